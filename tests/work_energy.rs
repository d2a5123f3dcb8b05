//! Work–energy balance along smooth joint motions: the work of the drives plus the work of
//! the given forces equals the change of kinetic and potential energy plus the energy
//! dissipated — a law, checked on the numbers of the generated functions.

mod common;

use common::{Rng, random_tree_model};
use kidym::compiler::eval::Interpreted;
use kidym::runtime::Model;

/// A smooth motion: q_i(t) = c_i + Σ_k a_ik sin(w_ik t + p_ik), with exact rates.
struct Motion {
    terms: Vec<Vec<(f64, f64, f64)>>,
    offset: Vec<f64>,
}

impl Motion {
    fn random(rng: &mut Rng, dof: usize) -> Self {
        let terms = (0..dof)
            .map(|_| {
                (0..3)
                    .map(|_| {
                        (
                            rng.range(-0.6, 0.6),
                            rng.range(0.3, 3.0),
                            rng.range(0.0, 6.0),
                        )
                    })
                    .collect()
            })
            .collect();
        Motion {
            terms,
            offset: rng.vec(dof, -1.0, 1.0),
        }
    }

    fn state(&self, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let mut q = self.offset.clone();
        let mut qd = vec![0.0; q.len()];
        let mut qdd = vec![0.0; q.len()];
        for (i, terms) in self.terms.iter().enumerate() {
            for &(a, w, p) in terms {
                q[i] += a * (w * t + p).sin();
                qd[i] += a * w * (w * t + p).cos();
                qdd[i] -= a * w * w * (w * t + p).sin();
            }
        }
        (q, qd, qdd)
    }
}

/// 10-point Gauss–Legendre nodes and weights on [−1, 1].
const GL10: [(f64, f64); 10] = [
    (-0.9739065285171717, 0.0666713443086881),
    (-0.8650633666889845, 0.1494513491505806),
    (-0.6794095682990244, 0.219086362515982),
    (-0.4333953941292472, 0.2692667193099963),
    (-0.1488743389816312, 0.2955242247147529),
    (0.1488743389816312, 0.2955242247147529),
    (0.4333953941292472, 0.2692667193099963),
    (0.6794095682990244, 0.219086362515982),
    (0.8650633666889845, 0.1494513491505806),
    (0.9739065285171717, 0.0666713443086881),
];

/// Checks the balance on [0, T]; returns the relative residual.
fn balance(model: &dyn Model, motion: &Motion, duration: f64) -> f64 {
    let dof = model.dof();
    let panels = 400;
    let h = duration / panels as f64;
    let (mut net, mut scale) = (0.0, 0.0);
    let mut tau = vec![0.0; dof];
    for k in 0..panels {
        let mid = (k as f64 + 0.5) * h;
        for &(x, w) in &GL10 {
            let t = mid + 0.5 * h * x;
            let (q, qd, qdd) = motion.state(t);
            model.inverse_dynamics(t, &q, &qd, &qdd, &mut tau);
            let drive: f64 = tau.iter().zip(&qd).map(|(m, v)| m * v).sum();
            // Friction enters the drive power and the dissipation identically, so the
            // integrand below is smooth even where a rate changes sign.
            let p = drive + model.external_power(t, &q, &qd) - model.dissipated_power(&q, &qd);
            net += 0.5 * h * w * p;
            scale += 0.5 * h * w * drive.abs();
        }
    }
    let (q0, qd0, _) = motion.state(0.0);
    let (q1, qd1, _) = motion.state(duration);
    let de = model.kinetic_energy(&q1, &qd1) - model.kinetic_energy(&q0, &qd0)
        + model.potential_energy(&q1)
        - model.potential_energy(&q0);
    (net - de).abs() / scale.max(de.abs())
}

#[test]
fn shipped_models_balance_work_and_energy() {
    let mut rng = Rng::new(11);
    for file in ["models/puma560.toml", "models/welder.toml"] {
        let m =
            Interpreted::new(kidym::compiler::compile_file(std::path::Path::new(file)).unwrap());
        for _ in 0..3 {
            let motion = Motion::random(&mut rng, m.dof());
            let r = balance(&m, &motion, 4.0);
            eprintln!("{file}: relative residual {r:.2e}");
            // 1.7e-15 measured (README)
            assert!(r < 2.5e-15, "{file}: work–energy residual {r:e}");
        }
    }
}

#[test]
fn random_tree_models_with_every_element_balance_work_and_energy() {
    let mut rng = Rng::new(12);
    let mut worst = 0.0_f64;
    for seed in 100..120 {
        let m =
            Interpreted::new(kidym::compiler::compile("tree", &random_tree_model(seed)).unwrap());
        let motion = Motion::random(&mut rng, m.dof());
        let r = balance(&m, &motion, 3.0);
        // 3.9e-15 measured (README)
        assert!(r < 6e-15, "tree {seed}: work–energy residual {r:e}");
        worst = worst.max(r);
    }
    eprintln!("random trees: worst relative residual {worst:.2e}");
}
