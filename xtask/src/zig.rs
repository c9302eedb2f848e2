//! The FMU binary for glibc 2.17 (the manylinux2014 baseline): cargo-zigbuild links it with
//! zig against glibc 2.17's symbol versions, so it loads on RHEL 7 and everything newer, not
//! only on systems as new as the build machine (a native build asks for GLIBC_2.35's `hypot`).
//!
//! Both tools are pinned and installed into the user's cache (`$XDG_CACHE_HOME` or
//! `~/.cache`, `lubejoint-tools/`) on first use: a fresh CI machine installs them itself, a CI
//! cache of that folder or a second run finds them after a version check of milliseconds.
//! (Not under the workspace: with zig there, cargo-zigbuild hands bindgen no include paths and
//! fmi-sys's bindings fail with "stddef.h not found"; from the cache folder it works.)
//! cargo-zigbuild from crates.io with `cargo install --locked`, zig from PyPI's `ziglang` wheel
//! with the project venv's pip (`pip install --target`, so it does not mix with the harness).

use crate::fmu::{cargo, target_dir};
use crate::system::{ensure_debian_packages, output, run};
use crate::{root, validate, Result};
use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

const CARGO_ZIGBUILD_VERSION: &str = "0.25.0";
/// zig 0.15 is the first whose target parsing cargo-zigbuild 0.25 passes to bindgen (fmi-sys
/// generates its bindings with bindgen); 0.14 fails there.
const ZIGLANG_VERSION: &str = "0.15.2";
/// The oldest glibc the packaged binary may need.
pub const GLIBC_VERSION: &str = "2.17";

pub fn tools_dir() -> PathBuf {
    let cache = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|home| PathBuf::from(home).join(".cache")))
        .unwrap_or_else(std::env::temp_dir);
    cache.join("lubejoint-tools")
}

/// `<arch>-unknown-linux-gnu.2.17`: cargo-zigbuild's spelling of "this glibc at most".
fn target() -> String {
    format!("{}-unknown-linux-gnu", std::env::consts::ARCH)
}

fn version_is(command: &mut Command, wanted: &str) -> bool {
    output(command).is_ok_and(|out| out.trim().ends_with(wanted))
}

fn cargo_zigbuild() -> Result<PathBuf> {
    let binary = tools_dir().join("bin/cargo-zigbuild");
    if version_is(
        Command::new(&binary).arg("--version"),
        CARGO_ZIGBUILD_VERSION,
    ) {
        return Ok(binary);
    }
    eprintln!(
        "xtask: installing cargo-zigbuild {CARGO_ZIGBUILD_VERSION} into {}",
        tools_dir().display()
    );
    run(cargo()
        .args(["install", "cargo-zigbuild", "--locked", "--version"])
        .arg(CARGO_ZIGBUILD_VERSION)
        .arg("--root")
        .arg(tools_dir()))?;
    Ok(binary)
}

fn zig() -> Result<PathBuf> {
    let dir = tools_dir().join(format!("ziglang-{ZIGLANG_VERSION}"));
    let binary = dir.join("ziglang/zig");
    if version_is(Command::new(&binary).arg("version"), ZIGLANG_VERSION) {
        return Ok(binary);
    }
    eprintln!(
        "xtask: installing zig {ZIGLANG_VERSION} (PyPI ziglang) into {}",
        dir.display()
    );
    let python = validate::venv()?.join("bin/python");
    run(validate::pip_install(&python)
        .arg("--upgrade")
        .arg("--target")
        .arg(&dir)
        .arg(format!("ziglang=={ZIGLANG_VERSION}")))?;
    Ok(binary)
}

/// Builds the cdylib for glibc 2.17 and returns the packaged form: the `fmu` profile keeps
/// the symbol table (zig's linker drops it when the profile strips), then `strip
/// --strip-debug` removes only the debug info, so panic backtraces in the FMU log stay
/// readable and the binary stays small (~0.9 MB instead of ~5 MB).
pub fn build_glibc_baseline() -> Result<PathBuf> {
    ensure_debian_packages(&["binutils"], "strip and objdump for the packaged binary")?;
    let cargo_zigbuild = cargo_zigbuild()?;
    let zig = zig()?;
    let started = Instant::now();
    let triple = target();
    run(Command::new(cargo_zigbuild)
        .current_dir(root())
        .env("CARGO_ZIGBUILD_ZIG_PATH", zig)
        .args([
            "zigbuild",
            "--profile",
            "fmu",
            "-p",
            "lubejoint",
            "--lib",
            "--target",
        ])
        .arg(format!("{triple}.{GLIBC_VERSION}")))?;
    let built = target_dir().join(&triple).join("fmu/liblubejoint.so");
    let stripped = built.with_file_name("liblubejoint.packaged.so");
    run(Command::new("strip")
        .arg("--strip-debug")
        .arg(&built)
        .arg("-o")
        .arg(&stripped))?;
    eprintln!(
        "xtask: glibc {GLIBC_VERSION} build took {:.1} s",
        started.elapsed().as_secs_f64()
    );
    Ok(stripped)
}
