//! `cargo xtask validate`: fmpy's validator on every FMU in fmu-build.

use crate::system::{ensure_debian_packages, run};
use crate::{root, Result};
use std::path::PathBuf;
use std::process::Command;

/// Pinned so that validation results do not change under us.
const FMPY: &str = "fmpy==0.3.32";

/// The project-local virtual environment (git-ignored), created on first use.
fn venv() -> Result<PathBuf> {
    let venv = root().join(".venv");
    let python = venv.join("bin/python");
    let has_fmpy = |python: &PathBuf| {
        Command::new(python)
            .args([
                "-c",
                "import importlib.metadata as m; print(m.version('fmpy'))",
            ])
            .output()
            .map(|out| {
                out.status.success() && FMPY.ends_with(String::from_utf8_lossy(&out.stdout).trim())
            })
            .unwrap_or(false)
    };
    if python.exists() && has_fmpy(&python) {
        return Ok(venv);
    }
    let venv_works = Command::new("python3")
        .args(["-c", "import venv, ensurepip"])
        .output()
        .map(|out| out.status.success())
        .unwrap_or(false);
    if !venv_works {
        ensure_debian_packages(
            &["python3", "python3-venv"],
            "the fmpy validator runs in a venv",
        )?;
    }
    if !python.exists() {
        eprintln!("xtask: creating {}", venv.display());
        run(Command::new("python3").arg("-m").arg("venv").arg(&venv))?;
    }
    eprintln!("xtask: installing {FMPY} into {}", venv.display());
    run(Command::new(&python).args(["-m", "pip", "install", "--quiet", FMPY]))?;
    Ok(venv)
}

pub fn validate() -> Result {
    let venv = venv()?;
    let fmus: Vec<PathBuf> = std::fs::read_dir(root().join("fmu-build"))
        .map_err(|e| format!("no fmu-build directory ({e}); run `cargo xtask fmu` first"))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|path| path.extension().is_some_and(|ext| ext == "fmu"))
        .collect();
    if fmus.is_empty() {
        return Err("no .fmu files in fmu-build; run `cargo xtask fmu` first".into());
    }
    let mut failed = Vec::new();
    for fmu in &fmus {
        eprintln!("xtask: fmpy validate {}", fmu.display());
        // fmpy exits non-zero when it finds a problem.
        if run(Command::new(venv.join("bin/fmpy")).arg("validate").arg(fmu)).is_err() {
            failed.push(fmu.display().to_string());
        }
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "fmpy validate found problems in {}",
            failed.join(", ")
        ))
    }
}
