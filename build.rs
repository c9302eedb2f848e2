//! Links the FMU binary (the cdylib) with a version script that exports only the fmi2*
//! functions: rustc would also export every `#[no_mangle]` symbol of the dependencies (fmi-sys
//! brings `callback_log`), which could clash with an importer's own symbols.

use std::path::PathBuf;

fn main() {
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let script = out_dir.join("fmi2-exports.map");
    std::fs::write(
        &script,
        "{\n  global: fmi2*;\n  local: callback_log; *;\n};\n",
    )
    .expect("OUT_DIR is writable");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!(
            "cargo:rustc-cdylib-link-arg=-Wl,--version-script={}",
            script.display()
        );
    }
    println!("cargo:rerun-if-changed=build.rs");
}
