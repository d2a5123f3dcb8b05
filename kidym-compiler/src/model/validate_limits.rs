//! Validation of `[limits]`: ranges and rate limits of coordinates, bounds of drives.

use super::Model;
use super::diagnostic::Diagnostic;
use super::schema::{Num, RawFile};
use super::suggest::{did_you_mean, listing};
use super::validate::Ctx;

impl Ctx<'_> {
    /// Validates `[limits]` into the coordinates and drives.
    pub(crate) fn limits(&mut self, raw: &RawFile, model: &mut Model) {
        for (k, l) in &raw.limits {
            let name = k.get_ref();
            let l = l.get_ref();
            if let Some(c) = model.coordinate_index(name) {
                if let Some(b) = &l.bound {
                    self.error(Diagnostic::new(format!("`{name}` is a coordinate: `bound` limits drives"), b.span()).label("bound of a coordinate").help("limit a coordinate with range = [min, max] and rate = max |rate|; a drive with bound = max |value|"));
                    continue;
                }
                if let Some(r) = &l.range {
                    if r.get_ref().len() != 2 {
                        self.error(
                            Diagnostic::new(
                                format!("a range has 2 values, found {}", r.get_ref().len()),
                                r.span(),
                            )
                            .label("not [min, max]")
                            .help("write range = [min, max]"),
                        );
                        continue;
                    }
                    let (Some(lo), Some(hi)) = (
                        self.number(&r.get_ref()[0], "range"),
                        self.number(&r.get_ref()[1], "range"),
                    ) else {
                        continue;
                    };
                    if lo >= hi {
                        self.error(
                            Diagnostic::new(
                                format!("range of `{name}` is empty: {lo} ≥ {hi}"),
                                r.span(),
                            )
                            .label("min is not below max")
                            .help("write range = [min, max] with min < max"),
                        );
                        continue;
                    }
                    model.coordinates[c].range = Some((lo, hi));
                }
                if let Some(r) = &l.rate {
                    let help = "rate is the largest |rate| allowed, a positive number";
                    let Some(v) = self.positive_limit(r, "rate limit", "rate limit", name, help)
                    else {
                        continue;
                    };
                    model.coordinates[c].max_rate = Some(v);
                }
            } else if let Some(d) = model.drives.iter().position(|d| &d.name == name) {
                if l.range.is_some() || l.rate.is_some() {
                    self.error(
                        Diagnostic::new(
                            format!("`{name}` is a drive: it takes only `bound`"),
                            k.span(),
                        )
                        .label("range or rate of a drive")
                        .help("limit a drive with bound = largest |value|"),
                    );
                    continue;
                }
                if let Some(b) = &l.bound {
                    let help = "bound is the largest |value| of the drive, a positive number";
                    let Some(v) = self.positive_limit(b, "drive bound", "bound", name, help) else {
                        continue;
                    };
                    model.drives[d].bound = Some(v);
                }
            } else {
                let mut known: Vec<&str> =
                    model.coordinates.iter().map(|c| c.name.as_str()).collect();
                known.extend(model.drives.iter().map(|d| d.name.as_str()));
                let help = did_you_mean(name, known.iter().copied(), "", || {
                    format!(
                        "limits are keyed by coordinates and drives: {}",
                        listing(&known)
                    )
                });
                self.error(
                    Diagnostic::new(
                        format!("`{name}` in [limits] is neither a coordinate nor a drive"),
                        k.span(),
                    )
                    .label("unknown name")
                    .help(help),
                );
            }
        }
    }

    /// A positive number of `[limits]` (`what` for a non-number, `noun` for a non-positive
    /// one, of `name`), or the error.
    fn positive_limit(
        &mut self,
        v: &Num,
        what: &str,
        noun: &str,
        name: &str,
        help: &str,
    ) -> Option<f64> {
        let x = self.number(v, what)?;
        if x <= 0.0 {
            self.error(
                Diagnostic::new(format!("{noun} of `{name}` is {x}"), v.span())
                    .label("not positive")
                    .help(help),
            );
            return None;
        }
        Some(x)
    }
}
