//! `cargo xtask cross-check`: an FMI Cross-Check vendor tree under `fmu-build/cross-check/`
//! (the layout and files of the modelica/fmi-cross-check rules), with FMPy's import result,
//! validated by FMPy's `validate_vendor_repo`.
//!
//! * `fmus/2.0/cs/<platform>/lubejoint/<version>/<Model>/`: `<Model>.fmu` and, from the
//!   committed `tests/reference/<Model>/`, `<Model>_ref.csv`, `<Model>_ref.opt`,
//!   `<Model>_in.csv` and `README.md`;
//! * `results/2.0/cs/<platform>/FMPy/<fmpy version>/lubejoint/<version>/<Model>/`: `passed` (or
//!   `failed`) and `<Model>_out.csv`, written by `tests/fmpy/cross_check_import.py`.
//!
//! Every packaged FMU must have a committed reference, so a new FMU cannot skip the check.

use crate::fmu::platform;
use crate::system::run;
use crate::validate::venv;
use crate::{root, Result};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// The exporting tool's name in the tree.
const TOOL: &str = "lubejoint";

/// The files of `tests/reference/<Model>/` that go beside the FMU.
const REFERENCE_FILES: [&str; 4] = ["_ref.csv", "_ref.opt", "_in.csv", "README.md"];

/// The FMU package's version, from the root Cargo.toml (`[package] version = "..."`).
fn package_version() -> Result<String> {
    let path = root().join("Cargo.toml");
    let text =
        fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    text.lines()
        .skip_while(|line| line.trim() != "[package]")
        .take_while(|line| !line.starts_with('[') || line.trim() == "[package]")
        .find_map(|line| {
            let (key, value) = line.split_once('=')?;
            (key.trim() == "version").then(|| value.trim().trim_matches('"').to_string())
        })
        .ok_or_else(|| format!("no [package] version in {}", path.display()))
}

fn copy(from: &Path, to: &Path) -> Result {
    fs::copy(from, to)
        .map(|_| ())
        .map_err(|e| format!("cannot copy {} to {}: {e}", from.display(), to.display()))
}

/// Writes the test-FMU part of the tree for `archives` (fmu-build/<Model>.fmu).
fn write_fmus(tree: &Path, archives: &[PathBuf], version: &str) -> Result {
    let exporter = tree
        .join("fmus/2.0/cs")
        .join(platform()?)
        .join(TOOL)
        .join(version);
    for archive in archives {
        let model = archive
            .file_stem()
            .and_then(|s| s.to_str())
            .ok_or_else(|| format!("odd FMU name {}", archive.display()))?;
        let reference = root().join("tests/reference").join(model);
        if !reference.is_dir() {
            return Err(format!(
                "{model} has no committed reference in {} (see examples/reference_outputs.rs)",
                reference.display()
            ));
        }
        let dir = exporter.join(model);
        fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        copy(archive, &dir.join(format!("{model}.fmu")))?;
        for suffix in REFERENCE_FILES {
            let name = if suffix == "README.md" {
                suffix.to_string()
            } else {
                format!("{model}{suffix}")
            };
            copy(&reference.join(&name), &dir.join(&name))?;
        }
    }
    Ok(())
}

/// Every result directory of the tree has `passed`.
fn check_passed(tree: &Path, archives: &[PathBuf]) -> Result {
    let mut passed = Vec::new();
    let mut pending = vec![tree.join("results")];
    while let Some(dir) = pending.pop() {
        for entry in fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))? {
            let path = entry.map_err(|e| e.to_string())?.path();
            if path.is_dir() {
                pending.push(path);
            } else if path.file_name().is_some_and(|n| n == "passed") {
                passed.push(path);
            }
        }
    }
    if passed.len() == archives.len() {
        Ok(())
    } else {
        Err(format!(
            "FMPy's import passed for {} of {} FMUs (see the verdicts above)",
            passed.len(),
            archives.len()
        ))
    }
}

/// Builds the tree for `archives`, imports it with FMPy and validates it.
pub fn cross_check(archives: &[PathBuf]) -> Result {
    let started = Instant::now();
    let venv = venv()?;
    let python = venv.join("bin/python");
    let tree = root().join("fmu-build/cross-check");
    if tree.exists() {
        fs::remove_dir_all(&tree).map_err(|e| format!("cannot clear {}: {e}", tree.display()))?;
    }
    write_fmus(&tree, archives, &package_version()?)?;
    // The import script exits non-zero when an import fails; the verdict files say which.
    let import = run(Command::new(&python)
        .arg(root().join("tests/fmpy/cross_check_import.py"))
        .arg(&tree)
        .env("PYTHONDONTWRITEBYTECODE", "1"));
    eprintln!(
        "xtask: fmpy.cross_check.validate_vendor_repo {}",
        tree.display()
    );
    // It exits with the number of problems and prints them.
    run(Command::new(&python)
        .args(["-m", "fmpy.cross_check.validate_vendor_repo"])
        .arg(&tree)
        .env("PYTHONDONTWRITEBYTECODE", "1"))
    .map_err(|e| format!("the cross-check tree has problems: {e}"))?;
    import?;
    check_passed(&tree, archives)?;
    eprintln!(
        "xtask: `cargo xtask cross-check` wrote {} in {:.1} s",
        tree.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_package_version() {
        let version = package_version().unwrap();
        assert!(
            version.split('.').count() == 3 && version.split('.').all(|p| p.parse::<u32>().is_ok()),
            "{version}"
        );
    }
}
