//! The `kidym::model!` macro: a thin shell around `kidym-compiler`.
//!
//! It reads the model file (path relative to the calling crate's `CARGO_MANIFEST_DIR`),
//! compiles it and expands to the generated module — or, if the model has problems, to a
//! `compile_error!` carrying the same rendered message the `kidym` CLI prints (file, line,
//! column, the quoted line with a caret, and what would be right). It never panics.
//!
//! If the environment variable `KIDYM_MANIFEST_DIR` is set, paths are relative to it
//! instead. This is for tests that compile code in a generated crate, such as trybuild's,
//! whose own manifest directory lies under `target/`: the test sets it to its real
//! `CARGO_MANIFEST_DIR` (the approach trybuild's author recommends, dtolnay/trybuild#202).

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
    let base =
        std::env::var_os("KIDYM_MANIFEST_DIR").or_else(|| std::env::var_os("CARGO_MANIFEST_DIR"));
    let path = match base {
        Some(dir) => std::path::Path::new(&dir).join(&rel),
        None => std::path::PathBuf::from(&rel),
    };
    // The generated module `include_str!`s the model file and `include_bytes!`s each file
    // it was built from (a `[model] urdf`), so that cargo's dep-info lists them and cargo
    // rebuilds the crate when one changes; those paths must be absolute (a relative one
    // would be taken relative to the calling source file).
    let path = std::path::absolute(&path).unwrap_or(path);
    let bytes = match kidym_compiler::input::read_file(&path) {
        Ok(b) => b,
        Err(e) => {
            let msg = format!(
                "cannot read model file `{rel}` ({}): {e}\n  = help: the path is relative to the crate's manifest directory (the directory of its Cargo.toml)",
                path.display()
            );
            return error(&lit, &msg);
        }
    };
    // a `[model] urdf` path is relative to the model file
    let dir = path.parent().unwrap_or(std::path::Path::new(""));
    match kidym_compiler::compile_bytes_in(&rel, &bytes, dir) {
        Ok(compiled) => {
            let abs = path.display().to_string();
            let runtime = quote!(::kidym::runtime);
            let module = kidym_compiler::emit::module(&compiled, Some(&abs), &runtime);
            // `option_env!` makes rustc record the variable in the dep-info, so cargo also
            // rebuilds when `KIDYM_MANIFEST_DIR` changes (the files read then change).
            quote! {
                #module
                const _: ::core::option::Option<&str> = ::core::option_env!("KIDYM_MANIFEST_DIR");
            }
            .into()
        }
        Err(diagnostics) => error(&lit, &diagnostics.render()),
    }
}

/// A `compile_error!` at the macro's argument; rustc adds its own `error: ` in front.
fn error(lit: &LitStr, message: &str) -> TokenStream {
    let message = message.strip_prefix("error: ").unwrap_or(message);
    syn::Error::new(lit.span(), message)
        .to_compile_error()
        .into()
}
