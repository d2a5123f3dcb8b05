//! Whether the samples resolve the motion. The joint laws at the samples are exact (jets),
//! and so are the kinetic and potential energies at the ends; the only error of the
//! work–energy balance is the quadrature's. Its residual is therefore a measure, free of
//! charge, of how well Simpson's rule on the samples integrates the power — and a joint
//! swinging past a singularity faster than the samples follow it shows there (issue 9:
//! joint 1 at ~280 rad/s within a few samples misses by 7 % of the absolute energy,
//! where a resolved motion misses by ~1e-10).

use crate::track::{Context, DOF, raised};
use crate::{Measures, Reason};

/// The largest balance residual, relative to the absolute energy `∫Σ|M_i q̇_i| dt`, that
/// the comparison accepts as quadrature error of a resolved motion; beyond it a
/// configuration is infeasible ([`Reason::Unresolved`]).
///
/// Measured (`kidym run --json`, every motion of `models/` and `tests/data/`): at the
/// default 1001 samples healthy motions leave at most 7e-11 (the IRB 2400's lines over
/// the base; the welder's spiral 3.4e-12, the UR5's seam 1.4e-12), falling as h⁴ (spiral
/// 3.3e-8 at 101 samples, 4.7e-7 at 51); the swing round axis 1 leaves 7.1e-2 at 1001
/// samples and 4.4e-4 at 2001. 1e-6 lies four orders above the first and four and a half
/// below the second, and above the rounding of the sums at any sample count the CLI takes
/// (N ε ≈ 2.2e-9 at 10⁷ samples). A relative error of 1e-6 in the work is what the
/// measures can then be trusted to; smooth motions reach it from about 51 samples.
pub const BALANCE_TOLERANCE: f64 = 1e-6;

/// Where a configuration's drive powers are least resolved: the largest fourth difference
/// of a power over five samples, `|Δ⁴p_i|` (Simpson's error term on that stretch, up to a
/// factor `h/90`), or the second difference before five samples were seen.
#[derive(Default)]
pub(crate) struct Roughness {
    /// The powers of the last four samples, sample `k` at `k % 4` (a ring: no shifting).
    last: [[f64; DOF]; 4],
    /// How many samples were seen.
    seen: usize,
    /// The worst difference: its size, its middle sample, the coordinate.
    worst: (f64, usize, usize),
    /// Whether `worst` is a fourth difference.
    fourth: bool,
}

impl Roughness {
    /// Sample `k`'s powers `p` (the samples come in order).
    // inlined into `Track::step` (generic, so compiled in the model's crate): its values
    // stay in registers
    #[inline(always)]
    pub(crate) fn observe(&mut self, k: usize, p: &[f64; DOF]) {
        let s = self.seen;
        if s >= 2 {
            let fourth = s >= 4;
            // the powers 1, 2, 3, 4 samples back
            let (b1, b2) = (&self.last[(s + 3) % 4], &self.last[(s + 2) % 4]);
            let (b3, b4) = (&self.last[(s + 1) % 4], &self.last[s % 4]);
            let d: [f64; DOF] = core::array::from_fn(|i| {
                if fourth {
                    p[i] - 4.0 * b1[i] + 6.0 * b2[i] - 4.0 * b3[i] + b4[i]
                } else {
                    p[i] - 2.0 * b1[i] + b2[i]
                }
            });
            let middle = if fourth { k - 2 } else { k - 1 };
            if fourth && !self.fourth {
                // the first fourth difference replaces the second ones, whatever its size
                for (i, d) in d.iter().enumerate() {
                    if i == 0 || d.abs() > self.worst.0 {
                        (self.worst, self.fourth) = ((d.abs(), middle, i), fourth);
                    }
                }
            } else {
                // What the loop above leaves, without a branch per coordinate: the largest
                // size if it exceeds the worst (a NaN difference is never larger), at the
                // first coordinate that has it.
                let largest = d.iter().fold(self.worst.0, |m, d| raised(m, d.abs()));
                if largest > self.worst.0
                    && let Some(i) = d.iter().position(|d| d.abs() == largest)
                {
                    self.worst = (largest, middle, i);
                }
            }
        }
        self.last[s % 4] = *p;
        self.seen += 1;
    }
}

