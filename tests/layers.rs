//! The layering that the compiler cannot see by itself: the package that builds the FMU binary
//! must not depend (normally, with its default features) on the importer, the CLI or the
//! plotting stack, which belong to the co-simulation package (docs/architecture.md).

use std::process::Command;

/// Crates only the co-simulation side may use.
const CO_SIMULATION_ONLY: [&str; 6] = [
    "fmi",
    "clap",
    "indicatif",
    "env_logger",
    "plotters",
    "roxmltree",
];

#[test]
fn the_fmu_package_depends_on_no_co_simulation_crate() {
    let output = Command::new(env!("CARGO"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "tree",
            "--offline",
            "--locked",
            "-p",
            "lubejoint",
            "-e",
            "normal",
            "--prefix",
            "none",
        ])
        .output()
        .expect("cargo tree runs");
    assert!(
        output.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let tree = String::from_utf8(output.stdout).expect("UTF-8");
    let crates: Vec<&str> = tree
        .lines()
        .filter_map(|line| line.split_whitespace().next())
        .collect();
    assert!(
        crates.contains(&"nalgebra"),
        "unexpected cargo tree output:\n{tree}"
    );
    for forbidden in CO_SIMULATION_ONLY {
        assert!(
            !crates.contains(&forbidden),
            "the FMU package depends on {forbidden}:\n{tree}"
        );
    }
}
