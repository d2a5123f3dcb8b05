//! The code `kidym::model!` generates and the interpreter behind the CLI run the same
//! instruction lists: they must agree to the last bit, for every function of every shipped
//! model, on 10 000 random states each.

mod common;

use common::{Rng, random_state};
use kidym::compiler::eval::Interpreted;
use kidym::runtime::Model as _;

kidym::model!("models/puma560.toml");
kidym::model!("models/welder.toml");

fn same_bits(what: &str, generated: &[f64], interpreted: &[f64]) {
    assert_eq!(generated.len(), interpreted.len(), "{what}: lengths");
    for (i, (g, s)) in generated.iter().zip(interpreted).enumerate() {
        assert_eq!(
            g.to_bits(),
            s.to_bits(),
            "{what}[{i}]: generated {g:e}, interpreted {s:e}"
        );
    }
}

macro_rules! compare_model {
    ($m:ident, $file:literal) => {{
        let interp =
            Interpreted::new(kidym::compiler::compile_file(std::path::Path::new($file)).unwrap());
        let mut rng = Rng::new(2024);
        for _ in 0..10_000 {
            let (t, qv, qdv, qddv) = random_state(&mut rng, $m::DOF);
            let q: [f64; $m::DOF] = qv.clone().try_into().unwrap();
            let qd: [f64; $m::DOF] = qdv.clone().try_into().unwrap();
            let qdd: [f64; $m::DOF] = qddv.clone().try_into().unwrap();
            let call = |name: &str, args: &[&[f64]]| interp.call(name, args).unwrap();
            same_bits(
                "inverse_dynamics",
                &$m::inverse_dynamics(t, &q, &qd, &qdd),
                &call("inverse_dynamics", &[&[t], &q, &qd, &qdd]),
            );
            same_bits(
                "rigid_body_dynamics",
                &$m::rigid_body_dynamics(&q, &qd, &qdd),
                &call("rigid_body_dynamics", &[&q, &qd, &qdd]),
            );
            same_bits(
                "kinetic_energy",
                &[$m::kinetic_energy(&q, &qd)],
                &call("kinetic_energy", &[&q, &qd]),
            );
            same_bits(
                "potential_energy",
                &[$m::potential_energy(&q)],
                &call("potential_energy", &[&q]),
            );
            same_bits(
                "dissipated_power",
                &[$m::dissipated_power(&q, &qd)],
                &call("dissipated_power", &[&q, &qd]),
            );
            same_bits(
                "external_power",
                &[$m::external_power(t, &q, &qd)],
                &call("external_power", &[&[t], &q, &qd]),
            );
            same_bits(
                "forward_kinematics",
                &$m::forward_kinematics(&q).to_array(),
                &call("forward_kinematics", &[&q]),
            );
            let poses: Vec<f64> = $m::body_poses(&q)
                .iter()
                .flat_map(|p| p.to_array())
                .collect();
            same_bits("body_poses", &poses, &call("body_poses", &[&q]));
            let points: Vec<f64> = $m::points(&q).iter().flatten().copied().collect();
            same_bits("points", &points, &call("points", &[&q]));
            let tw: Vec<f64> = $m::body_twists(&q, &qd)
                .iter()
                .flat_map(|p| p.to_array())
                .collect();
            same_bits("body_twists", &tw, &call("body_twists", &[&q, &qd]));
            let ac: Vec<f64> = $m::body_accelerations(&q, &qd, &qdd)
                .iter()
                .flat_map(|p| p.to_array())
                .collect();
            same_bits(
                "body_accelerations",
                &ac,
                &call("body_accelerations", &[&q, &qd, &qdd]),
            );
            let flat = |m: &[[f64; $m::DOF]; $m::DOF]| -> Vec<f64> {
                m.iter().flatten().copied().collect()
            };
            same_bits(
                "mass_matrix",
                &flat(&$m::mass_matrix(&q)),
                &call("mass_matrix", &[&q]),
            );
            same_bits(
                "gravity_vector",
                &$m::gravity_vector(&q),
                &call("gravity_vector", &[&q]),
            );
            same_bits(
                "bias_forces",
                &$m::bias_forces(&q, &qd),
                &call("bias_forces", &[&q, &qd]),
            );
            same_bits(
                "coriolis_matrix",
                &flat(&$m::coriolis_matrix(&q, &qd)),
                &call("coriolis_matrix", &[&q, &qd]),
            );
            // τ: the drive values of the random state, plus a random offset
            let tau: [f64; $m::DOF] =
                $m::inverse_dynamics(t, &q, &qd, &qdd).map(|x| x + rng.range(-5.0, 5.0));
            same_bits(
                "forward_dynamics",
                &$m::forward_dynamics(t, &q, &qd, &tau),
                &call("forward_dynamics", &[&[t], &q, &qd, &tau]),
            );
            // The trait objects agree too.
            let mut a = vec![0.0; $m::DOF];
            let mut b = vec![0.0; $m::DOF];
            kidym::runtime::Model::inverse_dynamics(&$m::Model, t, &qv, &qdv, &qddv, &mut a);
            interp.inverse_dynamics(t, &qv, &qdv, &qddv, &mut b);
            same_bits("Model::inverse_dynamics", &a, &b);
        }
    }};
}

#[test]
fn puma560_generated_equals_interpreted() {
    compare_model!(puma560, "models/puma560.toml");
}

#[test]
fn welder_generated_equals_interpreted() {
    compare_model!(welder, "models/welder.toml");
}

#[test]
fn generated_constants_describe_the_model() {
    assert_eq!(puma560::COORDINATES, ["q1", "q2", "q3", "q4", "q5", "q6"]);
    assert_eq!(puma560::DRIVES, ["M1", "M2", "M3", "M4", "M5", "M6"]);
    assert_eq!(welder::POINTS, ["K", "E", "D"]);
    assert_eq!(welder::BODIES[welder::TOOL], "torch");
    assert!(puma560::SOURCE.contains("name = \"puma560\""));
    let (lo, hi) = puma560::RANGES[1].unwrap();
    assert!((lo + 45f64.to_radians()).abs() < 1e-15 && (hi - 225f64.to_radians()).abs() < 1e-15);
}
