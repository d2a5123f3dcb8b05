//! URDF in (`kidym import`, `kidym::compiler::urdf`): the imported model against outside
//! implementations on the same URDF — dynibo's inverse dynamics (a numeric Newton–Euler
//! crate that reads URDF; it has no mimic joints, so a mimic robot is compared with its
//! followers freed and projected: `q_f = m q_l + o`, `τ_l = τ_l + m τ_f`) and an
//! independent numeric forward kinematics (`fk.rs`, through urdf-rs) — to 1e-12 relative,
//! on the robots of `tests/data/urdf/` and on random trees (`random.rs`).
#![cfg(feature = "cli")]

#[path = "../common/mod.rs"]
mod common;
mod errors;
mod fk;
mod random;
mod rebuild;
mod reference;
mod scale;
mod transmission;
mod warnings;

use common::Rng;
use kidym::compiler::eval::Interpreted;
use kidym::compiler::urdf::{self, Mapped, Options};
use kidym::runtime::Pose;
use random::MimicOf;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Relative agreement required of drive values (to the largest |τ| of the state) and of
/// positions (to the largest of 1 m and |p|); rotation entries absolutely.
const REL: f64 = 1e-12;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/urdf")
        .join(name)
}

/// Imports `text` and compiles the model with standard gravity (dynibo's 9.80665 m/s²).
fn import(name: &str, text: &str, tool: Option<&str>) -> (Mapped, Interpreted) {
    let opts = Options {
        tool: tool.map(str::to_string),
    };
    let mapped = urdf::import(name, text, &opts).unwrap_or_else(|d| panic!("{}", d.render()));
    let from = "gravity = [0, 0, -9.81]";
    assert_eq!(mapped.text.matches(from).count(), 1);
    let model = mapped.text.replace(from, "gravity = [0, 0, -9.80665]");
    let compiled = kidym::compiler::compile("imported.toml", &model)
        .unwrap_or_else(|d| panic!("{}\n{}", d.render(), mapped.text));
    (mapped, Interpreted::new(compiled))
}

struct Worst {
    fk: f64,
    id: f64,
}

/// Forward kinematics of every link against `fk::link_frames`; the worst relative error.
fn check_fk(text: &str, mapped: &Mapped, ours: &Interpreted, states: &[[Vec<f64>; 3]]) -> f64 {
    let robot = urdf_rs::read_from_string(text).expect("urdf-rs reads it");
    let link_of: HashMap<&str, &str> = mapped
        .bodies
        .iter()
        .map(|(b, l)| (b.as_str(), l.as_str()))
        .collect();
    let bodies: Vec<String> = ours
        .compiled()
        .model
        .bodies
        .iter()
        .map(|b| b.name.clone())
        .collect();
    let mut worst = 0.0_f64;
    for [q, _, _] in states {
        let values: HashMap<String, f64> = mapped
            .coordinates
            .iter()
            .zip(q)
            .map(|((_, j), &v)| (j.clone(), v))
            .collect();
        let frames = fk::link_frames(&robot, &values);
        let poses = ours.call("body_poses", &[q]).unwrap();
        for (b, name) in bodies.iter().enumerate() {
            let pose = Pose::from_array(<[f64; 7]>::try_from(&poses[7 * b..7 * b + 7]).unwrap());
            let (r, p) = &frames[link_of[name.as_str()]];
            let rot = pose.rotation();
            for i in 0..3 {
                let e = (pose.position[i] - p[i]).abs() / p.norm().max(1.0);
                assert!(
                    e <= REL,
                    "link `{name}`: position {i} differs by {e:e} (q = {q:?})"
                );
                worst = worst.max(e);
                for j in 0..3 {
                    let e = (rot[i][j] - r[(i, j)]).abs();
                    assert!(
                        e <= REL,
                        "link `{name}`: rotation ({i}, {j}) differs by {e:e}"
                    );
                    worst = worst.max(e);
                }
            }
        }
    }
    worst
}

