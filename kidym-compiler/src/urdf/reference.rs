//! `[model] urdf = "robot.urdf"`: a model file that takes its links, joints, inertias,
//! drives, limits, dampers and friction from a URDF at compile time and adds the rest.
//!
//! The URDF's part is spliced into the text: its `coordinates` right after the `[model]`
//! header, its `[[body]]` and `[[element]]` tables and `[limits.<name>]` sub-tables (for
//! the names the model file does not limit itself, and the rotors of its transmissions for
//! the drives the model file gives no rotor) after the end. The validator then sees
//! one ordinary model; [`Spliced::locate`] maps its messages back to the model file's
//! positions (a message about the URDF's part names the URDF instead), and
//! [`Spliced::locate_warnings`] its warnings, those about a frame the URDF gives to the
//! URDF's own line and column.

use super::{Options, import};
use crate::model::{Diagnostic, Diagnostics};
use serde::Deserialize;
use std::fmt::Write as _;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::Spanned;

#[derive(Deserialize)]
struct Peek {
    model: Option<PeekModel>,
    #[serde(default)]
    limits: toml::Table,
    /// `[[element]]`s, read only for the drives of its rotors.
    element: Option<toml::Value>,
}

impl Peek {
    /// The drives the model file gives a rotor itself.
    fn rotor_drives(&self) -> Vec<String> {
        let Some(toml::Value::Array(list)) = &self.element else {
            return Vec::new();
        };
        list.iter()
            .filter(|e| e.get("kind").and_then(toml::Value::as_str) == Some("rotor"))
            .filter_map(|e| e.get("drive").and_then(toml::Value::as_str))
            .map(str::to_string)
            .collect()
    }
}

#[derive(Deserialize)]
struct PeekModel {
    urdf: Option<Spanned<String>>,
    coordinates: Option<Spanned<toml::Value>>,
}

/// A model text with a URDF's part spliced in.
#[derive(Clone, Debug, PartialEq)]
pub struct Spliced {
    /// The text the validator reads.
    pub text: String,
    /// The URDF file read.
    pub urdf: PathBuf,
    /// Where the coordinates were inserted and how long they are.
    inserted: Range<usize>,
    /// Length of the model file's own text.
    own: usize,
    /// The URDF's text.
    urdf_text: String,
    /// Where the URDF's `[[body]]` tables start in [`Spliced::text`].
    bodies: usize,
    /// Where their frames' steps come from in the URDF ([`Mapped::sources`](super::mapping::Mapped::sources)).
    sources: Vec<(Range<usize>, Range<usize>)>,
}

/// Where a span of the spliced text lies in the files the user wrote.
enum Place {
    /// In the model file, there.
    Own(Range<usize>),
    /// In a frame the URDF gives, made from this part of the URDF.
    Urdf(Range<usize>),
    /// In what the URDF gives, elsewhere (an inertia, a limit, an element).
    Given,
}

impl Spliced {
    /// Where `span` of the spliced text lies.
    fn place(&self, span: &Range<usize>) -> Place {
        let n = self.inserted.len();
        let map = |x: usize| {
            if x < self.inserted.start {
                Some(x)
            } else if x < self.inserted.end || x - n >= self.own {
                None
            } else {
                Some(x - n)
            }
        };
        if let (Some(a), Some(b)) = (map(span.start), map(span.end.max(span.start + 1) - 1)) {
            return Place::Own(a..(b + 1).max(a));
        }
        let inside = |r: &Range<usize>| {
            let r = self.bodies + r.start..self.bodies + r.end;
            r.start <= span.start && span.end <= r.end
        };
        match self.sources.iter().find(|(r, _)| inside(r)) {
            Some((_, from)) => Place::Urdf(from.clone()),
            None => Place::Given,
        }
    }

    /// `message` said of what the URDF gives, at `from` in it if known.
    fn given(&self, message: &str, from: Option<&Range<usize>>) -> String {
        let urdf = self.urdf.display();
        match from {
            Some(r) => {
                let (line, col) = crate::model::diagnostic::line_col(&self.urdf_text, r.start);
                format!("{message} (in what {urdf} gives the model, from {urdf}:{line}:{col})")
            }
            None => format!("{message} (in what {urdf} gives the model)"),
        }
    }

    /// Messages about the spliced text → messages about the model file (those about what
    /// the URDF gives name it, and where in it, if a frame's step).
    pub fn locate(&self, mut d: Diagnostics, file: &str, source: &str) -> Diagnostics {
        for p in &mut d.list {
            let Some(span) = p.span.clone() else { continue };
            match self.place(&span) {
                Place::Own(s) => p.span = Some(s),
                Place::Urdf(from) => {
                    p.span = None;
                    p.message = self.given(&p.message, Some(&from));
                }
                Place::Given => {
                    p.span = None;
                    p.message = self.given(&p.message, None);
                }
            }
        }
        Diagnostics::new(file, source, d.list)
    }

