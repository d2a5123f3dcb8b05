//! Springs on coordinates.

use super::Span;
use crate::model::schema::RawElement;
use crate::model::validate::Ctx;
use crate::model::{Model, Spring};

impl Ctx<'_> {
    /// One `spring`: a coordinate, a stiffness, a rest value (default 0).
    pub(super) fn spring(&mut self, e: &RawElement, head: &Span, model: &mut Model) {
        let kind = "spring";
        let Some(coordinate) = self.coordinate_ref(&e.coordinate, kind, head, model) else {
            return;
        };
        let Some(stiffness) = self.required_number(&e.stiffness, "stiffness", kind, head) else {
            return;
        };
        let rest = self.optional_number(&e.rest, "rest", 0.0);
        model.springs.push(Spring {
            coordinate,
            stiffness,
            rest,
        });
    }
}
