//! The one pass over time that follows every configuration side by side.

use crate::singular::{self, Sides};
use crate::track::{Context, DOF, Limits, Solution, Track, joined, split_into};
use crate::{Comparison, Configuration, Criterion, Options, Reason, select};
use kidym_runtime::ik::{Boundary, IkError};
use kidym_runtime::motion::ToolMotion;
use kidym_runtime::quadrature::sample_time;
use kidym_runtime::{ArmModel, Jet, Motor};

/// Follows every configuration of `model` (or those in [`Options::configurations`]) along
/// `motion` in one pass over time, and selects one by [`Options::criterion`].
///
/// At each sample `t_k = k T / (N − 1)`: the pose on jets `motion.pose(Jet::variable(t_k))`;
/// one `ik_all` for all configurations, each with its previous joint vector as the hint;
/// for each configuration followed, from the second sample on, whichever of its own branch's
/// solution and its wrist twin's is nearest to its previous sample ([`ik::nearest`](kidym_runtime::ik::nearest)), so a
/// path through the wrist singularity stays continuous (a [`Crossing`](crate::Crossing) records the switch);
/// `q`, `q̇`, `q̈` are the jet's value and derivatives. Then the drive values
/// `model.inverse_dynamics(t, q, q̇, q̈)`, the powers `M_i q̇_i`, the dissipated and
/// external powers, and — at the first and last sample — the kinetic and potential energy.
/// The integrals are composite Simpson on these exact samples (order 4, see
/// [`quadrature`](kidym_runtime::quadrature)).
///
/// A sample exactly on the wrist singularity, where the pose fixes only the sum of the
/// outer wrist angles, is rebuilt from the IK just before and after it (see
/// `compare/singular.rs`), so the joint laws and Simpson's order hold through it too.
///
/// For an arm without shoulder offset, where the wrist point crosses axis 1 (joint 1 of
/// every configuration turns by a half turn there) the path continues in the shoulder
/// twin, the branch whose solution its rates explain; a sample next to the axis, which
/// the IK reports singular at the shoulder, is rebuilt from both sides like one on the
/// wrist singularity, and stays singular if the sides disagree.
///
/// A configuration becomes infeasible at the first sample where the motion gives no finite
/// pose, its IK fails (out of reach, singular with unbounded rates), its path jumps
/// ([`JUMP_TOLERANCE`](crate::JUMP_TOLERANCE)) or its rates do
/// ([`KINK_TOLERANCE`](crate::KINK_TOLERANCE)), a coordinate leaves
/// its range or exceeds its rate limit, a drive exceeds its bound, or the model gives a
/// non-finite number; the others continue. Nothing allocates per sample unless
/// [`Options::keep_samples`] is set.
///
/// A configuration that left the range of a joint whose range is wider than a turn is
/// followed once more (twice at most) from the other starting turn of that joint, where
/// the range allows it — the IK's angle at the start is ambiguous by whole turns there —
/// and the run that gets further is kept.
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
    let ranges = core::array::from_fn(|i| model.range(i));
    let max_rates = core::array::from_fn(|i| model.max_rate(i));
    let bounds = core::array::from_fn(|i| model.drive_bound(i));
    let cx = Context {
        n,
        h: duration / (n - 1) as f64,
        twins: (0..count).map(|c| model.wrist_twin(c)).collect(),
        motors: all_motors(&motors),
        keep: options.keep_samples,
        duration,
        limits: Limits::new(&ranges, &max_rates, &bounds),
        balance_tolerance: options.balance_tolerance,
    };
    let starts = vec![[0.0; DOF]; followed.len()];
    let mut tracks = follow(model, motion, &cx, &followed, &starts, options.progress);
    // A path that left a range wider than a turn may fit it from another starting turn of
    // that joint (−π and π are the same posture): such configurations are followed again
    // from there, and the further run is kept.
    for _ in 0..TURN_RETRIES {
        let again: Vec<(usize, [f64; DOF])> = tracks
            .iter()
            .enumerate()
            .filter_map(|(j, tr)| tr.other_turn(model).map(|s| (j, s)))
            .collect();
        if again.is_empty() {
            break;
        }
        let configs: Vec<usize> = again.iter().map(|&(j, _)| tracks[j].config).collect();
        let starts: Vec<[f64; DOF]> = again.iter().map(|&(_, s)| s).collect();
        let retried = follow(model, motion, &cx, &configs, &starts, None);
        for ((j, _), tr) in again.into_iter().zip(retried) {
            if tr.further_than(&tracks[j]) {
                tracks[j] = tr;
            } else {
                tracks[j].turns_tried = true;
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

/// How many times a configuration is followed again from another starting turn.
const TURN_RETRIES: usize = 2;

/// The pass itself: configurations `followed` along `motion`, each starting nearest the
/// joints `starts` (whole turns apart from the IK's own angles only where a range is wider
/// than a turn).
fn follow<M: ArmModel, P: ToolMotion>(
    model: &M,
    motion: &P,
    cx: &Context,
    followed: &[usize],
    starts: &[[f64; DOF]],
    progress: Option<fn(usize, usize)>,
) -> Vec<Track> {
    let (n, duration, count) = (cx.n, motion.duration(), model.configuration_count());
    let mut tracks: Vec<Track> = followed
        .iter()
        .map(|&c| Track::new(c, n, cx.keep))
        .collect();
    if !(duration > 0.0 && duration.is_finite()) {
        for tr in &mut tracks {
            tr.fail(0.0, Reason::Duration(duration));
        }
    }
    let mut hints = vec![[0.0; DOF]; count];
    for (&c, s) in followed.iter().zip(starts) {
        hints[c] = *s;
    }
    let placeholder = IkError::NoConvergence {
        iterations: 0,
        residual: f64::INFINITY,
    };
    let mut out: Vec<Solution> = vec![Err(placeholder); count];
    let every = (n / 100).max(1);
    // per sample, the paths that passed the checks before the dynamics: branch, and the
    // dynamics' inputs (the joints' values, rates and accelerations) and outputs
    let live = tracks.len();
    let mut branches = vec![0; live];
    let (mut qv, mut qd, mut qdd, mut m) = (
        vec![[0.0; DOF]; live],
        vec![[0.0; DOF]; live],
        vec![[0.0; DOF]; live],
        vec![[0.0; DOF]; live],
    );
    for k in 0..n {
        if let Some(report) = progress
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
        // The IK on both sides of t, built once per sample for the paths that need it
        // (rare): those exactly on the wrist singularity, and those next to it (|q5| ≲
        // 1e-7), where the IK's outer wrist rates are ill-conditioned and it reports the
        // wrist singular. Their sample is rebuilt from both sides.
        let mut sides: Option<Sides> = None;
        let mut due = 0;
        for tr in tracks.iter_mut().filter(|tr| tr.failed.is_none()) {
            let twin = cx.twins[tr.branch];
            // the joints are written where the dynamics reads them, and checked there
            let j = due;
            let mut q = (&mut qv[j], &mut qd[j], &mut qdd[j]);
            let mut chosen = tr.choose(cx, k, &out, &mut q);
            let rebuild_at = match &chosen {
                Ok(_) if singular::on_singularity(&out, tr.branch, twin, &hints[tr.branch]) => {
                    Some((joined((q.0, q.1, q.2)), q.1[4], false))
                }
                Err(Reason::Ik(IkError::Singular {
                    boundary: Boundary::Wrist,
                    ..
                })) if k > 0 => Some((tr.prev.map(Jet::constant), tr.prev_rate[4], false)),
                // the wrist point next to axis 1 of an arm without shoulder offset (joint
                // 1's rates grow as the distance shrinks): rebuilt from both sides, where
                // the path may go on in the shoulder twin
                Err(Reason::Ik(IkError::Singular {
                    boundary: Boundary::Shoulder,
                    ..
                })) if k > 0 => {
                    let speed = pose
                        .position
                        .map(|x| x.d1 * x.d1)
                        .iter()
                        .sum::<f64>()
                        .sqrt();
                    Some((tr.prev.map(Jet::constant), speed, true))
                }
                _ => None,
            };
            if let Some((at, rate, shoulder)) = rebuild_at {
                let s = sides.get_or_insert_with(|| match shoulder {
                    false => Sides::evaluate(model, motion, t, rate, &hints),
                    true => Sides::evaluate_shoulder(model, motion, t, rate, &hints),
                });
                let previous = (k > 0).then_some(&tr.prev);
                if let Some((rebuilt, b)) = s.rebuild(tr.branch, &cx.twins, previous, &at, shoulder)
                {
                    split_into(&mut q, &rebuilt);
                    chosen = Ok(b);
                }
            }
            let b = match chosen {
                Ok(b) => b,
                Err(reason) => {
                    tr.fail(t, reason);
                    continue;
                }
            };
            match tr.check(model, cx, k, (q.0, q.1, q.2)) {
                Ok(()) => {
                    branches[j] = b;
                    due += 1;
                }
                Err(reason) => tr.fail(t, reason),
            }
        }
        // the dynamics of every path that passed the checks, at once (on SIMD lanes in
        // generated code); then the checks of the drive values, and the sums
        model.inverse_dynamics_many(t, &qv[..due], &qd[..due], &qdd[..due], &mut m[..due]);
        let passed = tracks.iter_mut().filter(|tr| tr.failed.is_none());
        for (j, tr) in passed.enumerate() {
            let state = (&qv[j], &qd[j], &qdd[j]);
            if let Err(reason) = tr.step(model, cx, k, t, state, branches[j], &m[j]) {
                tr.fail(t, reason);
            }
        }
    }
    tracks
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
