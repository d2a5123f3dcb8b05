//! Validation of `[[element]]`.

use super::diagnostic::Diagnostic;
use super::expr::{Expr, ExprKind};
use super::schema::{Num, RawCoulomb, RawElement, RawFile, Str};
use super::names::is_identifier;
use super::suggest::did_you_mean;
use super::validate::{Ctx, Scope};
use super::{Damper, Drive, Force, ForceFrame, Friction, Model, Rotor, Spring};
use toml::Spanned;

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
                let help = did_you_mean(kind, kinds.iter().copied(), &format!("the kinds are: {}", kinds.join(", ")), || format!("the kinds are: {}", kinds.join(", ")));
                self.error(
                    Diagnostic::new(format!("unknown element kind `{kind}`"), e.kind.span())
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
                "drive" => {
                    let Some(name) = self.required(&e.name, "name", kind, &head) else {
                        continue;
                    };
                    if !is_identifier(name.get_ref()) {
                        self.error(
                            Diagnostic::new(
                                format!("drive name `{}` is not an identifier", name.get_ref()),
                                name.span(),
                            )
                            .label("not an identifier")
                            .help("name drives like M1, F_lift"),
                        );
                        continue;
                    }
                    let Some(c) = self.coordinate_ref(&e.coordinate, kind, &head, model) else {
                        continue;
                    };
                    if let Some(first) = &drives[c] {
                        self.error(
                            Diagnostic::new(
                                format!(
                                    "coordinate `{}` has two drives",
                                    model.coordinates[c].name
                                ),
                                name.span(),
                            )
                            .label("second drive")
                            .help(format!(
                                "every coordinate has exactly one drive; `{}` already drives it",
                                first.name
                            )),
                        );
                        continue;
                    }
                    drives[c] = Some(Drive {
                        name: name.get_ref().clone(),
                        coordinate: c,
                        bound: None,
                    });
                }
                "spring" => {
                    let Some(coordinate) = self.coordinate_ref(&e.coordinate, kind, &head, model)
                    else {
                        continue;
                    };
                    let Some(stiffness) =
                        self.required_number(&e.stiffness, "stiffness", kind, &head)
                    else {
                        continue;
                    };
                    let rest = self.optional_number(&e.rest, "rest", 0.0);
                    model.springs.push(Spring {
                        coordinate,
                        stiffness,
                        rest,
                    });
                }
                "damper" => {
                    let Some(coordinate) = self.coordinate_ref(&e.coordinate, kind, &head, model)
                    else {
                        continue;
                    };
                    let Some(coefficient) =
                        self.required_number(&e.coefficient, "coefficient", kind, &head)
                    else {
                        continue;
                    };
                    if !self.non_negative(
                        coefficient,
                        e.coefficient.as_ref().map(|n| n.span()),
                        "a damper coefficient",
                    ) {
                        continue;
                    }
                    model.dampers.push(Damper {
                        coordinate,
                        coefficient,
                    });
                }
                "friction" => {
                    let Some(coordinate) = self.coordinate_ref(&e.coordinate, kind, &head, model)
                    else {
                        continue;
                    };
                    let (positive, negative) = match (&e.value, &e.positive, &e.negative) {
                        (Some(v), None, None) => {
                            let Some(x) = self.number(v, "friction") else {
                                continue;
                            };
                            (x, x)
                        }
                        (None, Some(p), Some(n)) => {
                            let (Some(p), Some(n)) =
                                (self.number(p, "friction"), self.number(n, "friction"))
                            else {
                                continue;
                            };
                            (p, n)
                        }
                        _ => {
                            self.error(
                                Diagnostic::new("a friction element needs `value`, or both `positive` and `negative`", head.clone())
                                    .label("friction magnitude missing or given twice")
                                    .help("write value = 0.5 for equal friction both ways, or positive = 0.5, negative = 0.4"),
                            );
                            continue;
                        }
                    };
                    let span = |n: &Option<Num>| n.as_ref().map(|n| n.span());
                    let ok = if e.value.is_some() {
                        self.non_negative(positive, span(&e.value), "friction")
                    } else {
                        let p = self.non_negative(positive, span(&e.positive), "friction");
                        self.non_negative(negative, span(&e.negative), "friction") && p
                    };
                    if !ok {
                        continue;
                    }
                    model.frictions.push(Friction {
                        coordinate,
                        positive,
                        negative,
                    });
                }
                "rotor" => {
                    let Some(d) = self.required(&e.drive, "drive", kind, &head) else {
                        continue;
                    };
                    let Some(c) = drives
                        .iter()
                        .position(|x| x.as_ref().is_some_and(|x| &x.name == d.get_ref()))
                    else {
                        let known: Vec<&str> =
                            drives.iter().flatten().map(|x| x.name.as_str()).collect();
                        let help = did_you_mean(d.get_ref(), known.iter().copied(), "", || format!("the drives are: {}", known.join(", ")));
                        self.error(
                            Diagnostic::new(format!("unknown drive `{}`", d.get_ref()), d.span())
                                .label("no drive of this name")
                                .help(help),
                        );
                        continue;
                    };
                    if rotor_of[c] {
                        self.error(
                            Diagnostic::new(
                                format!("drive `{}` has two rotors", d.get_ref()),
                                d.span(),
                            )
                            .label("second rotor")
                            .help("a drive has at most one rotor"),
                        );
                        continue;
                    }
                    rotor_of[c] = true;
                    let inertia = self.optional_number(&e.inertia, "rotor inertia", 0.0);
                    let ratio = self.optional_number(&e.ratio, "gear ratio", 1.0);
                    let viscous = self.optional_number(&e.viscous, "viscous friction", 0.0);
                    let (cp, cn, coulomb_ok) = self.coulomb(&e.coulomb);
                    let inertia_ok = self.non_negative(
                        inertia,
                        e.inertia.as_ref().map(|n| n.span()),
                        "a rotor inertia",
                    );
                    let viscous_ok = self.non_negative(
                        viscous,
                        e.viscous.as_ref().map(|n| n.span()),
                        "motor viscous friction",
                    );
                    let ok = inertia_ok && viscous_ok && coulomb_ok;
                    if ratio == 0.0 {
                        self.error(Diagnostic::new("a gear ratio of zero", e.ratio.as_ref().map_or(head.clone(), |r| r.span())).label("zero").help("the gear ratio is motor angle per joint angle, e.g. 62.6; it may be negative"));
                        continue;
                    }
                    let electric = match (&e.torque_constant, &e.resistance) {
                        (None, None) => None,
                        (Some(k), Some(r)) => {
                            let (Some(k), Some(r)) = (
                                self.number(k, "torque constant"),
                                self.number(r, "resistance"),
                            ) else {
                                continue;
                            };
                            if k <= 0.0 || r < 0.0 {
                                let span = if k <= 0.0 {
                                    e.torque_constant.as_ref()
                                } else {
                                    e.resistance.as_ref()
                                }
                                .map_or(head.clone(), |n| n.span());
                                self.error(Diagnostic::new(format!("a motor with torque constant {k} and resistance {r}"), span).label(if k <= 0.0 { "not positive" } else { "negative" }).help("the torque constant (N·m/A, motor side) is positive and the winding resistance (Ω) zero or positive"));
                                continue;
                            }
                            Some((k, r))
                        }
                        (Some(x), None) | (None, Some(x)) => {
                            self.error(Diagnostic::new("a motor needs both `torque_constant` and `resistance`", x.span()).label("only one of the two").help("give torque_constant (N·m/A) and resistance (Ω) together, for the electrical energy with copper losses"));
                            continue;
                        }
                    };
                    if ok {
                        model.rotors.push(Rotor {
                            coordinate: c,
                            inertia,
                            ratio,
                            viscous,
                            coulomb_positive: cp,
                            coulomb_negative: cn,
                            electric,
                        });
                    }
                }
                "force" => {
                    let Some(b) = self.required(&e.body, "body", kind, &head) else {
                        continue;
                    };
                    let Some(body) = self.body_ref(b, &model.bodies) else {
                        continue;
                    };
                    let at = match &e.at {
                        Some(a) => match self.vector(a, "point of application") {
                            Some(v) => v,
                            None => continue,
                        },
                        None => [0.0; 3],
                    };
                    let Some(force) = self.varying_vector(e.force.as_ref(), "force") else {
                        continue;
                    };
                    let Some(moment) = self.varying_vector(e.moment.as_ref(), "moment") else {
                        continue;
                    };
                    if e.force.is_none() && e.moment.is_none() {
                        self.error(Diagnostic::new("a force element needs `force` or `moment`", head.clone()).label("nothing acts").help("write force = [fx, fy, fz] and/or moment = [mx, my, mz]; components may use t and the coordinates"));
                        continue;
                    }
                    let frame = match e.frame.as_ref().map(|f| (f.get_ref().as_str(), f.span())) {
                        None | Some(("world", _)) => ForceFrame::World,
                        Some(("body", _)) => ForceFrame::Body,
                        Some((other, span)) => {
                            self.error(Diagnostic::new(format!("unknown force frame `{other}`"), span).label("not a frame").help("frame is \"world\" (absolute axes, the default) or \"body\" (the body's axes)"));
                            continue;
                        }
                    };
                    model.forces.push(Force {
                        name: e.name.as_ref().map(|n| n.get_ref().clone()),
                        body,
                        at,
                        force,
                        moment,
                        frame,
                    });
                }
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
            self.error(
                Diagnostic::new(
                    format!("this `{kind}` element has no `{key}`"),
                    head.clone(),
                )
                .label(format!("`{key}` missing"))
                .help(format!("add {}", key_example(key))),
            );
        }
        v.as_ref()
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
                self.error(
                    Diagnostic::new(
                        format!("this `{kind}` element has no `{key}`"),
                        head.clone(),
                    )
                    .label(format!("`{key}` missing"))
                    .help(format!("add {}", key_example(key))),
                );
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
    ) -> Option<usize> {
        let s = self.required(v, "coordinate", kind, head)?;
        match model.coordinate_index(s.get_ref()) {
            Some(i) => Some(i),
            None => {
                let known: Vec<&str> = model.coordinates.iter().map(|c| c.name.as_str()).collect();
                let help = did_you_mean(s.get_ref(), known.iter().copied(), "", || format!("the coordinates are: {}", known.join(", ")));
                self.error(
                    Diagnostic::new(format!("unknown coordinate `{}`", s.get_ref()), s.span())
                        .label("not a coordinate")
                        .help(help),
                );
                None
            }
        }
    }

    /// A rotor's motor-side Coulomb friction: (positive, negative, valid).
    fn coulomb(&mut self, v: &Option<Spanned<RawCoulomb>>) -> (f64, f64, bool) {
        let Some(c) = v else {
            return (0.0, 0.0, true);
        };
        let what = "motor Coulomb friction";
        let one = |ctx: &mut Self, n: &Num| match ctx.number(n, what) {
            Some(x) => (x, ctx.non_negative(x, Some(n.span()), what)),
            None => (0.0, false),
        };
        match c.get_ref() {
            RawCoulomb::One(n) => {
                let (x, ok) = one(self, &Spanned::new(c.span(), n.clone()));
                (x, x, ok)
            }
            RawCoulomb::Pair(list) if list.len() == 2 => {
                let (p, p_ok) = one(self, &list[0]);
                let (n, n_ok) = one(self, &list[1]);
                (p, n, p_ok && n_ok)
            }
            RawCoulomb::Pair(list) => {
                self.error(Diagnostic::new(format!("Coulomb friction takes one value or two, found {}", list.len()), c.span()).label("wrong length").help("write coulomb = 0.4 or coulomb = [0.395, 0.435] (positive rates, negative rates; magnitudes)"));
                (0.0, 0.0, false)
            }
        }
    }

    fn varying_vector(
        &mut self,
        list: Option<&Spanned<Vec<Num>>>,
        what: &str,
    ) -> Option<[Expr; 3]> {
        let zero = || Expr {
            kind: ExprKind::Num(0.0),
            span: 0..0,
        };
        let Some(list) = list else {
            return Some([zero(), zero(), zero()]);
        };
        let items = self.three(
            list,
            what,
            "write [x, y, z]; components may use t and the coordinates",
        )?;
        let mut out = Vec::new();
        for n in items {
            out.push(self.varying(n, Scope::CoordinatesAndTime)?);
        }
        out.try_into().ok()
    }
}
