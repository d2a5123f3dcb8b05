//! The symbolic engine: a hash-consed expression DAG and its lowering to straight-line code.
//!
//! - [`graph`]: [`ExprId`], [`Node`] and the [`Graph`] arena — children before parents,
//!   equal nodes built once;
//! - [`build`]: the constructors, which fold constants and apply the cheap identities as
//!   nodes are made (so the DAG never holds `x·1` or `−(−x)`);
//! - `rotated`: `x² + y²` of a turned pair as the pair's own squares (`sin² + cos² = 1`);
//! - [`deriv`]: symbolic (directional) derivatives;
//! - [`lower`]: a [`Program`] — the instruction list both back ends run — with one slot per
//!   shared subexpression and `sin`/`cos` of one angle fused into one call;
//! - [`run`]: a program evaluated on numbers (`f64` or jets), as the interpreter does;
//! - [`count`]: operation counts of a program.

pub mod build;
pub mod count;
pub mod deriv;
pub mod graph;
pub mod lower;
mod rotated;
pub mod run;

pub use count::OpCount;
pub use graph::{ExprId, Func, Graph, Node, VarId};
pub use lower::{Arg, Instr, Op, Program};
