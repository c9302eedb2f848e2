//! Shared helpers of the tests that drive the packaged FMU through its C ABI.
#![allow(dead_code)] // each test binary uses a different subset

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{Common, InstanceCS};
use fmi::traits::FmiImport;
use std::path::PathBuf;

pub mod host_log;
pub mod raw;
pub mod session;

pub const FMU: &str = "JournalBearing";
pub const CRANK_FMU: &str = "SliderCrank";

#[path = "../../xtask/src/source_stamp.rs"]
mod source_stamp;

/// `fmu-build/<identifier>.fmu`. Panics, so the test fails rather than passes, when the FMU
/// is missing or fmu-build/ was not packaged from the current source (its source stamp
/// differs): run `cargo xtask fmu`, or `cargo xtask test`, which builds them first.
pub fn fmu_path(identifier: &str) -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if let Err(message) = source_stamp::check_fresh(&root) {
        panic!("{message}");
    }
    let path = root.join(format!("fmu-build/{identifier}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing although fmu-build/ is stamped: run `cargo xtask fmu`",
        path.display()
    );
    path
}

/// The packaged JournalBearing FMU through the importer (see [`fmu_path`]).
pub fn import() -> Fmi2Import {
    fmi::import::from_path(fmu_path(FMU)).expect("the FMU imports")
}

/// Both packaged FMUs with their binaries loaded for raw calls (see [`fmu_path`]).
pub fn raw_fmus() -> [raw::RawFmu; 2] {
    let bearing = raw::RawFmu::load(&fmu_path(FMU)).expect("JournalBearing.fmu loads");
    let crank = raw::RawFmu::load(&fmu_path(CRANK_FMU)).expect("SliderCrank.fmu loads");
    [bearing, crank]
}

/// Value reference of `name`, read from the FMU's own modelDescription.xml.
pub fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|_| panic!("variable {name} in modelDescription.xml"))
        .value_reference
}

pub fn vrs(import: &Fmi2Import, names: &[&str]) -> Vec<u32> {
    names.iter().map(|name| vr(import, name)).collect()
}

/// The SliderCrank parameters that must be finite and > 0.
pub const CRANK_POSITIVE: [&str; 8] = [
    "clearance",
    "crank_length",
    "rod_length",
    "crank_inertia",
    "rod_inertia",
    "crank_mass",
    "rod_mass",
    "slider_mass",
];

pub const INPUTS: [&str; 5] = ["e_x", "e_y", "v_x", "v_y", "omega"];
pub const OUTPUTS: [&str; 17] = [
    "F_x",
    "F_y",
    "eps",
    "h_min",
    "p_max",
    "theta_1",
    "theta_2",
    "K_xx",
    "K_xy",
    "K_yx",
    "K_yy",
    "C_xx",
    "C_xy",
    "C_yx",
    "C_yy",
    "friction_torque",
    "power_loss",
];

/// A new instance in Initialization Mode (start time 0, no stop time).
pub fn in_initialization(import: &Fmi2Import, name: &str) -> InstanceCS {
    let mut instance = import
        .instantiate_cs(name, false, true)
        .expect("instantiates");
    Common::setup_experiment(&mut instance, None, 0.0, None).expect("setup");
    Common::enter_initialization_mode(&mut instance).expect("enter init");
    instance
}

/// A new instance after initialization with the default parameters.
pub fn initialized(import: &Fmi2Import, name: &str) -> InstanceCS {
    let mut instance = in_initialization(import, name);
    Common::exit_initialization_mode(&mut instance).expect("exit init");
    instance
}

pub fn get_reals(instance: &mut InstanceCS, vrs: &[u32]) -> Result<Vec<f64>, fmi::fmi2::Fmi2Error> {
    let mut out = vec![0.0; vrs.len()];
    Common::get_real(instance, vrs, &mut out)?;
    Ok(out)
}
