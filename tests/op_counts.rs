//! Size of the generated code: the exact operation counts of every generated function of
//! both shipped models (an insta snapshot, so any change shows in review), the figures the
//! README quotes, and the linear growth of the dynamics with the number of bodies (shown on
//! generated serial chains of 6, 12, 24 and 48 revolute bodies), and the growth of the
//! Coriolis matrix and forward dynamics on those chains and on humanoid-like trees of
//! bounded depth.

mod common;

use common::chain::serial_chain;
use kidym::compiler::sym::{Func, Op};
use std::fmt::Write as _;

/// Arithmetic operation counts of (rigid_body_dynamics, inverse_dynamics).
fn counts(name: &str, text: &str) -> (usize, usize) {
    let c = kidym::compiler::compile(name, text).unwrap_or_else(|d| panic!("{}", d.render()));
    let op = |f: &str| c.function(f).unwrap().op_count();
    let (rb, id) = (op("rigid_body_dynamics"), op("inverse_dynamics"));
    eprintln!("{name}: rigid_body_dynamics {rb}; inverse_dynamics {id}");
    (rb.arithmetic(), id.arithmetic())
}

#[test]
fn operation_count_grows_linearly_with_the_bodies() {
    let sizes = [6, 12, 24, 48];
    let ops: Vec<(usize, usize)> = sizes
        .iter()
        .map(|&n| counts(&format!("chain{n}.toml"), &serial_chain(n)))
        .collect();
    let mut table = String::from(
        "bodies | rigid_body_dynamics | per body | inverse_dynamics | per body\n\
         -------|---------------------|----------|------------------|---------\n",
    );
    for (&n, &(rb, id)) in sizes.iter().zip(&ops) {
        let _ = writeln!(
            table,
            "{n:>6} | {rb:>19} | {:>8.1} | {id:>16} | {:>8.1}",
            rb as f64 / n as f64,
            id as f64 / n as f64
        );
    }
    eprintln!("{table}");
    // The README's table ("Performance"): rigid_body_dynamics of the chains, exactly.
    let rigid: Vec<usize> = ops.iter().map(|&(rb, _)| rb).collect();
    assert_eq!(rigid, [683, 1576, 3368, 6952], "{table}");
    insta::assert_snapshot!("serial_chains", table);
    for (what, pick) in [("rigid_body_dynamics", 0), ("inverse_dynamics", 1)] {
        let o: Vec<f64> = ops
            .iter()
            .map(|&(rb, id)| if pick == 0 { rb } else { id } as f64)
            .collect();
        // Increments per added body: 12 → 24 and 24 → 48.
        let inc1 = (o[2] - o[1]) / 12.0;
        let inc2 = (o[3] - o[2]) / 24.0;
        assert!(
            (inc1 - inc2).abs() <= 0.1 * inc1.max(inc2),
            "{what}: per-body increments {inc1:.1} (12→24) and {inc2:.1} (24→48) differ by more than 10%\n{table}"
        );
        let (per12, per48) = (o[1] / 12.0, o[3] / 48.0);
        assert!(
            per48 <= 1.5 * per12 && per12 <= 1.5 * per48,
            "{what}: {per48:.1} operations per body at 48 bodies, {per12:.1} at 12\n{table}"
        );
        eprintln!("{what}: {inc1:.1} operations per added body (12→24), {inc2:.1} (24→48)");
    }
}

/// One line per generated function: every counter of its `OpCount`, and its `abs` and
/// `sign` calls apart (the README names them; `OpCount` sums them into `other`).
fn count_table(file: &str) -> String {
    let c = kidym::compiler::compile_file(std::path::Path::new(file))
        .unwrap_or_else(|d| panic!("{}", d.render()));
    let mut out = String::from(
        "function                 arith   add   mul   div   neg  sqrt  trig  atrig other   abs  sign select\n",
    );
    for f in &c.functions {
        let o = f.op_count();
        let calls = |g: Func| {
            f.program
                .instrs
                .iter()
                .filter(|i| i.op == Op::Call(g))
                .count()
        };
        let _ = writeln!(
            out,
            "{:<24} {:>5} {:>5} {:>5} {:>5} {:>5} {:>5} {:>5} {:>6} {:>5} {:>5} {:>5} {:>6}",
            f.name,
            o.arithmetic(),
            o.add,
            o.mul,
            o.div,
            o.neg,
            o.sqrt,
            o.trig,
            o.inverse_trig,
            o.other,
            calls(Func::Abs),
            calls(Func::Sign),
            o.select
        );
    }
    out
}

