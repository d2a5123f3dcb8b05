//! Given forces and moments on bodies.

use super::Span;
use crate::model::diagnostic::Diagnostic;
use crate::model::expr::{Expr, ExprKind};
use crate::model::schema::Num;
use crate::model::schema::RawElement;
use crate::model::suggest::shown;
use crate::model::validate::Ctx;
use crate::model::validate::Scope;
use crate::model::{Force, ForceFrame, Model};
use toml::Spanned;

impl Ctx<'_> {
    /// One `force`: a body, a point of application, force and moment components (expressions of t and the coordinates) and their frame.
    pub(super) fn force(&mut self, e: &RawElement, head: &Span, model: &mut Model) {
        let kind = "force";
        let Some(b) = self.required(&e.body, "body", kind, head) else {
            return;
        };
        let Some(body) = self.body_ref(b, &model.bodies) else {
            return;
        };
        let at = match &e.at {
            Some(a) => match self.vector(a, "point of application") {
                Some(v) => v,
                None => return,
            },
            None => [0.0; 3],
        };
        let Some(force) = self.varying_vector(e.force.as_ref(), "force") else {
            return;
        };
        let Some(moment) = self.varying_vector(e.moment.as_ref(), "moment") else {
            return;
        };
        if e.force.is_none() && e.moment.is_none() {
            self.error(Diagnostic::new("a force element needs `force` or `moment`", head.clone()).label("nothing acts").help("write force = [fx, fy, fz] and/or moment = [mx, my, mz]; components may use t and the coordinates"));
            return;
        }
        let frame = match e.frame.as_ref().map(|f| (f.get_ref().as_str(), f.span())) {
            None | Some(("world", _)) => ForceFrame::World,
            Some(("body", _)) => ForceFrame::Body,
            Some((other, span)) => {
                self.error(Diagnostic::new(format!("unknown force frame `{}`", shown(other)), span).label("not a frame").help("frame is \"world\" (absolute axes, the default) or \"body\" (the body's axes)"));
                return;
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