/// Whether a feasible configuration's measures `m` balance within the tolerance
/// ([`BALANCE_TOLERANCE`] by default, plus the rounding of the end energies); if not, the sample
/// where its power is least resolved, the coordinate there, and the reason.
pub(crate) fn unresolved(
    m: &Measures,
    rough: &Roughness,
    cx: &Context,
    name: impl Fn(usize) -> String,
) -> Option<(usize, Reason)> {
    let residual = m.balance_residual();
    let ends = m.kinetic_start.abs()
        + m.kinetic_end.abs()
        + m.potential_start.abs()
        + m.potential_end.abs();
    let tolerance = cx.balance_tolerance;
    let allowed = tolerance * m.energy_absolute + 64.0 * f64::EPSILON * ends;
    // an infinite tolerance accepts everything, even against a zero energy (inf · 0 is NaN)
    if tolerance == f64::INFINITY || residual.abs() <= allowed {
        return None;
    }
    // Simpson's error falls as h⁴: the step that brings the residual to half the allowed
    let factor = (2.0 * residual.abs() / allowed).powf(0.25);
    let intervals = ((cx.n - 1) as f64 * factor).ceil();
    let samples = if intervals < 1e15 {
        let even = intervals as usize + intervals as usize % 2;
        even + 1
    } else {
        usize::MAX
    };
    let (_, k, i) = rough.worst;
    Some((
        k,
        Reason::Unresolved {
            coordinate: name(i),
            residual,
            energy: m.energy_absolute,
            samples,
            tolerance,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `observe` as it was, one comparison per coordinate: the model of the branch-free
    /// update.
    fn observe_in_full(r: &mut Roughness, k: usize, p: &[f64; DOF]) {
        let s = r.seen;
        if s >= 2 {
            let fourth = s >= 4;
            let (b1, b2) = (&r.last[(s + 3) % 4], &r.last[(s + 2) % 4]);
            let (b3, b4) = (&r.last[(s + 1) % 4], &r.last[s % 4]);
            let d: [f64; DOF] = core::array::from_fn(|i| {
                if fourth {
                    p[i] - 4.0 * b1[i] + 6.0 * b2[i] - 4.0 * b3[i] + b4[i]
                } else {
                    p[i] - 2.0 * b1[i] + b2[i]
                }
            });
            let middle = if fourth { k - 2 } else { k - 1 };
            let better_kind = fourth && !r.fourth;
            for (i, d) in d.iter().enumerate() {
                if (better_kind && i == 0) || (fourth == r.fourth && d.abs() > r.worst.0) {
                    (r.worst, r.fourth) = ((d.abs(), middle, i), fourth);
                }
            }
        }
        r.last[s % 4] = *p;
        r.seen += 1;
    }

    /// The branch-free update finds what the one comparison per coordinate found: the same
    /// size, sample and coordinate, on ties (several coordinates sharing the largest size),
    /// NaN and infinite powers too.
    #[test]
    fn the_update_keeps_the_first_largest() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for run in 0..400 {
            let (mut a, mut b) = (Roughness::default(), Roughness::default());
            for k in 0..60 {
                let p: [f64; DOF] = core::array::from_fn(|_| match next() % 16 {
                    // a handful of values, so that differences tie
                    0..=7 => (next() % 4) as f64,
                    8 => f64::NAN,
                    9 if run % 3 == 0 => f64::INFINITY,
                    _ => (next() % 1000) as f64 * 1e-3 - 0.5,
                });
                a.observe(k, &p);
                observe_in_full(&mut b, k, &p);
                assert_eq!(a.fourth, b.fourth, "run {run} sample {k}");
                let (wa, wb) = (a.worst, b.worst);
                assert_eq!((wa.0.to_bits(), wa.1, wa.2), (wb.0.to_bits(), wb.1, wb.2));
            }
        }
    }

    #[test]
    fn the_roughest_stretch_is_found() {
        let mut r = Roughness::default();
        // a cubic power on every coordinate but the third, which has a spike at sample 6:
        // Δ⁴ of a cubic vanishes
        for k in 0..12 {
            let x = k as f64;
            let mut p = [x * x * x; DOF];
            p[2] += if k == 6 { 1.0 } else { 0.0 };
            r.observe(k, &p);
        }
        assert!(r.fourth);
        assert_eq!((r.worst.1, r.worst.2), (6, 2));
        assert_eq!(r.worst.0, 6.0);
    }
}
