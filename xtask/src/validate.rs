//! The project-local Python environment, and `cargo xtask validate`: fmpy's validator on
//! every FMU in fmu-build.

use crate::system::{ensure_debian_packages, run};
use crate::{root, Result};
use std::path::PathBuf;
use std::process::Command;

/// The pinned Python requirements: the harness's (fmpy, numpy, pytest and theirs) and the
/// sweep package's (dask, pyarrow, matplotlib and theirs), installed together so that pip
/// checks them against each other.
fn requirements() -> [PathBuf; 2] {
    [
        root().join("tests/fmpy/requirements.txt"),
        root().join("python/requirements.txt"),
    ]
}

/// The sweep package (`python/`), installed editable so that the venv runs the checked-out
/// code; its pyproject.toml is part of the stamp (entry points, dependencies).
fn sweep_package() -> PathBuf {
    root().join("python")
}

/// A copy of what the venv was last installed from: when one of the files changes, the venv
/// is brought up to date again.
const STAMP: &str = "lubejoint-requirements.txt";

/// `python -m pip install`, quietly, to which the caller adds what to install.
pub fn pip_install(python: &std::path::Path) -> Command {
    let mut command = Command::new(python);
    command.args([
        "-m",
        "pip",
        "install",
        "--quiet",
        "--disable-pip-version-check",
    ]);
    command
}

/// The project-local virtual environment (git-ignored), created on first use, with both
/// requirements files and the sweep package installed.
pub fn venv() -> Result<PathBuf> {
    let venv = root().join(".venv");
    let python = venv.join("bin/python");
    let requirements = requirements();
    let pyproject = sweep_package().join("pyproject.toml");
    let mut wanted = Vec::new();
    for path in requirements.iter().chain([&pyproject]) {
        let text =
            std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        wanted.extend(text);
    }
    let stamp = venv.join(STAMP);
    let python_runs = || {
        Command::new(&python)
            .args(["-c", "import sys"])
            .output()
            .map(|out| out.status.success())
            .unwrap_or(false)
    };
    if std::fs::read(&stamp).ok().as_ref() == Some(&wanted) && python_runs() {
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
            "the fmpy validator and test harness run in a venv",
        )?;
    }
    if !python_runs() {
        eprintln!("xtask: creating {}", venv.display());
        run(Command::new("python3").arg("-m").arg("venv").arg(&venv))?;
    }
    eprintln!(
        "xtask: installing {} and {} into {}",
        requirements[0].display(),
        requirements[1].display(),
        venv.display()
    );
    let mut install = pip_install(&python);
    for path in &requirements {
        install.arg("-r").arg(path);
    }
    run(&mut install)?;
    // Its dependencies are pinned above; setuptools (pinned there too) builds it offline.
    run(pip_install(&python)
        .args(["--no-deps", "--no-build-isolation", "--editable"])
        .arg(sweep_package()))?;
    std::fs::write(&stamp, &wanted)
        .map_err(|e| format!("cannot write {}: {e}", stamp.display()))?;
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
