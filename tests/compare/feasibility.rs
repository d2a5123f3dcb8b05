//! Feasibility: the wrist singularity, joint ranges, rate limits, drive bounds, reach.

use super::*;

/// Where the joint law crosses `q5 = 0`: s(t) = 5/12 for q5 from 0.5 to −0.7.
#[test]
fn a_path_through_the_wrist_singularity_stays_continuous_in_the_twin_branch() {
    let a = [0.4, -0.6, 1.2, 0.4, 0.5, -0.5];
    let b = [0.9, -0.3, 0.7, 0.9, -0.7, 0.4];
    let duration = 2.0;
    let options = Options {
        keep_samples: true,
        configurations: Some(vec![0, 2]), // upper, upper_flip
        ..Options::default()
    };
    let m = joint_motion(a, b, duration);
    let c = compare(&welder::Model, &m, &options);
    // the time the law reaches q5 = 0, by bisection
    let (mut lo, mut hi) = (0.0, duration);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if law(a, b, duration, Jet::variable(mid))[4].v > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    for k in &c.configurations {
        assert!(k.feasible(), "{}: {:?}", k.name, k.infeasible);
        assert_eq!(k.crossings.len(), 1, "{}", k.name);
        let x = &k.crossings[0];
        assert!(
            x.time > lo && x.time - lo <= c.step() + 1e-12,
            "{} vs {lo}",
            x.time
        );
        assert_eq!(x.branch, welder::Model.wrist_twin(k.index).unwrap());
    }
    // the configuration the law starts in follows the law itself, through the singularity
    let start = c
        .configurations
        .iter()
        .find(|k| (k.samples.as_ref().unwrap().q[4] - 0.5).abs() < 1e-9)
        .expect("one configuration starts with q5 = 0.5");
    let s = start.samples.as_ref().unwrap();
    let mut worst = [0.0_f64; 3];
    for j in 0..s.len() {
        let q = law(a, b, duration, Jet::variable(c.time(j)));
        for (i, q) in q.iter().enumerate() {
            let d = [
                s.q[6 * j + i] - q.v,
                s.qd[6 * j + i] - q.d1,
                s.qdd[6 * j + i] - q.d2,
            ];
            for (w, d) in worst.iter_mut().zip(d) {
                *w = w.max(d.abs());
            }
        }
    }
    eprintln!("through the wrist singularity: |Δq|, |Δq̇|, |Δq̈| ≤ {worst:?}");
    assert!(
        worst[0] < 1e-9 && worst[1] < 1e-6 && worst[2] < 1e-3,
        "{worst:?}"
    );
    let text = report::table(&c);
    assert!(
        text.contains("continues in upper's branch at t = "),
        "{text}"
    );
}

