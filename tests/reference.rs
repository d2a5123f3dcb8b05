//! The symbolic path (through the interpreter) against the independent numeric reference
//! (`kidym::compiler::reference`), on the shipped models and on random tree models that
//! use every element kind; and on imported URDF robots with mimic joints (the Panda's
//! finger, random URDF trees of `tests/urdf/random.rs`).

mod common;
#[cfg(feature = "cli")]
#[path = "urdf/random.rs"]
#[allow(dead_code)]
mod random_urdf;

use common::{Rng, random_state, random_tree_model, rel_err};
use kidym::compiler::eval::Interpreted;
use kidym::compiler::reference::Reference;
use kidym::runtime::{Model as _, Pose};

/// The largest relative differences found, by what is compared.
#[derive(Debug, Default, Clone, Copy)]
struct Worst {
    inverse_dynamics: f64,
    rigid_body_dynamics: f64,
    energies_and_powers: f64,
    quaternion_norm: f64,
    positions: f64,
    rotations: f64,
    twists: f64,
    accelerations: f64,
}

impl Worst {
    fn max(self, o: Worst) -> Worst {
        Worst {
            inverse_dynamics: self.inverse_dynamics.max(o.inverse_dynamics),
            rigid_body_dynamics: self.rigid_body_dynamics.max(o.rigid_body_dynamics),
            energies_and_powers: self.energies_and_powers.max(o.energies_and_powers),
            quaternion_norm: self.quaternion_norm.max(o.quaternion_norm),
            positions: self.positions.max(o.positions),
            rotations: self.rotations.max(o.rotations),
            twists: self.twists.max(o.twists),
            accelerations: self.accelerations.max(o.accelerations),
        }
    }
}

/// The tolerances, relative (see [`common::rel_err`]): about 1.5 times the worst measured
/// on these seeds (README: 4.0e-15 for the dynamics of the random trees, 2.7e-15 on the
/// shipped models; 1.9e-14 for an energy of a random tree).
const TOLERANCE: Worst = Worst {
    inverse_dynamics: 6e-15,
    rigid_body_dynamics: 6e-15,
    energies_and_powers: 3e-14,
    quaternion_norm: 2e-15,
    positions: 1.5e-15,
    rotations: 2e-15,
    twists: 1.6e-15,
    accelerations: 3e-15,
};

