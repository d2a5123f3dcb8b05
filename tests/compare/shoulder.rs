//! Motions through the shoulder singularity of an arm without shoulder offset (the ABB
//! IRB 2400's geometry, `tests/data/irb2400_over_base.toml`): where the wrist point crosses
//! axis 1, each configuration's joint 1 turns by a half turn, and the path — joint 1 still
//! — goes on in the shoulder twin; along the axis joint 1 keeps the hint's value; a line
//! beside the axis, where joint 1 must swing round it, is singular at the shoulder.

use super::*;
use std::f64::consts::PI;

kidym::model!("tests/data/irb2400_over_base.toml");
use irb2400_over_base as irb;

/// The difference of two angles, moved into (−π, π].
fn angle(d: f64) -> f64 {
    (d + PI).rem_euclid(2.0 * PI) - PI
}

/// The quaternion `b` with the sign nearest to `a` (value, rate, acceleration).
fn same_sign(a: &[Jet; 4], b: &[Jet; 4]) -> [Jet; 4] {
    let dot: f64 = (0..4).map(|i| a[i].v * b[i].v).sum();
    if dot < 0.0 { b.map(|x| -x) } else { *b }
}

/// The largest error of the forward kinematics of a configuration's joint laws (on jets:
/// position, velocity, acceleration and the orientation's) against the tool law itself,
/// over every sample: (values, rates, accelerations).
fn fk_follows<P: kidym::runtime::motion::ToolMotion>(
    k: &kidym::compare::Configuration,
    motion: &P,
    n: usize,
) -> [f64; 3] {
    let s = k.samples.as_ref().expect("the samples are kept");
    let mut worst = [0.0f64; 3];
    for j in 0..n {
        let t = quadrature::sample_time(j, n, motion.duration());
        let q: [Jet; 6] =
            std::array::from_fn(|i| Jet::new(s.q[6 * j + i], s.qd[6 * j + i], s.qdd[6 * j + i]));
        let fk = irb::forward_kinematics(&q);
        let want = motion.pose(Jet::variable(t)).unwrap();
        let o = same_sign(&want.orientation, &fk.orientation);
        let pairs = (0..3)
            .map(|i| (fk.position[i], want.position[i]))
            .chain((0..4).map(|i| (o[i], want.orientation[i])));
        for (a, b) in pairs {
            worst[0] = worst[0].max((a.v - b.v).abs());
            worst[1] = worst[1].max((a.d1 - b.d1).abs());
            worst[2] = worst[2].max((a.d2 - b.d2).abs());
        }
    }
    worst
}

fn options(n: usize) -> Options {
    Options {
        samples: n,
        keep_samples: true,
        ..Options::default()
    }
}

/// The largest relative balance residual of the feasible configurations.
fn worst_balance(c: &Comparison) -> f64 {
    c.configurations
        .iter()
        .filter_map(|k| k.measures.as_ref())
        .map(|m| m.balance_residual().abs() / m.energy_absolute)
        .fold(0.0, f64::max)
}

