//! The symbolic path (through the interpreter) against the independent numeric reference
//! (`kidym::compiler::reference`), on the shipped models and on random tree models that
//! use every element kind.

mod common;

use common::{Rng, random_state, random_tree_model, rel_err};
use kidym::compiler::eval::Interpreted;
use kidym::compiler::reference::Reference;
use kidym::runtime::{Model as _, Pose};

/// Compares inverse dynamics, energies, powers, poses and twists at `n` random states.
fn agree(name: &str, text: &str, n: usize, seed: u64) {
    let compiled =
        kidym::compiler::compile(name, text).unwrap_or_else(|d| panic!("{}", d.render()));
    let model = compiled.model.clone();
    let reference = Reference::new(&model);
    let interp = Interpreted::new(compiled);
    let dof = model.dof();
    let mut rng = Rng::new(seed);
    let mut worst = 0.0_f64;
    for _ in 0..n {
        let (t, q, qd, qdd) = random_state(&mut rng, dof);
        let mut tau = vec![0.0; dof];
        interp.inverse_dynamics(t, &q, &qd, &qdd, &mut tau);
        let want = reference.inverse_dynamics(t, &q, &qd, &qdd);
        let e = rel_err(&tau, &want);
        assert!(
            e < 1e-10,
            "{name}: inverse dynamics differ by {e:e}\n  ours {tau:?}\n  reference {want:?}\n  at q={q:?} qd={qd:?} qdd={qdd:?} t={t}"
        );
        worst = worst.max(e);
        let rb = interp
            .call("rigid_body_dynamics", &[&q, &qd, &qdd])
            .unwrap();
        let e = rel_err(&rb, &reference.rigid_body_dynamics(&q, &qd, &qdd));
        assert!(e < 1e-10, "{name}: rigid-body dynamics differ by {e:e}");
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
            assert!(e < 1e-10, "{name}: {what} differs: {a} vs {b}");
        }
        let poses = interp.call("body_poses", &[&q]).unwrap();
        let twists = interp.call("body_twists", &[&q, &qd]).unwrap();
        let accels = interp.call("body_accelerations", &[&q, &qd, &qdd]).unwrap();
        let motions = reference.body_motions(&q, &qd, &qdd);
        for (b, m) in motions.iter().enumerate() {
            let p = Pose::from_array(<[f64; 7]>::try_from(&poses[7 * b..7 * b + 7]).unwrap());
            let r = p.rotation();
            let norm: f64 = p.orientation.iter().map(|x| x * x).sum();
            assert!(
                (norm - 1.0).abs() < 1e-12,
                "{name}: quaternion of body {b} not unit: {norm}"
            );
            let position = m.position.as_slice();
            assert!(
                rel_err(&p.position, position) < 1e-12,
                "{name}: position of body {b}"
            );
            let rotation: Vec<f64> = (0..9).map(|k| m.rotation[(k / 3, k % 3)]).collect();
            assert!(
                rel_err(r.as_flattened(), &rotation) < 1e-12,
                "{name}: rotation of body {b}"
            );
            let tw = &twists[6 * b..6 * b + 6];
            let want = [m.velocity.as_slice(), m.omega.as_slice()].concat();
            assert!(
                rel_err(tw, &want) < 1e-11,
                "{name}: twist of body {b}: {tw:?} vs {want:?}"
            );
            let ac = &accels[6 * b..6 * b + 6];
            let want = [m.acceleration.as_slice(), m.alpha.as_slice()].concat();
            assert!(
                rel_err(ac, &want) < 1e-10,
                "{name}: acceleration of body {b}: {ac:?} vs {want:?}"
            );
        }
    }
    eprintln!("{name}: worst relative difference of inverse dynamics over {n} states: {worst:.2e}");
}

#[test]
fn shipped_models_agree_with_the_reference() {
    for file in ["models/puma560.toml", "models/welder.toml"] {
        let text = std::fs::read_to_string(file).unwrap();
        agree(file, &text, 2000, 7);
    }
}

#[test]
fn random_tree_models_agree_with_the_reference() {
    for seed in 0..60 {
        let text = random_tree_model(seed);
        agree(&format!("random tree {seed}"), &text, 40, seed);
    }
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
