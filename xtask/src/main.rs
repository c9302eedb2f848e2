//! Project tasks: `cargo xtask <task>`.
//!
//! * `fmu`      build the cdylib for glibc >= 2.17 (cargo-zigbuild, see `zig.rs`), package
//!   every FMU into `fmu-build/<id>.fmu`, and the coupled system with them into
//!   `fmu-build/SliderCrankBearing.ssp` (from `ssp/`)
//! * `xml`      regenerate `modelDescription/<id>.xml` from the variable tables
//! * `validate` run `fmpy validate` (pinned, in a project-local `.venv`) on every `.fmu`
//! * `cross-check` `fmu`, then an FMI Cross-Check vendor tree in `fmu-build/cross-check` with
//!   FMPy's import results, checked by FMPy's `validate_vendor_repo`
//! * `test`     `fmu`, `validate`, `cross-check`, `cargo test --release` with the FMU tests
//!   required to run, then the fmpy harness (`tests/fmpy`) and the sweep package's tests
//!   (`python/tests`), each pytest in the venv, then `memcheck`; prints the counts of each and
//!   their total
//! * `fmpy`     `fmu`, then the fmpy harness alone
//! * `sweep`    `fmu` if fmu-build/ is missing or stale, then `python -m lubejoint_sweep sweep
//!   <args>` in the venv: a parameter sweep of cases on Dask (python/, the README's sweep section)
//! * `sweep-bench` the same, then `python -m lubejoint_sweep bench <args>`: the sweep's speed-up
//!   on 2 workers and its scheduling overhead per case
//! * `memcheck` a full life cycle of every FMU under valgrind memcheck (no error, no leak)
//! * `reproduce` `fmu`, then `cosim reproduce` (the paper's study into `results/`), then
//!   `publish-results`
//! * `publish-results` results/REPORT.md and one L/D's figures into docs/results.md
//! * `bench`    `fmu`, then `cosim bench` (run times through the FMUs and monolithic, side by
//!   side; the physics kernels have criterion benches: `cargo bench`)
//!
//! One library binary serves every FMU (it dispatches on the GUID), so packaging copies the
//! same `.so` under each FMU's modelIdentifier. The list of FMUs comes from the library itself
//! (`fmu-metadata list`), so a new FMU in `lubejoint::fmus::REGISTRY` is packaged with no
//! change here.

mod cross_check;
mod fmu;
mod harness;
mod memcheck;
mod old_root;
#[allow(dead_code)] // `check_fresh` is for the tests that include this file
mod source_stamp;
mod ssp;
mod sweep;
mod system;
mod validate;
mod zig;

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

/// Test counts of a runner, printed as `N passed, N failed, N skipped`.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
pub struct Counts {
    pub passed: u64,
    pub failed: u64,
    pub skipped: u64,
}

impl std::ops::Add for Counts {
    type Output = Counts;
    fn add(self, other: Counts) -> Counts {
        Counts {
            passed: self.passed + other.passed,
            failed: self.failed + other.failed,
            skipped: self.skipped + other.skipped,
        }
    }
}

impl std::fmt::Display for Counts {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(
            f,
            "{} passed, {} failed, {} skipped",
            self.passed, self.failed, self.skipped
        )
    }
}

/// `cargo xtask test`: the Rust tests, then the Python suites even when they failed, so one
/// run reports all, then the memory check.
fn test(extra: &[String]) -> Result {
    let archives = fmu::build_fmus()?;
    validate::validate()?;
    cross_check::cross_check(&archives)?;
    let (rust, rust_result) = fmu::cargo_test(extra);
    let (fmpy, fmpy_result) = harness::pytest(harness::FMPY);
    let (sweep, sweep_result) = harness::pytest(harness::SWEEP);
    println!("total: {}", rust + fmpy + sweep);
    rust_result.and(fmpy_result).and(sweep_result)?;
    memcheck::memcheck()
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmu") => fmu::build_fmus().map(|_| ()),
        Some("xml") => fmu::write_xml(),
        Some("validate") => validate::validate(),
        Some("cross-check") => fmu::build_fmus().and_then(|a| cross_check::cross_check(&a)),
        Some("test") => test(&args[1..]),
        Some("fmpy") => fmu::build_fmus().and_then(|_| harness::pytest(harness::FMPY).1),
        Some("sweep") => sweep::package("sweep", &args[1..]),
        Some("sweep-bench") => sweep::package("bench", &args[1..]),
        Some("memcheck") => memcheck::memcheck(),
        Some("reproduce") => fmu::build_fmus().and_then(|_| fmu::reproduce(&args[1..])),
        Some("bench") => fmu::build_fmus().and_then(|_| fmu::cosim("bench", &args[1..])),
        Some("publish-results") => fmu::publish_study(&root().join("results"), &root().join("docs")),
        _ => Err(
            "usage: cargo xtask fmu | xml | validate | cross-check | test [cargo test args] | fmpy | sweep SWEEP.toml --out DIR [args] | sweep-bench [args] | memcheck | reproduce [cosim reproduce args] | publish-results | bench [cosim bench args]"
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
