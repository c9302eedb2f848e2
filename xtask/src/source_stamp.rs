//! The source stamp of the packaged FMUs: one hash of every file their binaries and model
//! descriptions are built from. `cargo xtask fmu` writes it to `fmu-build/source-stamp` once
//! every archive is written; the tests that load a packaged FMU recompute it from the working
//! tree and fail when it is missing or differs, so they can neither pass without FMUs nor run
//! against FMUs built from older source.
//!
//! This file is compiled into the xtask, tests/common and the cosim crate's FMU tests (by
//! `#[path]`), so the Rust side has one definition; tests/fmpy/conftest.py computes the same
//! hash for the fmpy harness.

use std::path::{Path, PathBuf};

/// Where the stamp lives, relative to the workspace root.
pub const STAMP_FILE: &str = "fmu-build/source-stamp";

/// The inputs of the FMU build, relative to the workspace root: every file under the
/// directories, and the single files (a missing single file counts as empty).
pub const SOURCES: [&str; 6] = [
    "src",
    "modelDescription",
    "build.rs",
    "Cargo.toml",
    "Cargo.lock",
    ".cargo/config.toml",
];

/// 64-bit FNV-1a over, for each source file in the byte order of its '/'-separated relative
/// path: the path, a 0 byte, the content's length (8 bytes, little-endian) and the content.
/// Written as 16 lower-case hex digits. Not a cryptographic hash: it detects edits, not forgery.
pub fn source_stamp(root: &Path) -> Result<String, String> {
    let mut files = Vec::new();
    for source in SOURCES {
        let path = root.join(source);
        if path.is_dir() {
            collect_files(root, &path, &mut files)?;
        } else {
            files.push(source.to_string());
        }
    }
    files.sort();
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut feed = |bytes: &[u8]| {
        for &byte in bytes {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    for relative in &files {
        let content = match std::fs::read(root.join(relative)) {
            Ok(content) => content,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
            Err(e) => return Err(format!("cannot read {relative}: {e}")),
        };
        feed(relative.as_bytes());
        feed(&[0]);
        feed(&(content.len() as u64).to_le_bytes());
        feed(&content);
    }
    Ok(format!("{hash:016x}"))
}

fn collect_files(root: &Path, dir: &Path, files: &mut Vec<String>) -> Result<(), String> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| format!("cannot list {}: {e}", dir.display()))?;
    for entry in entries {
        let path: PathBuf = entry
            .map_err(|e| format!("cannot list {}: {e}", dir.display()))?
            .path();
        if path.is_dir() {
            collect_files(root, &path, files)?;
        } else {
            let relative = path.strip_prefix(root).expect("under the root");
            let parts: Vec<String> = relative
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            files.push(parts.join("/"));
        }
    }
    Ok(())
}

/// `Err` with what to do unless `root`'s fmu-build holds a stamp equal to the source's.
pub fn check_fresh(root: &Path) -> Result<(), String> {
    let stamp_path = root.join(STAMP_FILE);
    let rebuild = "run `cargo xtask fmu` (`cargo xtask test` does it first)";
    let written = std::fs::read_to_string(&stamp_path).map_err(|e| {
        format!(
            "the packaged FMUs are not known to be built: {} ({e}); {rebuild}",
            stamp_path.display()
        )
    })?;
    let current = source_stamp(root)?;
    if written.trim() != current {
        return Err(format!(
            "the packaged FMUs in {} are stale: built from source stamp {}, the source is now \
             {current} (one of {} changed); {rebuild}",
            root.join("fmu-build").display(),
            written.trim(),
            SOURCES.join(", ")
        ));
    }
    Ok(())
}