/// Compares inverse dynamics, energies, powers, poses and twists at `n` random states;
/// returns the largest differences (the README quotes the dynamics').
fn agree(name: &str, text: &str, n: usize, seed: u64) -> Worst {
    let compiled =
        kidym::compiler::compile(name, text).unwrap_or_else(|d| panic!("{}", d.render()));
    let model = compiled.model.clone();
    let reference = Reference::new(&model);
    let interp = Interpreted::new(compiled);
    let dof = model.dof();
    let mut rng = Rng::new(seed);
    let mut w = Worst::default();
    for _ in 0..n {
        let (t, q, qd, qdd) = random_state(&mut rng, dof);
        let mut tau = vec![0.0; dof];
        interp.inverse_dynamics(t, &q, &qd, &qdd, &mut tau);
        let want = reference.inverse_dynamics(t, &q, &qd, &qdd);
        let e = rel_err(&tau, &want);
        assert!(
            e < TOLERANCE.inverse_dynamics,
            "{name}: inverse dynamics differ by {e:e}\n  ours {tau:?}\n  reference {want:?}\n  at q={q:?} qd={qd:?} qdd={qdd:?} t={t}"
        );
        w.inverse_dynamics = w.inverse_dynamics.max(e);
        let rb = interp
            .call("rigid_body_dynamics", &[&q, &qd, &qdd])
            .unwrap();
        let e = rel_err(&rb, &reference.rigid_body_dynamics(&q, &qd, &qdd));
        assert!(
            e < TOLERANCE.rigid_body_dynamics,
            "{name}: rigid-body dynamics differ by {e:e}"
        );
        w.rigid_body_dynamics = w.rigid_body_dynamics.max(e);
        let pairs = [
            (
                "kinetic energy",
                interp.kinetic_energy(&q, &qd),
                reference.kinetic_energy(&q, &qd),
            ),
            (
                "potential energy",
                interp.potential_energy(&q),
                reference.potential_energy(&q),
            ),
            (
                "dissipated power",
                interp.dissipated_power(&q, &qd),
                reference.dissipated_power(&qd),
            ),
            (
                "external power",
                interp.external_power(t, &q, &qd),
                reference.external_power(t, &q, &qd),
            ),
        ];
        for (what, a, b) in pairs {
            let e = (a - b).abs() / (1.0 + b.abs());
            assert!(
                e < TOLERANCE.energies_and_powers,
                "{name}: {what} differs: {a} vs {b}"
            );
            w.energies_and_powers = w.energies_and_powers.max(e);
        }
        let poses = interp.call("body_poses", &[&q]).unwrap();
        let twists = interp.call("body_twists", &[&q, &qd]).unwrap();
        let accels = interp.call("body_accelerations", &[&q, &qd, &qdd]).unwrap();
        let motions = reference.body_motions(&q, &qd, &qdd);
        for (b, m) in motions.iter().enumerate() {
            let p = Pose::from_array(<[f64; 7]>::try_from(&poses[7 * b..7 * b + 7]).unwrap());
            let r = p.rotation();
            let norm: f64 = p.orientation.iter().map(|x| x * x).sum();
            w.quaternion_norm = w.quaternion_norm.max((norm - 1.0).abs());
            w.positions = w.positions.max(rel_err(&p.position, m.position.as_slice()));
            assert!(
                (norm - 1.0).abs() < TOLERANCE.quaternion_norm,
                "{name}: quaternion of body {b} not unit: {norm}"
            );
            let position = m.position.as_slice();
            assert!(
                rel_err(&p.position, position) < TOLERANCE.positions,
                "{name}: position of body {b}"
            );
            let rotation: Vec<f64> = (0..9).map(|k| m.rotation[(k / 3, k % 3)]).collect();
            w.rotations = w.rotations.max(rel_err(r.as_flattened(), &rotation));
            assert!(
                rel_err(r.as_flattened(), &rotation) < TOLERANCE.rotations,
                "{name}: rotation of body {b}"
            );
            let tw = &twists[6 * b..6 * b + 6];
            let want = [m.velocity.as_slice(), m.omega.as_slice()].concat();
            w.twists = w.twists.max(rel_err(tw, &want));
            assert!(
                rel_err(tw, &want) < TOLERANCE.twists,
                "{name}: twist of body {b}: {tw:?} vs {want:?}"
            );
            let ac = &accels[6 * b..6 * b + 6];
            let want = [m.acceleration.as_slice(), m.alpha.as_slice()].concat();
            w.accelerations = w.accelerations.max(rel_err(ac, &want));
            assert!(
                rel_err(ac, &want) < TOLERANCE.accelerations,
                "{name}: acceleration of body {b}: {ac:?} vs {want:?}"
            );
        }
    }
    w
}

#[test]
fn shipped_models_agree_with_the_reference() {
    let mut w = Worst::default();
    for file in ["models/puma560.toml", "models/welder.toml"] {
        let text = std::fs::read_to_string(file).unwrap();
        w = w.max(agree(file, &text, 2000, 7));
    }
    eprintln!("shipped models, worst relative differences: {w:#?}");
}

#[test]
fn random_tree_models_agree_with_the_reference() {
    let mut w = Worst::default();
    for seed in 0..60 {
        let text = random_tree_model(seed);
        w = w.max(agree(&format!("random tree {seed}"), &text, 40, seed));
    }
    eprintln!("random trees, worst relative differences: {w:#?}");
}

#[test]
fn random_models_use_every_element_kind() {
    let mut kinds = std::collections::HashSet::new();
    let mut prismatic = false;
    for seed in 0..60 {
        let c = kidym::compiler::compile("t", &random_tree_model(seed)).unwrap();
        let m = &c.model;
        for (k, n) in [
            ("spring", m.springs.len()),
            ("damper", m.dampers.len()),
            ("friction", m.frictions.len()),
            ("rotor", m.rotors.len()),
            ("force", m.forces.len()),
        ] {
            if n > 0 {
                kinds.insert(k);
            }
        }
        prismatic |= m
            .coordinates
            .iter()
            .any(|c| c.kind == kidym::compiler::model::JointKind::Prismatic);
    }
    assert_eq!(kinds.len(), 5, "{kinds:?}");
    assert!(prismatic);
}

/// An imported URDF's model text (the importer is the only way in for `<mimic>`).
#[cfg(feature = "cli")]
fn imported(name: &str, text: &str, tool: Option<&str>) -> String {
    let opts = kidym::compiler::urdf::Options {
        tool: tool.map(str::to_string),
    };
    kidym::compiler::urdf::import(name, text, &opts)
        .unwrap_or_else(|d| panic!("{}", d.render()))
        .text
}

