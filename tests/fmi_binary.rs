//! The packaged FMU binary as a Linux loader sees it: which glibc symbol versions it needs
//! (at most 2.17, the manylinux2014 baseline, so it loads on RHEL 7+, Ubuntu 14.04+, Debian 8+),
//! which symbols it exports (only the fmi2 functions), that it kept its symbol table (readable
//! panic backtraces), and that it computes bit for bit what the native build computes.
//!
//! Read with binutils' `objdump -T` / `nm`, independent tools of the linker that made it.

mod common;

use common::raw::{callbacks, RawFmu, Records};
use common::*;
use fmi::fmi2::binding::*;
use fmi::traits::FmiImport;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The FMI 2.0 functions a co-simulation binary exports (fmi2Functions.h without the
/// Model Exchange part): the common ones and the co-simulation ones.
const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

fn tool(program: &str, args: &[&str], binary: &Path) -> String {
    let out = Command::new(program)
        .args(args)
        .arg(binary)
        .output()
        .unwrap_or_else(|e| panic!("{program} (binutils) must be installed: {e}"));
    assert!(out.status.success(), "{program} {}", binary.display());
    String::from_utf8(out.stdout).unwrap()
}

/// The binary inside the packaged archive, as an importer unpacks it.
fn packaged_binary(fmu: &RawFmu) -> PathBuf {
    fmu.import
        .archive_path()
        .join(format!("binaries/linux64/{}.so", fmu.identifier))
}

/// `1.2.3` → [1, 2, 3], for comparing versions numerically (2.17 > 2.3).
fn version(text: &str) -> Vec<u32> {
    text.split('.').map(|part| part.parse().unwrap()).collect()
}

#[test]
fn needs_glibc_2_17_at_most_and_exports_only_the_fmi2_functions() {
    let fmus = raw_fmus();
    for fmu in &fmus {
        let binary = packaged_binary(fmu);
        let table = tool("objdump", &["-T"], &binary);
        let mut needed: Vec<&str> = table
            .split_whitespace()
            .filter_map(|word| {
                word.trim_matches(|c| c == '(' || c == ')')
                    .strip_prefix("GLIBC_")
            })
            .filter(|v| v.chars().all(|c| c.is_ascii_digit() || c == '.'))
            .collect();
        needed.sort_by_key(|v| version(v));
        let newest = needed.last().expect("the binary uses glibc");
        assert!(
            version(newest) <= version("2.17"),
            "{}: needs GLIBC_{newest}",
            fmu.identifier
        );
        let mut exported: Vec<String> = tool("nm", &["-D", "--defined-only"], &binary)
            .lines()
            .filter_map(|line| line.split_whitespace().nth(2).map(str::to_owned))
            .collect();
        exported.sort();
        let mut expected: Vec<String> = FMI2_CS_FUNCTIONS.iter().map(|s| s.to_string()).collect();
        expected.sort();
        assert_eq!(exported, expected, "{}: dynamic exports", fmu.identifier);
        // The symbol table stays (only debug info is stripped): a caught panic's backtrace
        // in the FMU log names the functions.
        let symbols = tool("nm", &[], &binary);
        assert!(
            symbols.contains("lubejoint") && symbols.lines().count() > 100,
            "{}: symbol table stripped",
            fmu.identifier
        );
    }
}

/// Loads a bare library (no archive) for raw calls with the packaged FMU's GUID.
fn load_library(path: &Path) -> Fmi2Binding {
    unsafe { Fmi2Binding::new(path) }.unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every output after a fixed run, as bit patterns: the bearing at points from the centre to
/// near contact (including K and C), the crank over 200 steps under a linearised film.
fn run(lib: &Fmi2Binding, fmu: &RawFmu) -> Vec<u64> {
    let records = Records::default();
    let functions = callbacks(&records);
    let c = unsafe {
        lib.fmi2Instantiate(
            c"bits".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            fmu.guid.as_ptr(),
            std::ptr::null(),
            &functions,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    let vr = |name: &str| vr(&fmu.import, name);
    let set = |name: &str, value: f64| {
        let r = vr(name);
        assert_eq!(
            unsafe { lib.fmi2SetReal(c, &r, 1, &value) },
            fmi2Status_fmi2OK
        );
    };
    let outputs: Vec<u32> = if fmu.identifier == FMU {
        OUTPUTS.iter().map(|n| vr(n)).collect()
    } else {
        [
            "e_x",
            "e_y",
            "v_x",
            "v_y",
            "q",
            "q_dot",
            "mechanical_energy",
            "film_work",
        ]
        .iter()
        .map(|n| vr(n))
        .collect()
    };
    let mut bits = Vec::new();
    let read = |bits: &mut Vec<u64>| {
        let mut values = vec![0.0; outputs.len()];
        let status =
            unsafe { lib.fmi2GetReal(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()) };
        assert_eq!(status, fmi2Status_fmi2OK, "{:?}", records.lock().unwrap());
        bits.extend(values.iter().map(|v| v.to_bits()));
    };
    unsafe {
        assert_eq!(
            lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2Status_fmi2OK
        );
        assert_eq!(lib.fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
    }
    let mut t = 0.0;
    if fmu.identifier == FMU {
        for (i, eps) in [0.1, 0.5, 0.9, 0.99].into_iter().enumerate() {
            let angle = 0.7 * i as f64;
            set("e_x", eps * 20e-6 * f64::cos(angle));
            set("e_y", eps * 20e-6 * f64::sin(angle));
            set("v_x", 1e-3);
            set("omega", 250.0);
            assert_eq!(unsafe { lib.fmi2DoStep(c, t, 1e-4, 0) }, fmi2Status_fmi2OK);
            t += 1e-4;
            read(&mut bits);
        }
    } else {
        for (name, value) in [("K_xx", 1e9), ("K_yy", 1e9), ("C_xx", 1e4), ("C_yy", 1e4)] {
            set(name, value);
        }
        for _ in 0..200 {
            assert_eq!(unsafe { lib.fmi2DoStep(c, t, 1e-5, 0) }, fmi2Status_fmi2OK);
            t += 1e-5;
            read(&mut bits);
        }
    }
    unsafe { lib.fmi2FreeInstance(c) };
    bits
}

#[test]
fn the_glibc_2_17_build_computes_bit_for_bit_what_the_native_build_does() {
    let fmus = raw_fmus();
    // `cargo xtask fmu` builds the native library too (for the metadata tool); the packaged
    // one is the zig-linked build of the same source.
    let native = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/release/liblubejoint.so");
    assert!(
        native.exists(),
        "{} missing (`cargo xtask fmu` builds it)",
        native.display()
    );
    let native = load_library(&native);
    for fmu in &fmus {
        let packaged = run(&fmu.lib, fmu);
        let reference = run(&native, fmu);
        assert_eq!(packaged.len(), reference.len());
        let differing = packaged
            .iter()
            .zip(&reference)
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            differing,
            0,
            "{}: {differing} of {} outputs differ",
            fmu.identifier,
            packaged.len()
        );
    }
}

#[test]
fn the_packaged_model_description_is_the_committed_one_with_version_and_date() {
    let fmus = raw_fmus();
    for fmu in &fmus {
        let packaged = fmu
            .model_description_xml()
            .expect("the archive has modelDescription.xml");
        let document = roxmltree::Document::parse(&packaged).expect("parses");
        let root = document.root_element();
        assert_eq!(root.attribute("version"), Some(env!("CARGO_PKG_VERSION")));
        let date = root
            .attribute("generationDateAndTime")
            .unwrap_or_else(|| panic!("{}: no generationDateAndTime", fmu.identifier));
        // xs:dateTime in UTC, as the xtask writes it: YYYY-MM-DDThh:mm:ssZ.
        let shape = date
            .chars()
            .map(|c| if c.is_ascii_digit() { 'd' } else { c })
            .collect::<String>();
        assert_eq!(shape, "dddd-dd-ddTdd:dd:ddZ", "{date}");
        // Nothing else differs from the committed file that tests/model_description.rs checks
        // against the code.
        let committed_path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join(format!("modelDescription/{}.xml", fmu.identifier));
        let committed = std::fs::read_to_string(committed_path).unwrap();
        let unstamped = packaged.replace(&format!(" generationDateAndTime=\"{date}\""), "");
        assert_eq!(unstamped, committed, "{}", fmu.identifier);
    }
}
