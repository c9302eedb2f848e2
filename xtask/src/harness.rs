//! The Python test suites, each pytest in the project-local venv against the freshly built
//! FMUs and the release `cosim` binary: the fmpy harness (`tests/fmpy`) and the sweep
//! package's tests (`python/tests`).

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

/// The release `cosim` (cheap when already built).
pub fn build_cosim() -> Result {
    run(cargo().current_dir(root()).args([
        "build",
        "--release",
        "-p",
        "lubejoint-cosim",
        "--bin",
        "cosim",
    ]))
}

/// A Python test suite: its folder and the label of its counts line.
#[derive(Clone, Copy)]
pub struct Suite {
    pub dir: &'static str,
    pub label: &'static str,
}

pub const FMPY: Suite = Suite {
    dir: "tests/fmpy",
    label: "fmpy",
};

pub const SWEEP: Suite = Suite {
    dir: "python/tests",
    label: "sweep",
};

/// Runs a suite; prints `<label>: N passed, N failed, N skipped` and returns the counts
/// with the outcome. Fails when pytest fails, including exit code 5 (no tests collected).
pub fn pytest(suite: Suite) -> (Counts, Result) {
    match run_pytest(suite) {
        Ok((counts, result)) => (counts, result),
        Err(message) => (Counts::default(), Err(message)),
    }
}

fn run_pytest(suite: Suite) -> Result<(Counts, Result)> {
    let venv = venv()?;
    // Both suites run the Rust master's CLI.
    build_cosim()?;
    let mut child = Command::new(venv.join("bin/python"))
        .current_dir(root())
        .args(["-m", "pytest", suite.dir, "-p", "no:cacheprovider"])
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
    let Suite { dir, label } = suite;
    println!("{label}: {counts}");
    let result = match status.code() {
        Some(0) if counts.passed > 0 => Ok(()),
        Some(0) => Err(format!("no test in {dir} passed (all skipped?)")),
        Some(5) => Err(format!("pytest collected no tests in {dir}")),
        _ => Err(format!("the tests in {dir} failed ({status})")),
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
