//! Where the path meets a singular boundary or the motion misbehaves: a sample exactly on
//! the wrist singularity keeps the joint laws and the work exact; a kink between samples
//! (a corner in the tool law, the stretched elbow touched) and a motion without a finite
//! pose are infeasible for that reason.

use super::*;
use std::f64::consts::PI;

/// The work of the drives along the joint law itself, by Simpson's rule on `n` samples:
/// the number the comparison must reproduce when its IK recovers the law.
fn law_work(a: [f64; 6], b: [f64; 6], duration: f64, n: usize) -> f64 {
    let h = duration / (n - 1) as f64;
    let powers: Vec<f64> = (0..n)
        .map(|k| {
            let t = kidym::runtime::quadrature::sample_time(k, n, duration);
            let q = law(a, b, duration, Jet::variable(t));
            let m =
                welder::inverse_dynamics(t, &q.map(|x| x.v), &q.map(|x| x.d1), &q.map(|x| x.d2));
            (0..6).map(|i| m[i] * q[i].d1).sum()
        })
        .collect();
    quadrature::simpson(&powers, h)
}

/// The difference of two angles, moved into (−π, π].
fn angle(d: f64) -> f64 {
    (d + PI).rem_euclid(2.0 * PI) - PI
}

/// The configuration whose first sample is the joint vector `a` (to `tol`, modulo turns).
fn starting_at<'c>(c: &'c Comparison, a: &[f64; 6], tol: f64) -> &'c kidym::compare::Configuration {
    c.configurations
        .iter()
        .find(|k| {
            k.samples
                .as_ref()
                .is_some_and(|s| (0..6).all(|i| angle(s.q[i] - a[i]).abs() < tol))
        })
        .unwrap_or_else(|| panic!("the law's configuration is feasible:\n{}", report::table(c)))
}

#[test]
fn a_sample_on_the_wrist_singularity_keeps_the_joint_laws_and_the_work_exact() {
    // q5 = 0.3 − 0.6 s crosses zero at the middle sample while q4 and q6 turn; on the
    // singularity the pose fixes only q4 + q6, so that sample is rebuilt from both sides
    let (a, b) = (
        [0.2, -0.6, 1.0, 0.4, 0.3, -0.2],
        [0.3, -0.5, 1.1, 0.9, -0.3, 0.4],
    );
    let (duration, n) = (2.0, 1001);
    let options = Options {
        samples: n,
        keep_samples: true,
        ..Options::default()
    };
    let c = compare(&welder::Model, &joint_motion(a, b, duration), &options);
    let k = starting_at(&c, &a, 1e-9);
    assert_eq!(k.crossings.len(), 1, "{:?}", k.crossings);
    assert_eq!(k.crossings[0].time, 1.0);
    let s = k.samples.as_ref().unwrap();
    assert_eq!(s.len(), n);
    let mut worst = [0.0_f64; 3];
    for j in 0..n {
        let q = law(a, b, duration, Jet::variable(c.time(j)));
        for (i, x) in q.iter().enumerate() {
            worst[0] = worst[0].max(angle(s.q[6 * j + i] - x.v).abs());
            worst[1] = worst[1].max((s.qd[6 * j + i] - x.d1).abs());
            worst[2] = worst[2].max((s.qdd[6 * j + i] - x.d2).abs());
        }
    }
    eprintln!("on the singularity: joint laws off by {worst:?} (value, rate, acceleration)");
    // values and rates as exact as the IK's next to the singularity; accelerations there
    // lose digits as 1/q5² on every sample near it, the rebuilt one included
    assert!(
        worst[0] < 7e-13 && worst[1] < 4e-10 && worst[2] < 4e-7,
        "joint laws off by {worst:?} (value, rate, acceleration)"
    );
    let got = k.measures.as_ref().unwrap().total_work;
    let want = law_work(a, b, duration, n);
    eprintln!(
        "on the singularity: total work {got} J, the law's {want} J, off by {:e}",
        got - want
    );
    assert!(
        (got - want).abs() < 1.5e-12,
        "total work {got} J, the law's {want} J"
    );
}

/// The start of the welder's tour, as a pose on jets, moved by `shift` along x.
fn shifted_start(shift: Jet) -> Pose<Jet> {
    let p = welder::forward_kinematics(&TOUR.0);
    Pose {
        position: [
            shift + p.position[0],
            Jet::constant(p.position[1]),
            Jet::constant(p.position[2]),
        ],
        orientation: p.orientation.map(Jet::constant),
    }
}

