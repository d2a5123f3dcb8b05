//! The work–energy balance, the quadrature's order, the energy measures and the selection.

use super::*;

#[test]
fn work_energy_balance_holds_for_every_feasible_configuration() {
    let c = compare(&welder::Model, &tour(), &Options::default());
    let (worst, n) = balance(&c);
    assert_eq!(n, 8, "{}", report::table(&c));
    eprintln!("tour, 8 configurations: worst relative residual {worst:e}");
    for k in &c.configurations {
        let m = k.measures.as_ref().unwrap();
        // rest to rest, frictionless, no given forces
        assert_eq!((m.kinetic_start, m.kinetic_end), (0.0, 0.0));
        assert_eq!((m.dissipated, m.external), (0.0, 0.0));
        // Σ max(p, 0) = (Σ |p| + Σ p) / 2 at every sample, hence for the integrals
        let half = 0.5 * (m.energy_absolute + m.total_work);
        assert!((m.energy_drawn - half).abs() < 1e-12 * m.energy_absolute);
        assert_eq!(m.total_work, m.work.iter().sum::<f64>());
    }
}

/// The welder with damping, Coulomb friction, a spring, a given force and motors on every
/// drive: every term of the balance is non-zero.
fn loaded_welder(resistance: f64) -> String {
    let mut t = welder_text();
    t.push_str(
        r#"
[[element]]
kind = "damper"
coordinate = "q2"
coefficient = 3.0

[[element]]
kind = "friction"
coordinate = "q3"
value = 1.5

[[element]]
kind = "spring"
coordinate = "q2"
stiffness = 20.0
rest = 0.2

[[element]]
kind = "force"
body = "torch"
force = [0, 0, "-20 * (1 + sin(3 * t))"]
"#,
    );
    for (i, ratio) in [60.0, -100.0, 50.0, 70.0, 70.0, -75.0].iter().enumerate() {
        t.push_str(&format!(
            "\n[[element]]\nkind = \"rotor\"\ndrive = \"M{}\"\ninertia = 2e-4\nratio = {ratio}\nviscous = 1e-3\ncoulomb = 0.02\ntorque_constant = 0.25\nresistance = {resistance}\n",
            i + 1
        ));
    }
    t
}

#[test]
fn balance_with_dissipation_external_forces_and_motors() {
    let m = interpret(&loaded_welder(1.2));
    let c = compare(&m, &tour(), &Options::default());
    let (worst, n) = balance(&c);
    assert!(n >= 4, "{}", report::table(&c));
    eprintln!("loaded welder: {n} feasible, worst relative residual {worst:e}");
    for k in c.configurations.iter().filter(|k| k.feasible()) {
        let m = k.measures.as_ref().unwrap();
        assert!(m.dissipated > 0.0 && m.external != 0.0 && m.potential_end != 0.0);
        // copper losses only add: the supply gives at least what the drives deliver
        let e = m.electrical.expect("motors on every drive");
        assert!(e > m.energy_drawn, "{}: {e} vs {}", k.name, m.energy_drawn);
    }
    // without winding resistance the electrical energy is the energy drawn, exactly
    let ideal = compare(
        &interpret(&loaded_welder(0.0)),
        &tour(),
        &Options::default(),
    );
    for k in ideal.configurations.iter().filter(|k| k.feasible()) {
        let m = k.measures.as_ref().unwrap();
        assert_eq!(m.electrical, Some(m.energy_drawn), "{}", k.name);
    }
}

#[test]
fn the_electrical_criterion_without_motors_falls_back_and_says_so() {
    let options = Options {
        criterion: Criterion::Electrical,
        samples: 201,
        ..Options::default()
    };
    let c = compare(&welder::Model, &tour(), &options);
    assert_eq!(c.criterion_used, Criterion::EnergyDrawn);
    assert!(
        c.notes[0].contains("M1, M2, M3, M4, M5, M6 have none"),
        "{:?}",
        c.notes
    );
    assert!(
        c.configurations
            .iter()
            .all(|k| k.measures.as_ref().unwrap().electrical.is_none())
    );
    let by_drawn = compare(
        &welder::Model,
        &tour(),
        &Options {
            criterion: Criterion::EnergyDrawn,
            samples: 201,
            ..Options::default()
        },
    );
    assert_eq!(c.selection, by_drawn.selection);
    assert!(report::table(&c).contains("Note: the electrical energy needs motor constants"));
}

