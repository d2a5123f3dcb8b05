//! Validation: raw TOML structures → a typed [`Model`], collecting every problem found.

use super::Model;
use super::diagnostic::{Diagnostic, Diagnostics};
use super::expr::{Expr, Span};
use super::names::{self, NameKind};
use super::schema::{RawFile, Str};
use super::suggest::{did_you_mean, shown};
use std::collections::{HashMap, HashSet};
use toml::Spanned;

/// The most coordinates a model may have. The compile's memory grows as n² and its time
/// faster (a chain of 200 revolute joints: 1.2 s and 230 MB for `kidym import`, which
/// checks its model; 2 000 ran out of 9 GB): beyond this, a clear error instead.
pub const MAX_COORDINATES: usize = 500;

/// Reads and validates a model.
///
/// `file` is the name used in messages; `source` the file's text.
///
/// ```
/// let text = r#"
/// [model]
/// name = "pendulum"
/// coordinates = ["phi"]
///
/// [[body]]
/// name = "rod"
/// frame = "ry(phi)"
/// mass = 1.0
/// center = [0, 0, -0.5]
///
/// [[element]]
/// kind = "drive"
/// name = "M"
/// coordinate = "phi"
/// "#;
/// let model = kidym_compiler::model::parse_model("pendulum.toml", text).unwrap();
/// assert_eq!(model.bodies[0].mass, 1.0);
/// let bad = text.replace("\"ry(phi)\"", "\"ry(psi)\"");
/// let err = kidym_compiler::model::parse_model("pendulum.toml", &bad).unwrap_err();
/// assert!(err.render().contains("pendulum.toml:8:13")); // `psi`
/// ```
pub fn parse_model(file: &str, source: &str) -> Result<Model, Diagnostics> {
    let raw: RawFile = match toml::from_str(source) {
        Ok(raw) => raw,
        Err(e) => return Err(Diagnostics::new(file, source, vec![toml_error(&e, source)])),
    };
    let mut ctx = Ctx::new(source);
    let model = ctx.model(&raw);
    if ctx.errors.is_empty()
        && let Some(mut m) = model
    {
        m.warnings = std::mem::take(&mut ctx.warnings);
        return Ok(m);
    }
    if ctx.errors.is_empty() {
        ctx.errors
            .push(Diagnostic::whole_file("the model is incomplete"));
    }
    // In file order (the checks run in dependency order); whole-file problems last.
    ctx.errors
        .sort_by_key(|d| d.span.as_ref().map_or(usize::MAX, |s| s.start));
    Err(Diagnostics::new(file, source, ctx.errors))
}

/// A TOML or schema error, rephrased where it helps (`source` is the file's text).
fn toml_error(e: &toml::de::Error, source: &str) -> Diagnostic {
    let msg = e.message().trim().to_string();
    let span = e.span().unwrap_or(0..0);
    // serde quotes the names it talks about in backticks.
    let quoted: Vec<&str> = msg.split('`').skip(1).step_by(2).collect();
    if msg.starts_with("unknown field") {
        let key = quoted.first().copied().unwrap_or("");
        let expected = &quoted[quoted.len().min(1)..];
        let list = expected.join(", ");
        let help = did_you_mean(
            key,
            expected.iter().copied(),
            &format!("the keys here are: {list}"),
            || match expected.is_empty() {
                true => "remove the key".to_string(),
                false => format!("remove the key or use one of: {list}"),
            },
        );
        return Diagnostic::new(format!("unknown key `{}`", shown(key)), span)
            .label("not a key of this table")
            .help(help);
    }
    if msg.starts_with("missing field") {
        let key = quoted.first().copied().unwrap_or("");
        if key == "model" {
            return Diagnostic::new("the file has no `[model]` table", span)
                .label("expected `[model]`")
                .help(
                    "begin the file with\n[model]\nname = \"arm\"\ncoordinates = [\"q1\", \"q2\"]",
                );
        }
        // The span is the table the key is missing from: its header or inline table.
        let table = source
            .get(span.clone())
            .and_then(|t| t.lines().next())
            .unwrap_or("")
            .trim();
        let example = match key {
            "name" if table == "[model]" => {
                "name = \"arm\" (the model's name, also the generated module's)"
            }
            "name" if table == "[[element]]" => "name = \"M1\" (drives are named)",
            "name" => "name = \"link1\"",
            "coordinates" => "coordinates = [\"q1\", \"q2\"] (the joint coordinates, in order)",
            "frame" => "frame = \"rz(q1) tx(0.5)\" (the body frame relative to its parent's)",
            "kind" => "kind = \"drive\" (or spring, damper, friction, rotor, force)",
            "body" => "body = \"link2\" (the body the point is fixed in)",
            "at" => "at = [x, y, z] (the position in the body frame, m)",
            _ => "the key; docs/model-format.md lists the required keys of each table",
        };
        let message = if table.starts_with('[') {
            format!("missing key `{key}` in {table}")
        } else {
            format!("missing key `{key}`")
        };
        return Diagnostic::new(message, span)
            .label(format!("this table has no `{key}`"))
            .help(format!("add {example}"));
    }
    if msg.contains("is outside the range of a TOML integer") {
        let digits = quoted.first().copied().unwrap_or("1");
        return Diagnostic::new(msg.clone(), span)
            .label("too large for an integer")
            .help(format!("write it as a float: {digits}.0"));
    }
    if msg.starts_with("invalid type") || msg.starts_with("invalid length") {
        return Diagnostic::new(msg, span)
            .label("wrong type")
            .help("numbers are TOML numbers or expression strings such as \"a2/2\"; names are strings; vectors are lists [x, y, z]");
    }
    Diagnostic::new(format!("invalid TOML: {msg}"), span)
        .help("the file must be valid TOML (https://toml.io): key = value lines under [table] headers, strings in double quotes")
}

