//! URDF in: a robot description (ROS's Unified Robot Description Format) → a model file.
//!
//! [`import`] reads a URDF text and writes the text of a model file that `kidym check`
//! accepts: one body per link, each joint's `<origin>` and motion as elementary transforms,
//! inertias in body axes, a drive per coordinate, limits, dampers and friction. Problems
//! with the URDF are located diagnostics quoting it, as for model files.
//!
//! - `parse`: XML (roxmltree, which keeps byte positions) → [`parse::Urdf`];
//! - `tree`: names, parents, cycles, the root, mimic joints resolved;
//! - `names`: the rule from URDF names to model names;
//! - `transmission`: `<transmission>` → rotors, or comments;
//! - `mapping`: the model text;
//! - `error`: positions.
//!
//! `docs/urdf.md` documents the mapping and its limits.

mod error;
pub mod mapping;
pub mod names;
pub mod parse;
pub mod reference;
pub mod transmission;
pub mod tree;

pub use mapping::{Mapped, Options};

use crate::model::Diagnostics;

/// A URDF text → a model text; `file` names the URDF in messages and in the header.
pub fn import(file: &str, source: &str, opts: &Options) -> Result<Mapped, Diagnostics> {
    let mut problems = Vec::new();
    let fail = |p| Diagnostics::new(file, source, p);
    let Some(urdf) = parse::parse(source, &mut problems) else {
        return Err(fail(problems));
    };
    if !problems.is_empty() {
        return Err(fail(problems));
    }
    let Some(tree) = tree::tree(&urdf, &mut problems) else {
        return Err(fail(problems));
    };
    match mapping::map(&urdf, &tree, file, opts, &mut problems) {
        Some(m) if problems.is_empty() => Ok(m),
        _ => Err(fail(problems)),
    }
}

/// The diagnostic for a URDF file that is not UTF-8 (`kidym import`, `[model] urdf`).
pub(crate) fn not_utf8(name: &str, bytes: &[u8], e: &std::str::Utf8Error) -> Diagnostics {
    crate::compile::not_utf8_text(
        "URDF file",
        name,
        bytes,
        e,
        "a URDF is read as UTF-8: save the file as UTF-8 (for a Latin-1 file: `iconv -f latin1 -t utf-8 in.urdf > out.urdf`), or replace the character",
    )
}

/// Reads and imports a URDF file.
pub fn import_file(path: &std::path::Path, opts: &Options) -> Result<Mapped, Diagnostics> {
    let name = path.display().to_string();
    match crate::input::read_file(path) {
        Ok(bytes) => match std::str::from_utf8(&bytes) {
            Ok(text) => import(&name, text, opts),
            Err(e) => Err(not_utf8(&name, &bytes, &e)),
        },
        Err(e) => Err(Diagnostics::new(
            &name,
            "",
            vec![
                crate::model::Diagnostic::whole_file(format!(
                    "cannot read URDF file `{name}`: {e}"
                ))
                .help("give the path of a URDF file (.urdf)"),
            ],
        )),
    }
}
