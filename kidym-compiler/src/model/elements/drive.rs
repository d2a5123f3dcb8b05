//! Drives: the unknown moment or force of one coordinate each.

use super::Span;
use crate::model::diagnostic::Diagnostic;
use crate::model::names::NameKind;
use crate::model::schema::RawElement;
use crate::model::validate::Ctx;
use crate::model::{Drive, Model};

impl Ctx<'_> {
    /// One `drive`: named, on a coordinate that has no other drive.
    pub(super) fn drive(
        &mut self,
        e: &RawElement,
        head: &Span,
        model: &Model,
        drives: &mut [Option<Drive>],
    ) {
        let kind = "drive";
        let Some(name) = self.required(&e.name, "name", kind, head) else {
            return;
        };
        if !self.name_ok(NameKind::Drive, "drive", name.get_ref(), name.span()) {
            return;
        }
        let Some(c) = self.coordinate_ref(&e.coordinate, kind, head, model) else {
            return;
        };
        if let Some(first) = &drives[c] {
            self.error(
                Diagnostic::new(
                    format!("coordinate `{}` has two drives", model.coordinates[c].name),
                    name.span(),
                )
                .label("second drive")
                .help(format!(
                    "every coordinate has exactly one drive; `{}` already drives it",
                    first.name
                )),
            );
            return;
        }
        drives[c] = Some(Drive {
            name: name.get_ref().clone(),
            coordinate: c,
            bound: None,
        });
    }
}