/// What names an expression may use.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Scope {
    /// Parameters and `pi` only: the value is a constant.
    Constant,
    /// Also the coordinates (frames).
    Coordinates,
    /// Also the coordinates and time `t` (given forces).
    CoordinatesAndTime,
    /// Time `t` and the motion's helpers, no coordinates (motion laws).
    Motion,
}

/// Validation state: the source, the problems found so far, the names defined so far.
pub(crate) struct Ctx<'a> {
    pub(crate) source: &'a str,
    pub(crate) errors: Vec<Diagnostic>,
    /// Warnings: valid, but probably not meant ([`Model::warnings`]).
    pub(crate) warnings: Vec<Diagnostic>,
    /// Parameters defined so far, with values.
    pub(crate) params: HashMap<String, f64>,
    /// Every parameter name with its span, to tell "defined later" from "undefined".
    pub(crate) all_params: HashMap<String, Span>,
    /// Parameters that could not be evaluated (already reported): uses of them fail silently.
    pub(crate) failed_params: HashSet<String>,
    /// The coordinates, each once, in declaration order.
    pub(crate) coordinates: Vec<String>,
    /// Where each coordinate is declared.
    pub(crate) coordinate_spans: Vec<Span>,
    /// Coordinates named in a frame that failed validation (already reported): not also
    /// reported as unused.
    pub(crate) excused: HashSet<usize>,
    /// The `let` helpers of the motion being validated, in order (looked up by name in
    /// constant time: a motion may have thousands).
    pub(crate) helpers: indexmap::IndexMap<String, Expr>,
    /// Bodies of the file left out of the model because of a reported error (a parent
    /// loop, an unknown parent).
    pub(crate) dropped_bodies: HashSet<String>,
    /// Helpers of that motion whose definition failed (already reported): uses of them
    /// fail silently.
    pub(crate) failed_helpers: HashSet<String>,
}

impl<'a> Ctx<'a> {
    fn new(source: &'a str) -> Self {
        Ctx {
            source,
            errors: Vec::new(),
            warnings: Vec::new(),
            params: HashMap::new(),
            all_params: HashMap::new(),
            failed_params: HashSet::new(),
            coordinates: Vec::new(),
            coordinate_spans: Vec::new(),
            excused: HashSet::new(),
            helpers: indexmap::IndexMap::new(),
            failed_helpers: HashSet::new(),
            dropped_bodies: HashSet::new(),
        }
    }

    pub(crate) fn error(&mut self, d: Diagnostic) {
        self.errors.push(d);
    }