#[test]
fn leaving_the_ranges_marks_just_that_configuration_infeasible_with_the_time() {
    // With a spherical wrist the reach margins (shoulder, elbow, wrist) depend on the pose
    // alone, so they are the same for every configuration; what one configuration alone can
    // leave is its joint ranges. Here, with q4 limited to [−190°, 175°], only
    // back_lower_flip's q4 (from −178° down to −270°) passes −190°; a turn over, it would
    // start at 182°, outside the range too. (The others fit, back_upper's 179°…182° a turn
    // down.)
    let limited = interpret(&welder_text().replacen(
        r#"q4 = { range = ["deg(-270)", "deg(270)"] }"#,
        r#"q4 = { range = ["deg(-190)", "deg(175)"] }"#,
        1,
    ));
    let (a, b) = (
        [0.4, -0.6, 1.2, 2.6, 0.9, -0.5],
        [0.6, -0.5, 1.0, 2.8, 1.1, 0.4],
    );
    let options = Options {
        keep_samples: true,
        ..Options::default()
    };
    let c = compare(&limited, &joint_motion(a, b, 2.0), &options);
    let bad: Vec<&str> = c
        .configurations
        .iter()
        .filter(|k| !k.feasible())
        .map(|k| k.name.as_str())
        .collect();
    assert_eq!(bad, ["back_lower_flip"], "{}", report::table(&c));
    let k = &c.configurations[position(&c, "back_lower_flip")];
    let why = k.infeasible.as_ref().unwrap();
    let (lo, _) = limited.range(3).unwrap();
    assert!((lo + 190f64.to_radians()).abs() < 1e-12);
    match &why.reason {
        Reason::Range {
            coordinate, value, ..
        } => assert!(coordinate == "q4" && *value < lo),
        r => panic!("{r:?}"),
    }
    assert!(why.time > 0.0 && why.time < 2.0);
    // no measures; the laws up to the sample before the range is left
    assert!(k.measures.is_none());
    let kept = k.samples.as_ref().unwrap().len();
    assert_eq!(c.time(kept), why.time);
    // the same motion without limits: the first sample beyond the range is at that time
    let free = compare(
        &interpret(&without_limits(&welder_text())),
        &joint_motion(a, b, 2.0),
        &options,
    );
    let s = free.configurations[k.index].samples.as_ref().unwrap();
    let first = (0..s.len()).find(|&j| s.q[6 * j + 3] < lo).unwrap();
    assert_eq!(why.time, free.time(first));
    let table = report::table(&c);
    assert!(
        table.contains(&format!(
            "back_lower_flip  infeasible at t = {} s: q4 = ",
            report::Sig(why.time)
        )),
        "{table}"
    );
    let json: serde_json::Value = serde_json::from_str(&report::json(&c)).unwrap();
    let j = &json["configurations"][k.index];
    assert_eq!(j["feasible"], false);
    assert!(j["reason"].as_str().unwrap().contains("leaves its range"));
    assert!(j["total_work"].is_null() && j["work"].is_null());
    assert!(close(&j["infeasible_at"], why.time));
}

#[test]
fn out_of_reach_for_all_is_none_feasible() {
    // the tour, with the torch pulled 1 m further out along x
    let duration = 2.0;
    let m = FnMotion::new(duration, move |t| {
        let mut p = welder::forward_kinematics(&law(TOUR.0, TOUR.1, duration, t));
        p.position[0] = p.position[0] + quintic(t, duration) * 1.0;
        p
    });
    let c = compare(&welder::Model, &m, &Options::default());
    assert_eq!(c.selection, Selection::NoneFeasible);
    let t0 = c.configurations[0].infeasible.as_ref().unwrap().time;
    assert!(t0 > 0.0 && t0 < duration);
    for k in &c.configurations {
        let why = k.infeasible.as_ref().unwrap();
        // the reach is the pose's: every configuration leaves it at the same sample
        assert_eq!(why.time, t0);
        assert!(
            matches!(
                why.reason,
                Reason::Ik(IkError::OutOfReach {
                    boundary: Boundary::Elbow,
                    by
                }) if by > 0.0 && by < 0.01
            ),
            "{:?}",
            why.reason
        );
    }
    let table = report::table(&c);
    assert!(table.contains("Selected: none — no configuration can carry the motion out"));
    assert!(table.contains("out of reach at the elbow by"));
    assert!(!table.contains("NaN"));
    let json: serde_json::Value = serde_json::from_str(&report::json(&c)).unwrap();
    assert!(json["selected"].is_null());
}

fn limited(extra: &str) -> Interpreted {
    interpret(&format!(
        "{}\n[limits]\n{extra}\n",
        without_limits(&welder_text())
    ))
}

