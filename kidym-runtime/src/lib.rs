//! The runtime side of kidym.
//!
//! Generated model modules (from `kidym::model!`) and the interpreter of the `kidym` CLI
//! both compute through the items here:
//!
//! - [`Scalar`]: the number type of every generated function — `f64`, or a jet that also
//!   carries time derivatives;
//! - [`Pose`] and [`Twist`]: what kinematic functions return;
//! - [`Model`]: the object-safe interface every generated model (and the interpreter)
//!   implements, so that the runtime can drive any model;
//! - [`compare`]: every configuration of an arm side by side along a tool motion — work,
//!   energy, feasibility, the selected configuration (with `std`; its quadrature without);
//! - `report` (with `std`): the comparison as a table, JSON and CSV.
//!
//! The crate is `#![no_std]` unless the `std` feature is on; nothing outside `compare` and
//! `report` allocates.
#![no_std]
#![warn(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

pub mod compare;
pub mod ik;
mod jet;
mod model;
pub mod motion;
mod pose;
#[cfg(feature = "std")]
pub mod report;
mod scalar;

pub use jet::Jet;
pub use model::{ArmModel, Model, Motor};
pub use pose::{Pose, Twist};
pub use scalar::Scalar;