#[test]
fn simpson_converges_at_order_four() {
    let runs: Vec<Comparison> = [51, 101, 201]
        .iter()
        .map(|&n| {
            let o = Options {
                samples: n,
                ..Options::default()
            };
            compare(&welder::Model, &tour(), &o)
        })
        .collect();
    for k in 0..8 {
        let w: Vec<f64> = runs
            .iter()
            .map(|c| c.configurations[k].measures.as_ref().unwrap().total_work)
            .collect();
        let ratio = (w[0] - w[1]) / (w[1] - w[2]);
        eprintln!(
            "{:16} total work {:.12} → {:.12} → {:.12}: ratio {ratio:.2}",
            runs[0].configurations[k].name, w[0], w[1], w[2]
        );
        // 16 for Simpson's rule (README: 15.6–16.0 measured)
        assert!((15.5..16.1).contains(&ratio), "ratio {ratio}");
    }
    // the public rule: the same ratio on a known integral
    let err = |n: usize| {
        let h = 2.0 / (n - 1) as f64;
        let f: Vec<f64> = (0..n).map(|k| (k as f64 * h).exp()).collect();
        quadrature::simpson(&f, h) - (2.0_f64.exp() - 1.0)
    };
    let r = err(11) / err(21);
    assert!((r - 16.0).abs() < 0.5, "{r}");
}

#[test]
fn the_spiral_of_the_model_file_balances_and_converges() {
    let spiral = welder::motion("spiral").expect("the welder's spiral");
    let options = Options {
        label: Some("spiral".into()),
        ..Options::default()
    };
    let c = compare(&welder::Model, &spiral, &options);
    let (worst, n) = balance(&c);
    eprintln!("spiral: {n} feasible, worst relative residual {worst:e}");
    assert!(n >= 2, "{}", report::table(&c));
    // the interpreter's model and motion give the same document
    let interpreted = interpret(&welder_text());
    let b = compare(
        &interpreted,
        &interpreted.motion("spiral").unwrap(),
        &options,
    );
    assert_eq!(report::json(&c), report::json(&b));
    // Simpson's order on the spiral: N, 2N − 1, 4N − 3 samples
    let runs: Vec<Comparison> = [101, 201, 401]
        .iter()
        .map(|&samples| {
            let o = Options {
                samples,
                ..Options::default()
            };
            compare(&welder::Model, &spiral, &o)
        })
        .collect();
    for (k, conf) in c.configurations.iter().enumerate() {
        let w: Option<Vec<f64>> = runs
            .iter()
            .map(|r| r.configurations[k].measures.as_ref().map(|m| m.total_work))
            .collect();
        let (Some(w), true) = (w, conf.feasible()) else {
            continue;
        };
        let ratio = (w[0] - w[1]) / (w[1] - w[2]);
        eprintln!(
            "spiral, {}: total work {:?}: ratio {ratio:.2}",
            conf.name, w
        );
        assert!(
            (15.5..16.1).contains(&ratio),
            "{}: ratio {ratio}",
            conf.name
        );
    }
}

#[test]
fn wrist_twins_tie_they_are_the_same_arm_dynamically() {
    // With the centres of mass of the wrist, gripper and torch on their x axes (and their
    // inertias diagonal) flipping the wrist (q4 + π, −q5, q6 + π) moves no mass, so every
    // measure of the twins is equal. (The shipped welder has them off the axes.)
    let text = welder_text()
        .replacen("center = [0.02, 0.004, -0.006]", "center = [0.02, 0, 0]", 1)
        .replacen("center = [0.01, 0.003, 0.002]", "center = [0.01, 0, 0]", 1)
        .replacen("center = [0.15, 0, 0.02]", "center = [0.15, 0, 0]", 1);
    assert_eq!(text.matches("center = [0.02, 0, 0]").count(), 1);
    let symmetric = interpret(&text);
    let options = Options {
        configurations: Some(vec![0, 2]),
        ..Options::default()
    };
    for criterion in [
        Criterion::TotalWork,
        Criterion::EnergyDrawn,
        Criterion::PeakDrive,
    ] {
        let c = compare(
            &symmetric,
            &tour(),
            &Options {
                criterion,
                ..options.clone()
            },
        );
        assert_eq!(c.selection, Selection::Tie(vec![0, 1]), "{criterion}");
        let json: serde_json::Value = serde_json::from_str(&report::json(&c)).unwrap();
        assert_eq!(json["tie"], serde_json::json!(["upper", "upper_flip"]));
        assert!(report::table(&c).contains("a tie between upper, upper_flip"));
    }
}