#[test]
fn joint_ranges_rate_limits_and_drive_bounds_make_configurations_infeasible() {
    let free = compare(
        &interpret(&without_limits(&welder_text())),
        &tour(),
        &Options {
            keep_samples: true,
            ..Options::default()
        },
    );
    // (limits, its bound, the quantity it bounds at sample j, what the reason names)
    type Pick = fn(&kidym::compare::Samples, usize) -> f64;
    let cases: [(&str, f64, Pick, &str); 3] = [
        (
            "q2 = { range = [-2.7, 2.7] }",
            2.7,
            |s, j| s.q[6 * j + 1].abs(),
            "q2 = ",
        ),
        (
            "q6 = { rate = 0.9 }",
            0.9,
            |s, j| s.qd[6 * j + 5].abs(),
            "the rate of q6",
        ),
        (
            "M2 = { bound = 60 }",
            60.0,
            |s, j| s.drive[6 * j + 1].abs(),
            "M2 = ",
        ),
    ];
    for (limits, bound, pick, says) in cases {
        let c = compare(&limited(limits), &tour(), &Options::default());
        let mut infeasible = 0;
        for (k, f) in c.configurations.iter().zip(&free.configurations) {
            let s = f.samples.as_ref().unwrap();
            let first = (0..s.len()).find(|&j| pick(s, j) > bound);
            match (first, &k.infeasible) {
                (None, None) => {}
                (Some(j), Some(why)) => {
                    infeasible += 1;
                    assert_eq!(why.time, free.time(j), "{limits}: {}", k.name);
                    assert!(why.time > 0.0, "{limits}: {}", k.name);
                    let text = why.reason.to_string();
                    assert!(text.starts_with(says), "{limits}: {text}");
                    let right_kind = match &why.reason {
                        Reason::Range { coordinate, .. } => coordinate == "q2",
                        Reason::Rate { coordinate, .. } => coordinate == "q6",
                        Reason::Drive { drive, .. } => drive == "M2",
                        _ => false,
                    };
                    assert!(right_kind, "{limits}: {:?}", why.reason);
                }
                (first, why) => panic!("{limits}, {}: {first:?} vs {why:?}", k.name),
            }
        }
        eprintln!("{limits}: {infeasible} of 8 infeasible");
        assert!(infeasible > 0 && infeasible < 8, "{limits}: {infeasible}");
    }
}

#[test]
fn a_sample_exactly_on_the_wrist_singularity_and_a_straight_wrist_stay_feasible() {
    // q5 = 0.3 − 0.6 s: with 1001 samples the middle one (s = ½) lies exactly on q5 = 0;
    // and a motion that keeps the wrist straight (q5 ≡ 0) the whole time. On the
    // singularity q4 and q6 turn about one line: only q4 + q6 (value and rate) is the law's.
    for (a, b) in [
        (
            [0.2, -0.6, 1.0, 0.4, 0.3, -0.2],
            [0.3, -0.5, 1.1, 0.4, -0.3, -0.2],
        ),
        (
            [0.2, -0.6, 1.0, 0.4, 0.0, -0.2],
            [0.5, -0.4, 0.8, 0.4, 0.0, 0.3],
        ),
    ] {
        let duration = 2.0;
        let options = Options {
            keep_samples: true,
            ..Options::default()
        };
        let c = compare(&welder::Model, &joint_motion(a, b, duration), &options);
        let same = |s: &[f64]| {
            (0..6).all(|i| {
                if i == 3 || i == 5 {
                    true
                } else {
                    (s[i] - a[i]).abs() < 1e-9
                }
            }) && (s[3] + s[5] - a[3] - a[5]).abs() < 1e-9
        };
        let start = c
            .configurations
            .iter()
            .find(|k| k.samples.as_ref().is_some_and(|s| same(&s.q[..6])))
            .unwrap_or_else(|| {
                panic!(
                    "the law's configuration is feasible:\n{}",
                    report::table(&c)
                )
            });
        let s = start.samples.as_ref().unwrap();
        let mut worst = [0.0_f64; 2];
        for j in 0..s.len() {
            let q = law(a, b, duration, Jet::variable(c.time(j)));
            let singular = q[4].v.abs() < 1e-12;
            for i in 0..6 {
                let (got, want) = if singular && (i == 3 || i == 5) {
                    (
                        (
                            s.q[6 * j + 3] + s.q[6 * j + 5],
                            s.qd[6 * j + 3] + s.qd[6 * j + 5],
                        ),
                        (q[3].v + q[5].v, q[3].d1 + q[5].d1),
                    )
                } else {
                    ((s.q[6 * j + i], s.qd[6 * j + i]), (q[i].v, q[i].d1))
                };
                let dv = (got.0 - want.0 + std::f64::consts::PI)
                    .rem_euclid(2.0 * std::f64::consts::PI)
                    - std::f64::consts::PI;
                worst[0] = worst[0].max(dv.abs());
                worst[1] = worst[1].max((got.1 - want.1).abs());
            }
        }
        assert!(
            worst[0] < 1e-9 && worst[1] < 1e-6,
            "{worst:?}\n{}",
            report::table(&c)
        );
        let k = &c.configurations[start.index];
        assert!(k.crossings.len() <= 1, "{} crossings", k.crossings.len());
    }
}

