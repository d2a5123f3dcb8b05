//! The generated modules of the shipped models, in a `#![no_std]` crate whose kidym
//! dependency has no `std` feature: generated code needs neither std nor an allocator.
//!
//! trybuild's generated crate for this crate's compile-fail test (tests/ui.rs) depends on
//! this library too; it is built there with `--cfg trybuild` and left empty, since that test
//! points the macro's relative paths at the workspace root (`KIDYM_MANIFEST_DIR`).
#![no_std]
#![cfg(not(trybuild))]

kidym::model!("../../models/puma560.toml");
kidym::model!("../../models/welder.toml");

/// Gravity load of the PUMA 560 at `q` (uses the generated code, so it is compiled).
pub fn puma560_gravity_load(q: &[f64; 6]) -> [f64; 6] {
    puma560::rigid_body_dynamics(q, &[0.0; 6], &[0.0; 6])
}

/// Tool pose of the welder at `q`.
pub fn welder_tool(q: &[f64; 6]) -> kidym::runtime::Pose<f64> {
    welder::forward_kinematics(q)
}