/// `rigid_body_dynamics` against dynibo's inverse dynamics of `plain` (the URDF without
/// `<mimic>`), the followers' loads projected onto their leaders.
fn check_id(
    plain: &str,
    tag: &str,
    mimics: &[MimicOf],
    mapped: &Mapped,
    ours: &Interpreted,
    states: &[[Vec<f64>; 3]],
) -> f64 {
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("urdf-{tag}.urdf"));
    std::fs::write(&path, plain).unwrap();
    let mut robot =
        dynibo::Robot::from_urdf(&path).unwrap_or_else(|e| panic!("dynibo cannot load {tag}: {e}"));
    let n = robot.generalized_count();
    let coordinate: HashMap<&str, usize> = mapped
        .coordinates
        .iter()
        .enumerate()
        .map(|(k, (_, j))| (j.as_str(), k))
        .collect();
    let follower: HashMap<&str, (usize, f64, f64)> = mimics
        .iter()
        .map(|(f, l, m, o)| (f.as_str(), (coordinate[l.as_str()], *m, *o)))
        .collect();
    let dof: Vec<String> = (0..n)
        .map(|d| robot.joint_name(d).unwrap().to_string())
        .collect();
    let mut worst = 0.0_f64;
    let mut tau = vec![0.0; n];
    for [q, qd, qdd] in states {
        let mut full = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        for (d, name) in dof.iter().enumerate() {
            let (k, m, o) = match coordinate.get(name.as_str()) {
                Some(&k) => (k, 1.0, 0.0),
                None => follower[name.as_str()],
            };
            full[0][d] = m * q[k] + o;
            full[1][d] = m * qd[k];
            full[2][d] = m * qdd[k];
        }
        robot
            .inverse_dynamics(&full[0], &full[1], &full[2], &[], &mut tau)
            .unwrap();
        let mut expected = vec![0.0; q.len()];
        for (d, name) in dof.iter().enumerate() {
            match coordinate.get(name.as_str()) {
                Some(&k) => expected[k] += tau[d],
                None => {
                    let (k, m, _) = follower[name.as_str()];
                    expected[k] += m * tau[d];
                }
            }
        }
        let mine = ours.call("rigid_body_dynamics", &[q, qd, qdd]).unwrap();
        let scale = expected.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let diff = mine
            .iter()
            .zip(&expected)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        let e = if scale > 0.0 { diff / scale } else { diff };
        assert!(
            e <= REL,
            "{tag}: drive values differ by {e:e} relative\n  kidym  {mine:?}\n  dynibo {expected:?}\n  q = {q:?}"
        );
        worst = worst.max(e);
    }
    worst
}

/// The equations of motion of a model with mimic joints, by their other derivations:
/// `M q̈ = ID(q, q̇, q̈) − ID(q, q̇, 0)` (CRBA against Newton–Euler), forward dynamics
/// inverting inverse dynamics, and `J q̇` the tool's twist (the Jacobian's summed columns
/// against the time derivative of its pose). The worst relative error.
fn check_laws(ours: &Interpreted, states: &[[Vec<f64>; 3]]) -> f64 {
    let n = ours.compiled().model.dof();
    let tool = ours.compiled().model.bodies.len() - 1;
    let rel = |a: &[f64], b: &[f64]| {
        let scale = b.iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
        a.iter()
            .zip(b)
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
            / scale
    };
    let mut worst = 0.0_f64;
    for [q, qd, qdd] in states {
        let zero = vec![0.0; n];
        let id = ours.call("rigid_body_dynamics", &[q, qd, qdd]).unwrap();
        let free = ours.call("rigid_body_dynamics", &[q, qd, &zero]).unwrap();
        let m = ours.call("mass_matrix", &[q]).unwrap();
        let mq: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| m[i * n + j] * qdd[j]).sum())
            .collect();
        let diff: Vec<f64> = id.iter().zip(&free).map(|(a, b)| a - b).collect();
        let e1 = rel(&mq, &diff);
        let tau = ours
            .call("inverse_dynamics", &[&[0.0], q, qd, qdd])
            .unwrap();
        let back = ours
            .call("forward_dynamics", &[&[0.0], q, qd, &tau])
            .unwrap();
        let e2 = rel(&back, qdd);
        let jac = ours.call("jacobian", &[q]).unwrap();
        let jq: Vec<f64> = (0..6)
            .map(|r| (0..n).map(|c| jac[r * n + c] * qd[c]).sum())
            .collect();
        let tw = ours.call("body_twists", &[q, qd]).unwrap();
        let e3 = rel(&jq, &tw[6 * tool..6 * tool + 6]);
        for (what, e) in [
            ("M q̈ against Newton–Euler", e1),
            ("forward dynamics", e2),
            ("J q̇", e3),
        ] {
            assert!(e <= 1e-9, "{what}: relative error {e:e} (q = {q:?})");
        }
        worst = worst.max(e1).max(e2).max(e3);
    }
    worst
}

