//! Joints and points: which step of which body each coordinate drives (mimic joints
//! included), the points' bodies, and body references by name.

use super::diagnostic::Diagnostic;
use super::names::NameKind;
use super::schema::{RawFile, Str};
use super::suggest::{did_you_mean, listing, shown};
use super::validate::Ctx;
use super::validate_bodies::BodySpans;
use super::{Body, Coordinate, JointKind, Point, StepKind};
use crate::ids::{BodyId, CoordinateId};

// # Coordinates, points
impl Ctx<'_> {
    /// Finds each coordinate's joint: exactly one step must use it.
    ///
    /// Returns one coordinate per declared name — a placeholder where the joint was not
    /// found, so that the elements can still be checked — and whether every joint was found.
    pub(crate) fn coordinate_joints(
        &mut self,
        bodies: &[Body],
        spans: &[BodySpans],
    ) -> (Vec<Coordinate>, bool) {
        let mut uses: Vec<Vec<(BodyId, usize)>> = vec![Vec::new(); self.coordinates.len()];
        let mut followed: Vec<Option<(BodyId, usize)>> = vec![None; self.coordinates.len()];
        for (b, body) in bodies.iter().enumerate() {
            let b = BodyId::new(b);
            let joints: Vec<(usize, CoordinateId)> = (body.frame.iter().enumerate())
                .filter_map(|(s, step)| step.value.coordinate.map(|c| (s, c)))
                .collect();
            if body.mimic {
                self.mimic_joint(body, &spans[b], &joints, &mut followed, b);
                continue;
            }
            for (s, c) in joints {
                uses[c].push((b, s));
            }
        }
        for (c, f) in followed.iter().enumerate() {
            if let (Some((b, s)), true) = (f, uses[c].is_empty()) {
                let name = &self.coordinates[c];
                self.error(
                    Diagnostic::new(format!("coordinate `{name}` has no joint of its own: only mimic bodies use it"), spans[*b].steps[*s].clone())
                        .label("a mimic follows a joint")
                        .help(format!("put `{name}` in the frame of a body without `mimic = true` (its own joint), or make this body's joint that one by removing `mimic = true`")),
                );
                self.excused.insert(c);
            }
        }
        let mut out = Vec::new();
        let mut complete = true;
        for (i, u) in uses.iter().enumerate() {
            let name = self.coordinates[i].clone();
            let placeholder = Coordinate {
                name: name.clone(),
                body: BodyId::new(0),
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

    /// A mimic body has exactly one joint; records the coordinate it follows.
    fn mimic_joint(
        &mut self,
        body: &Body,
        spans: &BodySpans,
        joints: &[(usize, CoordinateId)],
        followed: &mut [Option<(BodyId, usize)>],
        b: BodyId,
    ) {
        let at = spans.mimic.clone().unwrap_or(0..0);
        match joints {
            [(s, c)] => {
                followed[*c].get_or_insert((b, *s));
            }
            [] => self.error(
                Diagnostic::new(format!("body `{}` is a mimic but its frame has no joint", body.name), at)
                    .label("mimic without a joint")
                    .help("a mimic body's frame has one transform whose amount is an expression of the coordinate it follows, e.g. frame = \"tz(0.5*q1 + 0.01)\"; or remove `mimic = true`"),
            ),
            [_, (s, _), ..] => self.error(
                Diagnostic::new(format!("body `{}` is a mimic with {} joints", body.name, joints.len()), spans.steps[*s].clone())
                    .label("second joint")
                    .help("a mimic body has exactly one joint following another coordinate; split the frame over two bodies"),
            ),
        }
    }

    pub(crate) fn points(&mut self, raw: &RawFile, bodies: &[Body]) -> Vec<Point> {
        let mut out: Vec<Point> = Vec::new();
        for (k, p) in &raw.points {
            let name = k.get_ref();
            if !self.name_ok(NameKind::Point, "point", name, k.span()) {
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
    pub(crate) fn body_ref(&mut self, s: &Str, bodies: &[Body]) -> Option<BodyId> {
        let n = s.get_ref();
        match bodies.iter().position(|b| &b.name == n) {
            Some(i) => Some(BodyId::new(i)),
            None if self.dropped_bodies.contains(n) => None,
            None => {
                let known: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
                let help = did_you_mean(n, known.iter().copied(), "", || {
                    format!("the bodies are: {}", listing(&known))
                });
                self.error(
                    Diagnostic::new(format!("unknown body `{}`", shown(n)), s.span())
                        .label("no body of this name")
                        .help(help),
                );
                None
            }
        }
    }
}
