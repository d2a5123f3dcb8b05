//! The feasibility checks of a sample's joints: one straight-line pass, and the checks
//! one by one (the first failure and its culprit) only where that pass fails.

use super::*;

impl Track {
    /// The coordinate whose step from the previous sample its rates explain least, and that
    /// unexplained step.
    #[inline]
    pub(super) fn unexplained(&self, cx: &Context, q: &[Jet; DOF]) -> (usize, f64) {
        let mut worst = (0, 0.0);
        for (i, ((x, p), r)) in q.iter().zip(&self.prev).zip(&self.prev_rate).enumerate() {
            let d = (x.v - p - 0.5 * cx.h * (x.d1 + r)).abs();
            if d > worst.1 {
                worst = (i, d);
            }
        }
        worst
    }

    /// The coordinate whose rate change from the previous sample its accelerations explain
    /// least, that unexplained change, and the change the accelerations account for.
    #[inline]
    fn unexplained_rate(&self, cx: &Context, q: &[Jet; DOF]) -> (usize, f64, f64) {
        let mut worst = (0, 0.0, 0.0);
        for (i, ((x, &r), &a)) in q
            .iter()
            .zip(&self.prev_rate)
            .zip(&self.prev_acc)
            .enumerate()
        {
            let d = (x.d1 - r - 0.5 * cx.h * (x.d2 + a)).abs();
            let explained = cx.h * x.d2.abs().max(a.abs());
            if d > explained && d > worst.1 {
                worst = (i, d, explained);
            }
        }
        worst
    }

    /// Whether sample `k`'s joints, as values, rates and accelerations ([`Split`]), pass
    /// every check of [`Track::check`]: all of them at once, without a branch per
    /// coordinate (`false` may also mean a limit is NaN, which `check` itself then judges).
    /// On the split arrays, two coordinates go in one SSE2 instruction.
    #[inline]
    pub(super) fn passes(&self, cx: &Context, k: usize, q: Split) -> bool {
        if k > 0 {
            self.passes_all::<true>(cx, q)
        } else {
            self.passes_all::<false>(cx, q)
        }
    }

    /// [`Track::passes`] with the checks against the previous sample (`STEP`) or without
    /// them (the first sample): one loop either way.
    #[inline(always)]
    fn passes_all<const STEP: bool>(&self, cx: &Context, (qv, qd, qdd): Split) -> bool {
        let (l, h) = (&cx.limits, cx.h);
        // one loop per check: each compiles to SSE2 pairs (in one loop, mixed scalar and
        // packed code with shuffles)
        let mut ok = true;
        for i in 0..DOF {
            // 0 unless some number is infinite or NaN; from the second sample on, a value
            // or rate that is not fails the step check below (its step is infinite or NaN)
            let values = if STEP { 0.0 } else { qv[i] * 0.0 + qd[i] * 0.0 };
            ok &= values + qdd[i] * 0.0 == 0.0;
        }
        for ((v, lo), hi) in qv.iter().zip(&l.lo).zip(&l.hi) {
            ok &= (lo <= v) & (v <= hi);
        }
        for (d1, rate) in qd.iter().zip(&l.rate) {
            ok &= d1.abs() <= *rate;
        }
        if STEP {
            let (p, r, a) = (&self.prev, &self.prev_rate, &self.prev_acc);
            for i in 0..DOF {
                let jump = (qv[i] - p[i] - 0.5 * h * (qd[i] + r[i])).abs();
                ok &= jump <= JUMP_TOLERANCE;
            }
            for i in 0..DOF {
                let kink = (qd[i] - r[i] - 0.5 * h * (qdd[i] + a[i])).abs();
                // the previous acceleration passed these checks: never NaN
                let explained = h * raised(a[i].abs(), qdd[i].abs());
                // not (kink > explained and kink > KINK_TOLERANCE), for the finite numbers
                // that `ok` holds for at the end: one comparison
                ok &= kink <= raised(explained, KINK_TOLERANCE);
            }
        }
        ok
    }

    /// The checks of sample `k`'s joints `q` (values, rates, accelerations: [`Split`])
    /// before the dynamics: finite, no jump, no kink, in range and within the rate limits.
    /// Inlined into the pass, the detailed checks not (a call was ~30 instructions of the
    /// ~200 of a sample that passes).
    #[inline(always)]
    pub(crate) fn check<M: ArmModel>(
        &self,
        model: &M,
        cx: &Context,
        k: usize,
        q: Split,
    ) -> Result<(), Reason> {
        if self.passes(cx, k, q) {
            return Ok(());
        }
        self.check_each(model, cx, k, &joined(q))
    }

    /// [`Track::check`] one check after the other: which fails first, and by how much.
    #[inline(never)]
    pub(super) fn check_each<M: ArmModel>(
        &self,
        model: &M,
        cx: &Context,
        k: usize,
        q: &[Jet; DOF],
    ) -> Result<(), Reason> {
        let name = |i: usize| model.coordinate_name(i).to_string();
        if let Some(i) = q.iter().position(|x| !x.is_finite()) {
            return Err(Reason::NotFinite {
                quantity: format!("joint value, rate or acceleration of {}", name(i)),
            });
        }
        if k > 0 {
            let (i, by) = self.unexplained(cx, q);
            if by > JUMP_TOLERANCE {
                return Err(Reason::Jump {
                    coordinate: name(i),
                    by,
                });
            }
            let (i, by, _) = self.unexplained_rate(cx, q);
            if by > KINK_TOLERANCE {
                return Err(Reason::Kink {
                    coordinate: name(i),
                    change: q[i].d1 - self.prev_rate[i],
                    by,
                });
            }
        }
        // the joints are finite here: an absent limit (±∞) never fails
        let l = &cx.limits;
        for (i, x) in q.iter().enumerate() {
            let (value, rate) = (x.v, x.d1);
            let (lo, hi) = (l.lo[i], l.hi[i]);
            if !(lo <= value && value <= hi) {
                return Err(Reason::Range {
                    coordinate: name(i),
                    value,
                    range: (lo, hi),
                });
            }
            let limit = l.rate[i];
            if rate.abs() > limit {
                return Err(Reason::Rate {
                    coordinate: name(i),
                    rate,
                    limit,
                });
            }
        }
        Ok(())
    }
}
