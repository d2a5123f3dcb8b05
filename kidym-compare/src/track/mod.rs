//! One configuration followed along the motion: choosing its joints at each sample,
//! the feasibility checks, and the running sums of its measures.
//!
//! `choose.rs` picks the branch and unwraps it toward the previous sample; `checks.rs`
//! holds the joints against the limits (one straight-line pass; the checks one by one
//! only where it fails).

mod checks;
mod choose;

use crate::resolution::{self, Roughness};
use crate::{Configuration, Crossing, Infeasibility, Measures, Reason, Samples};
use kidym_runtime::ik::{self, Boundary, IkError};
use kidym_runtime::quadrature::{sample_time, simpson_factor};
use kidym_runtime::{ArmModel, Jet, Motor};

/// The largest step (rad) of a joint between two samples that its rates leave unexplained,
/// `|q_k − q_{k−1} − h (q̇_k + q̇_{k−1}) / 2|` (the trapezoid rule's error, `O(h³)` on a
/// smooth path). A larger step means the path switched branches or swung through a
/// near-singularity faster than the samples resolve; the configuration is then infeasible
/// ([`Reason::Jump`]).
pub const JUMP_TOLERANCE: f64 = 0.1;

/// The largest change (rad/s) of a joint's rate between two samples that its accelerations
/// leave unexplained, `|q̇_k − q̇_{k−1} − h (q̈_k + q̈_{k−1}) / 2|`, when it is also more than
/// the accelerations account for (`h max |q̈|`). Such a change is a kink in the joint law —
/// an impulsive drive moment the samples cannot see: the tool law has a corner, or the
/// path touched a singular boundary (the arm stretched) between two samples and came back
/// ([`Reason::Kink`]). On a smooth path the unexplained change is `O(h³)`, and below `h
/// max |q̈|` once the samples resolve the motion at all.
pub const KINK_TOLERANCE: f64 = 1e-4;

/// A step of joint 1 (rad) beyond which the path is looked for in the shoulder twin: the
/// wrist point crossing axis 1 turns each configuration's joint 1 by a half turn.
const SHOULDER_TURN: f64 = 0.25 * core::f64::consts::TAU;

/// The six joints of an arm with closed-form IK.
pub(super) const DOF: usize = 6;

pub(super) type Solution = Result<[Jet; DOF], IkError>;

/// What stays fixed along the pass.
pub(super) struct Context {
    pub(super) n: usize,
    pub(super) h: f64,
    pub(super) twins: Vec<Option<usize>>,
    pub(super) motors: Option<[Motor; DOF]>,
    pub(super) keep: bool,
    pub(super) duration: f64,
    /// The model's ranges, rate limits and drive bounds.
    pub(super) limits: Limits,
    /// [`Options::balance_tolerance`](crate::Options::balance_tolerance).
    pub(super) balance_tolerance: f64,
}

/// The model's ranges, rate limits and drive bounds, with ±∞ for "none": the checks of a
/// sample that passes them all are then straight-line arithmetic without a branch per
/// coordinate, and the detailed checks compare with the same numbers (a finite value is
/// within ±∞, so "none" never fails).
pub(super) struct Limits {
    lo: [f64; DOF],
    hi: [f64; DOF],
    rate: [f64; DOF],
    drive: [f64; DOF],
    /// The drive bounds with +∞ made `f64::MAX` (a NaN bound stays NaN), for the check of
    /// a sample whose drive values are all within it ([`Track::step`]): a value within
    /// these is finite as well, which then needs no test of its own (an infinite value is
    /// within an infinite bound, but not within `f64::MAX`).
    drive_capped: [f64; DOF],
}

impl Limits {
    pub(super) fn new(
        ranges: &[Option<(f64, f64)>; DOF],
        max_rates: &[Option<f64>; DOF],
        bounds: &[Option<f64>; DOF],
    ) -> Limits {
        let inf = f64::INFINITY;
        let (lo, hi) = (
            ranges.map(|r| r.map_or(-inf, |r| r.0)),
            ranges.map(|r| r.map_or(inf, |r| r.1)),
        );
        let rate = max_rates.map(|r| r.unwrap_or(inf));
        let drive = bounds.map(|b| b.unwrap_or(inf));
        Limits {
            lo,
            hi,
            rate,
            drive,
            drive_capped: drive.map(|b| if b == inf { f64::MAX } else { b }),
        }
    }
}