/// A torch lowered and turned so that the wrist point enters the cylinder around axis 1
/// that the shoulder offset leaves out of reach: the rates blow up at the shoulder boundary
/// (about t = 0.61 s), and that is the reason given — not "too fast", and no numbers from
/// past it.
#[test]
fn nearing_the_shoulder_boundary_is_singular_at_the_shoulder() {
    let duration = 2.0;
    let m = FnMotion::new(duration, move |t| {
        let s = quintic(t, duration);
        let half = s * 0.25; // rz(0.5 s) ry(π): [0, −sin(a/2), cos(a/2), 0]
        Pose {
            position: [Jet::cst(0.6), Jet::cst(0.15), s * -0.1 + 0.3],
            orientation: [Jet::cst(0.0), -half.sin(), half.cos(), Jet::cst(0.0)],
        }
    });
    let c = compare(&welder::Model, &m, &Options::default());
    assert_eq!(c.selection, Selection::NoneFeasible);
    let mut at_shoulder = 0;
    for k in &c.configurations {
        let why = k.infeasible.as_ref().unwrap();
        match &why.reason {
            Reason::Ik(IkError::Singular {
                boundary: Boundary::Shoulder,
                ..
            }) => {
                assert!(why.time > 0.6 && why.time < 0.62, "{}", why.time);
                at_shoulder += 1;
            }
            // the configurations reaching over the back leave q2's range a little earlier
            Reason::Range { .. } => assert!(why.time < 0.61, "{}", why.time),
            other => panic!("{}: {other:?}", k.name),
        }
    }
    assert_eq!(at_shoulder, 6);
    let table = report::table(&c);
    assert!(table.contains("singular at the shoulder") && !table.contains("too fast"));
    assert!(!table.contains("NaN"));
}

#[test]
fn a_joint_with_a_range_wider_than_a_turn_starts_on_the_turn_that_fits() {
    // q4 (range ±270°) runs from −3.0 down to −5.5 rad: from the IK's start nearest zero,
    // −3.0, the path leaves the range at −4.71; a turn over, from 3.28 to 0.78, it fits
    let (a, b) = (
        [0.4, -0.6, 1.2, -3.0, 0.8, -0.5],
        [0.6, -0.4, 1.0, -5.5, 1.0, 0.2],
    );
    let turn = 2.0 * std::f64::consts::PI;
    let options = Options {
        keep_samples: true,
        ..Options::default()
    };
    let c = compare(&welder::Model, &joint_motion(a, b, 2.0), &options);
    let k = c
        .configurations
        .iter()
        .find(|k| {
            k.samples.as_ref().is_some_and(|s| {
                (0..6).all(|i| (s.q[i] - a[i] - if i == 3 { turn } else { 0.0 }).abs() < 1e-9)
            })
        })
        .unwrap_or_else(|| panic!("the law a turn over is followed:\n{}", report::table(&c)));
    assert!(k.infeasible.is_none(), "{}", report::table(&c));
    let s = k.samples.as_ref().unwrap();
    let last = &s.q[6 * (s.len() - 1)..];
    assert!((last[3] - (b[3] + turn)).abs() < 1e-9, "{last:?}");
    // a range no wider than a turn is not tried a turn over: q2 (±180°) leaving it stays
    // infeasible (`leaving_the_ranges_marks_just_that_configuration_infeasible_with_the_time`)
}

