//! Project tasks: `cargo xtask <task>`.
//!
//! * `fmu`      build the release cdylib and package every FMU into `fmu-build/<id>.fmu`
//! * `xml`      regenerate `modelDescription/<id>.xml` from the variable tables
//! * `validate` run `fmpy validate` (pinned, in a project-local `.venv`) on every `.fmu`
//! * `test`     `fmu`, `validate`, `cargo test --release` with the FMU tests required to run,
//!   then `memcheck`
//! * `memcheck` a full life cycle of every FMU under valgrind memcheck (no error, no leak)
//! * `reproduce` `fmu`, then `cosim reproduce` (the paper's study into `results/`)
//!
//! One library binary serves every FMU (it dispatches on the GUID), so packaging copies the
//! same `.so` under each FMU's modelIdentifier. The list of FMUs comes from the library itself
//! (`fmu-metadata list`), so a new FMU in `lubejoint::fmus::REGISTRY` is packaged with no
//! change here.

mod fmu;
mod memcheck;
mod system;
mod validate;

use std::path::PathBuf;
use std::process::ExitCode;

/// The workspace root (this crate lives in `<root>/xtask`).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask is inside the workspace")
        .to_path_buf()
}

pub type Result<T = ()> = std::result::Result<T, String>;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmu") => fmu::build_fmus().map(|_| ()),
        Some("xml") => fmu::write_xml(),
        Some("validate") => validate::validate(),
        Some("test") => fmu::build_fmus()
            .and_then(|_| validate::validate())
            .and_then(|_| fmu::cargo_test(&args[1..]))
            .and_then(|_| memcheck::memcheck()),
        Some("memcheck") => memcheck::memcheck(),
        Some("reproduce") => fmu::build_fmus().and_then(|_| fmu::reproduce(&args[1..])),
        _ => Err(
            "usage: cargo xtask fmu | xml | validate | test [cargo test args] | memcheck | reproduce [cosim reproduce args]"
                .into(),
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}
