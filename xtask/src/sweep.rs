//! `cargo xtask sweep` and `sweep-bench`: the sweep package (`python/`) in the venv, with the
//! release `cosim` it runs each case with.

use crate::fmu::target_dir;
use crate::harness::build_cosim;
use crate::system::run;
use crate::validate::venv;
use crate::Result;
use std::process::Command;

/// `python -m lubejoint_sweep <command> <extra>`, in the caller's directory so that relative
/// paths in `extra` mean what they say.
pub fn package(command: &str, extra: &[String]) -> Result {
    let venv = venv()?;
    build_cosim()?;
    run(Command::new(venv.join("bin/python"))
        .args(["-m", "lubejoint_sweep", command])
        .args(extra)
        .env("LUBEJOINT_COSIM", target_dir().join("release/cosim")))
}