/// Every configuration is infeasible by a kink at the first sample after `at`.
fn all_kinks(c: &Comparison, at: f64) {
    let h = c.time(1);
    for k in &c.configurations {
        let why = k
            .infeasible
            .as_ref()
            .unwrap_or_else(|| panic!("{} is feasible:\n{}", k.name, report::table(c)));
        assert!(
            matches!(why.reason, Reason::Kink { .. }) && why.time > at && why.time <= at + h,
            "{}: {why}",
            k.name
        );
    }
}

#[test]
fn a_corner_in_the_tool_law_between_samples_is_a_kink() {
    let corner = 1.0003;
    let m = FnMotion::new(2.0, move |t: Jet| shifted_start((t - corner).abs() * 0.05));
    let c = compare(&welder::Model, &m, &Options::default());
    all_kinks(&c, corner);
    // the same tool law without the corner is feasible everywhere
    let smooth = FnMotion::new(2.0, move |t: Jet| shifted_start((t - corner) * 0.05));
    let c = compare(&welder::Model, &smooth, &Options::default());
    assert!(
        c.configurations.iter().all(|k| k.infeasible.is_none()),
        "{}",
        report::table(&c)
    );
}

/// The elbow angle at which the arm is stretched at the tour's start: the wrist point
/// furthest from joint 2's axis (golden-section search on the forward kinematics).
fn stretched_elbow() -> f64 {
    let reach = |q3: f64| {
        let mut q = TOUR.0;
        q[2] = q3;
        let p = welder::body_poses(&q);
        let (s, w) = (p[1].position, p[4].position);
        -((0..3).map(|i| (w[i] - s[i]).powi(2)).sum::<f64>())
    };
    let coarse = (0..720)
        .map(|i| -PI + i as f64 * PI / 360.0)
        .min_by(|&x, &y| reach(x).total_cmp(&reach(y)))
        .unwrap();
    let (mut lo, mut hi) = (coarse - PI / 360.0, coarse + PI / 360.0);
    let g = (5.0_f64.sqrt() - 1.0) / 2.0;
    for _ in 0..200 {
        let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if reach(x1) < reach(x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn touching_the_stretched_elbow_between_samples_is_a_kink() {
    // the joint law runs straight through the stretched elbow at t = 1.0003 s, between two
    // samples: the tool touches the reach's boundary and comes back, so every configuration's
    // elbow bounces off it — its rate flips sign, which takes an impulsive moment
    let stretched = stretched_elbow();
    let at = 1.0003;
    let m = FnMotion::new(2.0, move |t: Jet| {
        let mut q = TOUR.0.map(Jet::constant);
        q[2] = (t - at) * 0.3 + stretched;
        welder::forward_kinematics(&q)
    });
    let c = compare(&welder::Model, &m, &Options::default());
    all_kinks(&c, at);
}

#[test]
fn a_motion_without_a_finite_pose_is_reported_as_such() {
    // a law that is not a number from t = 1.2 s, and one whose rate is infinite at t = 0
    let broken = FnMotion::new(2.0, |t: Jet| {
        let mut p = shifted_start(t * 0.01);
        if t.v >= 1.2 {
            p.position[1] = Jet::constant(f64::NAN);
        }
        p
    });
    let steep = FnMotion::new(2.0, |t: Jet| shifted_start(t.sqrt() * 0.01));
    for (c, from) in [
        (compare(&welder::Model, &broken, &Options::default()), 1.2),
        (compare(&welder::Model, &steep, &Options::default()), 0.0),
    ] {
        for k in &c.configurations {
            let why = k.infeasible.as_ref().expect("infeasible");
            assert_eq!(why.reason, Reason::Motion(IkError::NotFinite), "{}", k.name);
            assert!(why.time >= from && why.time < from + c.time(1), "{why}");
        }
        let table = report::table(&c);
        assert!(
            table.contains("the pose is not finite") && !table.contains("NaN"),
            "{table}"
        );
    }
}

#[test]
fn a_motion_from_the_straight_wrist_without_the_twin_configurations() {
    // The model without the wrist-flipped configurations: a branch alone on the
    // singularity (the IK takes q4 from the hint) is rebuilt too, from the side inside the
    // motion (at δ and 2δ, Richardson). q5 leaves the straight wrist at ±0.3 rad/s while
    // the other joints follow a rest-to-rest law.
    let kept: String = welder_text()
        .lines()
        .filter(|l| !l.contains("wrist = \"flip\""))
        .map(|l| format!("{l}\n"))
        .collect();
    let model = interpret(&kept);
    assert_eq!(model.configuration_count(), 4);
    let duration = 2.0;
    let (a, b) = (
        [0.2, -0.6, 1.0, 0.4, 0.0, -0.2],
        [0.3, -0.5, 1.1, 0.9, 0.0, 0.4],
    );
    let mut followed = 0;
    for rate in [0.3, -0.3] {
        let joints = move |t: Jet| {
            let mut q = law(a, b, duration, t);
            q[4] = t * rate;
            q
        };
        let motion = FnMotion::new(duration, move |t: Jet| {
            welder::forward_kinematics(&joints(t))
        });
        let options = Options {
            keep_samples: true,
            ..Options::default()
        };
        let c = compare(&model, &motion, &options);
        let end = joints(Jet::variable(duration));
        let matches = |s: &kidym::compare::Samples| {
            let last = &s.q[6 * (s.len() - 1)..];
            s.len() == c.samples && (0..6).all(|i| angle(last[i] - end[i].v).abs() < 1e-9)
        };
        // the law itself, or its wrist twin if its own branch is one of those left out
        let Some(k) = c
            .configurations
            .iter()
            .find(|k| k.samples.as_ref().is_some_and(matches))
        else {
            continue;
        };
        followed += 1;
        assert!(k.infeasible.is_none(), "{}", report::table(&c));
        let s = k.samples.as_ref().unwrap();
        let q = joints(Jet::variable(0.0));
        for (i, x) in q.iter().enumerate() {
            assert!(
                angle(s.q[i] - x.v).abs() < 1e-9,
                "q{} at t = 0: {}",
                i + 1,
                s.q[i]
            );
            // one-sided: rates to O(δ³) with δ = 3.3e-3 s (1.8e-7 rad/s measured for q4)
            assert!(
                (s.qd[i] - x.d1).abs() < 1e-6,
                "q{} rate at t = 0: {}",
                i + 1,
                s.qd[i]
            );
        }
    }
    assert_eq!(
        followed, 1,
        "the law is in exactly one of the kept branches"
    );
}

#[test]
fn a_sample_next_to_the_wrist_singularity_is_rebuilt_too() {
    // q5 = 2e-9 rad at the middle sample (not 0): the IK's outer wrist rates there are
    // ill-conditioned (beyond 1e3 rad/s) and it reports the wrist singular; the path goes
    // through and the sample is rebuilt from both sides like one on the singularity
    let (a, b) = (
        [0.2, -0.6, 1.0, 0.4, 0.3, -0.2],
        [0.3, -0.5, 1.1, 0.9, -0.3, 0.4],
    );
    let duration = 2.0;
    let joints = move |t: Jet| {
        let mut q = law(a, b, duration, t);
        q[4] = q[4] + 2e-9;
        q
    };
    let motion = FnMotion::new(duration, move |t: Jet| {
        welder::forward_kinematics(&joints(t))
    });
    let middle = welder::ik_all(&motion.pose_jet(Jet::variable(1.0)), &[[0.0; 6]; 8]);
    assert!(
        middle.iter().any(|r| matches!(
            r,
            Err(IkError::Singular {
                boundary: Boundary::Wrist,
                ..
            })
        )),
        "{middle:?}"
    );
    let options = Options {
        keep_samples: true,
        ..Options::default()
    };
    let c = compare(&welder::Model, &motion, &options);
    let k = starting_at(&c, &a, 1e-8);
    assert!(k.infeasible.is_none(), "{}", report::table(&c));
    assert_eq!(k.crossings.len(), 1, "{:?}", k.crossings);
    let s = k.samples.as_ref().unwrap();
    let mut worst = [0.0_f64; 2];
    for j in 0..s.len() {
        let q = joints(Jet::variable(c.time(j)));
        for (i, x) in q.iter().enumerate() {
            worst[0] = worst[0].max(angle(s.q[6 * j + i] - x.v).abs());
            worst[1] = worst[1].max((s.qd[6 * j + i] - x.d1).abs());
        }
    }
    assert!(
        worst[0] < 1e-9 && worst[1] < 1e-7,
        "joint laws off by {worst:?}"
    );
}
