//! The one pass over time that follows every configuration side by side.

use super::outcome::sample_time;
use super::quadrature::simpson_factor;
use super::singular::{self, Sides};
use super::{
    Comparison, Configuration, Criterion, Crossing, Infeasibility, Measures, Options, Reason,
    Samples, select,
};
use crate::ik::{self, IkError};
use crate::motion::ToolMotion;
use crate::{ArmModel, Jet, Motor};
use std::format;
use std::string::ToString;
use std::vec::Vec;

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

/// The six joints of an arm with closed-form IK.
const DOF: usize = 6;

pub(super) type Solution = Result<[Jet; DOF], IkError>;

/// What stays fixed along the pass.
struct Context {
    n: usize,
    h: f64,
    twins: Vec<Option<usize>>,
    ranges: [Option<(f64, f64)>; DOF],
    max_rates: [Option<f64>; DOF],
    bounds: [Option<f64>; DOF],
    motors: Option<[Motor; DOF]>,
    keep: bool,
}

/// Running Simpson sums (in units of `h/3`) and peaks.
#[derive(Default)]
struct Sums {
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
struct Track {
    config: usize,
    /// The IK branch its path is in now (itself, or its wrist twin after a crossing).
    branch: usize,
    prev: [f64; DOF],
    prev_rate: [f64; DOF],
    prev_acc: [f64; DOF],
    failed: Option<Infeasibility>,
    crossings: Vec<Crossing>,
    sums: Sums,
    samples: Option<Samples>,
}

/// Follows every configuration of `model` (or those in [`Options::configurations`]) along
/// `motion` in one pass over time, and selects one by [`Options::criterion`].
///
/// At each sample `t_k = k T / (N − 1)`: the pose on jets `motion.pose(Jet::variable(t_k))`;
/// one `ik_all` for all configurations, each with its previous joint vector as the hint;
/// for each configuration followed, from the second sample on, whichever of its own branch's
/// solution and its wrist twin's is nearest to its previous sample ([`ik::nearest`]), so a
/// path through the wrist singularity stays continuous (a [`Crossing`] records the switch);
/// `q`, `q̇`, `q̈` are the jet's value and derivatives. Then the drive values
/// `model.inverse_dynamics(t, q, q̇, q̈)`, the powers `M_i q̇_i`, the dissipated and
/// external powers, and — at the first and last sample — the kinetic and potential energy.
/// The integrals are composite Simpson on these exact samples (order 4, see
/// [`quadrature`](super::quadrature)).
///
/// A sample exactly on the wrist singularity, where the pose fixes only the sum of the
/// outer wrist angles, is rebuilt from the IK just before and after it (see
/// `compare/singular.rs`), so the joint laws and Simpson's order hold through it too.
///
/// A configuration becomes infeasible at the first sample where the motion gives no finite
/// pose, its IK fails (out of reach, singular with unbounded rates), its path jumps
/// ([`JUMP_TOLERANCE`]) or its rates do ([`KINK_TOLERANCE`]), a coordinate leaves
/// its range or exceeds its rate limit, a drive exceeds its bound, or the model gives a
/// non-finite number; the others continue. Nothing allocates per sample unless
/// [`Options::keep_samples`] is set.
///
/// # Panics
/// If the model does not have six coordinates, or [`Options::configurations`] names a
/// configuration the model does not have.
pub fn compare<M: ArmModel, P: ToolMotion>(model: &M, motion: &P, options: &Options) -> Comparison {
    assert_eq!(
        model.dof(),
        DOF,
        "compare: an arm with closed-form IK has six coordinates"
    );
    let count = model.configuration_count();
    let mut followed: Vec<usize> = Vec::new();
    for &c in options
        .configurations
        .as_deref()
        .unwrap_or(&(0..count).collect::<Vec<_>>())
    {
        assert!(
            c < count,
            "compare: the model has {count} configurations, not {}",
            c + 1
        );
        if !followed.contains(&c) {
            followed.push(c);
        }
    }
    let n = options.samples();
    let duration = motion.duration();
    let motors: [Option<Motor>; DOF] = core::array::from_fn(|i| model.motor(i));
    let cx = Context {
        n,
        h: duration / (n - 1) as f64,
        twins: (0..count).map(|c| model.wrist_twin(c)).collect(),
        ranges: core::array::from_fn(|i| model.range(i)),
        max_rates: core::array::from_fn(|i| model.max_rate(i)),
        bounds: core::array::from_fn(|i| model.drive_bound(i)),
        motors: all_motors(&motors),
        keep: options.keep_samples,
    };
    let mut tracks: Vec<Track> = followed
        .iter()
        .map(|&c| Track {
            config: c,
            branch: c,
            prev: [0.0; DOF],
            prev_rate: [0.0; DOF],
            prev_acc: [0.0; DOF],
            failed: None,
            crossings: Vec::new(),
            sums: Sums::default(),
            samples: cx.keep.then(|| Samples {
                dof: DOF,
                q: Vec::with_capacity(n * DOF),
                qd: Vec::with_capacity(n * DOF),
                qdd: Vec::with_capacity(n * DOF),
                drive: Vec::with_capacity(n * DOF),
            }),
        })
        .collect();
    if !(duration > 0.0 && duration.is_finite()) {
        for tr in &mut tracks {
            tr.fail(0.0, Reason::Duration(duration));
        }
    }
    let mut hints = std::vec![[0.0; DOF]; count];
    let placeholder = IkError::NoConvergence {
        iterations: 0,
        residual: f64::INFINITY,
    };
    let mut out: Vec<Solution> = std::vec![Err(placeholder); count];
    let every = (n / 100).max(1);
    for k in 0..n {
        if let Some(report) = options.progress
            && k % every == 0
        {
            report(k, n);
        }
        if tracks.iter().all(|tr| tr.failed.is_some()) {
            break;
        }
        let t = sample_time(k, n, duration);
        let pose = match motion.pose(Jet::variable(t)) {
            Ok(p) if !p.to_array().iter().all(|x| x.is_finite()) => Err(IkError::NotFinite),
            other => other,
        };
        let pose = match pose {
            Ok(p) => p,
            Err(e) => {
                for tr in &mut tracks {
                    tr.fail(t, Reason::Motion(e));
                }
                break;
            }
        };
        if k > 0 {
            // each branch's hint: the previous joints of the path in it, else those of the
            // path in its twin
            for tr in tracks.iter().filter(|tr| tr.failed.is_none()) {
                if let Some(tw) = cx.twins[tr.branch] {
                    hints[tw] = tr.prev;
                }
            }
            for tr in tracks.iter().filter(|tr| tr.failed.is_none()) {
                hints[tr.branch] = tr.prev;
            }
        }
        model.ik_all(&pose, &hints, &mut out);
        // the IK on both sides of t, for paths exactly on the wrist singularity (rare)
        let mut sides: Option<Sides> = None;
        for tr in tracks.iter_mut().filter(|tr| tr.failed.is_none()) {
            let chosen = tr.choose(&cx, k, &out).map(|(q, branch)| {
                let twin = cx.twins[tr.branch];
                if !singular::on_singularity(&out, tr.branch, twin) {
                    return (q, branch);
                }
                let s =
                    sides.get_or_insert_with(|| Sides::evaluate(model, motion, t, q[4].d1, &hints));
                let previous = (k > 0).then_some(&tr.prev);
                s.rebuild(tr.branch, twin, previous, &q)
                    .unwrap_or((q, branch))
            });
            if let Err(reason) = chosen.and_then(|(q, b)| tr.step(model, &cx, k, t, q, b)) {
                tr.fail(t, reason);
            }
        }
    }
    let configurations: Vec<Configuration> =
        tracks.into_iter().map(|tr| tr.finish(model, &cx)).collect();
    let mut notes = Vec::new();
    let mut used = options.criterion;
    if used == Criterion::Electrical && cx.motors.is_none() {
        used = Criterion::EnergyDrawn;
        let missing: Vec<&str> = (0..DOF)
            .filter(|&i| motors[i].is_none())
            .map(|i| model.drive_name(i))
            .collect();
        notes.push(format!(
            "the electrical energy needs motor constants (a rotor with torque_constant and resistance) on every drive; {} {} none: selected by {} instead",
            missing.join(", "),
            if missing.len() == 1 { "has" } else { "have" },
            used.name()
        ));
    }
    let selection = select(&configurations, used, options.tie_tolerance);
    Comparison {
        model: model.name().to_string(),
        motion: options.label.clone(),
        duration,
        samples: n,
        coordinates: (0..DOF)
            .map(|i| model.coordinate_name(i).to_string())
            .collect(),
        drives: (0..DOF).map(|i| model.drive_name(i).to_string()).collect(),
        configuration_names: (0..count)
            .map(|c| model.configuration_name(c).to_string())
            .collect(),
        criterion: options.criterion,
        criterion_used: used,
        notes,
        configurations,
        selection,
    }
}

/// Every drive's motor, if every drive has one.
fn all_motors(motors: &[Option<Motor>; DOF]) -> Option<[Motor; DOF]> {
    let mut all = [Motor {
        ratio: 1.0,
        torque_constant: 1.0,
        resistance: 0.0,
    }; DOF];
    for (a, m) in all.iter_mut().zip(motors) {
        *a = (*m)?;
    }
    Some(all)
}

/// The largest joint distance between `q` and `prev`.
#[inline]
fn distance(q: &[Jet; DOF], prev: &[f64; DOF]) -> f64 {
    (0..DOF)
        .map(|i| (q[i].v - prev[i]).abs())
        .fold(0.0, f64::max)
}

impl Track {
    fn fail(&mut self, time: f64, reason: Reason) {
        if self.failed.is_none() {
            self.failed = Some(Infeasibility { time, reason });
        }
    }

