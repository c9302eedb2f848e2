//! An old Debian (bullseye: glibc 2.31, older than the 2.35 a native build needs) as a chroot,
//! for the test that loads the packaged FMUs there (tests/fmi_old_glibc.rs). Made once with
//! debootstrap from the Debian mirror this machine's apt uses, into the user's cache (~5 min,
//! ~300 MB) and reused; without
//! root (chroot needs it) the test is skipped and says why.

use crate::system::{ensure_debian_packages, output, run};
use crate::Result;
use std::path::PathBuf;
use std::process::Command;

const SUITE: &str = "bullseye";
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
    let mut debootstrap = Command::new("debootstrap");
    debootstrap
        .args(["--variant=minbase", "--include=python3", SUITE])
        .arg(&dir);
    // The mirror apt is set up with here; without one, debootstrap's own default.
    if let Some(mirror) = apt_mirror() {
        debootstrap.arg(mirror);
    }
    run(&mut debootstrap)?;
    std::fs::write(dir.join(STAMP), SUITE).map_err(|e| e.to_string())?;
    Ok(dir)
}

/// The first Debian archive URI in apt's sources (deb822 `URIs:` or one-line `deb URI …`).
fn apt_mirror() -> Option<String> {
    let mut files = vec![PathBuf::from("/etc/apt/sources.list")];
    if let Ok(entries) = std::fs::read_dir("/etc/apt/sources.list.d") {
        let mut enabled: Vec<PathBuf> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "list" || x == "sources"))
            .collect();
        enabled.sort();
        files.extend(enabled);
    }
    files
        .iter()
        .find_map(|path| mirror_in(&std::fs::read_to_string(path).ok()?))
}

/// The first Debian archive URI of one apt sources file.
fn mirror_in(text: &str) -> Option<String> {
    text.lines().find_map(|line| {
        let line = line.trim();
        let uri = if let Some(rest) = line.strip_prefix("URIs:") {
            rest.split_whitespace().next()
        } else if let Some(rest) = line.strip_prefix("deb ") {
            rest.split_whitespace().find(|word| !word.starts_with('['))
        } else {
            None
        }?;
        let debian_archive = uri.trim_end_matches('/').ends_with("/debian");
        (uri.starts_with("http") && debian_archive).then(|| uri.to_string())
    })
}

#[cfg(test)]
mod tests {
    use super::mirror_in;

    #[test]
    fn finds_the_debian_archive_in_apt_sources() {
        let deb822 = "Types: deb\nURIs: http://mirror.example/debian-security\n\nTypes: deb\nURIs: http://mirror.example/debian\nSuites: bookworm\n";
        assert_eq!(
            mirror_in(deb822).as_deref(),
            Some("http://mirror.example/debian")
        );
        let one_line = "# comment\ndeb [arch=amd64] http://mirror.example/debian/ bookworm main\n";
        assert_eq!(
            mirror_in(one_line).as_deref(),
            Some("http://mirror.example/debian/")
        );
        assert_eq!(
            mirror_in("deb https://apt.example/repo stable main\n"),
            None
        );
    }
}
