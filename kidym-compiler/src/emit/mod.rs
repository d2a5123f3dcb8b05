//! Code emission: compiled functions → Rust tokens.
//!
//! [`module`] builds the whole `pub mod <model> { ... }` that `kidym::model!` expands to;
//! [`pretty`] formats tokens for `kidym expand`. Each function is straight-line code: one
//! `let` per instruction of its [`crate::sym::Program`], named after the model's coordinates
//! where it can be, generic over the runtime's `Scalar`, without loops, allocation or panics;
//! a function of more than [`BIG`] instructions assigns a few reused registers instead
//! (`registers`: rustc's debug information cannot take tens of thousands of nested `let`s),
//! and one of more than [`TAPE`] is data run by the runtime's evaluator (`tape`: rustc
//! cannot build a million instructions of straight-line code in reasonable time).

mod function;
mod module;
mod names;
mod registers;
mod result;
mod signature;
mod tape;
mod trig;

pub use function::function;
pub use module::module;
pub use registers::BIG;
pub use tape::{Encoded, MODEL_BUDGET, TAPE, encode, is_table_driven};

/// Formats generated tokens as Rust source (prettyplease).
pub fn pretty(tokens: &TokenStream) -> Result<String, String> {
    let file: syn::File =
        syn::parse2(tokens.clone()).map_err(|e| format!("generated code does not parse: {e}"))?;
    Ok(prettyplease::unparse(&file))
}

/// Token streams, re-exported so that users of [`module`] need no `proc-macro2` dependency.
pub use proc_macro2::TokenStream;
