//! The `no_std` core of kidym's runtime.
//!
//! Generated model modules (from `kidym::model!`) and the interpreter of the `kidym` CLI
//! both compute through the items here:
//!
//! - [`Scalar`]: the number type of every generated function — `f64`, or a jet that also
//!   carries time derivatives;
//! - [`Pose`] and [`Twist`]: what kinematic functions return;
//! - [`Model`] and [`ArmModel`]: the object-safe interfaces every generated model (and the
//!   interpreter) implements, so that code on top can drive any model;
//! - [`ik`]: finishing a closed-form inverse kinematics solution, its Newton refinement and
//!   continuity along a motion;
//! - [`motion`]: the tool motion trait ([`motion::ToolMotion`]);
//! - [`quadrature`]: composite Simpson on equally spaced samples, and the sample times.
//!
//! The crate is `#![no_std]` without a feature to change that: nothing here allocates or
//! needs an operating system, and the math is `libm`'s. The side-by-side comparison of
//! configurations along a motion and its reports, which allocate and write files, are the
//! `kidym-compare` crate (`kidym::compare`).
#![no_std]
#![warn(missing_docs)]

mod fast_atan2;
mod fast_sin_cos;
pub mod ik;
mod jet;
mod jet_lanes;
mod lanes;
mod model;
pub mod motion;
mod pose;
pub mod quadrature;
mod scalar;
pub mod tape;
#[cfg(test)]
mod test_rng;

pub use jet::Jet;
pub use jet_lanes::JetLanes;
pub use lanes::{LANES, Lanes};
pub use model::{ArmModel, Model, Motor};
pub use pose::{Pose, Twist};
pub use scalar::Scalar;
