//! An old Debian (bullseye: glibc 2.31, older than the 2.35 a native build needs) as a chroot,
//! for the test that loads the packaged FMUs there (tests/fmi_old_glibc.rs). Made once with
//! debootstrap from deb.debian.org into the user's cache (~5 min, ~300 MB) and reused; without
//! root (chroot needs it) the test is skipped and says why.

use crate::system::{ensure_debian_packages, output, run};
use crate::Result;
use std::path::PathBuf;
use std::process::Command;

const SUITE: &str = "bullseye";
const MIRROR: &str = "http://deb.debian.org/debian";
/// Written after a complete debootstrap, so an interrupted one is redone.
const STAMP: &str = "lubejoint-root-complete";

/// The chroot to hand to the tests as LUBEJOINT_OLD_GLIBC_ROOT, or None when this machine
/// cannot make one.
pub fn old_glibc_root() -> Option<PathBuf> {
    match prepare() {
        Ok(root) => Some(root),
        Err(reason) => {
            eprintln!("xtask: no {SUITE} root for the old-glibc load test: {reason}");
            None
        }
    }
}

fn prepare() -> Result<PathBuf> {
    let dir = crate::zig::tools_dir().join(format!("debian-{SUITE}"));
    if dir.join(STAMP).exists() {
        return Ok(dir);
    }
    let uid = output(Command::new("id").arg("-u"))?;
    if uid.trim() != "0" {
        return Err("debootstrap and chroot need root".into());
    }
    ensure_debian_packages(&["debootstrap"], "the old-glibc root")?;
    eprintln!(
        "xtask: creating a Debian {SUITE} root in {} (once)",
        dir.display()
    );
    run(Command::new("debootstrap")
        .args(["--variant=minbase", "--include=python3", SUITE])
        .arg(&dir)
        .arg(MIRROR))?;
    std::fs::write(dir.join(STAMP), SUITE).map_err(|e| e.to_string())?;
    Ok(dir)
}