#[test]
fn puma560_operation_counts() {
    insta::assert_snapshot!(count_table("models/puma560.toml"));
}

#[test]
fn welder_operation_counts() {
    insta::assert_snapshot!(count_table("models/welder.toml"));
}

/// The README's table of the PUMA 560's counts (README.md, "Performance").
#[test]
fn puma560_counts_the_readme_quotes() {
    let c = kidym::compiler::compile_file(std::path::Path::new("models/puma560.toml")).unwrap();
    let op = |f: &str| c.function(f).unwrap().op_count();
    let rb = op("rigid_body_dynamics");
    assert_eq!(
        (rb.arithmetic(), rb.add, rb.mul, rb.trig),
        (337, 145, 192, 4)
    );
    let id = op("inverse_dynamics");
    assert_eq!((id.arithmetic(), id.trig, id.other), (391, 4, 6));
    // the flange's angle drops out of the mass matrix too (its body is axisymmetric)
    let mm = op("mass_matrix");
    assert_eq!((mm.arithmetic(), mm.trig), (189, 4));
    let fk = op("forward_kinematics");
    assert_eq!((fk.arithmetic(), fk.trig), (130, 9));
    let all = c.function("ik_all").unwrap();
    let o = all.op_count();
    assert_eq!(
        (o.arithmetic(), o.add, o.mul, o.div, o.neg),
        (465, 173, 265, 11, 16)
    );
    let calls = |g: Func| {
        all.program
            .instrs
            .iter()
            .filter(|i| i.op == Op::Call(g))
            .count()
    };
    let atan2 = all
        .program
        .instrs
        .iter()
        .filter(|i| i.op == Op::Atan2)
        .count();
    assert_eq!(
        (atan2, o.sqrt, calls(Func::Abs), calls(Func::Sign), o.select),
        (20, 20, 19, 4, 42)
    );
}

#[test]
fn puma560_rigid_body_dynamics_within_600_operations() {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models/puma560.toml"),
    )
    .unwrap();
    let (rb, id) = counts("puma560.toml", &text);
    eprintln!("puma560: {rb} arithmetic operations (rigid body), {id} (with rotors and friction)");
    assert!(
        rb <= 600,
        "the PUMA 560's rigid-body dynamics has {rb} arithmetic operations, more than 600"
    );
}

#[test]
fn puma560_equation_of_motion_operation_counts() {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models/puma560.toml"),
    )
    .unwrap();
    let c = kidym::compiler::compile("puma560.toml", &text).unwrap();
    let op = |f: &str| c.function(f).unwrap().op_count();
    let rb = op("rigid_body_dynamics").arithmetic();
    for f in [
        "mass_matrix",
        "gravity_vector",
        "bias_forces",
        "coriolis_matrix",
        "forward_dynamics",
    ] {
        eprintln!("puma560: {f} {}", op(f));
    }
    // CRBA's composites and one 6-vector per ancestor: a small multiple of one Newton–Euler
    // pass, not one pass per column
    let mm = op("mass_matrix").arithmetic();
    assert!(mm <= 2 * rb, "mass_matrix {mm}, rigid_body_dynamics {rb}");
    assert!(op("gravity_vector").arithmetic() <= rb);
    assert!(op("bias_forces").arithmetic() <= rb);
    // the recursions (mech/coriolis.rs, mech/aba.rs) are kept only where cheaper: the
    // PUMA keeps the counts of the Christoffel and LᵀDL constructions
    let (c, f) = (
        op("coriolis_matrix").arithmetic(),
        op("forward_dynamics").arithmetic(),
    );
    assert!(
        c <= 1115 && f <= 818,
        "coriolis_matrix {c}, forward_dynamics {f}"
    );
    // one division per pivot (a constant pivot folds to a constant reciprocal)
    assert!(
        op("forward_dynamics").div <= 6,
        "more than one division per pivot"
    );
}

