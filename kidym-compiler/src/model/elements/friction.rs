//! Coulomb friction on coordinates.

use super::Span;
use crate::model::diagnostic::Diagnostic;
use crate::model::schema::{Num, RawElement};
use crate::model::validate::Ctx;
use crate::model::{Friction, Model};

impl Ctx<'_> {
    /// One `friction`: a coordinate and `value`, or `positive` and `negative`, each zero or positive.
    pub(super) fn friction(&mut self, e: &RawElement, head: &Span, model: &mut Model) {
        let kind = "friction";
        let Some(coordinate) = self.coordinate_ref(&e.coordinate, kind, head, model) else {
            return;
        };
        let (positive, negative) = match (&e.value, &e.positive, &e.negative) {
            (Some(v), None, None) => {
                let Some(x) = self.number(v, "friction") else {
                    return;
                };
                (x, x)
            }
            (None, Some(p), Some(n)) => {
                let (Some(p), Some(n)) = (self.number(p, "friction"), self.number(n, "friction"))
                else {
                    return;
                };
                (p, n)
            }
            _ => {
                self.error(
                            Diagnostic::new("a friction element needs `value`, or both `positive` and `negative`", head.clone())
                                .label("friction magnitude missing or given twice")
                                .help("write value = 0.5 for equal friction both ways, or positive = 0.5, negative = 0.4"),
                        );
                return;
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
            return;
        }
        model.frictions.push(Friction {
            coordinate,
            positive,
            negative,
        });
    }
}