#[test]
fn sums_that_overflow_make_the_configuration_infeasible_not_infinite() {
    // an absurd upper-arm mass: every sample is finite, the work sums are not
    let heavy = interpret(&welder_text().replacen("mass = 17.4", "mass = 1e306", 1));
    let options = Options {
        configurations: Some(vec![0]),
        ..Options::default()
    };
    let c = compare(&heavy, &heavy.motion("spiral").unwrap(), &options);
    let k = &c.configurations[0];
    assert!(k.measures.is_none(), "{}", report::table(&c));
    let why = k.infeasible.as_ref().unwrap();
    assert!(
        matches!(&why.reason, Reason::NotFinite { quantity } if quantity.contains("overflows")),
        "{why}"
    );
    assert_eq!(c.selection, Selection::NoneFeasible);
    let table = report::table(&c);
    let bad = |w: &str| {
        matches!(
            w.trim_matches(|c| c == '(' || c == ')'),
            "inf" | "-inf" | "NaN"
        )
    };
    assert!(!table.split_whitespace().any(bad), "{table}");
}

/// The README's experiment ("The paper's experiment", docs/run.md): on the welder's spiral
/// exactly these six configurations are feasible. The two over-the-back ones with the elbow
/// up (`back_upper` and its wrist flip) swing q2 down past −180° near the end, at the same
/// sample (t = 3.744 s of 4 s), by 2.96e-4 rad; every other one stays in all its ranges, in
/// reach and off the singularities. The paper's criterion then picks `back_lower_flip`, and
/// energy drawn picks `upper`.
#[test]
fn the_spiral_s_feasible_set_is_exactly_the_readme_s() {
    let spiral = welder::motion("spiral").expect("the welder's spiral");
    let c = compare(&welder::Model, &spiral, &Options::default());
    let table = report::table(&c);
    let feasible: Vec<&str> = c
        .configurations
        .iter()
        .filter(|k| k.feasible())
        .map(|k| k.name.as_str())
        .collect();
    assert_eq!(
        feasible,
        [
            "upper",
            "lower",
            "upper_flip",
            "lower_flip",
            "back_lower",
            "back_lower_flip"
        ],
        "{table}"
    );
    for name in ["back_upper", "back_upper_flip"] {
        let k = &c.configurations[position(&c, name)];
        let why = k.infeasible.as_ref().unwrap();
        assert_eq!(report::Sig(why.time).to_string(), "3.744", "{name}");
        assert_eq!(why.time, c.time(936), "{name}: sample 936 of 1001");
        match &why.reason {
            Reason::Range {
                coordinate,
                value,
                range,
            } => {
                assert_eq!(coordinate, "q2", "{name}");
                let pi = std::f64::consts::PI;
                assert!((range.0 + pi).abs() < 1e-15 && (range.1 - pi).abs() < 1e-15);
                let by = range.0 - value;
                assert!((by - 2.95972e-4).abs() < 5e-10, "{name}: by {by:e}");
            }
            r => panic!("{name}: {r:?}"),
        }
    }
    let chosen = position(&c, "back_lower_flip");
    assert_eq!(c.selection, Selection::Chosen(chosen), "{table}");
    let w = |name: &str| {
        c.configurations[position(&c, name)]
            .measures
            .as_ref()
            .unwrap()
            .total_work
    };
    // lower beats upper by the paper's criterion (README: 1.34158 J vs −35.5271 J)
    assert!(w("lower").abs() < w("upper").abs());
    assert_eq!(report::Sig(w("back_lower_flip")).to_string(), "-0.627584");
    let by_energy = compare(
        &welder::Model,
        &spiral,
        &Options {
            criterion: Criterion::EnergyDrawn,
            ..Options::default()
        },
    );
    assert_eq!(
        by_energy.selection,
        Selection::Chosen(position(&c, "upper")),
        "{}",
        report::table(&by_energy)
    );
}
