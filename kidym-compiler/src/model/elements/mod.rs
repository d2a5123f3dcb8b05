//! Validation of `[[element]]`: what every element shares (its kind, its keys, a unique
//! name, references to coordinates), one file per kind for the rest.

mod damper;
mod drive;
mod force;
mod friction;
mod rotor;
mod spring;

use super::diagnostic::Diagnostic;
use super::schema::{Num, RawElement, RawFile, Str};
use super::suggest::{did_you_mean, listing, shown};
use super::validate::Ctx;
use super::{Drive, Model};
use crate::ids::CoordinateId;
use toml::Spanned;

/// A byte range of the file.
type Span = std::ops::Range<usize>;

/// The element kinds, with the keys each takes (besides `kind`).
const KINDS: &[(&str, &[&str])] = &[
    ("drive", &["name", "coordinate"]),
    ("spring", &["name", "coordinate", "stiffness", "rest"]),
    ("damper", &["name", "coordinate", "coefficient"]),
    (
        "friction",
        &["name", "coordinate", "value", "positive", "negative"],
    ),
    (
        "rotor",
        &[
            "name",
            "drive",
            "inertia",
            "ratio",
            "viscous",
            "coulomb",
            "torque_constant",
            "resistance",
        ],
    ),
    ("force", &["name", "body", "at", "force", "moment", "frame"]),
];

/// An example line for a required element key, for help texts.
fn key_example(key: &str) -> String {
    match key {
        "name" => "name = \"M1\"".into(),
        "coordinate" => "coordinate = \"q1\" (the coordinate it acts on)".into(),
        "drive" => "drive = \"M1\" (the drive whose motor this is)".into(),
        "body" => "body = \"link2\" (the body it acts on)".into(),
        "stiffness" => "stiffness = 5.0 (N·m/rad, or N/m for a shift)".into(),
        "coefficient" => "coefficient = 0.2 (N·m·s/rad, or N·s/m for a shift)".into(),
        other => format!("{other} = ... to the element"),
    }
}

/// The keys present in an element, with their spans.
fn present(e: &RawElement) -> Vec<(&'static str, std::ops::Range<usize>)> {
    let mut out = Vec::new();
    macro_rules! key {
        ($($f:ident),*) => { $( if let Some(v) = &e.$f { out.push((stringify!($f), v.span())); } )* };
    }
    key!(
        name,
        coordinate,
        drive,
        body,
        stiffness,
        rest,
        coefficient,
        value,
        positive,
        negative,
        inertia,
        ratio,
        viscous,
        coulomb,
        torque_constant,
        resistance,
        at,
        force,
        moment,
        frame
    );
    out
}

