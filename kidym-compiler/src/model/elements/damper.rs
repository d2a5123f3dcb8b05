//! Viscous dampers on coordinates.

use super::Span;
use crate::model::schema::RawElement;
use crate::model::validate::Ctx;
use crate::model::{Damper, Model};

impl Ctx<'_> {
    /// One `damper`: a coordinate and a coefficient, zero or positive.
    pub(super) fn damper(&mut self, e: &RawElement, head: &Span, model: &mut Model) {
        let kind = "damper";
        let Some(coordinate) = self.coordinate_ref(&e.coordinate, kind, head, model) else {
            return;
        };
        let Some(coefficient) = self.required_number(&e.coefficient, "coefficient", kind, head)
        else {
            return;
        };
        if !self.non_negative(
            coefficient,
            e.coefficient.as_ref().map(|n| n.span()),
            "a damper coefficient",
        ) {
            return;
        }
        model.dampers.push(Damper {
            coordinate,
            coefficient,
        });
    }
}