    /// The joint vector of this sample: its branch's solution or its twin's, whichever is
    /// nearer the previous sample (unwrapped toward it), and the branch it came from.
    fn choose(
        &self,
        cx: &Context,
        k: usize,
        out: &[Solution],
    ) -> Result<([Jet; DOF], usize), Reason> {
        let own = out[self.branch];
        if k == 0 {
            return own.map(|q| (q, self.branch)).map_err(Reason::Ik);
        }
        let near = |s: &Solution| s.ok().and_then(|s| ik::nearest(&self.prev, [s]));
        let twin = cx.twins[self.branch].and_then(|b| near(&out[b]).map(|s| (s, b)));
        match (near(&own), twin, own) {
            (Some(a), Some((b, tb)), _) => {
                let (da, db) = (distance(&a, &self.prev), distance(&b, &self.prev));
                if (a[4].v - b[4].v).abs() < 1e-9 {
                    // Exactly on the wrist singularity both branches have the middle wrist
                    // angle of the alignment; its rate there is one-sided, +ψ̇ in one branch
                    // and −ψ̇ in the other. The path goes on in the branch whose rate
                    // continues its own (the values of the free wrist angles are this
                    // branch's, kept by its hint).
                    let r = self.prev_rate[4];
                    if (b[4].d1 - a[4].d1).abs() > 1e-9 && (b[4].d1 - r).abs() < (a[4].d1 - r).abs()
                    {
                        let mut q = a;
                        q[4] = Jet::new(a[4].v, b[4].d1, b[4].d2);
                        return Ok((q, tb));
                    }
                    return Ok((a, self.branch));
                }
                if db < da {
                    Ok((b, tb))
                } else {
                    Ok((a, self.branch))
                }
            }
            (Some(a), _, _) => Ok((a, self.branch)),
            // the own branch fails: the twin only if the path continues into it
            (None, Some((b, tb)), Err(e)) => {
                if self.unexplained(cx, &b).1 > JUMP_TOLERANCE {
                    Err(Reason::Ik(e))
                } else {
                    Ok((b, tb))
                }
            }
            (None, _, Err(e)) => Err(Reason::Ik(e)),
            (None, _, Ok(_)) => Err(Reason::NotFinite {
                quantity: "joint vector".to_string(),
            }),
        }
    }

