//! `cargo xtask memcheck`: a full life cycle of every FMU in fmu-build under valgrind memcheck
//! (examples/fmu_lifecycle.rs): no memory error and no definite or indirect leak.

use crate::fmu::{cargo, target_dir};
use crate::system::{ensure_debian_packages, run};
use crate::{root, Result};
use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

pub fn memcheck() -> Result {
    ensure_debian_packages(
        &["valgrind"],
        "the memory check runs the FMUs under valgrind memcheck",
    )?;
    run(cargo()
        .current_dir(root())
        .args(["build", "--release", "--example", "fmu_lifecycle"]))?;
    let mut fmus: Vec<PathBuf> = std::fs::read_dir(root().join("fmu-build"))
        .map_err(|e| format!("no fmu-build directory ({e}); run `cargo xtask fmu` first"))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|path| path.extension().is_some_and(|ext| ext == "fmu"))
        .collect();
    fmus.sort();
    if fmus.is_empty() {
        return Err("no .fmu files in fmu-build; run `cargo xtask fmu` first".into());
    }
    let started = Instant::now();
    // Still-reachable blocks are the C library's and the Rust runtime's (dynamic TLS, the
    // main thread's handle), not the FMUs'; definite and indirect leaks fail the check.
    run(Command::new("valgrind")
        .args([
            "--leak-check=full",
            "--errors-for-leak-kinds=definite,indirect",
            "--error-exitcode=1",
        ])
        .arg(target_dir().join("release/examples/fmu_lifecycle"))
        .args(&fmus))?;
    eprintln!(
        "xtask: memcheck of {} FMUs took {:.1} s",
        fmus.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
