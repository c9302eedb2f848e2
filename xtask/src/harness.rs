//! The fmpy harness (`tests/fmpy`): pytest in the project-local venv, against the freshly
//! built FMUs and the release `cosim` binary.

use crate::fmu::{cargo, target_dir};
use crate::system::run;
use crate::validate::venv;
use crate::{root, Counts, Result};
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

/// Counts from pytest's closing line, e.g. `=== 3 failed, 57 passed, 1 skipped in 61.70s ===`.
fn parse_summary(line: &str) -> Option<Counts> {
    let body = line.trim().trim_matches('=').trim();
    let (counts, _) = body.rsplit_once(" in ")?;
    let mut summary = Counts::default();
    let mut any = false;
    for part in counts.split(',') {
        let mut words = part.split_whitespace();
        let (Some(n), Some(what)) = (words.next(), words.next()) else {
            return None;
        };
        let n: u64 = n.parse().ok()?;
        match what {
            "passed" => summary.passed += n,
            // Errors (in collection, fixtures) are failures too.
            "failed" | "error" | "errors" => summary.failed += n,
            "skipped" | "xfailed" | "deselected" => summary.skipped += n,
            // xpassed, warnings: neither pass nor fail a run.
            _ => {}
        }
        any = true;
    }
    any.then_some(summary)
}

/// Runs the harness; prints `fmpy: N passed, N failed, N skipped` and returns the counts
/// with the outcome. Fails when pytest fails, including exit code 5 (no tests collected).
pub fn pytest() -> (Counts, Result) {
    match run_pytest() {
        Ok((counts, result)) => (counts, result),
        Err(message) => (Counts::default(), Err(message)),
    }
}

fn run_pytest() -> Result<(Counts, Result)> {
    let venv = venv()?;
    // The harness compares with the Rust master's CLI (cheap when already built).
    run(cargo().current_dir(root()).args([
        "build",
        "--release",
        "-p",
        "lubejoint-cosim",
        "--bin",
        "cosim",
    ]))?;
    let mut child = Command::new(venv.join("bin/python"))
        .current_dir(root())
        .args(["-m", "pytest", "tests/fmpy", "-p", "no:cacheprovider"])
        .env("LUBEJOINT_COSIM", target_dir().join("release/cosim"))
        .env("LUBEJOINT_FMU_DIR", root().join("fmu-build"))
        .env("PYTHONDONTWRITEBYTECODE", "1")
        .stdout(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot run pytest: {e}"))?;
    let stdout = child.stdout.take().expect("piped");
    let mut summary = None;
    for line in BufReader::new(stdout).lines() {
        let line = line.map_err(|e| format!("reading pytest output: {e}"))?;
        println!("{line}");
        if line.starts_with('=') {
            summary = parse_summary(&line).or(summary);
        }
    }
    let status = child.wait().map_err(|e| format!("pytest: {e}"))?;
    let counts = summary.unwrap_or_default();
    println!("fmpy: {counts}");
    let result = match status.code() {
        Some(0) if counts.passed > 0 => Ok(()),
        Some(0) => Err("no fmpy harness test passed (all skipped?)".into()),
        Some(5) => Err("pytest collected no tests in tests/fmpy".into()),
        _ => Err(format!("the fmpy harness failed ({status})")),
    };
    Ok((counts, result))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_pytest_closing_lines() {
        let line = "============ 2 failed, 57 passed, 1 skipped, 3 warnings in 61.70s (0:01:01) ============";
        assert_eq!(
            parse_summary(line),
            Some(Counts {
                passed: 57,
                failed: 2,
                skipped: 1
            })
        );
        assert_eq!(
            parse_summary("=== 1 error in 0.12s ==="),
            Some(Counts {
                passed: 0,
                failed: 1,
                skipped: 0
            })
        );
        assert_eq!(
            parse_summary("==== 60 passed in 1.5s ===="),
            Some(Counts {
                passed: 60,
                failed: 0,
                skipped: 0
            })
        );
        // Section headers are not summaries.
        assert_eq!(parse_summary("===== test session starts ====="), None);
        assert_eq!(parse_summary("===== fmpy harness report ====="), None);
        assert_eq!(parse_summary("=== no tests ran in 0.01s ==="), None);
    }
}