#[test]
fn total_work_and_energy_drawn_disagree_where_one_configuration_regenerates() {
    // A heavy wrist body with its centre of mass off the wrist axis (gripper and torch
    // massless): flipping the wrist now puts that mass on the other side. Only q5 moves,
    // slowly, from 0.3 to 1.3 rad with the forearm horizontal. In the configuration that
    // follows this law (A) the mass only descends, so drive 5 only brakes: the energy
    // drawn is nothing, the total work the large drop ΔΠ_A < 0. In its twin (B) the mass
    // dips a little and then rises by less than A's drop: |total work| is smaller, but the
    // rise must be paid for. So the paper's criterion picks B, energy drawn picks A.
    let text = without_limits(&welder_text())
        .replacen(
            "mass = 0.34\ncenter = [0.02, 0.004, -0.006]",
            "mass = 5.0\ncenter = [0.05, 0, 0.1]",
            1,
        )
        .replacen("mass = 0.09", "mass = 0.0", 1)
        .replacen("mass = 1.5", "mass = 0.0", 1);
    let model = interpret(&text);
    let (a, b) = (
        [0.0, -0.5, 0.5, 0.0, 0.3, 0.0],
        [0.0, -0.5, 0.5, 0.0, 1.3, 0.0],
    );
    let duration = 10.0;
    let motion = joint_motion(a, b, duration);
    // A: the configuration whose solution at the start is the law's
    let pose = welder::forward_kinematics(&a);
    let sols = welder::ik_all(&pose, &[[0.0; 6]; 8]);
    let ia = (0..8)
        .find(|&i| sols[i].is_ok_and(|s| (0..6).all(|j| (s[j] - a[j]).abs() < 1e-9)))
        .unwrap();
    let ib = model.wrist_twin(ia).unwrap();
    // the construction: A's potential falls by m g (a Δsin q5 − c Δcos q5), B's rises
    let (m, g, x, z) = (5.0, 9.81, 0.05, 0.1);
    let drop = m * g * (x * (1.3_f64.sin() - 0.3_f64.sin()) - z * (1.3_f64.cos() - 0.3_f64.cos()));
    let rise = m * g * (-x * (1.3_f64.sin() - 0.3_f64.sin()) - z * (1.3_f64.cos() - 0.3_f64.cos()));
    // B's dip: its potential is least where tan q5 = x / z
    let dip = {
        let pb = |q: f64| m * g * (-x * q.sin() - z * q.cos());
        pb((x / z).atan()) - pb(0.3)
    };
    assert!(drop > 0.0 && rise > 0.0 && rise < drop && dip < 0.0);
    let options = |criterion| Options {
        criterion,
        configurations: Some(vec![ia, ib]),
        ..Options::default()
    };
    let by_work = compare(&model, &motion, &options(Criterion::TotalWork));
    let by_drawn = compare(&model, &motion, &options(Criterion::EnergyDrawn));
    let ma = by_work.configurations[0].measures.as_ref().unwrap();
    let mb = by_work.configurations[1].measures.as_ref().unwrap();
    eprintln!(
        "A ({}): total work {:.6} J, drawn {:.3e} J; B ({}): total work {:.6} J, drawn {:.6} J",
        by_work.configurations[0].name,
        ma.total_work,
        ma.energy_drawn,
        by_work.configurations[1].name,
        mb.total_work,
        mb.energy_drawn
    );
    // the measures agree with the physics (slow: kinetic terms are small)
    assert!(
        (ma.total_work + drop).abs() < 1e-6,
        "{} vs {}",
        ma.total_work,
        -drop
    );
    assert!(
        (mb.total_work - rise).abs() < 1e-6,
        "{} vs {rise}",
        mb.total_work
    );
    assert!(ma.energy_drawn < 1e-9, "{}", ma.energy_drawn);
    assert!((mb.energy_drawn - (rise - dip)).abs() < 1e-2 * rise);
    assert_eq!(by_work.selection, Selection::Chosen(1));
    assert_eq!(by_drawn.selection, Selection::Chosen(0));
    assert_eq!(by_drawn.selected().unwrap().index, ia);
}
