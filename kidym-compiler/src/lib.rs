//! The kidym compiler, as an ordinary library.
//!
//! A model file goes through these modules in order:
//!
//! - [`model`]: the TOML schema, the expression language, validation into a typed,
//!   spanned [`model::Model`], and diagnostics that quote the file;
//! - [`sym`]: the hash-consed expression DAG, simplification, derivatives, lowering to
//!   straight-line [`sym::Program`]s and operation counts;
//! - [`mech`]: the mechanics derived from a model — forward kinematics, velocities,
//!   symbolic recursive Newton–Euler inverse dynamics, energies and powers;
//! - [`ik`]: closed-form inverse kinematics, one program per configuration (shoulder,
//!   elbow, wrist signs), from the arm's geometry found in the model; tool poses from
//!   three tool points;
//! - [`motion`]: the model's `[[motion]]` tool motions, as programs in time;
//! - [`catalogue`]: the table of generated functions (name, arguments, shape, doc), each
//!   paired with its derivation, and the constants both back ends need;
//! - [`emit`]: programs → Rust tokens (what `kidym::model!` expands to);
//! - [`eval`]: programs → numbers at run time (the interpreter behind the CLI);
//! - `reference` (feature `reference`): an independent numeric Newton–Euler over the typed
//!   model, for the tests and benchmarks that check the symbolic path; it shares nothing with
//!   [`sym`] or [`mech`].
//!
//! - [`urdf`]: URDF robot descriptions → model files (`kidym import`).
//!
//! [`compile`] runs the whole pipeline on a model text.

pub mod catalogue;
pub mod emit;
pub mod eval;
pub mod geom;
pub mod ids;
pub mod ik;
pub mod input;
pub mod mech;
pub mod model;
pub mod motion;
#[cfg(feature = "reference")]
pub mod reference;
pub mod sym;
pub mod urdf;

mod compile;
mod overflow;
pub use catalogue::{ArgGroup, Compiled, Constants, Function, IkConstants, Shape};
pub use compile::{compile, compile_bytes, compile_bytes_in, compile_file, compile_in};
