//! Validation: raw TOML structures → a typed [`Model`], collecting every problem found.

use super::diagnostic::{Diagnostic, Diagnostics};
use super::expr::{Expr, ExprKind, Span, Symbol};
use super::schema::{Num, NumList, RawBody, RawFile, RawNum, Str};
use super::source::{self, RawStep, STEP_HELP, closest, is_identifier};
use super::{Affine, Body, Coordinate, JointKind, Model, Point, Step, StepKind};
use crate::sym::Graph;
use std::collections::{HashMap, HashSet};
use toml::Spanned;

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
        && let Some(m) = model
    {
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
        let help = match closest(key, expected.iter().copied()) {
            Some(c) => format!("did you mean `{c}`? the keys here are: {list}"),
            None if expected.is_empty() => "remove the key".to_string(),
            None => format!("remove the key or use one of: {list}"),
        };
        return Diagnostic::new(format!("unknown key `{key}`"), span)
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
    /// The `let` helpers of the motion being validated, in order.
    pub(crate) helpers: Vec<(String, Expr)>,
}

impl<'a> Ctx<'a> {
    fn new(source: &'a str) -> Self {
        Ctx {
            source,
            errors: Vec::new(),
            params: HashMap::new(),
            all_params: HashMap::new(),
            failed_params: HashSet::new(),
            coordinates: Vec::new(),
            coordinate_spans: Vec::new(),
            excused: HashSet::new(),
            helpers: Vec::new(),
        }
    }

    pub(crate) fn error(&mut self, d: Diagnostic) {
        self.errors.push(d);
    }