/// A joint law whose wrist point crosses axis 1 (joint 1 still, the arm swinging in its
/// plane), at a sample (its middle) and between samples: every configuration carries it out,
/// crossing into its shoulder twin once, and the one that starts on the law recovers the law
/// itself — values, rates and accelerations — and its work.
#[test]
fn a_joint_law_across_axis_1_is_recovered_through_the_shoulder_twin() {
    // a joint vector with the wrist point on axis 1: the IK of a pose on it (the tool's z up,
    // so the wrist point is c4 below the tool)
    let on_axis = Pose {
        position: [0.0, 0.0, 1.0],
        orientation: [1.0, 0.0, 0.0, 0.0],
    };
    let m = irb::ik_all(&on_axis, &[[0.3, 0.0, 0.0, 0.0, 0.0, 0.0]; 8])[0].unwrap();
    assert_eq!(m[0], 0.3);
    let delta = [0.0, 0.3, 0.1, 0.2, 0.15, -0.25];
    let (duration, n) = (2.0, 1001);
    // (before, after): the crossing at s = 0.5, the middle sample, and at s = 0.35
    for (before, after) in [(1.0, 1.0), (0.7, 1.3)] {
        let a: [f64; 6] = std::array::from_fn(|i| m[i] - before * delta[i]);
        let b: [f64; 6] = std::array::from_fn(|i| m[i] + after * delta[i]);
        let motion = FnMotion::new(duration, move |t| {
            irb::forward_kinematics(&law(a, b, duration, t))
        });
        let c = compare(&irb::Model, &motion, &options(n));
        let table = report::table(&c);
        for k in &c.configurations {
            assert!(k.infeasible.is_none(), "{table}");
            assert_eq!(k.crossings.len(), 1, "{}: {:?}", k.name, k.crossings);
            assert_eq!(k.crossings[0].singularity, Boundary::Shoulder);
            let fk = fk_follows(k, &motion, n);
            assert!(
                fk[0] < 1e-12 && fk[1] < 1e-9 && fk[2] < 1e-6,
                "{}: FK of the joint laws is off the tool law by {fk:?}",
                k.name
            );
        }
        // the configuration starting on the law follows it
        let k = c
            .configurations
            .iter()
            .find(|k| {
                let s = k.samples.as_ref().unwrap();
                (0..6).all(|i| angle(s.q[i] - a[i]).abs() < 1e-9)
            })
            .unwrap_or_else(|| panic!("no configuration starts on the law\n{table}"));
        let s = k.samples.as_ref().unwrap();
        let mut worst = [0.0f64; 3];
        let mut powers = Vec::with_capacity(n);
        for j in 0..n {
            let t = quadrature::sample_time(j, n, duration);
            let q = law(a, b, duration, Jet::variable(t));
            for (i, x) in q.iter().enumerate() {
                worst[0] = worst[0].max(angle(s.q[6 * j + i] - x.v).abs());
                worst[1] = worst[1].max((s.qd[6 * j + i] - x.d1).abs());
                worst[2] = worst[2].max((s.qdd[6 * j + i] - x.d2).abs());
            }
            let qv = q.map(|x| x.v);
            let (qd, qdd) = (q.map(|x| x.d1), q.map(|x| x.d2));
            let drive = irb::inverse_dynamics(t, &qv, &qd, &qdd);
            powers.push((0..6).map(|i| drive[i] * qd[i]).sum::<f64>());
        }
        assert!(
            worst[0] < 1e-9 && worst[1] < 1e-8 && worst[2] < 1e-5,
            "{}: off the law by {worst:?}",
            k.name
        );
        let work = k.measures.as_ref().unwrap().total_work;
        let exact = quadrature::simpson(&powers, duration / (n - 1) as f64);
        assert!(
            (work - exact).abs() < 1e-9 * exact.abs().max(1.0),
            "{work} vs {exact}"
        );
        let r = worst_balance(&c);
        assert!(r < 1e-10, "balance residual {r:e}");
    }
}

