//! Running commands, and installing the Debian packages the build needs when they are missing.

use crate::Result;
use std::process::Command;

/// Runs `command`, failing with its description if it does not succeed.
pub fn run(command: &mut Command) -> Result {
    let description = format!("{command:?}");
    let status = command
        .status()
        .map_err(|e| format!("cannot run {description}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{description} failed ({status})"))
    }
}

/// Runs `command` and returns its standard output.
pub fn output(command: &mut Command) -> Result<String> {
    let description = format!("{command:?}");
    let out = command
        .output()
        .map_err(|e| format!("cannot run {description}: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "{description} failed ({}):\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    String::from_utf8(out.stdout).map_err(|e| format!("{description}: output is not UTF-8: {e}"))
}

fn installed(package: &str) -> bool {
    Command::new("dpkg")
        .args(["-s", package])
        .output()
        .map(|out| {
            out.status.success()
                && String::from_utf8_lossy(&out.stdout).contains("Status: install ok installed")
        })
        .unwrap_or(false)
}

/// Installs the missing ones of `packages` with apt-get, saying so first. `why` explains the
/// need in the message.
pub fn ensure_debian_packages(packages: &[&str], why: &str) -> Result {
    if Command::new("dpkg").arg("--version").output().is_err() {
        eprintln!(
            "xtask: no dpkg here; assuming {} ({why}) are installed",
            packages.join(", ")
        );
        return Ok(());
    }
    let missing: Vec<&str> = packages.iter().copied().filter(|p| !installed(p)).collect();
    if missing.is_empty() {
        return Ok(());
    }
    eprintln!(
        "xtask: {} missing ({why}); installing with `apt-get install -y {}`",
        missing.join(", "),
        missing.join(" ")
    );
    let as_root = output(Command::new("id").arg("-u"))
        .map(|uid| uid.trim() == "0")
        .unwrap_or(false);
    let apt = |args: &[&str]| {
        let mut command = if as_root {
            Command::new("apt-get")
        } else {
            let mut sudo = Command::new("sudo");
            sudo.arg("apt-get");
            sudo
        };
        command.args(args).env("DEBIAN_FRONTEND", "noninteractive");
        run(&mut command)
    };
    apt(&["update"])?;
    let mut install = vec!["install", "-y", "--no-install-recommends"];
    install.extend(&missing);
    apt(&install)
}