/// The Panda: its second finger is a mimic of the first (`ty(-panda_finger_joint1)`), so
/// the first finger's coordinate moves two joints and carries both fingers' loads.
#[cfg(feature = "cli")]
#[test]
fn panda_with_a_mimic_finger_agrees_with_the_reference() {
    let urdf = std::fs::read_to_string("tests/data/urdf/panda.urdf").unwrap();
    let text = imported("panda.urdf", &urdf, Some("panda_hand_tcp"));
    assert!(text.contains("mimic = true"), "{text}");
    let w = agree("imported panda.urdf", &text, 500, 11);
    eprintln!("panda (mimic finger), worst relative differences: {w:#?}");
}

/// Random URDF trees (every joint type, mimic joints with random multipliers and offsets,
/// chains of mimics among them), imported.
#[cfg(feature = "cli")]
#[test]
fn random_urdf_trees_with_mimic_joints_agree_with_the_reference() {
    let mut rng = Rng::new(4242);
    let (mut w, mut with_mimic) = (Worst::default(), 0);
    const ROBOTS: usize = 60;
    for k in 0..ROBOTS {
        let links = 2 + rng.below(11);
        let r = random_urdf::random_urdf(&mut rng, links);
        let text = imported(&format!("random{k}.urdf"), &r.text, None);
        w = w.max(agree(&format!("random URDF {k}"), &text, 20, k as u64));
        with_mimic += usize::from(!r.mimics.is_empty());
    }
    assert!(
        with_mimic >= ROBOTS / 4,
        "only {with_mimic} of {ROBOTS} random robots have mimic joints"
    );
    eprintln!(
        "{ROBOTS} random URDF trees ({with_mimic} with mimic joints), worst relative differences: {w:#?}"
    );
}

/// A model with two leaves that Newton–Euler folds into their parent (axisymmetric about
/// their joint axis, centre of mass on it), behind shifts and rotations, one with a scaled
/// and offset joint and a rotor, on a parent that is not the root (so that the couple the
/// leaves add beyond their rigid composite reaches a drive): the folded pass against the reference; and folding
/// happens (a twin whose leaf is a hair off axisymmetric is not folded and costs more).
#[test]
fn leaves_folded_into_their_parent_agree_with_the_reference() {
    let model = |iyy: &str| {
        format!(
            r#"
[model]
name = "folded"
coordinates = ["q0", "q1", "q2", "q3"]

[[body]]
name = "base_link"
frame = "rz(q0) tz(0.4)"
mass = 3.0
center = [0.05, 0, 0.1]
inertia = [0.2, 0.2, 0.1]

[[body]]
name = "arm"
parent = "base_link"
frame = "ry(0.3) ra(0.2, 1, 0.3, q1) tx(0.3) ry(0.4)"
mass = 2.0
center = [0.1, 0.05, -0.02]
inertia = [0.1, 0.2, 0.15]

[[body]]
name = "disc"
parent = "arm"
frame = "ty(0.2) rx(0.7) rz(q2) tz(0.05)"
mass = 0.5
center = [0, 0, 0.04]
inertia = [0.01, {iyy}, 0.004]

[[body]]
name = "wheel"
parent = "arm"
frame = "tx(0.1) ry(-0.5) rz(1.5 * q3 + 0.2)"
mass = 0.3
center = [0, 0, 0]
inertia = [0.002, 0.002, 0.001]

[[element]]
kind = "drive"
name = "D0"
coordinate = "q0"

[[element]]
kind = "drive"
name = "D1"
coordinate = "q1"

[[element]]
kind = "drive"
name = "D2"
coordinate = "q2"

[[element]]
kind = "drive"
name = "D3"
coordinate = "q3"

[[element]]
kind = "rotor"
drive = "D3"
inertia = 1e-4
ratio = 20
viscous = 1e-3
coulomb = [0.01, 0.02]
"#
        )
    };
    let folded = model("0.01");
    agree("folded", &folded, 200, 7);
    let ops = |text: &str| {
        let c = kidym::compiler::compile("t", text).unwrap_or_else(|d| panic!("{}", d.render()));
        c.function("rigid_body_dynamics")
            .unwrap()
            .op_count()
            .arithmetic()
    };
    let (with, without) = (ops(&folded), ops(&model("0.0100001")));
    assert!(with + 10 < without, "folded {with}, not folded {without}");
}