/// The model's straight line exactly over the base (`over`, the tool pointing down) and a
/// diagonal one turning the tool (`turning`), through the compare API: every configuration
/// is feasible, crossing into its shoulder twin once, joint 1 never moves, the forward
/// kinematics of its joint laws is the tool law, and the work–energy balance holds.
#[test]
fn lines_over_the_base_carry_on_in_the_shoulder_twins() {
    let n = 1001;
    for name in ["over", "turning"] {
        let motion = irb::motion(name).unwrap();
        let c = compare(&irb::Model, &motion, &options(n));
        let table = report::table(&c);
        for k in &c.configurations {
            assert!(k.infeasible.is_none(), "{name}\n{table}");
            assert_eq!(k.crossings.len(), 1, "{name} {}: {:?}", k.name, k.crossings);
            let x = &k.crossings[0];
            assert_eq!(x.singularity, Boundary::Shoulder);
            assert!((x.time - 1.0).abs() < 0.0025, "{name}: {x:?}");
            // the twin: the other shoulder
            let (from, into) = (&k.name, &c.configuration_names[x.branch]);
            assert_ne!(from[..1], into[..1], "{name}: {from} into {into}");
            let s = k.samples.as_ref().unwrap();
            let q1 = (0..n).map(|j| angle(s.q[6 * j] - s.q[0]).abs());
            assert!(
                q1.fold(0.0, f64::max) < 1e-12,
                "{name} {}: joint 1 moves",
                k.name
            );
            let fk = fk_follows(k, &motion, n);
            assert!(
                fk[0] < 1e-12 && fk[1] < 1e-9 && fk[2] < 1e-6,
                "{name} {}: FK of the joint laws is off the tool law by {fk:?}",
                k.name
            );
        }
        let r = worst_balance(&c);
        assert!(r < 1e-10, "{name}: balance residual {r:e}\n{table}");
    }
}

/// Up and down along axis 1: joint 1 keeps the value it started with (the IK's hint), no
/// crossing. A line 0.1 mm beside the axis: joint 1 would swing by a half turn within
/// ~0.2 ms, rates above 1e3 rad/s, so every configuration is singular at the shoulder
/// there (the sides of its sample do not agree), not carried through.
#[test]
fn along_the_axis_joint_1_stays_and_beside_it_the_rates_blow_up() {
    let n = 1001;
    let along = irb::motion("along").unwrap();
    let c = compare(&irb::Model, &along, &options(n));
    for k in &c.configurations {
        assert!(k.infeasible.is_none(), "{}", report::table(&c));
        assert!(k.crossings.is_empty());
        let s = k.samples.as_ref().unwrap();
        assert!((0..n).all(|j| s.q[6 * j] == s.q[0] && s.qd[6 * j] == 0.0));
        let fk = fk_follows(k, &along, n);
        assert!(fk[0] < 1e-12 && fk[1] < 1e-9 && fk[2] < 1e-6, "{fk:?}");
    }
    assert!(worst_balance(&c) < 1e-11, "{:e}", worst_balance(&c));
    let beside = irb::motion("beside").unwrap();
    let c = compare(&irb::Model, &beside, &options(n));
    for k in &c.configurations {
        match &k.infeasible {
            Some(kidym::compare::Infeasibility {
                time,
                reason:
                    Reason::Ik(IkError::Singular {
                        boundary: Boundary::Shoulder,
                        ..
                    }),
            }) => assert!((time - 1.0).abs() < 0.01, "{time}"),
            other => panic!("{}: {other:?}", k.name),
        }
    }
}

