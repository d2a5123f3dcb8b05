//! The function catalogue: which functions a model gets, with what signature, and the
//! numbers both back ends need.
//!
//! - [`table`]: the catalogue itself — name, argument groups, return shape and doc of every
//!   generated function ([`CATALOGUE`]); a leaf, read by the emitter and the interpreter;
//! - [`derive`](mod@derive): each entry paired with its derivation (mechanics, IK, motions), giving the
//!   model's [`Function`]s;
//! - [`constants`]: ranges, limits, motors and the IK's constants, computed once;
//! - [`compiled`]: the [`Compiled`] model — typed model, functions, constants — that the
//!   emitter and the interpreter take.
//!
//! Adding a generated function is one entry in [`table`] plus its derivation in
//! [`derive()`]; [`crate::emit`] and [`crate::eval`] handle it from its shape and arguments.

pub mod compiled;
pub mod constants;
pub mod derive;
pub mod table;

pub use compiled::Compiled;
pub use constants::{Constants, IkConstants};
pub use derive::{Derived, Function, derive, is_non_finite_refusal};
pub use table::{ArgGroup, CATALOGUE, CLOSED_FORM, Dims, Entry, Kind, POINTS_FIT, Presence, Shape};