/// A sample's joint values, rates and accelerations: the parts of its jets.
pub(super) type Split<'a> = (&'a [f64; DOF], &'a [f64; DOF], &'a [f64; DOF]);

/// Where a sample's joint values, rates and accelerations are written: the dynamics'
/// inputs, so that the chosen joints are written once, where they are used.
pub(super) type SplitMut<'a> = (&'a mut [f64; DOF], &'a mut [f64; DOF], &'a mut [f64; DOF]);

/// `s` split into `q`: its values, rates and accelerations.
#[inline(always)]
pub(super) fn split_into(q: &mut SplitMut, s: &[Jet; DOF]) {
    for (i, x) in s.iter().enumerate() {
        (q.0[i], q.1[i], q.2[i]) = (x.v, x.d1, x.d2);
    }
}

/// The jets of a sample's split parts (for the rare paths that need them whole).
pub(super) fn joined((qv, qd, qdd): Split) -> [Jet; DOF] {
    core::array::from_fn(|i| Jet::new(qv[i], qd[i], qdd[i]))
}

/// Running Simpson sums (in units of `h/3`) and peaks.
#[derive(Default)]
pub(super) struct Sums {
    work: [f64; DOF],
    drawn: f64,
    absolute: f64,
    electrical: f64,
    dissipated: f64,
    external: f64,
    peak_drive: [f64; DOF],
    peak_rate: [f64; DOF],
    energies: [f64; 4], // T start, Π start, T end, Π end
}

/// One configuration being followed.
pub(super) struct Track {
    pub(super) config: usize,
    /// The IK branch its path is in now (itself, or its wrist twin after a crossing).
    pub(super) branch: usize,
    pub(super) prev: [f64; DOF],
    pub(super) prev_rate: [f64; DOF],
    pub(super) prev_acc: [f64; DOF],
    pub(super) failed: Option<Infeasibility>,
    pub(super) crossings: Vec<Crossing>,
    pub(super) sums: Sums,
    /// Where its drive powers are least resolved so far.
    pub(super) rough: Roughness,
    pub(super) samples: Option<Samples>,
    /// Its joints at the first sample, once it passed.
    pub(super) start: Option<[f64; DOF]>,
    /// Whether starting another turn over was tried and did not get further.
    pub(super) turns_tried: bool,
}

/// A peak raised to `x`: `peak.max(x)`, bit for bit, for a `peak` that is never NaN and
/// never −0 (every caller's starts at 0 or is an absolute value, and takes only absolute
/// values), in one `maxsd` — `f64::max` also covers a NaN `peak`, four instructions more,
/// and this runs ~20 times per path and sample. A NaN `x` leaves the peak, as with `max`.
#[inline(always)]
pub(super) fn raised(peak: f64, x: f64) -> f64 {
    if x > peak { x } else { peak }
}

impl Track {
    /// Configuration `config` at the start, keeping its samples (`n` of them) if `keep`.
    pub(super) fn new(config: usize, n: usize, keep: bool) -> Track {
        Track {
            config,
            branch: config,
            prev: [0.0; DOF],
            prev_rate: [0.0; DOF],
            prev_acc: [0.0; DOF],
            failed: None,
            crossings: Vec::new(),
            sums: Sums::default(),
            rough: Roughness::default(),
            samples: keep.then(|| Samples {
                dof: DOF,
                q: Vec::with_capacity(n * DOF),
                qd: Vec::with_capacity(n * DOF),
                qdd: Vec::with_capacity(n * DOF),
                drive: Vec::with_capacity(n * DOF),
            }),
            start: None,
            turns_tried: false,
        }
    }

