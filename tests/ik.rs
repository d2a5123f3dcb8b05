//! Inverse kinematics derived from the model: FK∘IK = identity on random reachable poses,
//! eight distinct solutions, reach reported, the Robotics Toolbox's ikine_a pose for pose,
//! the three-point input, exact rates from jets, continuity through the wrist singularity,
//! Newton refinement for a wrist that misses Pieper's condition.

mod common;

use common::Rng;
use kidym::compiler::eval::Interpreted;
use kidym::runtime::ik::{Boundary, IkError, nearest};
use kidym::runtime::{Jet, Pose, Scalar};
use std::f64::consts::PI;

kidym::model!("models/puma560.toml");
kidym::model!("models/welder.toml");

/// Largest position error (m) and rotation-matrix entry error between two poses.
fn pose_error(a: &Pose<f64>, b: &Pose<f64>) -> (f64, f64) {
    let dp = (0..3)
        .map(|i| (a.position[i] - b.position[i]).abs())
        .fold(0.0, f64::max);
    let (ra, rb) = (a.rotation(), b.rotation());
    let dr = (0..9)
        .map(|k| (ra[k / 3][k % 3] - rb[k / 3][k % 3]).abs())
        .fold(0.0, f64::max);
    (dp, dr)
}

/// Largest difference of two joint vectors modulo 2π.
fn angle_distance(a: &[f64; 6], b: &[f64]) -> f64 {
    (0..6)
        .map(|i| {
            let d = (a[i] - b[i]).rem_euclid(2.0 * PI);
            d.min(2.0 * PI - d)
        })
        .fold(0.0, f64::max)
}

fn random_q(rng: &mut Rng, ranges: &[Option<(f64, f64)>; 6]) -> [f64; 6] {
    std::array::from_fn(|i| match ranges[i] {
        Some((lo, hi)) => rng.range(lo, hi),
        None => rng.range(-PI, PI),
    })
}

macro_rules! fk_ik_identity {
    ($m:ident) => {{
        let mut rng = Rng::new(33);
        let (mut worst_p, mut worst_r) = (0.0_f64, 0.0_f64);
        for _ in 0..10_000 {
            let q = random_q(&mut rng, &$m::RANGES);
            let pose = $m::forward_kinematics(&q);
            let sols = $m::ik_all(&pose, &[[0.0; 6]; 8]);
            let mut found = false;
            for (k, s) in sols.iter().enumerate() {
                let name = $m::CONFIGURATIONS[k];
                let s = s.unwrap_or_else(|e| panic!("{name} at q = {q:?}: {e}"));
                let (dp, dr) = pose_error(&$m::forward_kinematics(&s), &pose);
                assert!(dp < 1e-10 && dr < 1e-10, "{name} at q = {q:?}: FK(IK) off by {dp:e} m, {dr:e}");
                (worst_p, worst_r) = (worst_p.max(dp), worst_r.max(dr));
                found |= angle_distance(&s, &q) < 1e-8;
                // the solutions are distinct
                for (j, t) in sols.iter().enumerate().skip(k + 1) {
                    let t = t.unwrap();
                    assert!(angle_distance(&s, &t) > 1e-6, "{name} and {} coincide at q = {q:?}", $m::CONFIGURATIONS[j]);
                }
            }
            assert!(found, "the joint vector {q:?} the pose came from is not among its solutions");
        }
        eprintln!("{}: FK∘IK worst {worst_p:.1e} m, {worst_r:.1e} over 10 000 poses × 8 configurations", $m::NAME);
    }};
}

#[test]
fn puma560_fk_of_ik_is_the_pose_for_every_configuration() {
    fk_ik_identity!(puma560);
}

#[test]
fn welder_fk_of_ik_is_the_pose_for_every_configuration() {
    fk_ik_identity!(welder);
}

