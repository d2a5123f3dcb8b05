//! What the IK takes: three tool points instead of a pose, and poses that are not poses.

use super::*;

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

#[test]
fn no_nan_for_any_pose_and_no_answer_for_a_quaternion_that_is_not_unit() {
    let mut rng = Rng::new(404);
    let interp = Interpreted::new(
        kidym::compiler::compile_file(std::path::Path::new("models/welder.toml")).unwrap(),
    );
    let (mut rejected, mut solved) = (0, 0);
    for n in 0..20_000 {
        let scale = [0.0, 1e-9, 1.0, 1e3, f64::NAN][rng.below(5)];
        let mut orientation = [0; 4].map(|_| rng.range(-1.0, 1.0) * scale);
        let norm = orientation.iter().map(|x| x * x).sum::<f64>().sqrt();
        if rng.chance(0.5) && norm > 0.0 {
            orientation = orientation.map(|x| x / norm);
        }
        let unit = (orientation.iter().map(|x| x * x).sum::<f64>().sqrt() - 1.0).abs() <= 1e-6;
        let pose = Pose {
            position: [
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(-1.0, 2.0),
            ],
            orientation,
        };
        let all = puma560::ik_all(&pose, &[[0.0; 6]; 8]);
        let more = welder::ik_all(&pose, &[[0.0; 6]; 8]);
        for r in all.iter().chain(more.iter()) {
            match r {
                Ok(q) => {
                    assert!(unit, "{pose:?} is not a rigid pose, yet {q:?}");
                    assert!(q.iter().all(|x| x.is_finite()), "{pose:?}: {q:?}");
                    solved += 1;
                }
                Err(IkError::NotUnitQuaternion { norm }) => {
                    assert!(!unit && norm.is_finite(), "{pose:?}");
                    rejected += 1;
                }
                Err(IkError::NotFinite) => {
                    assert!(!pose.to_array().iter().all(|x| x.is_finite()), "{pose:?}");
                    rejected += 1;
                }
                Err(_) => assert!(unit, "{pose:?}: {r:?}"),
            }
        }
        if n % 50 == 0 {
            let i = interp.ik_all(&pose, &[[0.0; 6]; 8]).unwrap();
            // (Debug text: NaN norms compare unequal)
            assert_eq!(format!("{i:?}"), format!("{:?}", more.to_vec()));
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
    assert!(rejected > 100_000 && solved > 2_000, "{rejected} {solved}");
}
