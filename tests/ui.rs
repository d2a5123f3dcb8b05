//! Compile-fail tests of `kidym::model!`: a bad model is a compiler error at the macro call
//! that carries the model file's name, line and column and quotes it with a caret — the same
//! text as `kidym check` — never a proc-macro panic. Expected outputs are the `.stderr` files
//! next to the cases; regenerate them with `TRYBUILD=overwrite cargo test --test ui` and review.

#[test]
fn ui() {
    // trybuild compiles the cases in a generated crate under `target/`, whose
    // CARGO_MANIFEST_DIR is not this one: tell the macro where model paths start.
    // SAFETY: this test binary has one test, so no other thread reads the environment.
    unsafe { std::env::set_var("KIDYM_MANIFEST_DIR", env!("CARGO_MANIFEST_DIR")) };
    trybuild::TestCases::new().compile_fail("tests/ui/*.rs");
}
