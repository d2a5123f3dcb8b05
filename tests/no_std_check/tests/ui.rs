//! Compile-fail tests of `kidym::model!`: a bad model is a compiler error at the macro call
//! that carries the model file's name, line and column and quotes it with a caret — the same
//! text as `kidym check` — never a proc-macro panic. Expected outputs are the `.stderr` files
//! next to the cases; regenerate them with
//! `TRYBUILD=overwrite cargo test -p kidym-no-std-check --test ui` and review.
//!
//! The test lives in this small crate, whose only dependency is kidym without default
//! features, because trybuild's generated crate depends on everything the crate running the
//! test depends on: from the macro crate it would check the whole compiler as a normal
//! dependency besides building it for the macro.

#[test]
fn ui() {
    // trybuild compiles the cases in a generated crate under `target/`, whose
    // CARGO_MANIFEST_DIR is not this one: tell the macro where model paths start.
    // SAFETY: this test binary has one test, so no other thread reads the environment.
    // The cases name model files of the workspace root (tests/malformed/).
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .expect("this crate is tests/no_std_check of the workspace");
    unsafe { std::env::set_var("KIDYM_MANIFEST_DIR", root) };
    trybuild::TestCases::new().compile_fail("tests/ui/*.rs");
}
