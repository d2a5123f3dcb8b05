//! Validation of `[ik]` and `[configurations]`.

use super::diagnostic::Diagnostic;
use super::schema::{RawConfiguration, RawFile, Str};
use super::source::{closest, is_identifier};
use super::validate::Ctx;
use super::{Configuration, Elbow, IkSpec, Model, Shoulder, Wrist};

/// The solvers `[ik] solver` may name.
const SOLVERS: &[&str] = &["spherical-wrist"];

impl Ctx<'_> {
    /// `[ik]` and `[configurations]` → an [`IkSpec`] (or `None`, with errors reported).
    pub(crate) fn ik(&mut self, raw: &RawFile, model: &Model) -> Option<IkSpec> {
        let Some(ik) = &raw.ik else {
            if let Some((k, _)) = raw.configurations.first() {
                self.error(
                    Diagnostic::new("[configurations] without [ik]", k.span())
                        .label("configurations of which solver?")
                        .help("add [ik] with solver = \"spherical-wrist\", or remove [configurations]"),
                );
            }
            return None;
        };
        let spec = ik.get_ref();
        let solver = spec.solver.get_ref();
        if !SOLVERS.contains(&solver.as_str()) {
            let help = match closest(solver, SOLVERS.iter().copied()) {
                Some(c) => format!(
                    "did you mean `{c}`? the solvers are: {}",
                    SOLVERS.join(", ")
                ),
                None => format!("the solvers are: {}", SOLVERS.join(", ")),
            };
            self.error(
                Diagnostic::new(format!("unknown IK solver `{solver}`"), spec.solver.span())
                    .label("not a solver")
                    .help(help),
            );
            return None;
        }
        let tool = match &spec.tool {
            Some(t) => self.body_ref(t, &model.bodies)?,
            None => model.bodies.len().checked_sub(1)?,
        };
        let points = match &spec.points {
            None => None,
            Some(list) => {
                let names = list.get_ref();
                if names.len() != 3 {
                    self.error(
                        Diagnostic::new(format!("the three-point input takes 3 points, found {}", names.len()), list.span())
                            .label("not three points")
                            .help("name three points of [points] fixed in the tool, e.g. points = [\"K\", \"E\", \"D\"]"),
                    );
                    return None;
                }
                let mut idx = [0; 3];
                for (i, n) in names.iter().enumerate() {
                    idx[i] = self.point_ref(n, model)?;
                }
                Some(idx)
            }
        };
        let tolerance = match &spec.tolerance {
            Some(t) => self.number(t, "tolerance")?,
            None => 1e-9,
        };
        let point_tolerance = match &spec.point_tolerance {
            Some(t) => self.number(t, "point tolerance")?,
            None => 1e-6,
        };
        for (v, what, n) in [
            (tolerance, "tolerance", &spec.tolerance),
            (point_tolerance, "point tolerance", &spec.point_tolerance),
        ] {
            if v < 0.0 {
                let span = n.as_ref().map_or(ik.span(), |n| n.span());
                self.error(
                    Diagnostic::new(format!("the {what} is negative ({v})"), span)
                        .label("negative")
                        .help(format!("the {what} is a distance in m, zero or positive")),
                );
                return None;
            }
        }
        let max_iterations = match &spec.max_iterations {
            Some(m) if *m.get_ref() < 1 || *m.get_ref() > 1000 => {
                self.error(Diagnostic::new(format!("max_iterations = {} is out of range", m.get_ref()), m.span()).label("not in 1..=1000").help("Newton refinement converges in a few iterations; give 1 to 1000 (default 30)"));
                return None;
            }
            Some(m) => *m.get_ref() as usize,
            None => 30,
        };
        let configurations = self.configurations(raw)?;
        Some(IkSpec {
            tool,
            points,
            tolerance,
            point_tolerance,
            max_iterations,
            configurations,
            span: spec.solver.span(),
        })
    }

    fn point_ref(&mut self, n: &Str, model: &Model) -> Option<usize> {
        match model.points.iter().position(|p| &p.name == n.get_ref()) {
            Some(i) => Some(i),
            None => {
                let known: Vec<&str> = model.points.iter().map(|p| p.name.as_str()).collect();
                let help = match closest(n.get_ref(), known.iter().copied()) {
                    Some(c) => format!("did you mean `{c}`?"),
                    None if known.is_empty() => "define the points in [points], e.g. K = { body = \"link6\", at = [0, 0, 0] }".to_string(),
                    None => format!("the points are: {}", known.join(", ")),
                };
                self.error(
                    Diagnostic::new(format!("unknown point `{}`", n.get_ref()), n.span())
                        .label("not in [points]")
                        .help(help),
                );
                None
            }
        }
    }

    /// `[configurations]`, or all eight (`lun` … `rdf`) when it is absent.
    fn configurations(&mut self, raw: &RawFile) -> Option<Vec<Configuration>> {
        if raw.configurations.is_empty() {
            let mut all = Vec::new();
            for (s, sn) in [(Shoulder::Left, 'l'), (Shoulder::Right, 'r')] {
                for (e, en) in [(Elbow::Up, 'u'), (Elbow::Down, 'd')] {
                    for (w, wn) in [(Wrist::NoFlip, 'n'), (Wrist::Flip, 'f')] {
                        all.push(Configuration {
                            name: format!("{sn}{en}{wn}"),
                            shoulder: Some(s),
                            elbow: e,
                            wrist: w,
                        });
                    }
                }
            }
            return Some(all);
        }
        let mut out: Vec<Configuration> = Vec::new();
        let mut ok = true;
        for (k, c) in &raw.configurations {
            let name = k.get_ref();
            if !is_identifier(name) {
                self.error(Diagnostic::new(format!("configuration name `{name}` is not an identifier"), k.span()).label("not an identifier").help("name configurations like lun, upper, elbow_down: they name generated functions"));
                ok = false;
                continue;
            }
            match self.configuration(name, c.get_ref()) {
                Some(conf) => {
                    if let Some(twin) = out.iter().find(|o| {
                        (o.shoulder, o.elbow, o.wrist) == (conf.shoulder, conf.elbow, conf.wrist)
                    }) {
                        self.error(Diagnostic::new(format!("configurations `{}` and `{name}` are the same", twin.name), k.span()).label("same signs as another").help("each configuration takes a different combination of shoulder, elbow and wrist"));
                        ok = false;
                    }
                    out.push(conf);
                }
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    fn configuration(&mut self, name: &str, c: &RawConfiguration) -> Option<Configuration> {
        let shoulder = match &c.shoulder {
            None => None,
            Some(s) => Some(self.sign(
                s,
                &[("left", Shoulder::Left), ("right", Shoulder::Right)],
                "shoulder",
            )?),
        };
        let elbow = match &c.elbow {
            None => Elbow::Up,
            Some(s) => self.sign(s, &[("up", Elbow::Up), ("down", Elbow::Down)], "elbow")?,
        };
        let wrist = match &c.wrist {
            None => Wrist::NoFlip,
            Some(s) => self.sign(
                s,
                &[("noflip", Wrist::NoFlip), ("flip", Wrist::Flip)],
                "wrist",
            )?,
        };
        Some(Configuration {
            name: name.to_string(),
            shoulder,
            elbow,
            wrist,
        })
    }

    fn sign<T: Copy>(&mut self, s: &Str, options: &[(&str, T)], what: &str) -> Option<T> {
        match options.iter().find(|(n, _)| n == s.get_ref()) {
            Some(&(_, v)) => Some(v),
            None => {
                let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
                self.error(
                    Diagnostic::new(format!("`{}` is not a {what} sign", s.get_ref()), s.span())
                        .label(format!("expected {}", names.join(" or ")))
                        .help(format!("{what} is one of: {}", names.join(", "))),
                );
                None
            }
        }
    }
}