    /// Checks `name` against the rules of its kind ([`names::check`]); a refusal is
    /// reported as "{what} name `name` {reason}".
    pub(crate) fn name_ok(&mut self, kind: NameKind, what: &str, name: &str, span: Span) -> bool {
        match names::check(kind, name) {
            None => true,
            Some(r) => {
                self.error(
                    Diagnostic::new(format!("{what} name `{}` {}", shown(name), r.reason), span)
                        .label(r.label)
                        .help(r.help),
                );
                false
            }
        }
    }

    fn model(&mut self, raw: &RawFile) -> Option<Model> {
        let m = raw.model.get_ref();
        let name = m.name.get_ref().clone();
        self.name_ok(NameKind::Model, "model", &name, m.name.span());
        self.declare_coordinates(&m.coordinates);
        if m.coordinates.get_ref().len() > MAX_COORDINATES {
            // the rest of the validation is itself slow at that size (11 s for 2 000)
            return None;
        }
        self.parameters(raw);
        let gravity = match &m.gravity {
            Some(g) => self.vector(g, "gravity").unwrap_or([0.0; 3]),
            None => super::defaults::GRAVITY,
        };
        let (bodies, spans) = self.bodies(&raw.bodies);
        let (coordinates, joints_found) = self.coordinate_joints(&bodies, &spans);
        let points = self.points(raw, &bodies);
        let mut model = Model {
            name,
            coordinates,
            gravity,
            parameters: Vec::new(),
            bodies,
            points,
            drives: Vec::new(),
            springs: Vec::new(),
            dampers: Vec::new(),
            frictions: Vec::new(),
            rotors: Vec::new(),
            forces: Vec::new(),
            ik: None,
            motions: Vec::new(),
            warnings: Vec::new(),
        };
        model.parameters = raw
            .parameters
            .keys()
            .filter_map(|k| {
                self.params
                    .get(k.get_ref())
                    .map(|&v| (k.get_ref().clone(), v))
            })
            .collect();
        self.elements(raw, &mut model);
        self.limits(raw, &mut model);
        model.ik = self.ik(raw, &model);
        model.motions = self.motions(raw, &model);
        joints_found.then_some(model)
    }

    fn declare_coordinates(&mut self, coords: &Spanned<Vec<Str>>) {
        let n = coords.get_ref().len();
        if n > MAX_COORDINATES {
            self.error(
                Diagnostic::new(
                    format!("the model has {n} coordinates; kidym compiles at most {MAX_COORDINATES}"),
                    coords.span(),
                )
                .label("too many coordinates")
                .help("the compile grows as the square of the coordinates in memory (the mass matrix alone has n² entries): 2 000 took over 9 GB; split the model, or make joints that do not move fixed"),
            );
        }
        if coords.get_ref().is_empty() {
            self.error(
                Diagnostic::new("the model has no coordinates", coords.span())
                    .label("empty list")
                    .help("list the joint coordinates, e.g. coordinates = [\"q1\", \"q2\"]"),
            );
        }
        for c in coords.get_ref() {
            let n = c.get_ref();
            self.name_ok(NameKind::Coordinate, "coordinate", n, c.span());
            if self.coordinates.contains(n) {
                self.error(
                    Diagnostic::new(format!("coordinate `{n}` is listed twice"), c.span())
                        .label("second listing")
                        .help("each coordinate is listed once: remove this one, or rename it if it is another joint's"),
                );
                continue;
            }
            self.coordinates.push(n.clone());
            self.coordinate_spans.push(c.span());
        }
    }

    fn parameters(&mut self, raw: &RawFile) {
        for k in raw.parameters.keys() {
            self.all_params
                .entry(k.get_ref().clone())
                .or_insert(k.span());
        }
        for (k, v) in &raw.parameters {
            let n = k.get_ref();
            if !self.name_ok(NameKind::Parameter, "parameter", n, k.span()) {
                self.failed_params.insert(n.clone());
                continue;
            }
            if self.coordinates.contains(n) {
                self.error(
                    Diagnostic::new(
                        format!("parameter `{n}` has the name of a coordinate"),
                        k.span(),
                    )
                    .label("also a coordinate")
                    .help("rename the parameter"),
                );
                self.failed_params.insert(n.clone());
                continue;
            }
            match self.number(v, &format!("parameter `{n}`")) {
                Some(x) => {
                    self.params.insert(n.clone(), x);
                }
                None => {
                    self.failed_params.insert(n.clone());
                }
            }
        }
    }
}
