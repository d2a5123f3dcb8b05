//! Validation of `[[motion]]`: tool motions as laws of time.

use super::diagnostic::Diagnostic;
use super::expr::Expr;
use super::schema::{RawFile, RawMotion};
use super::source::{self, closest, is_identifier};
use super::validate::{Ctx, Scope};
use super::{Model, Motion, MotionLaw, MotionStep};
use toml::Spanned;

impl Ctx<'_> {
    /// The motions of the file.
    pub(crate) fn motions(&mut self, raw: &RawFile, model: &Model) -> Vec<Motion> {
        let mut out: Vec<Motion> = Vec::new();
        // every name met, also of motions with errors, so a second one is reported
        let mut seen: Vec<&str> = Vec::new();
        for m in &raw.motions {
            let head = m.span();
            let m = m.get_ref();
            let name = m.name.get_ref();
            if !is_identifier(name) {
                self.error(
                    Diagnostic::new(
                        format!("motion name `{name}` is not an identifier"),
                        m.name.span(),
                    )
                    .label("not an identifier")
                    .help("name motions like spiral, weld_seam: they name generated functions"),
                );
                continue;
            }
            if seen.contains(&name.as_str()) {
                self.error(
                    Diagnostic::new(format!("two motions are named `{name}`"), m.name.span())
                        .label("second motion of this name")
                        .help("motion names must be unique"),
                );
                continue;
            }
            seen.push(name);
            if model.ik.is_none() {
                self.error(Diagnostic::new(format!("motion `{name}` needs [ik]"), m.name.span()).label("a motion moves the IK tool").help("add [ik] with solver = \"spherical-wrist\" and tool = the body the motion moves"));
                continue;
            }
            if let Some(motion) = self.motion(m, head, model) {
                out.push(motion);
            }
            self.helpers.clear();
        }
        out
    }

    fn motion(
        &mut self,
        m: &RawMotion,
        head: std::ops::Range<usize>,
        model: &Model,
    ) -> Option<Motion> {
        let name = m.name.get_ref();
        // a bad duration does not stop the checks of the laws
        let duration = self.number(&m.duration, "duration");
        let duration_ok = duration.is_some_and(|d| d > 0.0);
        if let Some(duration) = duration.filter(|d| *d <= 0.0) {
            self.error(
                Diagnostic::new(
                    format!("motion `{name}` lasts {duration} s"),
                    m.duration.span(),
                )
                .label("not positive")
                .help("a duration is a positive number of seconds"),
            );
        }
        // helpers: each may use t, the parameters and the helpers before it
        for (k, v) in &m.helpers {
            let n = k.get_ref();
            if !is_identifier(n)
                || n == "t"
                || n == "pi"
                || super::expr::Function::by_name(n).is_some()
                || self.params.contains_key(n)
                || self.coordinates.contains(n)
            {
                self.error(Diagnostic::new(format!("helper name `{n}` is not free"), k.span()).label("already a name").help("helpers are identifiers other than t, pi, the functions, the parameters and the coordinates"));
                return None;
            }
            let e = self.varying(v, Scope::Motion)?;
            self.helpers.push((n.clone(), e));
        }
        let law = match (&m.points, &m.pose) {
            (Some(points), None) => MotionLaw::Points(Box::new(self.point_laws(points, model)?)),
            (None, Some(pose)) => MotionLaw::Pose(self.pose_law(pose)?),
            _ => {
                self.error(
                    Diagnostic::new(format!("motion `{name}` needs `points` or `pose`, one of them"), head)
                        .label("no law, or two")
                        .help("give the laws of the three [ik] points, points = { K = [x, y, z], ... }, or the tool pose as a frame, pose = \"tx(...) ty(...) tz(...) rz(...)\""),
                );
                return None;
            }
        };
        let span = m
            .points
            .as_ref()
            .map(|p| p.span())
            .or(m.pose.as_ref().map(|p| p.span()))
            .unwrap_or_default();
        if !duration_ok {
            return None;
        }
        Some(Motion {
            name: name.clone(),
            duration: duration?,
            law,
            span,
        })
    }

    fn point_laws(
        &mut self,
        points: &Spanned<indexmap::IndexMap<super::schema::Str, super::schema::NumList>>,
        model: &Model,
    ) -> Option<[[Expr; 3]; 3]> {
        let Some(ik_points) = model.ik.as_ref().and_then(|ik| ik.points) else {
            self.error(
                Diagnostic::new(
                    "point laws need the three tool points of [ik] points",
                    points.span(),
                )
                .label("which points?")
                .help(
                    "name three points fixed in the tool in [ik]: points = [\"K\", \"E\", \"D\"]",
                ),
            );
            return None;
        };
        let names: Vec<&str> = ik_points
            .iter()
            .map(|&i| model.points[i].name.as_str())
            .collect();
        let mut laws: [Option<[Expr; 3]>; 3] = [None, None, None];
        let mut ok = true;
        for (k, v) in points.get_ref() {
            let Some(i) = names.iter().position(|n| n == k.get_ref()) else {
                let help = match closest(k.get_ref(), names.iter().copied()) {
                    Some(c) => format!(
                        "did you mean `{c}`? the tool points are {}",
                        names.join(", ")
                    ),
                    None => format!("the tool points of [ik] points are {}", names.join(", ")),
                };
                self.error(
                    Diagnostic::new(format!("`{}` is not a tool point", k.get_ref()), k.span())
                        .label("not in [ik] points")
                        .help(help),
                );
                ok = false;
                continue;
            };
            let Some(items) = self.three(
                v,
                &format!("the law of `{}`", k.get_ref()),
                "write [x(t), y(t), z(t)]",
            ) else {
                ok = false;
                continue;
            };
            let mut law = Vec::new();
            for n in items {
                match self.varying(n, Scope::Motion) {
                    Some(e) => law.push(e),
                    None => ok = false,
                }
            }
            if let Ok(l) = <[Expr; 3]>::try_from(law) {
                laws[i] = Some(l);
            }
        }
        let missing: Vec<&str> = (0..3)
            .filter(|&i| laws[i].is_none())
            .map(|i| names[i])
            .collect();
        if ok && !missing.is_empty() {
            self.error(
                Diagnostic::new(format!("no law for {}", missing.join(", ")), points.span())
                    .label("all three points move")
                    .help(format!("give the laws of {}", names.join(", "))),
            );
            return None;
        }
        let [a, b, c] = laws;
        Some([a?, b?, c?])
    }

    fn pose_law(&mut self, pose: &super::schema::Str) -> Option<Vec<MotionStep>> {
        let raw = match source::parse_frame(self.source, pose) {
            Ok(r) => r,
            Err(d) => {
                self.error(d);
                return None;
            }
        };
        let mut steps = Vec::new();
        for r in raw {
            let (motion, axis, amount) = self.elementary(&r, Scope::Motion)?;
            steps.push(MotionStep {
                motion,
                axis,
                amount,
            });
        }
        Some(steps)
    }
}