    /// Where to start again if the path left a range wider than a turn: its first joints
    /// with that joint a turn over, toward the range's other side — if that start lies in
    /// the range too.
    pub(super) fn other_turn<M: ArmModel>(&self, model: &M) -> Option<[f64; DOF]> {
        const TURN: f64 = 2.0 * core::f64::consts::PI;
        let Some(Infeasibility {
            reason:
                Reason::Range {
                    coordinate,
                    value,
                    range: (lo, hi),
                },
            ..
        }) = &self.failed
        else {
            return None;
        };
        if self.turns_tried || hi - lo <= TURN {
            return None;
        }
        let i = (0..DOF).find(|&i| model.coordinate_name(i) == coordinate)?;
        let mut s = self.start?;
        s[i] += if value < lo { TURN } else { -TURN };
        (*lo <= s[i] && s[i] <= *hi).then_some(s)
    }

    /// Whether this run of a configuration got further than `other`: feasible, or failing
    /// later.
    pub(super) fn further_than(&self, other: &Track) -> bool {
        match (&self.failed, &other.failed) {
            (None, Some(_)) => true,
            (Some(a), Some(b)) => a.time > b.time,
            _ => false,
        }
    }

    pub(super) fn fail(&mut self, time: f64, reason: Reason) {
        if self.failed.is_none() {
            self.failed = Some(Infeasibility { time, reason });
        }
    }
}

