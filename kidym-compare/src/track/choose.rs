//! Choosing a configuration's joints at a sample: its branch or its twin, whichever is
//! nearer the previous sample, unwrapped toward it; the shoulder twin where joint 1 turns.

use super::*;

/// The values of `q` with each angle moved by whole turns toward `prev`: [`ik::nearest`]
/// of one candidate, without its search (`v + (u − v)` for the unwrapped `u`, the bits of
/// `Jet::shifted` by `u − v`). Values only: the derivatives stay where they are, and only
/// the chosen one of two candidates is assembled ([`place`]). Inlined, with `choose`, into
/// the pass (callgrind: 1.4 M fewer instructions per spiral comparison than out of line;
/// inlined into an out-of-line `choose` it had compiled to one value at a time).
#[inline(always)]
fn toward(q: &[Jet; DOF], prev: &[f64; DOF]) -> [f64; DOF] {
    // gathered first, so that the arithmetic runs on pairs
    let v: [f64; DOF] = core::array::from_fn(|i| q[i].v);
    core::array::from_fn(|i| v[i] + (ik::unwrap_near(v[i], prev[i]) - v[i]))
}

/// `q` set to `s` with the values `v` ([`toward`]).
#[inline]
fn place(q: &mut SplitMut, s: &[Jet; DOF], v: &[f64; DOF]) {
    *q.0 = *v;
    for (i, x) in s.iter().enumerate() {
        (q.1[i], q.2[i]) = (x.d1, x.d2);
    }
}

/// The largest joint distance between the values `v` and `prev` (`f64::max`'s result: the
/// running maximum starts at 0 and is never NaN).
#[inline]
fn distance(v: &[f64; DOF], prev: &[f64; DOF]) -> f64 {
    (0..DOF).fold(0.0, |d, i| raised(d, (v[i] - prev[i]).abs()))
}

impl Track {
    /// The joint vector of this sample, written to `q` (values, rates, accelerations): its
    /// branch's solution or its twin's, whichever is nearer the previous sample (unwrapped
    /// toward it), and the branch it came from — or, where that turns joint 1 by more than
    /// a quarter turn, the shoulder twin's ([`Track::shoulder_twin`]); `q` means nothing
    /// after an error. (Written in place: a returned joint vector with its `Reason` is
    /// ~200 bytes, moved twice, and then split.) Inlined into the pass, as
    /// [`Track::check`] and [`Track::step`] are.
    #[inline(always)]
    pub(crate) fn choose(
        &self,
        cx: &Context,
        k: usize,
        out: &[Solution],
        q: &mut SplitMut,
    ) -> Result<usize, Reason> {
        let b = self.choose_wrist(cx, k, out, q)?;
        if k > 0
            && (q.0[0] - self.prev[0]).abs() > SHOULDER_TURN
            && let Some((s, tb)) = self.shoulder_twin(cx, out)
        {
            split_into(q, &s);
            return Ok(tb);
        }
        Ok(b)
    }

    /// Where the wrist point crossed axis 1 of an arm without shoulder offset since the
    /// previous sample, each configuration's joint 1 turns by a half turn (its arm plane
    /// must hold the wrist point on the reach's side), and the path — joint 1 standing
    /// still, the wrist point passing from in front of link 1 to behind it — continues in
    /// the other shoulder configuration (its elbow name may change too, as the names are
    /// relative to the reach). That branch is found as the one, other than this branch and
    /// its wrist twin, whose solution the previous sample's rates explain
    /// (within [`JUMP_TOLERANCE`]), best.
    pub(crate) fn shoulder_twin(
        &self,
        cx: &Context,
        out: &[Solution],
    ) -> Option<([Jet; DOF], usize)> {
        let twin = cx.twins[self.branch];
        let mut best: Option<([Jet; DOF], usize, f64)> = None;
        for (b, s) in out.iter().enumerate() {
            if b == self.branch || Some(b) == twin {
                continue;
            }
            let Some(q) = s.ok().and_then(|s| ik::nearest(&self.prev, [s])) else {
                continue;
            };
            let by = self.unexplained(cx, &q).1;
            if by <= JUMP_TOLERANCE && best.as_ref().is_none_or(|x| by < x.2) {
                best = Some((q, b, by));
            }
        }
        best.map(|(q, b, _)| (q, b))
    }

    /// [`Track::choose`] between this branch and its wrist twin only.
    #[inline(always)]
    fn choose_wrist(
        &self,
        cx: &Context,
        k: usize,
        out: &[Solution],
        q: &mut SplitMut,
    ) -> Result<usize, Reason> {
        // by reference: a solution is 152 bytes, and this runs for every path at every sample
        let own = &out[self.branch];
        if k == 0 {
            let s = own.as_ref().map_err(|e| Reason::Ik(*e))?;
            split_into(q, s);
            return Ok(self.branch);
        }
        let prev = &self.prev;
        #[inline(always)]
        fn near<'a>(s: &'a Solution, prev: &[f64; DOF]) -> Option<(&'a [Jet; DOF], [f64; DOF])> {
            s.as_ref().ok().map(|s| (s, toward(s, prev)))
        }
        let twin = cx.twins[self.branch].and_then(|b| near(&out[b], prev).map(|s| (s, b)));
        match (near(own, prev), twin, own) {
            (Some((sa, a)), Some(((sb, b), tb)), _) => {
                let (da, db) = (distance(&a, prev), distance(&b, prev));
                if (a[4] - b[4]).abs() < 1e-9 {
                    // Exactly on the wrist singularity both branches have the middle wrist
                    // angle of the alignment; its rate there is one-sided, +ψ̇ in one branch
                    // and −ψ̇ in the other. The path goes on in the branch whose rate
                    // continues its own (the values of the free wrist angles are this
                    // branch's, kept by its hint).
                    let r = self.prev_rate[4];
                    place(q, sa, &a);
                    let (a4, b4) = (&sa[4], &sb[4]);
                    if (b4.d1 - a4.d1).abs() > 1e-9 && (b4.d1 - r).abs() < (a4.d1 - r).abs() {
                        (q.1[4], q.2[4]) = (b4.d1, b4.d2);
                        return Ok(tb);
                    }
                    return Ok(self.branch);
                }
                if db < da {
                    place(q, sb, &b);
                    Ok(tb)
                } else {
                    place(q, sa, &a);
                    Ok(self.branch)
                }
            }
            (Some((sa, a)), _, _) => {
                place(q, sa, &a);
                Ok(self.branch)
            }
            // the own branch fails: the twin only if the path continues into it
            (None, Some(((sb, b), tb)), Err(e)) => {
                place(q, sb, &b);
                if self.unexplained(cx, &joined((q.0, q.1, q.2))).1 > JUMP_TOLERANCE {
                    Err(Reason::Ik(*e))
                } else {
                    Ok(tb)
                }
            }
            (None, _, Err(e)) => Err(Reason::Ik(*e)),
            (None, _, Ok(_)) => Err(Reason::NotFinite {
                quantity: "joint vector".to_string(),
            }),
        }
    }
}
