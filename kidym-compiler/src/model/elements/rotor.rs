//! Rotors: a drive's motor inertia through a gear, with motor-side friction.

use super::Span;
use crate::ids::CoordinateId;
use crate::model::diagnostic::Diagnostic;
use crate::model::schema::RawElement;
use crate::model::schema::{Num, RawCoulomb};
use crate::model::suggest::{did_you_mean, listing, shown};
use crate::model::validate::Ctx;
use crate::model::{Drive, Model, Rotor};
use toml::Spanned;

impl Ctx<'_> {
    /// One `rotor`: the drive it belongs to (at most one rotor each), inertia, gear ratio, motor-side friction and, optionally, the electrical constants.
    pub(super) fn rotor(
        &mut self,
        e: &RawElement,
        head: &Span,
        model: &mut Model,
        drives: &[Option<Drive>],
        rotor_of: &mut [bool],
    ) {
        let kind = "rotor";
        let Some(d) = self.required(&e.drive, "drive", kind, head) else {
            return;
        };
        let Some(c) = drives
            .iter()
            .position(|x| x.as_ref().is_some_and(|x| &x.name == d.get_ref()))
        else {
            let known: Vec<&str> = drives.iter().flatten().map(|x| x.name.as_str()).collect();
            let help = did_you_mean(d.get_ref(), known.iter().copied(), "", || {
                format!("the drives are: {}", listing(&known))
            });
            self.error(
                Diagnostic::new(format!("unknown drive `{}`", shown(d.get_ref())), d.span())
                    .label("no drive of this name")
                    .help(help),
            );
            return;
        };
        if rotor_of[c] {
            self.error(
                Diagnostic::new(format!("drive `{}` has two rotors", d.get_ref()), d.span())
                    .label("second rotor")
                    .help("a drive has at most one rotor"),
            );
            return;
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
            self.error(
                Diagnostic::new(
                    "a gear ratio of zero",
                    e.ratio.as_ref().map_or(head.clone(), |r| r.span()),
                )
                .label("zero")
                .help(
                    "the gear ratio is motor angle per joint angle, e.g. 62.6; it may be negative",
                ),
            );
            return;
        }
        let electric = match (&e.torque_constant, &e.resistance) {
            (None, None) => None,
            (Some(k), Some(r)) => {
                let (Some(k), Some(r)) = (
                    self.number(k, "torque constant"),
                    self.number(r, "resistance"),
                ) else {
                    return;
                };
                if k <= 0.0 || r < 0.0 {
                    let span = if k <= 0.0 {
                        e.torque_constant.as_ref()
                    } else {
                        e.resistance.as_ref()
                    }
                    .map_or(head.clone(), |n| n.span());
                    self.error(Diagnostic::new(format!("a motor with torque constant {k} and resistance {r}"), span).label(if k <= 0.0 { "not positive" } else { "negative" }).help("the torque constant (N·m/A, motor side) is positive and the winding resistance (Ω) zero or positive"));
                    return;
                }
                Some((k, r))
            }
            (Some(x), None) | (None, Some(x)) => {
                self.error(Diagnostic::new("a motor needs both `torque_constant` and `resistance`", x.span()).label("only one of the two").help("give torque_constant (N·m/A) and resistance (Ω) together, for the electrical energy with copper losses"));
                return;
            }
        };
        if ok {
            model.rotors.push(Rotor {
                coordinate: CoordinateId::new(c),
                inertia,
                ratio,
                viscous,
                coulomb_positive: cp,
                coulomb_negative: cn,
                electric,
            });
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
}
