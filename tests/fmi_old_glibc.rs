//! The packaged FMUs on an older Linux than the build machine: a Debian bullseye root (glibc
//! 2.31; a native build needs 2.35) entered with chroot, where tests/old_glibc/load_fmu.py
//! loads each binary with ctypes and runs a short life cycle. Its outputs must be bit for bit
//! those of the same run here, and the native build must fail to load there (or this root
//! would not test anything).
//!
//! `cargo xtask test` makes the root once (debootstrap, as root) and passes it in
//! LUBEJOINT_OLD_GLIBC_ROOT; without it the test is skipped and says why.

mod common;

use common::raw::{callbacks, RawFmu, Records};
use common::*;
use fmi::fmi2::binding::*;
use fmi::traits::FmiImport;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The Debian bullseye root `cargo xtask test` makes with debootstrap when it can (that needs
/// root), which then also runs this file's ignored test.
fn old_root() -> PathBuf {
    let root = std::env::var_os("LUBEJOINT_OLD_GLIBC_ROOT").expect(
        "LUBEJOINT_OLD_GLIBC_ROOT names a root with glibc 2.31 (`cargo xtask test` sets it)",
    );
    PathBuf::from(root)
}

/// Runs the loader in the chroot on `binary` (copied in); returns its stdout or stderr.
fn load_in_root(root: &Path, fmu: &RawFmu, binary: &Path) -> Result<String, String> {
    let work = root.join(format!("tmp/lubejoint-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/old_glibc/load_fmu.py");
    std::fs::copy(&script, work.join("load_fmu.py")).unwrap();
    std::fs::copy(binary, work.join("fmu.so")).unwrap();
    let inside = Path::new("/").join(work.strip_prefix(root).unwrap());
    let variables = fmu
        .import
        .model_description()
        .model_variables
        .variables
        .iter()
        .map(|v| format!("{}={}", v.value_reference, v.name))
        .collect::<Vec<_>>();
    let out = Command::new("chroot")
        .arg(root)
        .arg("python3")
        .arg(inside.join("load_fmu.py"))
        .arg(inside.join("fmu.so"))
        .arg(fmu.guid.to_str().unwrap())
        .arg(&fmu.identifier)
        .args(variables)
        .output()
        .expect("chroot runs");
    std::fs::remove_dir_all(&work).unwrap();
    if out.status.success() {
        Ok(String::from_utf8(out.stdout).unwrap())
    } else {
        Err(String::from_utf8_lossy(&out.stderr).into_owned())
    }
}

/// The loader's run, here through the raw ABI: the same calls, the same outputs.
fn run_here(fmu: &RawFmu) -> Vec<(String, f64)> {
    let records = Records::default();
    let functions = callbacks(&records);
    let lib = &fmu.lib;
    let vr = |name: &str| vr(&fmu.import, name);
    unsafe {
        let c = lib.fmi2Instantiate(
            c"here".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            fmu.guid.as_ptr(),
            std::ptr::null(),
            &functions,
            0,
            0,
        );
        assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(lib.fmi2EnterInitializationMode(c), 0);
        assert_eq!(lib.fmi2ExitInitializationMode(c), 0);
        let set = |name: &str, value: f64| assert_eq!(lib.fmi2SetReal(c, &vr(name), 1, &value), 0);
        let outputs: &[&str] = if fmu.identifier == FMU {
            set("e_x", 10e-6);
            set("e_y", -5e-6);
            set("v_x", 1e-3);
            set("omega", 250.0);
            assert_eq!(lib.fmi2DoStep(c, 0.0, 1e-4, 1), 0);
            &["F_x", "F_y", "K_xx", "C_yy"]
        } else {
            for t in 0..100 {
                assert_eq!(lib.fmi2DoStep(c, t as f64 * 1e-5, 1e-5, 1), 0);
            }
            &["q", "e_x", "mechanical_energy"]
        };
        let values = outputs
            .iter()
            .map(|name| {
                let mut value = f64::NAN;
                assert_eq!(lib.fmi2GetReal(c, &vr(name), 1, &mut value), 0);
                (name.to_string(), value)
            })
            .collect();
        lib.fmi2FreeInstance(c);
        values
    }
}

#[test]
#[ignore = "needs LUBEJOINT_OLD_GLIBC_ROOT, a glibc 2.31 root (`cargo xtask test` makes one and runs this when it can)"]
fn the_packaged_fmus_load_and_compute_the_same_on_glibc_2_31() {
    let root = old_root();
    let fmus = raw_fmus();
    for fmu in &fmus {
        let binary = fmu
            .import
            .archive_path()
            .join(format!("binaries/linux64/{}.so", fmu.identifier));
        let printed = load_in_root(&root, fmu, &binary)
            .unwrap_or_else(|e| panic!("{} in the old root: {e}", fmu.identifier));
        let mut lines = printed.lines();
        let glibc = lines
            .next()
            .unwrap()
            .strip_prefix("glibc=")
            .unwrap()
            .to_owned();
        assert!(
            glibc.starts_with("2.") && glibc.as_str() < "2.35",
            "root glibc {glibc}"
        );
        // Python's repr of a float round-trips exactly.
        let there: Vec<(String, f64)> = lines
            .map(|line| {
                let (name, value) = line.split_once('=').unwrap();
                (name.to_owned(), value.parse().unwrap())
            })
            .collect();
        let here = run_here(fmu);
        let bits = |v: &[(String, f64)]| {
            v.iter()
                .map(|(n, x)| (n.clone(), x.to_bits()))
                .collect::<Vec<_>>()
        };
        assert_eq!(
            bits(&there),
            bits(&here),
            "{} on glibc {glibc}",
            fmu.identifier
        );
    }
    // The native build (GLIBC_2.35's hypot) does not load there: the root is old enough to
    // tell the two builds apart.
    let native = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/release/liblubejoint.so");
    if native.exists() {
        let error = load_in_root(&root, &fmus[0], &native).expect_err("native build must fail");
        assert!(error.contains("GLIBC_2."), "{error}");
    }
}
