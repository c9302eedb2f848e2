//! What the FMU-level tests of the cosim crate share: the workspace root and its packaged FMUs.

use std::path::{Path, PathBuf};

#[path = "../../../xtask/src/source_stamp.rs"]
mod source_stamp;

pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// `fmu-build/<identifier>.fmu` of the workspace. Panics, so the test fails, when fmu-build/ is
/// missing or was not packaged from the current source (`cargo xtask fmu` builds it).
pub fn fmu(identifier: &str) -> PathBuf {
    let root = root();
    if let Err(message) = source_stamp::check_fresh(&root) {
        panic!("{message}");
    }
    let path = root.join(format!("fmu-build/{identifier}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing although fmu-build/ is stamped: run `cargo xtask fmu`",
        path.display()
    );
    path
}

/// A fresh directory for one test's files.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
