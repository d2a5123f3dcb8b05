//! `kidym import`: a URDF robot → a model file.

use crate::Failure;
use kidym::compiler::urdf::{self, Options};
use std::path::Path;

/// Imports `urdf_path`; writes the model to `output` (and says so) or returns its text.
pub fn import(
    urdf_path: &Path,
    output: Option<&Path>,
    tool: Option<&str>,
) -> Result<String, Failure> {
    let opts = Options {
        tool: tool.map(str::to_string),
    };
    let mapped = urdf::import_file(urdf_path, &opts).map_err(|d| Failure(d.render()))?;
    refused_by_check(urdf_path, &mapped.text)?;
    match output {
        None => Ok(mapped.text),
        Some(out) => {
            std::fs::write(out, &mapped.text)
                .map_err(|e| Failure(format!("error: cannot write `{}`: {e}", out.display())))?;
            Ok(format!(
                "{}: {} coordinates, {} bodies → {}\n",
                urdf_path.display(),
                mapped.coordinates.len(),
                mapped.bodies.len(),
                out.display()
            ))
        }
    }
}

/// An error if `kidym check` would refuse the imported model (a number of the URDF whose
/// constants overflow f64, a mass of 1e308): the message located in the URDF, as check
/// gives it for a model that names the URDF in `[model] urdf`, instead of a model file
/// written only to be refused.
fn refused_by_check(urdf_path: &Path, text: &str) -> Result<(), Failure> {
    let Err(direct) = kidym::compiler::compile("imported.toml", text) else {
        return Ok(());
    };
    let dir = urdf_path.parent().unwrap_or(Path::new(""));
    let file = urdf_path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    let quoted = file.replace('\\', "\\\\").replace('"', "\\\"");
    let wrapper = format!("[model]\nname = \"imported\"\nurdf = \"{quoted}\"\n");
    let shown = format!("(the model imported from {})", urdf_path.display());
    let message = match kidym::compiler::compile_bytes_in(&shown, wrapper.as_bytes(), dir) {
        Err(d) => d.render(),
        // not expected: the two paths build the same model; say what check said
        Ok(_) => direct.render(),
    };
    Err(Failure(format!(
        "{message}\n  = note: `kidym import` writes only a model that `kidym check` accepts"
    )))
}