    /// The coordinate whose step from the previous sample its rates explain least, and that
    /// unexplained step.
    #[inline]
    fn unexplained(&self, cx: &Context, q: &[Jet; DOF]) -> (usize, f64) {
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

    /// Sample `k` at time `t`, the joints `q` in IK branch `branch`: checks, dynamics,
    /// accumulation.
    fn step<M: ArmModel>(
        &mut self,
        model: &M,
        cx: &Context,
        k: usize,
        t: f64,
        q: [Jet; DOF],
        branch: usize,
    ) -> Result<(), Reason> {
        let name = |i: usize| model.coordinate_name(i).to_string();
        let qv = q.map(|x| x.v);
        let qd = q.map(|x| x.d1);
        let qdd = q.map(|x| x.d2);
        if let Some(i) = q.iter().position(|x| !x.is_finite()) {
            return Err(Reason::NotFinite {
                quantity: format!("joint value, rate or acceleration of {}", name(i)),
            });
        }
        if k > 0 {
            let (i, by) = self.unexplained(cx, &q);
            if by > JUMP_TOLERANCE {
                return Err(Reason::Jump {
                    coordinate: name(i),
                    by,
                });
            }
            let (i, by, _) = self.unexplained_rate(cx, &q);
            if by > KINK_TOLERANCE {
                return Err(Reason::Kink {
                    coordinate: name(i),
                    change: qd[i] - self.prev_rate[i],
                    by,
                });
            }
        }
        for (i, (&value, &rate)) in qv.iter().zip(&qd).enumerate() {
            if let Some((lo, hi)) = cx.ranges[i]
                && !(lo <= value && value <= hi)
            {
                return Err(Reason::Range {
                    coordinate: name(i),
                    value,
                    range: (lo, hi),
                });
            }
            if let Some(limit) = cx.max_rates[i]
                && rate.abs() > limit
            {
                return Err(Reason::Rate {
                    coordinate: name(i),
                    rate,
                    limit,
                });
            }
        }
        let mut m = [0.0; DOF];
        model.inverse_dynamics(t, &qv, &qd, &qdd, &mut m);
        for (i, &value) in m.iter().enumerate() {
            if !value.is_finite() {
                return Err(Reason::NotFinite {
                    quantity: format!("drive value {}", model.drive_name(i)),
                });
            }
            if let Some(bound) = cx.bounds[i]
                && value.abs() > bound
            {
                return Err(Reason::Drive {
                    drive: model.drive_name(i).to_string(),
                    value,
                    bound,
                });
            }
        }
        let dissipated = model.dissipated_power(&qv, &qd);
        let external = model.external_power(t, &qv, &qd);
        if !dissipated.is_finite() || !external.is_finite() {
            return Err(Reason::NotFinite {
                quantity: "dissipated or external power".to_string(),
            });
        }
        let first_or_last = k == 0 || k + 1 == cx.n;
        let energies = if first_or_last {
            let e = [model.kinetic_energy(&qv, &qd), model.potential_energy(&qv)];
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
        for i in 0..DOF {
            let p = m[i] * qd[i];
            s.work[i] += f * p;
            drawn += p.max(0.0);
            absolute += p.abs();
            if let Some(motors) = &cx.motors {
                let mo = motors[i];
                let current = m[i] / (mo.ratio * mo.torque_constant);
                electrical += (p + mo.resistance * current * current).max(0.0);
            }
            s.peak_drive[i] = s.peak_drive[i].max(m[i].abs());
            s.peak_rate[i] = s.peak_rate[i].max(qd[i].abs());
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
            sm.q.extend_from_slice(&qv);
            sm.qd.extend_from_slice(&qd);
            sm.qdd.extend_from_slice(&qdd);
            sm.drive.extend_from_slice(&m);
        }
        if branch != self.branch {
            self.crossings.push(Crossing { time: t, branch });
            self.branch = branch;
        }
        self.prev = qv;
        self.prev_rate = qd;
        self.prev_acc = qdd;
        Ok(())
    }

    fn finish<M: ArmModel>(self, model: &M, cx: &Context) -> Configuration {
        let w = cx.h / 3.0;
        let s = &self.sums;
        let feasible = self.failed.is_none();
        let measures = feasible.then(|| {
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
