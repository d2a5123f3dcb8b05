//! The runtime side of kidym.
//!
//! Generated model modules (from `kidym::model!`) and the interpreter of the `kidym` CLI
//! both compute through the items here:
//!
//! - [`Scalar`]: the number type of every generated function — `f64`, or a jet that also
//!   carries time derivatives;
//! - [`Pose`] and [`Twist`]: what kinematic functions return;
//! - [`Model`]: the object-safe interface every generated model (and the interpreter)
//!   implements, so that the runtime can drive any model.
//!
//! The crate is `#![no_std]` unless the `std` feature is on; nothing here allocates.
#![no_std]
#![warn(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

pub mod ik;
mod jet;
mod model;
pub mod motion;
mod pose;
mod scalar;

pub use jet::Jet;
pub use model::{ArmModel, Model, Motor};
pub use pose::{Pose, Twist};
pub use scalar::Scalar;
