//! An outside implementation against ours: the PUMA 560's rigid-body inverse dynamics from
//! `dynibo` 0.5.3 (a numeric recursive Newton–Euler crate that reads URDF), run on the URDF
//! twin `benches/puma560.urdf`, against kidym's symbolic `rigid_body_dynamics` of
//! `models/puma560.toml`, through the interpreter.
//!
//! dynibo fixes gravity at 9.80665 m/s², so our model is compiled from the model file's text
//! with its gravity line replaced. See `benches/dynibo_notes.md`.

mod common;

use common::Rng;
use kidym::compiler::eval::Interpreted;
use std::path::Path;

const STATES: usize = 2000;
/// Largest |difference| of the drive values, N·m (README: 4.3e-14 measured, on torques
/// up to 53 N·m).
const TOL: f64 = 6e-14;
/// Largest |difference| of the gravity load, N·m (2.8e-14 measured).
const GRAVITY_TOL: f64 = 5e-14;
/// Largest |difference| of the tool's position (m) and rotation matrix (1.6e-15 measured).
const FK_TOL: f64 = 3e-15;

fn dynibo_robot() -> dynibo::Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/puma560.urdf");
    let robot = dynibo::Robot::from_urdf(&path)
        .unwrap_or_else(|e| panic!("dynibo cannot load {}: {e}", path.display()));
    assert_eq!(robot.joint_count(), 6);
    robot
}

/// `models/puma560.toml` with standard gravity, 9.80665 m/s² along −z, compiled.
fn kidym_model() -> Interpreted {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/puma560.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let from = "gravity = [0.0, 0.0, -9.81]";
    assert_eq!(
        text.matches(from).count(),
        1,
        "models/puma560.toml should have exactly one line `{from}`"
    );
    let text = text.replace(from, "gravity = [0.0, 0.0, -9.80665]");
    let compiled = kidym::compiler::compile("puma560.toml", &text)
        .unwrap_or_else(|d| panic!("{}", d.render()));
    assert_eq!(compiled.model.gravity, [0.0, 0.0, -9.80665]);
    Interpreted::new(compiled)
}

/// Random states: q uniform in the model's joint ranges, rates and accelerations in [-2, 2].
fn random_states(model: &Interpreted, n: usize, seed: u64) -> Vec<[Vec<f64>; 3]> {
    let ranges: Vec<(f64, f64)> = model
        .compiled()
        .model
        .coordinates
        .iter()
        .map(|c| c.range.expect("the PUMA 560 has joint ranges"))
        .collect();
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| {
            let q = ranges.iter().map(|&(lo, hi)| rng.range(lo, hi)).collect();
            [q, rng.vec(6, -2.0, 2.0), rng.vec(6, -2.0, 2.0)]
        })
        .collect()
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}

#[test]
fn dynibo_rigid_body_dynamics_equals_ours() {
    let mut robot = dynibo_robot();
    let ours = kidym_model();
    let mut worst = 0.0_f64;
    let mut largest = 0.0_f64;
    let mut tau = [0.0; 6];
    for (k, [q, qd, qdd]) in random_states(&ours, STATES, 560).iter().enumerate() {
        robot.inverse_dynamics(q, qd, qdd, &[], &mut tau).unwrap();
        let mine = ours.call("rigid_body_dynamics", &[q, qd, qdd]).unwrap();
        let d = max_abs_diff(&mine, &tau);
        assert!(
            d <= TOL,
            "state {k}: max |diff| {d:e} N·m > {TOL:e}\n  kidym  {mine:?}\n  dynibo {tau:?}\n  q={q:?} qd={qd:?} qdd={qdd:?}"
        );
        worst = worst.max(d);
        largest = tau.iter().fold(largest, |m, x| m.max(x.abs()));
    }
    eprintln!(
        "dynibo vs kidym rigid_body_dynamics, {STATES} random states: max |diff| {worst:.3e} N·m \
         (largest |torque| {largest:.1} N·m)"
    );
}

#[test]
fn dynibo_gravity_equals_ours() {
    let mut robot = dynibo_robot();
    let ours = kidym_model();
    let mut worst = 0.0_f64;
    let mut g = [0.0; 6];
    let zero = [0.0; 6];
    for (k, [q, _, _]) in random_states(&ours, 500, 9).iter().enumerate() {
        robot.gravity(q, &[], &mut g).unwrap();
        let mine = ours
            .call("rigid_body_dynamics", &[q, &zero, &zero])
            .unwrap();
        let d = max_abs_diff(&mine, &g);
        assert!(
            d <= GRAVITY_TOL,
            "state {k}: gravity differs by {d:e}\n  kidym  {mine:?}\n  dynibo {g:?}"
        );
        worst = worst.max(d);
    }
    eprintln!("dynibo vs kidym gravity load, 500 random states: max |diff| {worst:.3e} N·m");
}

#[test]
fn dynibo_forward_kinematics_equals_ours() {
    let mut robot = dynibo_robot();
    let ee = robot.link_id("ee").unwrap();
    let ours = kidym_model();
    let mut worst = 0.0_f64;
    for (k, [q, _, _]) in random_states(&ours, 500, 11).iter().enumerate() {
        let frame = robot.forward_kinematics(q, ee).unwrap();
        let pose = ours.call("forward_kinematics", &[q]).unwrap();
        let pose = kidym::runtime::Pose::from_array(<[f64; 7]>::try_from(pose).unwrap());
        let rot = frame.rotation.to_rotation_matrix();
        let r = pose.rotation();
        for i in 0..3 {
            let d = (pose.position[i] - frame.translation.vector[i]).abs();
            assert!(d < FK_TOL, "state {k}: position {i} differs by {d:e}");
            worst = worst.max(d);
            for j in 0..3 {
                let d = (r[i][j] - rot[(i, j)]).abs();
                assert!(
                    d < FK_TOL,
                    "state {k}: rotation ({i}, {j}) differs by {d:e}"
                );
                worst = worst.max(d);
            }
        }
    }
    eprintln!("dynibo vs kidym forward kinematics, 500 random states: max |diff| {worst:.3e}");
}