#[test]
fn one_configuration_function_equals_its_share_of_ik_all() {
    let mut rng = Rng::new(5);
    for _ in 0..200 {
        let q = random_q(&mut rng, &puma560::RANGES);
        let pose = puma560::forward_kinematics(&q);
        let all = puma560::ik_all(&pose, &[q; 8]);
        let singles = [
            puma560::ik_lun(&pose, &q),
            puma560::ik_luf(&pose, &q),
            puma560::ik_ldn(&pose, &q),
            puma560::ik_ldf(&pose, &q),
            puma560::ik_run(&pose, &q),
            puma560::ik_ruf(&pose, &q),
            puma560::ik_rdn(&pose, &q),
            puma560::ik_rdf(&pose, &q),
        ];
        for (a, s) in all.iter().zip(&singles) {
            let (a, s) = (a.unwrap(), s.unwrap());
            assert!(angle_distance(&a, &s) < 1e-12);
        }
    }
}

#[test]
fn poses_out_of_reach_are_reported_for_every_configuration() {
    let mut rng = Rng::new(8);
    for _ in 0..1000 {
        // 2.5 to 4 m from the base: beyond both arms' reach
        let dir = [
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        ];
        let n = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
        let r = rng.range(2.5, 4.0);
        let pose = Pose {
            position: dir.map(|d| d / n * r),
            orientation: [0.5, 0.5, 0.5, 0.5],
        };
        for s in puma560::ik_all(&pose, &[[0.0; 6]; 8])
            .iter()
            .chain(welder::ik_all(&pose, &[[0.0; 6]; 8]).iter())
        {
            match s {
                Err(IkError::OutOfReach { by, .. }) => assert!(*by > 0.0),
                other => panic!("{pose:?} gave {other:?}"),
            }
        }
    }
    // The wrist point on axis 1 of the PUMA: inside the cylinder of its shoulder offset.
    let pose = Pose {
        position: [0.0, 0.0, 1.0],
        orientation: [1.0, 0.0, 0.0, 0.0],
    };
    for s in puma560::ik_all(&pose, &[[0.0; 6]; 8]) {
        match s {
            Err(IkError::OutOfReach {
                boundary: Boundary::Shoulder,
                by,
            }) => assert!((by - 0.15005).abs() < 1e-9, "{by}"),
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn puma560_equals_robotics_toolbox_ikine_a_for_every_configuration() {
    // tests/data/puma560_rtb_ikine_a.csv: RTB 1.5.0's ikine_a for 100 poses × 8 letters;
    // the poses are rows of puma560_rtb_fkine.csv (see tests/data/README.md).
    let fk: Vec<Vec<f64>> = csv::Reader::from_path("tests/data/puma560_rtb_fkine.csv")
        .unwrap()
        .records()
        .map(|r| r.unwrap().iter().map(|c| c.parse().unwrap()).collect())
        .collect();
    let mut n = 0;
    let mut worst = 0.0_f64;
    for r in csv::Reader::from_path("tests/data/puma560_rtb_ikine_a.csv")
        .unwrap()
        .records()
    {
        let r = r.unwrap();
        let row = &fk[r[0].parse::<usize>().unwrap()];
        let want: Vec<f64> = (2..8).map(|i| r[i].parse().unwrap()).collect();
        let pose = Pose {
            position: [row[6], row[7], row[8]],
            orientation: [row[18], row[19], row[20], row[21]],
        };
        let k = puma560::CONFIGURATIONS
            .iter()
            .position(|c| *c == &r[1])
            .unwrap();
        let got = puma560::ik_all(&pose, &[[0.0; 6]; 8])[k].unwrap();
        let d = angle_distance(&got, &want);
        assert!(
            d < 1e-9,
            "pose {} config {}: {got:?} vs RTB {want:?}",
            &r[0],
            &r[1]
        );
        worst = worst.max(d);
        n += 1;
    }
    assert_eq!(n, 800);
    eprintln!("RTB ikine_a: 800 solutions, worst difference {worst:.1e} rad");
}

#[test]
fn three_points_give_the_same_joints_as_the_pose() {
    let mut rng = Rng::new(21);
    for _ in 0..2000 {
        let q = random_q(&mut rng, &welder::RANGES);
        let pose = welder::forward_kinematics(&q);
        let points = welder::points(&q); // K, E, D, as [ik] points lists them
        let from_points = welder::tool_pose_from_points(&points).unwrap();
        let (dp, dr) = pose_error(&from_points, &pose);
        assert!(dp < 1e-12 && dr < 1e-12, "{dp:e} {dr:e}");
        let a = welder::ik_all(&pose, &[[0.0; 6]; 8]);
        let b = welder::ik_all(&from_points, &[[0.0; 6]; 8]);
        for (a, b) in a.iter().zip(&b) {
            assert!(angle_distance(&a.unwrap(), &b.unwrap()) < 1e-10);
        }
    }
}

#[test]
fn three_points_that_are_not_the_tool_are_rejected() {
    let q = [0.3, -0.5, 0.9, 0.2, 0.7, -0.1];
    let mut p = welder::points(&q);
    p[2][2] += 0.01; // D moved by 1 cm: no longer the rigid torch
    match welder::tool_pose_from_points(&p) {
        Err(IkError::NotRigid { by }) => assert!(by > 0.005 && by < 0.011, "{by}"),
        other => panic!("{other:?}"),
    }
    let line = [[0.0, 0.0, 0.0], [0.35, 0.0, 0.0], [0.7, 0.0, 0.0]];
    assert!(matches!(
        welder::tool_pose_from_points(&line),
        Err(IkError::Collinear { .. })
    ));
}

/// A smooth joint motion with its exact rates and accelerations.
fn motion(t: f64) -> [Jet; 6] {
    let a = [0.4, 0.3, 0.5, 0.7, 0.6, 0.9];
    let w = [0.7, 1.1, 0.9, 1.7, 1.3, 2.1];
    // centres and amplitudes keep the arm away from its singular boundaries (the elbow
    // stretches at q3 = atan2(a3, d4) − π/2 ≈ −1.524), where rates are ill-conditioned
    let c = [0.2, 0.6, -0.7, 0.3, 0.9, -0.5];
    std::array::from_fn(|i| {
        let (s, co) = (w[i] * t).sin_cos();
        Jet::new(c[i] + a[i] * s, a[i] * w[i] * co, -a[i] * w[i] * w[i] * s)
    })
}

#[test]
fn jets_give_exact_joint_rates_and_accelerations() {
    let mut rows = 0;
    for k in 0..400 {
        let t = k as f64 * 0.01;
        let qj = motion(t);
        let pose = puma560::forward_kinematics(&qj); // the tool motion, on jets
        let q0 = qj.map(|j| j.v);
        // which configuration the motion is in
        let fpose = puma560::forward_kinematics(&q0);
        let sols = puma560::ik_all(&fpose, &[q0; 8]);
        let Some(c) = sols
            .iter()
            .position(|s| s.is_ok_and(|s| angle_distance(&s, &q0) < 1e-8))
        else {
            continue;
        };
        let sol = match puma560::ik_all(&pose, &[q0; 8])[c] {
            Ok(s) => s,
            Err(e) => panic!("t = {t}: {e}"),
        };
        for i in 0..6 {
            assert!(
                (sol[i].d1 - qj[i].d1).abs() < 1e-9 * (1.0 + qj[i].d1.abs()),
                "q̇{} at t = {t}: {} vs {}",
                i + 1,
                sol[i].d1,
                qj[i].d1
            );
            assert!(
                (sol[i].d2 - qj[i].d2).abs() < 1e-8 * (1.0 + qj[i].d2.abs()),
                "q̈{} at t = {t}: {} vs {}",
                i + 1,
                sol[i].d2,
                qj[i].d2
            );
        }
        // J(q) q̇ equals the tool's twist: v = ṗ, ω = 2 (q̇ ⊗ q̄)
        let j = puma560::jacobian(&q0);
        let qd = sol.map(|x| x.d1);
        let [w, x, y, z] = pose.orientation.map(|c| c.v);
        let [dw, dx, dy, dz] = pose.orientation.map(|c| c.d1);
        let omega = [
            2.0 * (-dw * x + dx * w - dy * z + dz * y),
            2.0 * (-dw * y + dx * z + dy * w - dz * x),
            2.0 * (-dw * z - dx * y + dy * x + dz * w),
        ];
        let twist = [
            pose.position[0].d1,
            pose.position[1].d1,
            pose.position[2].d1,
            omega[0],
            omega[1],
            omega[2],
        ];
        for r in 0..6 {
            let jq: f64 = (0..6).map(|c| j[r][c] * qd[c]).sum();
            assert!(
                (jq - twist[r]).abs() < 1e-9,
                "row {r} at t = {t}: J q̇ = {jq}, twist {}",
                twist[r]
            );
        }
        rows += 1;
    }
    assert!(rows > 300, "{rows}");
}

#[test]
fn jet_rates_agree_with_central_differences_along_a_tool_motion() {
    // A tool motion given in pose space: the tip circles while the tool turns about z.
    let pose_at = |t: Jet| -> Pose<Jet> {
        let (s, c) = (t * 0.8).sin_cos();
        let half = t * 0.3;
        let (hs, hc) = half.sin_cos();
        Pose {
            position: [c * 0.1 + 0.45, s * 0.1 - 0.15, t * 0.05 + 0.4],
            orientation: [hc, Jet::constant(0.0), Jet::constant(0.0), hs],
        }
    };
    let h = 1e-5;
    let mut hint = [0.0; 6];
    for k in 0..200 {
        let t = 0.02 * k as f64;
        let pj = pose_at(Jet::variable(t));
        let qj = welder_free_puma_ik(&pj, &hint);
        let q = |tt: f64| {
            let p = pose_at(Jet::constant(tt));
            welder_free_puma_ik(&p, &hint).map(|x| x.v)
        };
        let (qp, qm, q0) = (q(t + h), q(t - h), q(t));
        for i in 0..6 {
            let fd1 = (qp[i] - qm[i]) / (2.0 * h);
            let fd2 = (qp[i] - 2.0 * q0[i] + qm[i]) / (h * h);
            assert!(
                (qj[i].d1 - fd1).abs() < 1e-6 * (1.0 + fd1.abs()),
                "q̇{i} at {t}: {} vs {fd1}",
                qj[i].d1
            );
            assert!(
                (qj[i].d2 - fd2).abs() < 1e-3 * (1.0 + fd2.abs()),
                "q̈{i} at {t}: {} vs {fd2}",
                qj[i].d2
            );
        }
        hint = qj.map(|x| x.v);
    }
}

/// The PUMA's `lun` solution on jets.
fn welder_free_puma_ik(p: &Pose<Jet>, hint: &[f64; 6]) -> [Jet; 6] {
    puma560::ik_lun(p, hint).expect("the circle is in reach")
}

#[test]
fn a_motion_through_the_wrist_singularity_gives_continuous_joint_laws() {
    // q5 passes through 0 (axes 4 and 6 aligned) while the other joints move too.
    let law = |t: f64| {
        [
            0.3 + 0.2 * t,
            0.5,
            -1.2 + 0.1 * t,
            0.7 - 0.3 * t,
            t,
            -0.4 + 0.5 * t,
        ]
    };
    let steps = 400;
    let mut prev = law(-0.2);
    // the configuration the law starts in, and its wrist-flipped twin
    let start = puma560::ik_all(&puma560::forward_kinematics(&prev), &[prev; 8]);
    let c = start
        .iter()
        .position(|s| s.is_ok_and(|s| angle_distance(&s, &prev) < 1e-9))
        .expect("the law is a solution");
    let name = puma560::CONFIGURATIONS[c];
    let twin_name = format!(
        "{}{}",
        &name[..2],
        if name.ends_with('n') { 'f' } else { 'n' }
    );
    let twin = puma560::CONFIGURATIONS
        .iter()
        .position(|n| *n == twin_name)
        .unwrap();
    let mut max_step = 0.0_f64;
    let mut hit_singular = false;
    for k in 0..=steps {
        let t = -0.2 + 0.4 * k as f64 / steps as f64;
        let q = law(t);
        hit_singular |= q[4] == 0.0;
        let pose = puma560::forward_kinematics(&q);
        // the configuration and its wrist-flipped twin: the path continues in whichever
        // is nearest (it crosses from one to the other at the singularity)
        let all = puma560::ik_all(&pose, &[prev; 8]);
        let cands = [all[c], all[twin]];
        let next = nearest(&prev, cands.iter().filter_map(|c| c.ok())).expect("a solution");
        let (dp, dr) = pose_error(&puma560::forward_kinematics(&next), &pose);
        assert!(dp < 1e-10 && dr < 1e-10, "t = {t}: {dp:e} {dr:e}");
        let step = (0..6)
            .map(|i| (next[i] - prev[i]).abs())
            .fold(0.0, f64::max);
        max_step = max_step.max(step);
        prev = next;
    }
    assert!(hit_singular, "a sample lies exactly on the singularity");
    // the law moves each joint by at most 0.5 × 0.001 per step
    assert!(max_step < 2e-3, "the joint path jumps by {max_step}");
    // at the singular pose itself, the free angle is the hint
    let q = law(0.0);
    let s = puma560::ik_all(&puma560::forward_kinematics(&q), &[q; 8])[c].unwrap();
    assert!(
        (s[3] - q[3]).abs() < 1e-12,
        "q4 = {} vs hint {}",
        s[3],
        q[3]
    );
}

#[test]
fn near_pieper_wrist_is_solved_by_newton_refinement_in_every_configuration() {
    let c =
        kidym::compiler::compile_file(std::path::Path::new("tests/data/puma560_near_pieper.toml"))
            .unwrap();
    assert!(
        c.ik.as_ref().unwrap().refine,
        "the wrist misses by 3 mm: refinement is on"
    );
    let m = Interpreted::new(c);
    let mut rng = Rng::new(77);
    let mut worst = 0.0_f64;
    let mut most = 0;
    let mut poses = 0;
    while poses < 300 {
        let q = random_q(&mut rng, &puma560::RANGES);
        let qs: Vec<f64> = q.to_vec();
        let p = m.call("forward_kinematics", &[&qs]).unwrap();
        // generic poses: every idealised solution lies well inside its reach (next to a
        // boundary where two branches merge, the 3 mm offset can remove a branch)
        let raw = m.call("ik_all", &[&p, &[0.0; 48]]).unwrap();
        if !raw
            .chunks(12)
            .all(|c| c[6..9].iter().all(|&e| e < -0.01) && c[9..12].iter().all(|&s| s > 0.2))
        {
            continue;
        }
        poses += 1;
        let pose = Pose {
            position: [p[0], p[1], p[2]],
            orientation: [p[3], p[4], p[5], p[6]],
        };
        for k in 0..8 {
            let (s, report) = m
                .ik_report(k, &pose, &[0.0; 6])
                .unwrap()
                .unwrap_or_else(|e| panic!("config {k} at {q:?}: {e}"));
            let f = m.call("forward_kinematics", &[&s[..]]).unwrap();
            let got = Pose {
                position: [f[0], f[1], f[2]],
                orientation: [f[3], f[4], f[5], f[6]],
            };
            let (dp, dr) = pose_error(&got, &pose);
            assert!(dp < 1e-10 && dr < 1e-10, "config {k}: {dp:e} {dr:e}");
            let report = report.expect("refined");
            assert!(report.residual < 1e-12);
            worst = worst.max(dp.max(dr));
            most = most.max(report.iterations);
        }
    }
    eprintln!("near-Pieper: worst {worst:.1e}, at most {most} Newton iterations");
    // without enough tolerance the model is refused, with the size of the miss
    let text = std::fs::read_to_string("tests/data/puma560_near_pieper.toml")
        .unwrap()
        .replace("tolerance = 0.01", "tolerance = 0.001");
    let err = kidym::compiler::compile("near.toml", &text)
        .unwrap_err()
        .render();
    assert!(err.contains("miss each other by 3.000e-3 m"), "{err}");
}

#[test]
fn interpreter_ik_equals_generated_bit_for_bit() {
    let m = Interpreted::new(
        kidym::compiler::compile_file(std::path::Path::new("models/puma560.toml")).unwrap(),
    );
    let mut rng = Rng::new(4);
    for _ in 0..2000 {
        let q = random_q(&mut rng, &puma560::RANGES);
        let pose = puma560::forward_kinematics(&q);
        let a = puma560::ik_all(&pose, &[q; 8]);
        let b = m.ik_all(&pose, &[q; 8]).unwrap();
        for (a, b) in a.iter().zip(&b) {
            let (a, b) = (a.unwrap(), b.unwrap());
            assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
        }
        let pj = puma560::forward_kinematics(&motion(rng.range(0.0, 3.0)));
        let a = puma560::ik_all(&pj, &[q; 8]);
        let b = m.ik_all(&pj, &[q; 8]).unwrap();
        for (a, b) in a.iter().zip(&b) {
            if let (Ok(a), Ok(b)) = (a, b) {
                for i in 0..6 {
                    assert_eq!(
                        [a[i].v, a[i].d1, a[i].d2].map(f64::to_bits),
                        [b[i].v, b[i].d1, b[i].d2].map(f64::to_bits)
                    );
                }
            }
        }
    }
    let _ = Scalar::value(0.0);
}

#[test]
fn accurate_next_to_the_wrist_singularity() {
    let mut rng = Rng::new(91);
    for k in 3..=12 {
        for _ in 0..200 {
            let mut q = random_q(&mut rng, &puma560::RANGES);
            q[4] = if rng.chance(0.5) { 1.0 } else { -1.0 } * 10f64.powi(-k);
            let pose = puma560::forward_kinematics(&q);
            for (c, s) in puma560::ik_all(&pose, &[q; 8]).iter().enumerate() {
                let s = s.unwrap_or_else(|e| panic!("q5 = 1e-{k}: {e}"));
                let (dp, dr) = pose_error(&puma560::forward_kinematics(&s), &pose);
                assert!(
                    dp < 1e-10 && dr < 1e-10,
                    "q5 = 1e-{k}, {}: FK(IK) off by {dp:e} m, {dr:e}",
                    puma560::CONFIGURATIONS[c]
                );
            }
        }
    }
}

#[test]
fn an_arm_without_shoulder_offset_is_solved_in_every_configuration() {
    let c = kidym::compiler::compile_file(std::path::Path::new(
        "tests/data/arm_without_shoulder_offset.toml",
    ))
    .unwrap();
    let m = Interpreted::new(c);
    let mut rng = Rng::new(12);
    let mut n = 0;
    while n < 500 {
        let q = random_q(&mut rng, &puma560::RANGES);
        let p = m.call("forward_kinematics", &[&q[..]]).unwrap();
        let pose = Pose {
            position: [p[0], p[1], p[2]],
            orientation: [p[3], p[4], p[5], p[6]],
        };
        let sols = m.ik_all(&pose, &[[0.0; 6]; 8]).unwrap();
        let mut found = false;
        for s in &sols {
            let s = s.unwrap();
            let f = m.call("forward_kinematics", &[&s[..]]).unwrap();
            let got = Pose {
                position: [f[0], f[1], f[2]],
                orientation: [f[3], f[4], f[5], f[6]],
            };
            let (dp, dr) = pose_error(&got, &pose);
            assert!(dp < 1e-10 && dr < 1e-10, "{dp:e} {dr:e}");
            found |= angle_distance(&s, &q) < 1e-8;
        }
        assert!(found);
        n += 1;
    }
}

#[test]
fn puma560_equals_robotics_toolbox_ikine_a_at_the_named_poses() {
    // tests/data/puma560_rtb_ikine_a_named.csv: RTB's ikine_a at qz, qn, qr, qs (rows 0..3
    // of puma560_rtb_fkine.csv). Where the wrist is singular (q5 = 0) only q4 + q6 is
    // determined; where RTB's own residual shows its answer misses the pose, it is skipped.
    let fk: Vec<Vec<f64>> = csv::Reader::from_path("tests/data/puma560_rtb_fkine.csv")
        .unwrap()
        .records()
        .map(|r| r.unwrap().iter().map(|c| c.parse().unwrap()).collect())
        .collect();
    let (mut compared, mut rtb_wrong) = (0, 0);
    for r in csv::Reader::from_path("tests/data/puma560_rtb_ikine_a_named.csv")
        .unwrap()
        .records()
    {
        let r = r.unwrap();
        let row = &fk[r[0].parse::<usize>().unwrap()];
        let pose = Pose {
            position: [row[6], row[7], row[8]],
            orientation: [row[18], row[19], row[20], row[21]],
        };
        let want: Vec<f64> = (2..8).map(|i| r[i].parse().unwrap()).collect();
        if r[9].parse::<f64>().unwrap() > 1e-20 {
            rtb_wrong += 1;
            continue;
        }
        let k = puma560::CONFIGURATIONS
            .iter()
            .position(|c| *c == &r[1])
            .unwrap();
        let got = puma560::ik_all(&pose, &[[0.0; 6]; 8])[k]
            .unwrap_or_else(|e| panic!("{} {}: {e}", &r[0], &r[1]));
        let (dp, dr) = pose_error(&puma560::forward_kinematics(&got), &pose);
        assert!(dp < 1e-10 && dr < 1e-10);
        let wrap = |d: f64| {
            let d = d.rem_euclid(2.0 * PI);
            d.min(2.0 * PI - d)
        };
        for i in [0, 1, 2, 4] {
            assert!(
                wrap(got[i] - want[i]) < 1e-9,
                "pose {} {}: q{} {} vs RTB {}",
                &r[0],
                &r[1],
                i + 1,
                got[i],
                want[i]
            );
        }
        if want[4].sin().abs() < 1e-9 {
            // q4 and q6 turn about one line: only their sum (or difference) is fixed
            let s = if want[4].cos() > 0.0 { 1.0 } else { -1.0 };
            assert!(
                wrap((got[3] + s * got[5]) - (want[3] + s * want[5])) < 1e-9,
                "pose {} {}",
                &r[0],
                &r[1]
            );
        } else {
            assert!(
                wrap(got[3] - want[3]) < 1e-9 && wrap(got[5] - want[5]) < 1e-9,
                "pose {} {}: {got:?} vs {want:?}",
                &r[0],
                &r[1]
            );
        }
        compared += 1;
    }
    eprintln!(
        "named poses: {compared} solutions compared, {rtb_wrong} RTB answers skipped (their residual shows they miss the pose)"
    );
    assert!(compared >= 24, "{compared}");
}

#[test]
fn no_nan_for_any_pose() {
    let mut rng = Rng::new(404);
    for _ in 0..20_000 {
        let scale = [0.0, 1e-9, 1.0, 1e3][rng.below(4)];
        let pose = Pose {
            position: [
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(-1.0, 2.0),
            ],
            orientation: [0; 4].map(|_| rng.range(-1.0, 1.0) * scale),
        };
        let all = puma560::ik_all(&pose, &[[0.0; 6]; 8]);
        let more = welder::ik_all(&pose, &[[0.0; 6]; 8]);
        for q in all.iter().chain(more.iter()).flatten() {
            assert!(q.iter().all(|x| x.is_finite()), "{pose:?}: {q:?}");
        }
        let pts = [
            [0; 3].map(|_| rng.range(-1.0, 1.0)),
            [0; 3].map(|_| rng.range(-1.0, 1.0)),
            [0; 3].map(|_| rng.range(-1.0, 1.0)),
        ];
        if let Ok(p) = welder::tool_pose_from_points(&pts) {
            assert!(p.to_array().iter().all(|x| x.is_finite()));
        }
    }
}

#[test]
fn rates_at_the_stretched_elbow_are_reported_singular() {
    // q3 where the PUMA's arm is straight (elbow spread 0), moving: the rates needed are
    // unbounded there
    let mut q = [
        0.4,
        0.3,
        (0.0203_f64).atan2(0.4318) - PI / 2.0,
        0.2,
        0.6,
        0.1,
    ];
    let pose = puma560::forward_kinematics(&q.map(|x| Jet::new(x, 0.5, 0.0)));
    let results = puma560::ik_all(&pose, &[q; 8]);
    assert!(
        results.iter().any(|r| matches!(
            r,
            Err(IkError::Singular {
                boundary: Boundary::Elbow,
                ..
            }) | Err(IkError::OutOfReach {
                boundary: Boundary::Elbow,
                ..
            })
        )),
        "{results:?}"
    );
    // away from it, the same motion has finite rates
    q[2] -= 0.3;
    let pose = puma560::forward_kinematics(&q.map(|x| Jet::new(x, 0.5, 0.0)));
    assert!(puma560::ik_all(&pose, &[q; 8]).iter().all(|r| r.is_ok()));
}