fn states(rng: &mut Rng, dof: usize, n: usize) -> Vec<[Vec<f64>; 3]> {
    (0..n)
        .map(|_| {
            [
                rng.vec(dof, -1.0, 1.0),
                rng.vec(dof, -2.0, 2.0),
                rng.vec(dof, -2.0, 2.0),
            ]
        })
        .collect()
}

/// Strips every `<mimic .../>` element.
fn without_mimic(text: &str) -> String {
    text.lines()
        .filter(|l| !l.trim_start().starts_with("<mimic"))
        .map(|l| format!("{l}\n"))
        .collect()
}

fn shared_robot(file: &str, tool: Option<&str>, mimics: &[MimicOf]) -> Worst {
    let text = std::fs::read_to_string(data(file)).unwrap();
    let (mapped, ours) = import(file, &text, tool);
    let mut rng = Rng::new(10);
    let s = states(&mut rng, mapped.coordinates.len(), 300);
    let w = Worst {
        fk: check_fk(&text, &mapped, &ours, &s),
        id: check_id(&without_mimic(&text), file, mimics, &mapped, &ours, &s),
    };
    let laws = check_laws(&ours, &s);
    eprintln!(
        "{file}: M q̈, forward dynamics and J q̇ by their other derivations: worst relative error {laws:.2e}"
    );
    eprintln!(
        "{file}: 300 states, worst relative error: forward kinematics {:.2e}, inverse dynamics {:.2e}",
        w.fk, w.id
    );
    w
}

#[test]
fn ur5_matches_dynibo_and_numeric_fk() {
    shared_robot("ur5_robot.urdf", Some("tool0"), &[]);
}

#[test]
fn double_pendulum_with_continuous_joints_matches() {
    shared_robot("double_pendulum_continuous.urdf", None, &[]);
}

#[test]
fn so101_cad_export_matches() {
    shared_robot("so101.urdf", None, &[]);
}

#[test]
fn panda_with_mimic_finger_matches() {
    let mimic = [(
        "panda_finger_joint2".to_string(),
        "panda_finger_joint1".to_string(),
        1.0,
        0.0,
    )];
    shared_robot("panda.urdf", Some("panda_hand_tcp"), &mimic);
}

#[test]
fn random_trees_match_dynibo_and_numeric_fk() {
    let mut rng = Rng::new(2026);
    let (mut fk, mut id, mut laws, mut with_mimic) = (0.0_f64, 0.0_f64, 0.0_f64, 0);
    const ROBOTS: usize = 60;
    for k in 0..ROBOTS {
        let links = 2 + rng.below(11);
        let r = random::random_urdf(&mut rng, links);
        let tag = format!("random{k}");
        let (mapped, ours) = import(&tag, &r.text, None);
        let s = states(&mut rng, mapped.coordinates.len(), 20);
        fk = fk.max(check_fk(&r.text, &mapped, &ours, &s));
        id = id.max(check_id(
            &r.without_mimic,
            &tag,
            &r.mimics,
            &mapped,
            &ours,
            &s,
        ));
        with_mimic += usize::from(!r.mimics.is_empty());
        laws = laws.max(check_laws(&ours, &s));
    }
    assert!(
        with_mimic >= ROBOTS / 4,
        "only {with_mimic} random robots have mimic joints"
    );
    eprintln!(
        "{ROBOTS} random URDF trees ({with_mimic} with mimic joints), 20 states each: worst relative error: forward kinematics {fk:.2e}, inverse dynamics {id:.2e}; M q̈, forward dynamics, J q̇ {laws:.2e}"
    );
}
