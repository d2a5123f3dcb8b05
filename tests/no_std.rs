//! Builds `tests/no_std_check` — a `#![no_std]` crate that expands both shipped models with
//! kidym's default features off. It is a workspace member, built here by a cargo invocation
//! of its own (`-p`), so that no feature of another member (such as kidym's `std`, which
//! brings in the std crate kidym-compare) is unified into it, while it shares the
//! workspace's target directory and, built with the `test` profile like the rest of
//! `cargo test`, the artifacts of the compiler and its dependencies: they are not built
//! again.

#[path = "common/cargo.rs"]
mod cargo;

use cargo::{cargo, member, succeeds};

#[test]
fn generated_modules_build_in_a_no_std_crate() {
    succeeds(
        member("build", "kidym-no-std-check"),
        "the no_std crate does not build",
    );
}

/// The build above means something only if the runtime it links has no `std`: the
/// features cargo resolves for that package alone (proc-macro dependencies left out: the
/// compiler inside the macro runs on the host, with std).
#[test]
fn the_no_std_crate_gets_the_runtime_without_std() {
    let out = cargo()
        .args([
            "tree",
            "--quiet",
            "-p",
            "kidym-no-std-check",
            "-e",
            "normal,no-proc-macro",
            "--prefix",
            "none",
            "--format",
            "{p} features=[{f}]",
        ])
        .output()
        .expect("cargo runs");
    let tree = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let runtime: Vec<&str> = tree
        .lines()
        .filter(|l| l.starts_with("kidym-runtime "))
        .collect();
    assert!(!runtime.is_empty(), "{tree}");
    for line in runtime {
        assert!(
            line.ends_with("features=[]"),
            "the runtime has features: {line}"
        );
    }
    let kidym: Vec<&str> = tree.lines().filter(|l| l.starts_with("kidym v")).collect();
    assert!(kidym.iter().all(|l| l.ends_with("features=[]")), "{tree}");
}