impl Ctx<'_> {
    /// Validates the elements into the model's lists.
    pub(crate) fn elements(&mut self, raw: &RawFile, model: &mut Model) {
        let mut drives: Vec<Option<Drive>> = vec![None; model.coordinates.len()];
        let mut names: Vec<String> = Vec::new();
        let mut rotor_of: Vec<bool> = vec![false; model.coordinates.len()];
        // Rotors name drives, so drives go first.
        let mut order: Vec<&Spanned<RawElement>> = raw
            .elements
            .iter()
            .filter(|e| e.get_ref().kind.get_ref() == "drive")
            .collect();
        order.extend(
            raw.elements
                .iter()
                .filter(|e| e.get_ref().kind.get_ref() != "drive"),
        );
        for el in order {
            let e = el.get_ref();
            let kind = e.kind.get_ref().as_str();
            let Some(&(_, allowed)) = KINDS.iter().find(|(k, _)| *k == kind) else {
                let kinds: Vec<&str> = KINDS.iter().map(|(k, _)| *k).collect();
                let help = did_you_mean(
                    kind,
                    kinds.iter().copied(),
                    &format!("the kinds are: {}", kinds.join(", ")),
                    || format!("the kinds are: {}", kinds.join(", ")),
                );
                self.error(
                    Diagnostic::new(
                        format!("unknown element kind `{}`", shown(kind)),
                        e.kind.span(),
                    )
                    .label("not an element kind")
                    .help(help),
                );
                continue;
            };
            let mut bad_key = false;
            for (key, span) in present(e) {
                if !allowed.contains(&key) {
                    self.error(
                        Diagnostic::new(format!("a `{kind}` element takes no `{key}`"), span)
                            .label("not a key of this kind")
                            .help(format!(
                                "a `{kind}` element takes: kind, {}",
                                allowed.join(", ")
                            )),
                    );
                    bad_key = true;
                }
            }
            if bad_key {
                continue;
            }
            if let Some(n) = &e.name {
                if names.contains(n.get_ref()) {
                    self.error(
                        Diagnostic::new(
                            format!("two elements are named `{}`", n.get_ref()),
                            n.span(),
                        )
                        .label("second element of this name")
                        .help("element names must be unique"),
                    );
                    continue;
                }
                names.push(n.get_ref().clone());
            }
            let head = el.span();
            match kind {
                "drive" => self.drive(e, &head, model, &mut drives),
                "spring" => self.spring(e, &head, model),
                "damper" => self.damper(e, &head, model),
                "friction" => self.friction(e, &head, model),
                "rotor" => self.rotor(e, &head, model, &drives, &mut rotor_of),
                "force" => self.force(e, &head, model),
                _ => unreachable!("kinds are checked above"),
            }
        }
        for (c, d) in drives.iter().enumerate() {
            if d.is_none() && c < model.coordinates.len() {
                let name = &model.coordinates[c].name;
                let span = self.coordinate_spans[c].clone();
                self.error(
                    Diagnostic::new(format!("coordinate `{name}` has no drive"), span)
                        .label("no drive acts on it")
                        .help(format!("add\n[[element]]\nkind = \"drive\"\nname = \"M_{name}\"\ncoordinate = \"{name}\"")),
                );
            }
        }
        model.drives = drives.into_iter().flatten().collect();
    }

    fn required<'s>(
        &mut self,
        v: &'s Option<Str>,
        key: &str,
        kind: &str,
        head: &std::ops::Range<usize>,
    ) -> Option<&'s Str> {
        if v.is_none() {
            self.missing(key, kind, head);
        }
        v.as_ref()
    }

    /// Reports that a `kind` element lacks its required `key`.
    fn missing(&mut self, key: &str, kind: &str, head: &std::ops::Range<usize>) {
        self.error(
            Diagnostic::new(
                format!("this `{kind}` element has no `{key}`"),
                head.clone(),
            )
            .label(format!("`{key}` missing"))
            .help(format!("add {}", key_example(key))),
        );
    }

    fn required_number(
        &mut self,
        v: &Option<Num>,
        key: &str,
        kind: &str,
        head: &std::ops::Range<usize>,
    ) -> Option<f64> {
        match v {
            Some(n) => self.number(n, key),
            None => {
                self.missing(key, kind, head);
                None
            }
        }
    }

    fn optional_number(&mut self, v: &Option<Num>, what: &str, default: f64) -> f64 {
        v.as_ref()
            .and_then(|n| self.number(n, what))
            .unwrap_or(default)
    }

    fn non_negative(&mut self, x: f64, at: Option<std::ops::Range<usize>>, what: &str) -> bool {
        if x >= 0.0 {
            return true;
        }
        let span = at.unwrap_or(0..0);
        let help = if what.contains("friction") && !what.contains("viscous") {
            format!(
                "{what} is a magnitude, zero or positive: its direction follows from the motion"
            )
        } else {
            format!("{what} is zero or positive")
        };
        self.error(
            Diagnostic::new(format!("{what} is negative ({x})"), span)
                .label("negative")
                .help(help),
        );
        false
    }

    fn coordinate_ref(
        &mut self,
        v: &Option<Str>,
        kind: &str,
        head: &std::ops::Range<usize>,
        model: &Model,
    ) -> Option<CoordinateId> {
        let s = self.required(v, "coordinate", kind, head)?;
        match model.coordinate_index(s.get_ref()) {
            Some(i) => Some(i),
            None => {
                let known: Vec<&str> = model.coordinates.iter().map(|c| c.name.as_str()).collect();
                let help = did_you_mean(s.get_ref(), known.iter().copied(), "", || {
                    format!("the coordinates are: {}", listing(&known))
                });
                self.error(
                    Diagnostic::new(
                        format!("unknown coordinate `{}`", shown(s.get_ref())),
                        s.span(),
                    )
                    .label("not a coordinate")
                    .help(help),
                );
                None
            }
        }
    }
}