impl Track {
    /// Sample `k` at time `t`, the joints `(qv, qd, qdd)` (values, rates, accelerations:
    /// [`Split`]) in IK branch `branch`, which passed [`Track::check`], and their drive
    /// values `m`: the checks of the dynamics, and accumulation.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(super) fn step<M: ArmModel>(
        &mut self,
        model: &M,
        cx: &Context,
        k: usize,
        t: f64,
        (qv, qd, qdd): Split,
        branch: usize,
        m: &[f64; DOF],
    ) -> Result<(), Reason> {
        // all finite and within their bounds, one branch for the sample: within the capped
        // bounds (a missing bound is f64::MAX there, not +∞), a value is finite too
        let cap = &cx.limits.drive_capped;
        let within = (0..DOF).fold(true, |ok, i| ok & (m[i].abs() <= cap[i]));
        for (i, &value) in m.iter().enumerate().filter(|_| !within) {
            if !value.is_finite() {
                return Err(Reason::NotFinite {
                    quantity: format!("drive value {}", model.drive_name(i)),
                });
            }
            let bound = cx.limits.drive[i];
            if value.abs() > bound {
                return Err(Reason::Drive {
                    drive: model.drive_name(i).to_string(),
                    value,
                    bound,
                });
            }
        }
        let dissipated = model.dissipated_power(qv, qd);
        let external = model.external_power(t, qv, qd);
        if !dissipated.is_finite() || !external.is_finite() {
            return Err(Reason::NotFinite {
                quantity: "dissipated or external power".to_string(),
            });
        }
        let first_or_last = k == 0 || k + 1 == cx.n;
        let energies = if first_or_last {
            let e = [model.kinetic_energy(qv, qd), model.potential_energy(qv)];
            if !e[0].is_finite() || !e[1].is_finite() {
                return Err(Reason::NotFinite {
                    quantity: "kinetic or potential energy".to_string(),
                });
            }
            e
        } else {
            [0.0; 2]
        };
        // every check passed: accumulate
        let f = simpson_factor(k, cx.n);
        let s = &mut self.sums;
        let (mut drawn, mut absolute, mut electrical) = (0.0, 0.0, 0.0);
        let p: [f64; DOF] = core::array::from_fn(|i| m[i] * qd[i]);
        self.rough.observe(k, &p);
        // the sums in order, one loop each: the independent ones then go in SSE2 pairs
        for &x in &p {
            drawn += x.max(0.0);
            absolute += x.abs();
        }
        for (w, &x) in s.work.iter_mut().zip(&p) {
            *w += f * x;
        }
        for (peak, x) in s.peak_drive.iter_mut().zip(m) {
            *peak = raised(*peak, x.abs());
        }
        // the sizes first, as for the drives (raised by each rate's size in turn, the loop
        // compiled to one scalar load, `andpd`, `maxsd` and store per coordinate)
        let rates: [f64; DOF] = core::array::from_fn(|i| qd[i].abs());
        for (peak, &x) in s.peak_rate.iter_mut().zip(&rates) {
            *peak = raised(*peak, x);
        }
        if let Some(motors) = &cx.motors {
            for i in 0..DOF {
                let mo = motors[i];
                let current = m[i] / (mo.ratio * mo.torque_constant);
                electrical += (p[i] + mo.resistance * current * current).max(0.0);
            }
        }
        s.drawn += f * drawn;
        s.absolute += f * absolute;
        s.electrical += f * electrical;
        s.dissipated += f * dissipated;
        s.external += f * external;
        if k == 0 {
            s.energies[..2].copy_from_slice(&energies);
        }
        if k + 1 == cx.n {
            s.energies[2..].copy_from_slice(&energies);
        }
        if let Some(sm) = &mut self.samples {
            sm.q.extend_from_slice(qv);
            sm.qd.extend_from_slice(qd);
            sm.qdd.extend_from_slice(qdd);
            sm.drive.extend_from_slice(m);
        }
        if branch != self.branch {
            let singularity = if cx.twins[self.branch] == Some(branch) {
                Boundary::Wrist
            } else {
                Boundary::Shoulder
            };
            self.crossings.push(Crossing {
                time: t,
                branch,
                singularity,
            });
            self.branch = branch;
        }
        self.prev = *qv;
        self.prev_rate = *qd;
        self.prev_acc = *qdd;
        if k == 0 {
            // from the copy just made: read from `qv`, it was loaded (and kept on the stack)
            // at every sample
            self.start = Some(self.prev);
        }
        Ok(())
    }

    pub(super) fn finish<M: ArmModel>(mut self, model: &M, cx: &Context) -> Configuration {
        let w = cx.h / 3.0;
        let s = &self.sums;
        let feasible = self.failed.is_none();
        let mut measures = feasible.then(|| {
            let work: Vec<f64> = s.work.iter().map(|x| x * w).collect();
            Measures {
                total_work: work.iter().sum(),
                work,
                energy_drawn: s.drawn * w,
                energy_absolute: s.absolute * w,
                electrical: cx.motors.map(|_| s.electrical * w),
                peak_drive: s.peak_drive.to_vec(),
                peak_rate: s.peak_rate.to_vec(),
                kinetic_start: s.energies[0],
                potential_start: s.energies[1],
                kinetic_end: s.energies[2],
                potential_end: s.energies[3],
                dissipated: s.dissipated * w,
                external: s.external * w,
            }
        });
        // finite samples whose sums overflow (absurd model values): no numbers, and why
        if let Some(m) = &measures
            && !m.all_finite()
        {
            measures = None;
            self.failed = Some(Infeasibility {
                time: cx.duration,
                reason: Reason::NotFinite {
                    quantity: "sum over the motion (a work or energy overflows)".to_string(),
                },
            });
        }
        // the balance only the quadrature's error keeps from zero: a motion the samples do
        // not resolve (resolution.rs)
        if let Some(m) = &measures
            && let Some((k, reason)) =
                resolution::unresolved(m, &self.rough, cx, |i| model.coordinate_name(i).to_string())
        {
            measures = None;
            self.failed = Some(Infeasibility {
                time: sample_time(k, cx.n, cx.duration),
                reason,
            });
            if let Some(sm) = &mut self.samples {
                for v in [&mut sm.q, &mut sm.qd, &mut sm.qdd, &mut sm.drive] {
                    v.truncate(k * DOF);
                }
            }
        }
        Configuration {
            index: self.config,
            name: model.configuration_name(self.config).to_string(),
            infeasible: self.failed,
            measures,
            crossings: self.crossings,
            // an infeasible configuration keeps its laws up to the sample before it failed
            samples: self.samples,
        }
    }
}

#[cfg(test)]
mod tests;