    /// Warnings about the spliced text → those about the model file (`file`, `source`),
    /// then those about a frame the URDF gives, located in the URDF; either list left out
    /// when empty.
    pub fn locate_warnings(
        &self,
        list: &[Diagnostic],
        file: &str,
        source: &str,
    ) -> Vec<Diagnostics> {
        let (mut own, mut urdf) = (Vec::new(), Vec::new());
        for w in list {
            let mut w = w.clone();
            match w.span.clone().map(|s| self.place(&s)) {
                None => own.push(w),
                Some(Place::Own(s)) => {
                    w.span = Some(s);
                    own.push(w);
                }
                Some(Place::Urdf(from)) => {
                    // the span pointed into the generated step (`rz(7)`): the label
                    // holds for the URDF's number; the help must not suggest `deg()`,
                    // which a URDF cannot say (a frame's only warning is that angle's)
                    w.span = Some(from);
                    w.help =
                        Some("a URDF's rpy is in radians: for degrees, multiply by π/180".into());
                    urdf.push(w);
                }
                Some(Place::Given) => {
                    w.span = None;
                    w.message = self.given(&w.message, None);
                    own.push(w);
                }
            }
        }
        let urdf_name = shown_path(&self.urdf);
        [
            Diagnostics::new(file, source, own),
            Diagnostics::new(&urdf_name, &self.urdf_text, urdf),
        ]
        .into_iter()
        .filter(|d| !d.list.is_empty())
        .collect()
    }
}

/// The model text with its URDF spliced in, `None` if it has no `[model] urdf`; `dir` is
/// the directory the URDF's path is relative to (the model file's).
pub fn splice(file: &str, source: &str, dir: &Path) -> Result<Option<Spliced>, Diagnostics> {
    // Anything unreadable here is reported by the validator with the usual message.
    let Ok(peek) = toml::from_str::<Peek>(source) else {
        return Ok(None);
    };
    let own_rotors = peek.rotor_drives();
    let Some(model) = peek.model else {
        return Ok(None);
    };
    let Some(rel) = model.urdf else {
        return Ok(None);
    };
    let fail = |d: Diagnostic| Err(Diagnostics::new(file, source, vec![d]));
    if let Some(c) = model.coordinates {
        return fail(
            Diagnostic::new("with `urdf`, the coordinates come from the URDF", c.span())
                .label("remove this key")
                .help("the coordinates are the URDF's movable joints that mimic no other, in its order, named by the rule of docs/urdf.md"),
        );
    }
    let path = dir.join(rel.get_ref());
    let bytes = match crate::input::read_file(&path) {
        Ok(b) => b,
        Err(e) => {
            return fail(
                Diagnostic::new(format!("cannot read `{}`: {e}", path.display()), rel.span())
                    .label("this URDF")
                    .help("the path is relative to the model file's directory"),
            );
        }
    };
    let urdf_name = shown_path(&path);
    let text = match std::str::from_utf8(&bytes) {
        Ok(t) => t,
        Err(e) => {
            return Err(super::not_utf8(&urdf_name, &bytes, &e));
        }
    };
    let mapped = import(&urdf_name, text, &Options::default())?;
    // the coordinates, right after the `[model]` header line
    let header = source
        .match_indices("[model]")
        .find(|(i, _)| {
            source[..*i]
                .rsplit('\n')
                .next()
                .is_some_and(|l| l.trim().is_empty())
        })
        .map(|(i, _)| i);
    let Some(header) = header else {
        return Ok(None);
    };
    let at = source[header..]
        .find('\n')
        .map_or(source.len(), |k| header + k + 1);
    let names: Vec<String> = mapped
        .coordinates
        .iter()
        .map(|(c, _)| format!("\"{c}\""))
        .collect();
    let line = format!("coordinates = [{}]\n", names.join(", "));
    let mut out = String::with_capacity(source.len() + mapped.text.len());
    out.push_str(&source[..at]);
    if at == source.len() && !source.ends_with('\n') {
        out.push('\n');
    }
    let start = out.len();
    out.push_str(&line);
    let inserted = start..out.len();
    out.push_str(&source[at..]);
    let _ = writeln!(out, "\n# ---- from {} ([model] urdf) ----", path.display());
    let bodies = out.len();
    out.push_str(&mapped.body_tables);
    out.push_str(&mapped.element_tables);
    // a rotor of the model file replaces the URDF's on that drive
    for (drive, table) in &mapped.rotors {
        if !own_rotors.contains(drive) {
            out.push_str(table);
        }
    }
    for (key, value) in &mapped.limits {
        if !peek.limits.contains_key(key) {
            let _ = writeln!(out, "\n[limits.{key}]");
            for kv in split_keys(value) {
                let _ = writeln!(out, "{kv}");
            }
        }
    }
    Ok(Some(Spliced {
        text: out,
        urdf: path,
        inserted,
        own: source.len() + usize::from(at == source.len() && !source.ends_with('\n')),
        urdf_text: text.to_string(),
        bodies,
        sources: mapped.sources,
    }))
}

/// `range = [-1, 1], rate = 2` → its `key = value` parts (commas inside brackets kept).
fn split_keys(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let (mut depth, mut cur) = (0, String::new());
    for c in s.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            ',' if depth == 0 => {
                out.push(cur.trim().to_string());
                cur.clear();
                continue;
            }
            _ => {}
        }
        cur.push(c);
    }
    out.push(cur.trim().to_string());
    out
}

/// `path` as messages name it: `a/b/../c` as `a/c` (lexically, so that a model in
/// `tests/x/` naming `../urdf/r.urdf` is not shown as `tests/x/../urdf/r.urdf`); a `..`
/// that cannot be folded (leading, or after another `..`) is kept.
fn shown_path(path: &std::path::Path) -> String {
    use std::path::Component;
    let mut parts: Vec<Component<'_>> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(parts.last(), Some(Component::Normal(_))) => {
                parts.pop();
            }
            _ => parts.push(c),
        }
    }
    let shown: std::path::PathBuf = parts.iter().collect();
    shown.display().to_string()
}
