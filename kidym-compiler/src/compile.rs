//! The whole pipeline: model text → validated model → the catalogue's functions.

use crate::catalogue::{self, Compiled};
use crate::model::{self, Diagnostic, Diagnostics};

/// Compiles a model text; `file` names it in messages.
///
/// ```
/// let text = "[model]\nname = \"p\"\ncoordinates = [\"x\"]\n[[body]]\nname = \"cart\"\nframe = \"tx(x)\"\nmass = 2\n[[element]]\nkind = \"drive\"\nname = \"F\"\ncoordinate = \"x\"\n";
/// let c = kidym_compiler::compile("p.toml", text).unwrap();
/// let id = c.function("inverse_dynamics").unwrap();
/// // F = m ẍ for a cart on a horizontal rail: one multiplication.
/// assert_eq!(id.op_count().mul, 1);
/// ```
pub fn compile(file: &str, source: &str) -> Result<Compiled, Diagnostics> {
    let dir = std::path::Path::new(file)
        .parent()
        .unwrap_or(std::path::Path::new(""));
    compile_in(file, source, dir)
}

/// Compiles a model text whose `[model] urdf` (if any) is relative to `dir`.
pub fn compile_in(
    file: &str,
    source: &str,
    dir: &std::path::Path,
) -> Result<Compiled, Diagnostics> {
    match crate::urdf::reference::splice(file, source, dir)? {
        None => compile_text(file, source),
        Some(s) => match compile_text(file, &s.text) {
            Ok(mut c) => {
                c.inputs.push(s.urdf.clone());
                // the warnings' spans are in the spliced text: back to the files
                c.warnings = s.locate_warnings(&c.model.warnings, file, source);
                Ok(c)
            }
            Err(d) => Err(s.locate(d, file, source)),
        },
    }
}

fn compile_text(file: &str, source: &str) -> Result<Compiled, Diagnostics> {
    let model = model::parse_model(file, source)?;
    let derived = catalogue::derive(&model).map_err(|mut d| {
        if let [only] = d.as_slice()
            && only.span.is_none()
            && catalogue::is_non_finite_refusal(only)
            && let Some(located) = crate::overflow::locate(source, only)
        {
            d = vec![located];
        }
        d.sort_by_key(|d| d.span.as_ref().map_or(usize::MAX, |s| s.start));
        Diagnostics::new(file, source, d)
    })?;
    let warnings = if model.warnings.is_empty() {
        Vec::new()
    } else {
        vec![Diagnostics::new(file, source, model.warnings.clone())]
    };
    Ok(Compiled {
        warnings,
        model,
        source: source.to_string(),
        ik: derived.ik,
        constants: derived.constants,
        functions: derived.functions,
        inputs: Vec::new(),
    })
}

/// Compiles a model file's bytes: text that is not UTF-8 (TOML must be) is an error at the
/// first byte that is not, with its line and column.
pub fn compile_bytes(file: &str, bytes: &[u8]) -> Result<Compiled, Diagnostics> {
    let dir = std::path::Path::new(file)
        .parent()
        .unwrap_or(std::path::Path::new(""));
    compile_bytes_in(file, bytes, dir)
}

/// [`compile_bytes`] with a `[model] urdf` path relative to `dir` (the macro's model file
/// is named relative to the crate, not to the working directory).
pub fn compile_bytes_in(
    file: &str,
    bytes: &[u8],
    dir: &std::path::Path,
) -> Result<Compiled, Diagnostics> {
    match std::str::from_utf8(bytes) {
        Ok(text) => compile_in(file, text, dir),
        Err(e) => Err(not_utf8(file, bytes, &e)),
    }
}

/// The diagnostic for a model file that is not UTF-8.
fn not_utf8(file: &str, bytes: &[u8], e: &std::str::Utf8Error) -> Diagnostics {
    not_utf8_text(
        "model file",
        file,
        bytes,
        e,
        "TOML files must be UTF-8: save the file as UTF-8 (for a Latin-1 file: `iconv -f latin1 -t utf-8 in.toml > out.toml`), or replace the character",
    )
}

/// The diagnostic for a `what` (`model file`, `URDF file`) that is not UTF-8, located on
/// the lossily decoded text (the bytes before the first bad one are the same there, so the
/// offset is too).
pub(crate) fn not_utf8_text(
    what: &str,
    file: &str,
    bytes: &[u8],
    e: &std::str::Utf8Error,
    help: &str,
) -> Diagnostics {
    let at = e.valid_up_to();
    let text = String::from_utf8_lossy(bytes).into_owned();
    let len = e.error_len().unwrap_or(bytes.len() - at);
    let shown: Vec<String> = bytes[at..at + len]
        .iter()
        .map(|b| format!("0x{b:02X}"))
        .collect();
    let (line, col) = model::line_col(&text, at);
    let d = Diagnostic::new(
        format!(
            "the {what} is not UTF-8: byte {} at line {line}, column {col} is not valid UTF-8 text",
            shown.join(" ")
        ),
        at..at + '\u{FFFD}'.len_utf8(),
    )
    .label("not UTF-8 (shown as \u{FFFD})")
    .help(help);
    Diagnostics::new(file, &text, vec![d])
}

/// Reads and compiles a model file.
pub fn compile_file(path: &std::path::Path) -> Result<Compiled, Diagnostics> {
    let name = path.display().to_string();
    match crate::input::read_file(path) {
        Ok(bytes) => compile_bytes(&name, &bytes),
        Err(e) => Err(Diagnostics::new(
            &name,
            "",
            vec![
                Diagnostic::whole_file(format!("cannot read model file `{name}`: {e}"))
                    .help("give the path of a model file (.toml)"),
            ],
        )),
    }
}
