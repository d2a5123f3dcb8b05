//! The `kidym::model!` macro: a thin shell around `kidym-compiler`.
//!
//! It reads the model file (path relative to the calling crate's `CARGO_MANIFEST_DIR`),
//! compiles it and expands to the generated module — or, if the model has problems, to a
//! `compile_error!` carrying the same rendered message the `kidym` CLI prints (file, line,
//! column, the quoted line with a caret, and what would be right). It never panics.

use proc_macro::TokenStream;
use quote::quote;
use syn::{LitStr, parse_macro_input};

/// Compiles a model file into a module of closed-form functions.
///
/// ```ignore
/// kidym::model!("models/puma560.toml");
/// let tau = puma560::inverse_dynamics(0.0, &q, &qd, &qdd);
/// ```
#[proc_macro]
pub fn model(input: TokenStream) -> TokenStream {
    let lit = parse_macro_input!(input as LitStr);
    let rel = lit.value();
    let path = match std::env::var("CARGO_MANIFEST_DIR") {
        Ok(dir) => std::path::Path::new(&dir).join(&rel),
        Err(_) => std::path::PathBuf::from(&rel),
    };
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            let msg = format!(
                "error: cannot read model file `{rel}` ({}): {e}\n  = help: the path is relative to the crate's manifest directory",
                path.display()
            );
            return error(&lit, &msg);
        }
    };
    match kidym_compiler::compile(&rel, &text) {
        Ok(compiled) => {
            let abs = path.display().to_string();
            let runtime = quote!(::kidym::runtime);
            kidym_compiler::emit::module(&compiled, Some(&abs), &runtime).into()
        }
        Err(diagnostics) => error(&lit, &diagnostics.render()),
    }
}

fn error(lit: &LitStr, message: &str) -> TokenStream {
    syn::Error::new(lit.span(), message)
        .to_compile_error()
        .into()
}
