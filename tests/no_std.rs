//! Builds `tests/no_std_check` — a `#![no_std]` crate that expands both shipped models with
//! kidym's default features off — as a separate cargo project, so that no feature of this
//! workspace (such as kidym's `std`, which brings in the std crate kidym-compare) is unified
//! into it.

use std::process::Command;

#[test]
fn generated_modules_build_in_a_no_std_crate() {
    let root = env!("CARGO_MANIFEST_DIR");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["build", "--quiet", "--manifest-path"])
        .arg(format!("{root}/tests/no_std_check/Cargo.toml"))
        .arg("--target-dir")
        .arg(format!("{root}/target/no_std_check"))
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "the no_std crate does not build:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
