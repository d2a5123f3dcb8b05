//! Rates and accelerations from jets: exact against the forward chain and central
//! differences, continuous through the wrist singularity, singular at the stretched elbow.

use super::*;

/// A smooth joint motion with its exact rates and accelerations.
pub(super) fn motion(t: f64) -> [Jet; 6] {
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
    // largest relative error of q̇ and q̈, and largest |J q̇ − twist|
    let mut worst = [0.0_f64; 3];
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
            worst[0] = worst[0].max((sol[i].d1 - qj[i].d1).abs() / (1.0 + qj[i].d1.abs()));
            worst[1] = worst[1].max((sol[i].d2 - qj[i].d2).abs() / (1.0 + qj[i].d2.abs()));
            assert!(
                (sol[i].d1 - qj[i].d1).abs() < 3e-14 * (1.0 + qj[i].d1.abs()),
                "q̇{} at t = {t}: {} vs {}",
                i + 1,
                sol[i].d1,
                qj[i].d1
            );
            assert!(
                (sol[i].d2 - qj[i].d2).abs() < 2.5e-13 * (1.0 + qj[i].d2.abs()),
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
            worst[2] = worst[2].max((jq - twist[r]).abs());
            assert!(
                (jq - twist[r]).abs() < 8e-15,
                "row {r} at t = {t}: J q̇ = {jq}, twist {}",
                twist[r]
            );
        }
        rows += 1;
    }
    eprintln!("jets: {rows} samples; worst q̇, q̈ (relative), J q̇ − twist: {worst:?}");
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
fn accurate_next_to_the_wrist_singularity() {
    let mut rng = Rng::new(91);
    let (mut worst_p, mut worst_r) = (0.0_f64, 0.0_f64);
    for k in 3..=12 {
        for _ in 0..200 {
            let mut q = random_q(&mut rng, &puma560::RANGES);
            q[4] = if rng.chance(0.5) { 1.0 } else { -1.0 } * 10f64.powi(-k);
            let pose = puma560::forward_kinematics(&q);
            for (c, s) in puma560::ik_all(&pose, &[q; 8]).iter().enumerate() {
                let s = s.unwrap_or_else(|e| panic!("q5 = 1e-{k}: {e}"));
                let (dp, dr) = pose_error(&puma560::forward_kinematics(&s), &pose);
                (worst_p, worst_r) = (worst_p.max(dp), worst_r.max(dr));
                // README: 7.8e-16 m, 2.0e-11 at worst (q5 = 1e-12: the rotation loses digits
                // as the wrist nears the singularity)
                assert!(
                    dp < 1.5e-15 && dr < 3e-11,
                    "q5 = 1e-{k}, {}: FK(IK) off by {dp:e} m, {dr:e}",
                    puma560::CONFIGURATIONS[c]
                );
            }
        }
    }
    eprintln!("next to the wrist singularity: FK∘IK worst {worst_p:.1e} m, {worst_r:.1e}");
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