/// Arithmetic operation counts of (coriolis_matrix, forward_dynamics).
fn equation_counts(name: &str, text: &str) -> (usize, usize) {
    let c = kidym::compiler::compile(name, text).unwrap_or_else(|d| panic!("{}", d.render()));
    let op = |f: &str| c.function(f).unwrap().op_count().arithmetic();
    (op("coriolis_matrix"), op("forward_dynamics"))
}

#[test]
fn coriolis_and_forward_dynamics_grow_with_the_tree_not_cubically() {
    let mut table = String::from(
        "model        | joints | coriolis_matrix | per joint | forward_dynamics | per joint\n\
         -------------|--------|-----------------|-----------|------------------|----------\n",
    );
    let mut row = |name: &str, n: usize, (c, f): (usize, usize)| {
        let _ = writeln!(
            table,
            "{name:<12} | {n:>6} | {c:>15} | {:>9.1} | {f:>16} | {:>9.1}",
            c as f64 / n as f64,
            f as f64 / n as f64
        );
        (c as f64, f as f64)
    };
    let sizes = [6, 12, 24, 48];
    let chains: Vec<(f64, f64)> = (sizes.iter())
        .map(|&n| {
            row(
                &format!("chain{n}"),
                n,
                equation_counts("chain", &serial_chain(n)),
            )
        })
        .collect();
    let limbs = [2, 4, 8, 14];
    let trees: Vec<(usize, (f64, f64))> = (limbs.iter())
        .map(|&l| {
            let n = common::humanoid::humanoid_joints(l);
            let urdf = common::humanoid::humanoid_urdf(l);
            let text = kidym::compiler::urdf::import("humanoid.urdf", &urdf, &Default::default())
                .unwrap()
                .text;
            (
                n,
                row(
                    &format!("humanoid{n}"),
                    n,
                    equation_counts("humanoid", &text),
                ),
            )
        })
        .collect();
    eprintln!("{table}");
    // chains: C has n² entries, so doubling the chain may quadruple it (cubic would be 8×);
    // forward dynamics by the articulated-body algorithm doubles
    for w in chains.windows(2).skip(1) {
        let (c, f) = (w[1].0 / w[0].0, w[1].1 / w[0].1);
        assert!(
            c <= 4.4,
            "coriolis_matrix grows {c:.2}× when the chain doubles\n{table}"
        );
        assert!(
            f <= 4.4,
            "forward_dynamics grows {f:.2}× when the chain doubles\n{table}"
        );
    }
    let f = chains[3].1 / chains[2].1;
    assert!(
        f <= 2.2,
        "forward_dynamics 24 → 48 joints: {f:.2}×\n{table}"
    );
    // bounded depth: the same operations per added joint from 31 to 59 and 59 to 101
    for (what, pick) in [("coriolis_matrix", 0), ("forward_dynamics", 1)] {
        let v = |i: usize| {
            let (n, (c, f)) = trees[i];
            (n as f64, if pick == 0 { c } else { f })
        };
        let ((n1, a), (n2, b), (n3, c)) = (v(1), v(2), v(3));
        let (inc1, inc2) = ((b - a) / (n2 - n1), (c - b) / (n3 - n2));
        assert!(
            (inc1 - inc2).abs() <= 0.1 * inc1.max(inc2),
            "{what}: {inc1:.1} operations per added joint (31 → 59), {inc2:.1} (59 → 101)\n{table}"
        );
    }
    insta::assert_snapshot!("equation_of_motion_scale", table);
}
