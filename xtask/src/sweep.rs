//! `cargo xtask sweep` and `sweep-bench`: the sweep package (`python/`) in the venv, with the
//! release `cosim` it runs each case with and the FMUs that cosim loads.

use crate::fmu::{build_fmus, target_dir};
use crate::harness::build_cosim;
use crate::system::run;
use crate::validate::venv;
use crate::{root, Result};
use std::path::Path;
use std::process::Command;

/// `python -m lubejoint_sweep <command> <extra>`, in the caller's directory so that relative
/// paths in `extra` mean what they say.
pub fn package(command: &str, extra: &[String]) -> Result {
    ensure_fmus()?;
    let venv = venv()?;
    build_cosim()?;
    let mut args = extra.to_vec();
    if command == "sweep" {
        if let Some(out) = default_out(extra) {
            eprintln!("xtask: no --out given, writing the sweep to {out}");
            args.extend(["--out".to_string(), out]);
        }
    }
    run(Command::new(venv.join("bin/python"))
        .args(["-m", "lubejoint_sweep", command])
        .args(&args)
        .env("LUBEJOINT_COSIM", target_dir().join("release/cosim")))
}

/// The packaged FMUs, rebuilt only when missing or older than the source: a sweep reruns
/// often, and every case of it loads the same two archives.
fn ensure_fmus() -> Result {
    match crate::source_stamp::check_fresh(&root()) {
        Ok(()) => {
            eprintln!("xtask: fmu-build/ is current, not rebuilding the FMUs");
            Ok(())
        }
        Err(why) => {
            eprintln!("xtask: {why}; building them");
            build_fmus().map(|_| ())
        }
    }
}

/// `results/sweeps/<stem of the sweep file>` (git-ignored) for `cargo xtask sweep SWEEP.toml`
/// without `--out`, so that the one-line form works; None when `--out` is given or the first
/// argument is not a sweep file (the package then reports what is missing).
fn default_out(extra: &[String]) -> Option<String> {
    if extra
        .iter()
        .any(|a| a == "--out" || a.starts_with("--out="))
    {
        return None;
    }
    let sweep_file = extra.first().filter(|a| !a.starts_with('-'))?;
    let stem = Path::new(sweep_file)
        .file_stem()?
        .to_string_lossy()
        .into_owned();
    Some(
        root()
            .join("results/sweeps")
            .join(stem)
            .to_string_lossy()
            .into_owned(),
    )
}