/// A diagonal line with the tool tilted whose wrist point misses axis 1 by 2.4 mm (`near`):
/// joint 1 swings round the axis at ~280 rad/s, its drive at ~2e5 N·m, within a few
/// samples. Neither the jump nor the kink check sees it, as the joint values are nearly
/// resolved; the power is not: with 1001 samples the work–energy balance misses by ~7 % of
/// the absolute energy (by 4e-4 with 2001), where a resolved motion's misses by ~1e-10. Every
/// configuration says so (unresolved, at joint 1, at the swing), with a number of samples
/// that resolves it — and with that many every configuration is feasible and balances.
#[test]
fn a_swing_round_axis_1_faster_than_the_samples_is_unresolved() {
    let near = irb::motion("near").unwrap();
    let mut suggested = 0;
    for n in [1001, 2001] {
        let c = compare(&irb::Model, &near, &options(n));
        let table = report::table(&c);
        for k in &c.configurations {
            let Some(kidym::compare::Infeasibility {
                time,
                reason:
                    Reason::Unresolved {
                        coordinate,
                        residual,
                        energy,
                        samples,
                        ..
                    },
            }) = &k.infeasible
            else {
                panic!("{n} samples, {}: {:?}\n{table}", k.name, k.infeasible);
            };
            assert_eq!(coordinate, "q1", "{table}");
            assert!((time - 0.99).abs() < 0.01, "{time}");
            let ratio = residual.abs() / energy;
            assert!(ratio > 1e-4, "{n} samples: {ratio:e}");
            assert!(*samples > n && samples % 2 == 1, "{samples}");
            // the laws are kept up to the sample before the swing
            let kept = k.samples.as_ref().unwrap().len();
            assert_eq!(kept, (time / c.step()).round() as usize, "{time}");
            if n == 1001 {
                suggested = suggested.max(*samples);
            }
        }
        assert!(
            table.contains("samples do not resolve the motion"),
            "{table}"
        );
        assert_eq!(c.selection, Selection::NoneFeasible);
        // without the balance check, what was reported before: feasible everywhere
        let unchecked = Options {
            balance_tolerance: f64::INFINITY,
            ..options(n)
        };
        let c = compare(&irb::Model, &near, &unchecked);
        assert!(c.configurations.iter().all(|k| k.feasible()), "{n}");
    }
    let c = compare(&irb::Model, &near, &options(suggested));
    let table = report::table(&c);
    for k in &c.configurations {
        assert!(k.infeasible.is_none(), "{suggested} samples\n{table}");
        let rate = k.measures.as_ref().unwrap().peak_rate[0];
        assert!(rate > 250.0, "{}: joint 1 at {rate} rad/s", k.name);
    }
    let r = worst_balance(&c);
    assert!(
        r < 1e-10,
        "{suggested} samples: balance residual {r:e}\n{table}"
    );
}

/// The same through `kidym run`: the JSON's `reason` and `infeasible_at` and the HTML
/// report say it for every configuration, and the run fails (none feasible).
#[test]
fn kidym_run_says_the_swing_is_unresolved_in_the_json_and_the_html() {
    let html = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("near.html");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args([
            "run",
            "tests/data/irb2400_over_base.toml",
            "--motion",
            "near",
        ])
        .arg("--json")
        .arg("--html")
        .arg(&html)
        .output()
        .expect("the kidym binary runs");
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let configs = doc["configurations"].as_array().unwrap();
    assert_eq!(configs.len(), 8);
    for k in configs {
        assert_eq!(k["feasible"], false, "{k}");
        let reason = k["reason"].as_str().unwrap();
        assert!(
            reason.starts_with("the samples do not resolve the motion")
                && reason.contains("worst at q1")
                && reason.contains("--samples 194"),
            "{reason}"
        );
        let at = k["infeasible_at"].as_f64().unwrap();
        assert!((at - 0.99).abs() < 0.01, "{at}");
    }
    let page = std::fs::read_to_string(&html).unwrap();
    // each configuration's reason, in its data and in the terminal table the page shows
    let said = page
        .matches("the samples do not resolve the motion")
        .count();
    assert_eq!(said, 16);
}

/// `kidym run` (the interpreter) on the line over the base: every configuration feasible,
/// crossing axis 1 into the other shoulder, and the same JSON document, bit for bit, as
/// the comparison of the generated model.
#[test]
fn kidym_run_carries_the_line_over_the_base_out_in_every_configuration() {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args([
            "run",
            "tests/data/irb2400_over_base.toml",
            "--motion",
            "over",
        ])
        .arg("--json")
        .output()
        .expect("the kidym binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let cli = String::from_utf8(o.stdout).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&cli).unwrap();
    let configs = doc["configurations"].as_array().unwrap();
    assert_eq!(configs.len(), 8);
    for k in configs {
        assert_eq!(k["feasible"], true, "{k}");
        let x = k["crossings"].as_array().unwrap();
        assert_eq!(x.len(), 1, "{k}");
        assert_eq!(x[0]["singularity"], "shoulder");
    }
    let options = Options {
        label: Some("over".to_string()),
        ..Options::default()
    };
    let generated = compare(&irb::Model, &irb::motion("over").unwrap(), &options);
    assert_eq!(cli, report::json(&generated));
}