    fn model(&mut self, raw: &RawFile) -> Option<Model> {
        let m = raw.model.get_ref();
        let name = m.name.get_ref().clone();
        if !is_identifier(&name) || source::RUST_KEYWORDS.contains(&name.as_str()) {
            self.error(
                Diagnostic::new(
                    format!("model name `{name}` is not an identifier"),
                    m.name.span(),
                )
                .label("the generated module is named after the model")
                .help("use letters, digits and `_`, starting with a letter, e.g. \"puma560\""),
            );
        }
        self.declare_coordinates(&m.coordinates);
        self.parameters(raw);
        let gravity = match &m.gravity {
            Some(g) => self.vector(g, "gravity").unwrap_or([0.0; 3]),
            None => [0.0, 0.0, -9.81],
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
        if coords.get_ref().is_empty() {
            self.error(
                Diagnostic::new("the model has no coordinates", coords.span())
                    .label("empty list")
                    .help("list the joint coordinates, e.g. coordinates = [\"q1\", \"q2\"]"),
            );
        }
        for c in coords.get_ref() {
            let n = c.get_ref();
            let reason = if !is_identifier(n) || source::RUST_KEYWORDS.contains(&n.as_str()) {
                Some("is not an identifier (letters, digits and `_`, starting with a letter)")
            } else if n == "t" || n == "pi" || super::expr::Function::by_name(n).is_some() {
                Some("is reserved (`t` is time, `pi` and the function names are built in)")
            } else if n.ends_with("_v") || n.ends_with("_a") {
                Some("ends in `_v` or `_a`, which name the rates and accelerations of coordinates")
            } else {
                None
            };
            if let Some(reason) = reason {
                self.error(
                    Diagnostic::new(format!("coordinate name `{n}` {reason}"), c.span())
                        .label("not usable as a coordinate name")
                        .help("name coordinates like q1, phi, s_lift"),
                );
            }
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
            if !is_identifier(n)
                || n == "t"
                || n == "pi"
                || super::expr::Function::by_name(n).is_some()
            {
                self.error(
                    Diagnostic::new(format!("parameter name `{n}` is not usable"), k.span())
                        .label("not a free identifier")
                        .help("parameter names are identifiers other than t, pi and the function names"),
                );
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

    /// Resolves a name in an expression; `Err(None)` for a name whose own definition has
    /// already been reported.
    fn lookup(&self, name: &str, span: &Span, scope: Scope) -> Result<Symbol, Option<Diagnostic>> {
        if let Some(&v) = self.params.get(name) {
            return Ok(Symbol::Const(v));
        }
        if name == "pi" {
            return Ok(Symbol::Const(std::f64::consts::PI));
        }
        if scope == Scope::Motion {
            if let Some((_, e)) = self.helpers.iter().find(|(n, _)| n == name) {
                return Ok(Symbol::Inline(Box::new(e.clone())));
            }
            if name == "t" {
                return Ok(Symbol::Time);
            }
            if self.coordinates.iter().any(|c| c == name) {
                return Err(Some(
                    Diagnostic::new(format!("coordinate `{name}` in a motion"), span.clone())
                        .label("a motion is a law of time")
                        .help("a motion gives the tool's pose as a function of t; the coordinates follow from it by inverse kinematics"),
                ));
            }
        }
        if let Some(i) = self.coordinates.iter().position(|c| c == name) {
            return if scope == Scope::Constant {
                Err(Some(
                    Diagnostic::new(format!("coordinate `{name}` in a constant"), span.clone())
                        .label("a coordinate varies")
                        .help("this value must be a constant: a number, parameters and pi"),
                ))
            } else {
                Ok(Symbol::Coordinate(i))
            };
        }
        if name == "t" {
            return if scope == Scope::CoordinatesAndTime {
                Ok(Symbol::Time)
            } else {
                Err(Some(
                    Diagnostic::new("time `t` is not allowed here", span.clone())
                        .label("time")
                        .help("only the components of given forces (`force` elements) may depend on time"),
                ))
            };
        }
        if self.failed_params.contains(name) {
            return Err(None);
        }
        if let Some(def) = self.all_params.get(name) {
            let (line, _) = super::diagnostic::line_col(self.source, def.start);
            return Err(Some(Diagnostic::new(format!("parameter `{name}` is used before it is defined"), span.clone())
                .label("defined later")
                .help(format!("`{name}` is defined on line {line}; a parameter may use only the parameters above it: move it up"))));
        }
        let mut known: Vec<&str> = self.params.keys().map(String::as_str).collect();
        match scope {
            Scope::Constant => {}
            Scope::Motion => {
                known.extend(self.helpers.iter().map(|(n, _)| n.as_str()));
                known.push("t");
            }
            _ => known.extend(self.coordinates.iter().map(String::as_str)),
        }
        known.push("pi");
        known.sort();
        let help = match closest(name, known.iter().copied()) {
            Some(c) => format!("did you mean `{c}`?"),
            None => format!("the names defined here are: {}", known.join(", ")),
        };
        let what = if scope == Scope::Constant {
            "not a parameter or constant"
        } else if scope == Scope::Motion {
            "not a parameter, helper, t or constant"
        } else {
            "not a parameter, coordinate or constant"
        };
        Err(Some(
            Diagnostic::new(format!("undefined name `{name}`"), span.clone())
                .label(what)
                .help(help),
        ))
    }

    /// Resolves every name of `e`, reporting each one that is wrong; false if any is.
    fn resolve(&mut self, e: &mut Expr, scope: Scope) -> bool {
        let mut problems: Vec<Option<Diagnostic>> = Vec::new();
        let _ = e.resolve(
            &mut |name: &str, span: &Span| match self.lookup(name, span, scope) {
                Ok(s) => Ok(s),
                Err(d) => {
                    problems.push(d);
                    Ok::<_, ()>(Symbol::Unresolved(name.to_string()))
                }
            },
        );
        let ok = problems.is_empty();
        for d in problems.into_iter().flatten() {
            if !self.errors.contains(&d) {
                self.error(d);
            }
        }
        ok
    }

    /// Parses and resolves an expression string.
    pub(crate) fn expr(&mut self, s: &Str, scope: Scope) -> Option<Expr> {
        let mut e = match source::parse_expr(self.source, s) {
            Ok(e) => e,
            Err(d) => {
                self.error(d);
                return None;
            }
        };
        self.resolve(&mut e, scope).then_some(e)
    }

    /// A number field: a TOML number or a constant expression, finite.
    pub(crate) fn number(&mut self, n: &Num, what: &str) -> Option<f64> {
        let v = match n.get_ref() {
            RawNum::Number(v) => *v,
            RawNum::Expr(text) => {
                let s = Spanned::new(n.span(), text.clone());
                let e = self.expr(&s, Scope::Constant)?;
                e.eval::<f64>(&[], 0.0)
            }
        };
        if !v.is_finite() {
            self.error(
                Diagnostic::new(format!("{what} is not a finite number"), n.span())
                    .label(format!("evaluates to {v}"))
                    .help("check for division by zero, sqrt or ln of a negative number, acos/asin beyond ±1"),
            );
            return None;
        }
        Some(v)
    }

    /// An expression field that may vary (given force components).
    pub(crate) fn varying(&mut self, n: &Num, scope: Scope) -> Option<Expr> {
        match n.get_ref() {
            RawNum::Number(v) => Some(Expr {
                kind: ExprKind::Num(*v),
                span: n.span(),
            }),
            RawNum::Expr(text) => self.expr(&Spanned::new(n.span(), text.clone()), scope),
        }
    }

    /// The three items of a 3-vector, or a reported error.
    pub(crate) fn three<'l>(
        &mut self,
        list: &'l NumList,
        what: &str,
        help: &str,
    ) -> Option<&'l [Num]> {
        let items = list.get_ref();
        if items.len() != 3 {
            self.error(
                Diagnostic::new(
                    format!("{what} needs 3 components, found {}", items.len()),
                    list.span(),
                )
                .label("not a 3-vector")
                .help(help),
            );
            return None;
        }
        Some(items)
    }

    /// A 3-vector of constants.
    pub(crate) fn vector(&mut self, list: &NumList, what: &str) -> Option<[f64; 3]> {
        let items = self.three(list, what, "write [x, y, z]")?;
        let mut out = [0.0; 3];
        let mut ok = true;
        for (o, n) in out.iter_mut().zip(items) {
            match self.number(n, what) {
                Some(x) => *o = x,
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// The bodies in parent-first order, with the span of each body's name.
    fn bodies(&mut self, raw: &[Spanned<RawBody>]) -> (Vec<Body>, Vec<BodySpans>) {
        let mut names: HashMap<String, usize> = HashMap::new();
        for (i, b) in raw.iter().enumerate() {
            let n = b.get_ref().name.get_ref();
            if n == "base" || !is_identifier(n) {
                self.error(
                    Diagnostic::new(
                        format!("body name `{n}` is not usable"),
                        b.get_ref().name.span(),
                    )
                    .label(if n == "base" {
                        "`base` is the absolute frame"
                    } else {
                        "not an identifier"
                    })
                    .help("name bodies with identifiers other than `base`, e.g. \"link1\""),
                );
            } else if names.contains_key(n) {
                self.error(
                    Diagnostic::new(
                        format!("two bodies are named `{n}`"),
                        b.get_ref().name.span(),
                    )
                    .label("second body of this name")
                    .help("body names must be unique"),
                );
            } else {
                names.insert(n.clone(), i);
            }
        }
        // Parents by index into `raw`; None is the base.
        let mut parent: Vec<Option<Option<usize>>> = Vec::new();
        for b in raw {
            let p = match &b.get_ref().parent {
                None => Some(None),
                Some(p) if p.get_ref() == "base" => Some(None),
                Some(p) => match names.get(p.get_ref()) {
                    Some(&j) => Some(Some(j)),
                    None => {
                        let mut known: Vec<&str> = names.keys().map(String::as_str).collect();
                        known.sort();
                        let help = match closest(p.get_ref(), known.iter().copied()) {
                            Some(c) => format!("did you mean `{c}`?"),
                            None => format!(
                                "the parent is `base` or one of the bodies: {}",
                                known.join(", ")
                            ),
                        };
                        self.error(
                            Diagnostic::new(format!("unknown parent `{}`", p.get_ref()), p.span())
                                .label(format!("no body is named `{}`", p.get_ref()))
                                .help(help),
                        );
                        None
                    }
                },
            };
            parent.push(p);
        }
        // Parent-first order, stable with respect to the file.
        let mut placed = vec![false; raw.len()];
        let mut order = Vec::new();
        loop {
            let before = order.len();
            for i in 0..raw.len() {
                if placed[i] {
                    continue;
                }
                let ready = match parent[i] {
                    Some(None) => true,
                    Some(Some(j)) => placed[j],
                    None => false,
                };
                if ready {
                    placed[i] = true;
                    order.push(i);
                }
            }
            if order.len() == before {
                break;
            }
        }
        let mut in_reported_loop = vec![false; raw.len()];
        for i in 0..raw.len() {
            if placed[i] || parent[i].is_none() || in_reported_loop[i] {
                continue;
            }
            // Walk up from i until a body repeats: that is the loop.
            let mut chain = vec![i];
            let mut k = i;
            while let Some(Some(j)) = parent[k] {
                if placed[j] || parent[j].is_none() {
                    break;
                }
                if let Some(pos) = chain.iter().position(|&c| c == j) {
                    if pos == 0 {
                        let names: Vec<&str> = chain
                            .iter()
                            .chain([&i])
                            .map(|&c| raw[c].get_ref().name.get_ref().as_str())
                            .collect();
                        let b = raw[i].get_ref();
                        let span = b.parent.as_ref().map_or(b.name.span(), |p| p.span());
                        self.error(
                            Diagnostic::new(format!("the bodies form a loop: {}", names.join(" → ")), span)
                                .label("this parent closes the loop")
                                .help("bodies form a tree: follow the parents from any body and you must reach `base`; give one body of the loop another parent (e.g. \"base\")"),
                        );
                        for &c in &chain {
                            in_reported_loop[c] = true;
                        }
                    }
                    break;
                }
                chain.push(j);
                k = j;
            }
        }
        let new_index: HashMap<usize, usize> =
            order.iter().enumerate().map(|(n, &o)| (o, n)).collect();
        let mut bodies = Vec::new();
        let mut spans = Vec::new();
        for &i in &order {
            let parent = parent[i].flatten().and_then(|j| new_index.get(&j).copied());
            let (body, body_spans) = self.body(raw[i].get_ref(), parent);
            bodies.push(body);
            spans.push(body_spans);
        }
        // Bodies left out of the tree (their parent is unknown or in a loop, already
        // reported) are still checked, so that all their problems show at once; their
        // coordinates are not also reported as unused.
        for i in (0..raw.len()).filter(|&i| !placed[i]) {
            let b = raw[i].get_ref();
            self.body(b, None);
            self.excuse(b.frame.get_ref());
        }
        (bodies, spans)
    }

    /// Marks the coordinates named in `text` as accounted for by an error already reported.
    fn excuse(&mut self, text: &str) {
        for word in text.split(|c: char| !(c.is_alphanumeric() || c == '_')) {
            if let Some(i) = self.coordinates.iter().position(|c| c == word) {
                self.excused.insert(i);
            }
        }
    }

    /// One body's own data (frame, mass, centre, inertia).
    fn body(&mut self, b: &RawBody, parent: Option<usize>) -> (Body, BodySpans) {
        let (frame, step_spans) = self.frame(&b.frame);
        let mass = b
            .mass
            .as_ref()
            .and_then(|m| self.number(m, "mass"))
            .unwrap_or(0.0);
        if mass < 0.0 {
            self.error(
                Diagnostic::new(
                    format!("body `{}` has negative mass {mass}", b.name.get_ref()),
                    b.mass.as_ref().map_or(b.name.span(), |m| m.span()),
                )
                .label("negative")
                .help("a mass is zero or positive, in kg"),
            );
        }
        let center = b
            .center
            .as_ref()
            .and_then(|c| self.vector(c, "centre of mass"))
            .unwrap_or([0.0; 3]);
        let inertia = match &b.inertia {
            Some(list) => self.inertia(
                list,
                b.effective_inertia.as_ref().is_some_and(|e| *e.get_ref()),
            ),
            None => [[0.0; 3]; 3],
        };
        (
            Body {
                name: b.name.get_ref().clone(),
                parent,
                frame,
                mass,
                center,
                inertia,
            },
            BodySpans { steps: step_spans },
        )
    }

    /// A frame string → elementary steps, with the span of each step's joint argument.
    fn frame(&mut self, s: &Str) -> (Vec<Step>, Vec<Span>) {
        let raw = match source::parse_frame(self.source, s) {
            Ok(r) => r,
            Err(d) => {
                self.error(d);
                self.excuse(s.get_ref());
                return (Vec::new(), Vec::new());
            }
        };
        let mut steps = Vec::new();
        let mut spans = Vec::new();
        for r in raw {
            match self.step(&r) {
                Some(step) => {
                    steps.push(step);
                    spans.push(r.span.clone());
                }
                None => {
                    let text = self.source.get(r.span.clone()).unwrap_or(s.get_ref());
                    self.excuse(text);
                }
            }
        }
        (steps, spans)
    }

    fn step(&mut self, r: &RawStep) -> Option<Step> {
        let (motion, axis, amount) = self.elementary(r, Scope::Coordinates)?;
        let value = self.affine(&amount)?;
        Some(Step { motion, axis, value })
    }

    /// An elementary transform's kind, unit axis and amount (resolved in `amount_scope`).
    pub(crate) fn elementary(&mut self, r: &RawStep, amount_scope: Scope) -> Option<(StepKind, [f64; 3], Expr)> {
        let (motion, axis, nargs) = match r.name.as_str() {
            "tx" => (StepKind::Shift, Some([1.0, 0.0, 0.0]), 1),
            "ty" => (StepKind::Shift, Some([0.0, 1.0, 0.0]), 1),
            "tz" => (StepKind::Shift, Some([0.0, 0.0, 1.0]), 1),
            "rx" => (StepKind::Rotate, Some([1.0, 0.0, 0.0]), 1),
            "ry" => (StepKind::Rotate, Some([0.0, 1.0, 0.0]), 1),
            "rz" => (StepKind::Rotate, Some([0.0, 0.0, 1.0]), 1),
            "ta" => (StepKind::Shift, None, 4),
            "ra" => (StepKind::Rotate, None, 4),
            other => {
                // `rotz`, `transx`: the first letter says rotate or shift, the last the axis.
                let short = match (other.chars().next(), other.chars().last()) {
                    (Some(a @ ('r' | 't')), Some(b @ ('x' | 'y' | 'z'))) if other.len() > 2 => {
                        Some(format!("{a}{b}"))
                    }
                    _ => None,
                };
                let help = match short
                    .as_deref()
                    .or_else(|| closest(other, ["tx", "ty", "tz", "rx", "ry", "rz", "ta", "ra"]))
                {
                    Some(c) => format!("did you mean `{c}`? {STEP_HELP}"),
                    None => STEP_HELP.to_string(),
                };
                self.error(
                    Diagnostic::new(
                        format!("unknown elementary transform `{other}`"),
                        r.name_span.clone(),
                    )
                    .label("not a shift or rotation")
                    .help(help),
                );
                return None;
            }
        };
        if r.args.len() != nargs {
            self.error(
                Diagnostic::new(
                    format!(
                        "`{}` takes {nargs} argument{}, found {}",
                        r.name,
                        if nargs == 1 { "" } else { "s" },
                        r.args.len()
                    ),
                    r.span.clone(),
                )
                .label("wrong number of arguments")
                .help(STEP_HELP),
            );
            return None;
        }
        let mut args = Vec::new();
        let mut ok = true;
        for (k, a) in r.args.iter().enumerate() {
            let scope = if k + 1 == nargs { amount_scope } else { Scope::Constant };
            let mut a = a.clone();
            ok &= self.resolve(&mut a, scope);
            args.push(a);
        }
        if !ok {
            return None;
        }
        let axis = match axis {
            Some(a) => a,
            None => {
                let v: Vec<f64> = args[..3].iter().map(|a| a.eval::<f64>(&[], 0.0)).collect();
                let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                if !(len.is_finite() && len > 1e-12) {
                    let span = args[0].span.start..args[2].span.end;
                    self.error(
                        Diagnostic::new(format!("the axis of `{}` has length {len}", r.name), span)
                            .label("not a direction")
                            .help("give a nonzero axis direction (x, y, z); it is normalised"),
                    );
                    return None;
                }
                [v[0] / len, v[1] / len, v[2] / len]
            }
        };
        Some((motion, axis, args.swap_remove(nargs - 1)))
    }

    /// The amount of a step as `scale · q + offset`.
    fn affine(&mut self, e: &Expr) -> Option<Affine> {
        let mut g = Graph::new();
        let vars: Vec<_> = self.coordinates.iter().map(|c| g.var(c)).collect();
        let node = e.to_graph(&mut g, &vars, None);
        let used: Vec<usize> = (0..vars.len())
            .filter(|&i| g.depends_on(node, g.var_id(&self.coordinates[i]).expect("declared")))
            .collect();
        let zeros = vec![0.0; self.coordinates.len()];
        let offset = e.eval::<f64>(&zeros, 0.0);
        if !offset.is_finite() {
            self.error(
                Diagnostic::new(
                    "the amount of this transform is not a finite number",
                    e.span.clone(),
                )
                .label(format!("evaluates to {offset} at zero coordinates"))
                .help("check for division by zero, or a function outside its domain"),
            );
            return None;
        }
        match used.as_slice() {
            [] => Some(Affine::constant(offset)),
            [i] => {
                let v = g.var_id(&self.coordinates[*i]).expect("declared");
                let d = g.diff(node, v);
                match g.const_value(d) {
                    Some(k) if k != 0.0 && k.is_finite() => Some(Affine {
                        coordinate: Some(*i),
                        scale: k,
                        offset,
                    }),
                    _ => {
                        self.error(
                            Diagnostic::new(format!("the joint amount is not linear in `{}`", self.coordinates[*i]), e.span.clone())
                                .label("must be k·q + c with constants k ≠ 0 and c")
                                .help(format!("write the coordinate itself, e.g. rz({0}) or rz({0} - pi/2); kidym treats it as the joint angle or shift", self.coordinates[*i])),
                        );
                        None
                    }
                }
            }
            many => {
                let names: Vec<&str> = many.iter().map(|&i| self.coordinates[i].as_str()).collect();
                self.error(
                    Diagnostic::new(
                        format!(
                            "one transform uses several coordinates: {}",
                            names.join(", ")
                        ),
                        e.span.clone(),
                    )
                    .label("a joint has one coordinate")
                    .help("give each coordinate its own elementary transform"),
                );
                None
            }
        }
    }
}

/// Spans kept from validating a body, for later messages.
pub(crate) struct BodySpans {
    /// Span of each step of the frame.
    pub(crate) steps: Vec<Span>,
}

// # Coordinates, points
impl Ctx<'_> {
    /// Finds each coordinate's joint: exactly one step must use it.
    ///
    /// Returns one coordinate per declared name — a placeholder where the joint was not
    /// found, so that the elements can still be checked — and whether every joint was found.
    fn coordinate_joints(
        &mut self,
        bodies: &[Body],
        spans: &[BodySpans],
    ) -> (Vec<Coordinate>, bool) {
        let mut uses: Vec<Vec<(usize, usize)>> = vec![Vec::new(); self.coordinates.len()];
        for (b, body) in bodies.iter().enumerate() {
            for (s, step) in body.frame.iter().enumerate() {
                if let Some(c) = step.value.coordinate {
                    uses[c].push((b, s));
                }
            }
        }
        let mut out = Vec::new();
        let mut complete = true;
        for (i, u) in uses.iter().enumerate() {
            let name = self.coordinates[i].clone();
            let placeholder = Coordinate {
                name: name.clone(),
                body: 0,
                step: 0,
                kind: JointKind::Revolute,
                range: None,
                max_rate: None,
            };
            match u.as_slice() {
                [] if self.excused.contains(&i) => {
                    out.push(placeholder);
                    complete = false;
                }
                [] => {
                    let span = self.coordinate_spans[i].clone();
                    self.error(
                        Diagnostic::new(format!("coordinate `{name}` is not used by any transform"), span)
                            .label("declared here, used nowhere")
                            .help(format!("put it in exactly one body frame, e.g. frame = \"rz({name})\", or remove it from the list")),
                    );
                    out.push(placeholder);
                    complete = false;
                }
                [(b, s)] => out.push(Coordinate {
                    name: name.clone(),
                    body: *b,
                    step: *s,
                    kind: match bodies[*b].frame[*s].motion {
                        StepKind::Rotate => JointKind::Revolute,
                        StepKind::Shift => JointKind::Prismatic,
                    },
                    range: None,
                    max_rate: None,
                }),
                [(b0, s0), rest @ ..] => {
                    let (b, s) = rest[0];
                    let (line, _) = super::diagnostic::line_col(
                        self.source,
                        spans[*b0].steps.get(*s0).map_or(0, |s| s.start),
                    );
                    self.error(
                        Diagnostic::new(format!("coordinate `{name}` is used by {} transforms", u.len()), spans[b].steps[s].clone())
                            .label("second use")
                            .help(format!("a coordinate is the amount of exactly one joint; it is already used in body `{}` (line {line}); add a coordinate for this joint", bodies[*b0].name)),
                    );
                    out.push(placeholder);
                    complete = false;
                }
            }
        }
        (out, complete)
    }

    fn points(&mut self, raw: &RawFile, bodies: &[Body]) -> Vec<Point> {
        let mut out: Vec<Point> = Vec::new();
        for (k, p) in &raw.points {
            let name = k.get_ref();
            if !is_identifier(name) {
                self.error(
                    Diagnostic::new(
                        format!("point name `{name}` is not an identifier"),
                        k.span(),
                    )
                    .label("not an identifier")
                    .help("name points like K, tip, E"),
                );
                continue;
            }
            let p = p.get_ref();
            let Some(body) = self.body_ref(&p.body, bodies) else {
                continue;
            };
            let Some(at) = self.vector(&p.at, "point position") else {
                continue;
            };
            out.push(Point {
                name: name.clone(),
                body,
                at,
            });
        }
        out
    }

    /// Resolves a body name, or reports it.
    pub(crate) fn body_ref(&mut self, s: &Str, bodies: &[Body]) -> Option<usize> {
        let n = s.get_ref();
        match bodies.iter().position(|b| &b.name == n) {
            Some(i) => Some(i),
            None => {
                let known: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
                let help = match closest(n, known.iter().copied()) {
                    Some(c) => format!("did you mean `{c}`?"),
                    None => format!("the bodies are: {}", known.join(", ")),
                };
                self.error(
                    Diagnostic::new(format!("unknown body `{n}`"), s.span())
                        .label("no body of this name")
                        .help(help),
                );
                None
            }
        }
    }

    /// A central inertia: 3 principal moments or 6 components, positive semi-definite and
    /// (unless declared effective) satisfying the triangle inequality.
    fn inertia(&mut self, list: &NumList, effective: bool) -> [[f64; 3]; 3] {
        let items = list.get_ref();
        let mut v = Vec::new();
        for n in items {
            match self.number(n, "inertia component") {
                Some(x) => v.push(x),
                None => return [[0.0; 3]; 3],
            }
        }
        let j = match v.as_slice() {
            [a, b, c] => [[*a, 0.0, 0.0], [0.0, *b, 0.0], [0.0, 0.0, *c]],
            [xx, yy, zz, xy, yz, xz] => [[*xx, *xy, *xz], [*xy, *yy, *yz], [*xz, *yz, *zz]],
            _ => {
                self.error(
                    Diagnostic::new(format!("an inertia has 3 or 6 components, found {}", v.len()), list.span())
                        .label("wrong length")
                        .help("write [Jx, Jy, Jz] (principal) or [Jxx, Jyy, Jzz, Jxy, Jyz, Jxz], in kg·m²"),
                );
                return [[0.0; 3]; 3];
            }
        };
        let m = nalgebra::Matrix3::from_fn(|r, c| j[r][c]);
        let mut ev: Vec<f64> = m.symmetric_eigenvalues().iter().copied().collect();
        ev.sort_by(f64::total_cmp);
        let scale = ev.iter().map(|x| x.abs()).fold(0.0, f64::max);
        let tol = 1e-9 * scale;
        if ev[0] < -tol {
            self.error(
                Diagnostic::new("the inertia tensor is not positive semi-definite", list.span())
                    .label(format!("principal moments {}, {}, {}", short(ev[0]), short(ev[1]), short(ev[2])))
                    .help("principal moments of inertia are zero or positive; check the signs of the products of inertia"),
            );
        } else if !effective && ev[0] + ev[1] < ev[2] - tol {
            self.error(
                Diagnostic::new("the inertia violates the triangle inequality", list.span())
                    .label(format!("principal moments {} + {} < {}", short(ev[0]), short(ev[1]), short(ev[2])))
                    .help("no rigid body has these moments: each principal moment is at most the sum of the other two. If they are lumped or identified (effective) values, add `effective_inertia = true` to this body"),
            );
        }
        j
    }
}

/// A number rounded to 6 significant digits, in its shortest form (`0.03`, `-1.5e-7`).
fn short(x: f64) -> String {
    format!("{x:.5e}").parse::<f64>().unwrap_or(x).to_string()
}

impl Expr {
    /// Builds the expression in a graph; `coordinates[i]` is the node of coordinate `i`,
    /// `time` the node of `t` (unused names become NaN, which validation rules out).
    pub fn to_graph(
        &self,
        g: &mut Graph,
        coordinates: &[crate::sym::ExprId],
        time: Option<crate::sym::ExprId>,
    ) -> crate::sym::ExprId {
        use super::expr::{BinOp, Function};
        use crate::sym::Func;
        match &self.kind {
            ExprKind::Num(v) => g.cst(*v),
            ExprKind::Name(Symbol::Const(v)) => g.cst(*v),
            ExprKind::Name(Symbol::Coordinate(i)) => coordinates[*i],
            ExprKind::Name(Symbol::Time) => time.unwrap_or_else(|| g.cst(f64::NAN)),
            ExprKind::Name(Symbol::Unresolved(_)) => g.cst(f64::NAN),
            ExprKind::Name(Symbol::Inline(e)) => e.to_graph(g, coordinates, time),
            ExprKind::Neg(a) => {
                let a = a.to_graph(g, coordinates, time);
                g.neg(a)
            }
            ExprKind::Binary(op, a, b) => {
                let a = a.to_graph(g, coordinates, time);
                let b = b.to_graph(g, coordinates, time);
                match op {
                    BinOp::Add => g.add(a, b),
                    BinOp::Sub => g.sub(a, b),
                    BinOp::Mul => g.mul(a, b),
                    BinOp::Div => g.div(a, b),
                    BinOp::Pow => g.pow(a, b),
                }
            }
            ExprKind::Call(f, args) => {
                let x = args[0].to_graph(g, coordinates, time);
                let f = match f {
                    Function::Sin => Func::Sin,
                    Function::Cos => Func::Cos,
                    Function::Tan => Func::Tan,
                    Function::Asin => Func::Asin,
                    Function::Acos => Func::Acos,
                    Function::Atan => Func::Atan,
                    Function::Sqrt => Func::Sqrt,
                    Function::Exp => Func::Exp,
                    Function::Ln => Func::Ln,
                    Function::Abs => Func::Abs,
                    Function::Atan2 => {
                        let x2 = args[1].to_graph(g, coordinates, time);
                        return g.atan2(x, x2);
                    }
                    Function::Deg => return g.scale(std::f64::consts::PI / 180.0, x),
                };
                g.call(f, x)
            }
        }
    }
}
