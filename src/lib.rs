//! kidym: a KiDyM-style symbolic model compiler for robot manipulators.
//!
//! A model file (TOML) describes a robot's bodies as plain shifts and rotations and lists
//! its mechanical elements. [`model!`] turns it, at compile time, into a module of
//! closed-form, straight-line functions — forward kinematics, inverse dynamics, energies —
//! generic over the [`runtime::Scalar`] type, without allocation, usable from `#![no_std]`.
//!
//! ```
//! kidym::model!("models/puma560.toml");
//! let q = [0.0, core::f64::consts::FRAC_PI_4, core::f64::consts::PI, 0.0, core::f64::consts::FRAC_PI_4, 0.0];
//! let tau = puma560::inverse_dynamics(0.0, &q, &[0.0; 6], &[0.0; 6]);
//! assert!((tau[1] - 31.6399).abs() < 1e-4); // the Robotics Toolbox's gravity load
//! ```
//!
//! With the `std` feature (a default), [`compare`] carries a tool motion out in every
//! configuration of an arm side by side — work, energy, feasibility, the configuration a
//! criterion selects — and reports it as a table, JSON or CSV. The same compiler, as a
//! library ([`compiler`], with the `cli` feature), feeds the interpreter behind the `kidym`
//! command-line tool.
#![no_std]

pub use kidym_macros::model;
/// The `no_std` runtime: scalars and jets, poses, the `Model` and `ArmModel` traits, IK
/// finishing, tool motions, quadrature.
pub use kidym_runtime as runtime;

/// Every configuration side by side along a tool motion, and its reports (table, JSON, CSV);
/// with the `std` feature (a default).
#[cfg(feature = "std")]
pub use kidym_compare as compare;

/// The compiler as a library (model files, symbolic engine, emission, interpreter).
#[cfg(feature = "cli")]
pub use kidym_compiler as compiler;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
