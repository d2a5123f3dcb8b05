//! Cargo on the workspace's member crates that tests build by an invocation of their own
//! (`tests/no_std_check`, `tests/urdf_rebuild`): `-p` alone, so that no feature of another
//! member is unified into them, with the `test` profile of the running `cargo test`, so
//! that they share its target directory and reuse the compiler's artifacts.

use std::process::Command;

/// `cargo` (the one running the tests), in the workspace's root.
pub fn cargo() -> Command {
    let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"));
    cmd
}

/// `cargo VERB --quiet --profile test -p PACKAGE` (`build`, `run`), to add environment to.
pub fn member(verb: &str, package: &str) -> Command {
    let mut cmd = cargo();
    cmd.args([verb, "--quiet", "--profile", "test", "-p", package]);
    cmd
}

/// Runs `cmd`; its standard output, or a panic with `what` failed and cargo's standard
/// error.
pub fn succeeds(mut cmd: Command, what: &str) -> String {
    let out = cmd.output().expect("cargo runs");
    assert!(
        out.status.success(),
        "{what}:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("cargo's output is UTF-8")
}
