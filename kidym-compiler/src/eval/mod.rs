//! The interpreter: runs a [`crate::sym::Program`] at run time.
//!
//! It executes the same instructions, in the same order and through the same
//! [`kidym_runtime::Scalar`] operations as the code `kidym::model!` generates, so both give the same bits.
//! [`Interpreted`] wraps a whole compiled model behind the runtime's [`kidym_runtime::Model`]
//! trait, which is how the CLI runs a model file without recompiling.

mod interpreted;

pub use interpreted::Interpreted;

/// Runs a program on numbers ([`crate::sym::Program::run`], re-exported for the back end's
/// users).
pub fn run<S: kidym_runtime::Scalar>(
    program: &crate::sym::Program,
    inputs: &[S],
    slots: &mut Vec<S>,
    outputs: &mut [S],
) {
    program.run(inputs, slots, outputs);
}
