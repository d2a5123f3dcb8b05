//! Bodies and frames: the tree of bodies, elementary transforms, inertias.

use super::diagnostic::Diagnostic;
use super::expr::{Expr, Span};
use super::names::NameKind;
use super::schema::{NumList, RawBody, Str};
use super::source::{self, RawStep, STEP_HELP};
use super::suggest::{closest, did_you_mean, listing, shown};
use super::validate::{Ctx, Scope};
use super::{Affine, Body, Step, StepKind};
use crate::ids::{BodyId, CoordinateId};
use crate::sym::Graph;
use std::collections::HashMap;
use toml::Spanned;

impl Ctx<'_> {
    /// The bodies in parent-first order, with the span of each body's name.
    pub(crate) fn bodies(&mut self, raw: &[Spanned<RawBody>]) -> (Vec<Body>, Vec<BodySpans>) {
        let mut names: HashMap<String, usize> = HashMap::new();
        for (i, b) in raw.iter().enumerate() {
            let n = b.get_ref().name.get_ref();
            if !self.name_ok(NameKind::Body, "body", n, b.get_ref().name.span()) {
                continue;
            }
            if names.contains_key(n) {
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
        let mut known: Option<Vec<&str>> = None;
        for b in raw {
            let p = match &b.get_ref().parent {
                None => Some(None),
                Some(p) if p.get_ref() == "base" => Some(None),
                Some(p) => match names.get(p.get_ref()) {
                    Some(&j) => Some(Some(j)),
                    None => {
                        // sorted once: per unknown parent it was quadratic in the bodies
                        let known = known.get_or_insert_with(|| {
                            let mut k: Vec<&str> = names.keys().map(String::as_str).collect();
                            k.sort();
                            k
                        });
                        let help = did_you_mean(p.get_ref(), known.iter().copied(), "", || {
                            format!(
                                "the parent is `base` or one of the bodies: {}",
                                listing(known)
                            )
                        });
                        self.error(
                            Diagnostic::new(
                                format!("unknown parent `{}`", shown(p.get_ref())),
                                p.span(),
                            )
                            .label(format!("no body is named `{}`", p.get_ref()))
                            .help(help),
                        );
                        None
                    }
                },
            };
            parent.push(p);
        }
        // Parent-first order, otherwise file order (as documented): of the bodies whose
        // parent is placed, the first in the file comes next (Kahn's algorithm with a
        // min-heap), so `b, a, c` with `b`, `c` children of `a` gives `a, b, c`.
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); raw.len()];
        let mut ready = std::collections::BinaryHeap::new();
        for (i, p) in parent.iter().enumerate() {
            match p {
                Some(None) => ready.push(std::cmp::Reverse(i)),
                Some(Some(j)) => children[*j].push(i),
                None => {}
            }
        }
        let mut placed = vec![false; raw.len()];
        let mut order = Vec::new();
        while let Some(std::cmp::Reverse(i)) = ready.pop() {
            placed[i] = true;
            order.push(i);
            ready.extend(children[i].iter().map(|&c| std::cmp::Reverse(c)));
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
        // Bodies left out of the tree (their parents reported): references to them are not
        // reported again as unknown.
        self.dropped_bodies = (0..raw.len())
            .filter(|&i| !placed[i])
            .map(|i| raw[i].get_ref().name.get_ref().clone())
            .collect();
        let new_index: HashMap<usize, usize> =
            order.iter().enumerate().map(|(n, &o)| (o, n)).collect();
        let mut bodies = Vec::new();
        let mut spans = Vec::new();
        for &i in &order {
            let parent = (parent[i].flatten())
                .and_then(|j| new_index.get(&j).copied())
                .map(BodyId::new);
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
    fn body(&mut self, b: &RawBody, parent: Option<BodyId>) -> (Body, BodySpans) {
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
                mimic: b.mimic.as_ref().is_some_and(|m| *m.get_ref()),
            },
            BodySpans {
                steps: step_spans,
                mimic: b.mimic.as_ref().filter(|m| *m.get_ref()).map(|m| m.span()),
            },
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
        // An angle of more than a turn is almost always degrees written as radians
        // (`ry(q3 + 90)`); a whole turn or less (pi, -pi/2) is an ordinary offset.
        if motion == StepKind::Rotate && value.offset.abs() > std::f64::consts::TAU * (1.0 + 1e-12)
        {
            // huge angles (1e308 from a URDF) in exponent form, not 309 digits or `inf°`
            let short = |x: f64| {
                if x.abs() >= 1e9 {
                    format!("{x:e}")
                } else {
                    format!("{x}")
                }
            };
            let deg = value.offset.to_degrees();
            let label = if deg.abs() < 1e9 {
                format!("{} rad = {deg:.1}°", value.offset)
            } else if deg.is_finite() {
                format!("{} rad = {deg:e}°", short(value.offset))
            } else {
                format!("{} rad", short(value.offset))
            };
            let turns = value.offset / std::f64::consts::TAU;
            let turns = if turns.abs() >= 1e9 {
                format!("{turns:.4e}")
            } else {
                format!("{turns:.4}")
            };
            self.warnings.push(
                Diagnostic::new(
                    format!(
                        "the constant angle of `{}` is {} rad ({turns} turns): more than a whole turn",
                        r.name,
                        short(value.offset),
                    ),
                    amount.span.clone(),
                )
                .label(label)
                .help(format!(
                    "angles are in radians: for {0} degrees write deg({0})",
                    short(value.offset)
                )),
            );
        }
        Some(Step {
            motion,
            axis,
            value,
        })
    }

    /// An elementary transform's kind, unit axis and amount (resolved in `amount_scope`).
    pub(crate) fn elementary(
        &mut self,
        r: &RawStep,
        amount_scope: Scope,
    ) -> Option<(StepKind, [f64; 3], Expr)> {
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
                        format!("unknown elementary transform `{}`", shown(other)),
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
            let scope = if k + 1 == nargs {
                amount_scope
            } else {
                Scope::Constant
            };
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
                let len = crate::geom::norm([v[0], v[1], v[2]]);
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
                        coordinate: Some(CoordinateId::new(*i)),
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
    /// Span of `mimic = true`, if the body is a mimic.
    pub(crate) mimic: Option<Span>,
}

// # Inertias
impl Ctx<'_> {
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
