//! The encoded tape run by the runtime's evaluator gives the interpreter's bits: on a
//! hand-written program with every operation and a constant in every operand position, on a
//! long program whose registers are reused, and on one with four-byte indices.

use super::encode;
use crate::sym::{Arg, Func, Graph, Instr, Op, Program};
use kidym_runtime::{Jet, Scalar, tape};

/// Runs `p` both ways on `inputs`; returns (interpreter, tape) results.
fn both<S: Scalar>(p: &Program, inputs: &[S]) -> (Vec<S>, Vec<S>) {
    let mut want = vec![S::cst(0.0); p.outputs.len()];
    p.run(inputs, &mut Vec::new(), &mut want);
    let e = encode(p);
    let mut regs = vec![S::cst(f64::NAN); e.registers];
    let mut got = vec![S::cst(0.0); p.outputs.len()];
    tape::run(&e.tape(), inputs, &mut regs, &mut got);
    (want, got)
}

fn f64_bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn jet_bits(v: &[Jet]) -> Vec<[u64; 3]> {
    v.iter()
        .map(|j| [j.v.to_bits(), j.d1.to_bits(), j.d2.to_bits()])
        .collect()
}

/// Every `Op`, every `Func`, constants left, right and in each operand of a select; an
/// input and a constant as outputs.
fn every_operation() -> Program {
    let (s, i, c) = (Arg::Slot, Arg::Input, Arg::Const);
    let mut instrs = Vec::new();
    let mut push = |op: Op, a: Arg, b: Arg, cc: Arg| {
        let dst = instrs.len() as u32;
        instrs.push((op, a, b, cc, dst));
    };
    let binary = [Op::Add, Op::Sub, Op::Mul, Op::Div, Op::Atan2, Op::Pow];
    for op in binary {
        push(op, i(0), i(1), i(0));
        push(op, c(-0.7), i(1), c(-0.7));
        push(op, i(1), c(1.25), i(1));
    }
    push(Op::Neg, i(2), i(2), i(2));
    push(Op::Neg, c(3.5), c(3.5), c(3.5));
    for f in [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Asin,
        Func::Acos,
        Func::Atan,
        Func::Sqrt,
        Func::RootOfSquare,
        Func::Exp,
        Func::Ln,
        Func::Abs,
        Func::Sign,
    ] {
        push(Op::Call(f), i(0), i(0), i(0));
    }
    push(Op::Call(Func::Sqrt), c(2.0), c(2.0), c(2.0));
    push(Op::Select, s(0), s(1), i(2));
    push(Op::Select, c(1.5), s(1), i(1));
    push(Op::Select, s(2), c(-2.0), c(1.0));
    // slots are numbered as instructions here, so a sin_cos (two slots) comes last
    let mut program: Vec<Instr> = instrs
        .into_iter()
        .map(|(op, a, b, c, dst)| Instr { op, dst, a, b, c })
        .collect();
    let n = program.len() as u32;
    program.push(Instr {
        op: Op::SinCos,
        dst: n,
        a: s(5),
        b: s(5),
        c: s(5),
    });
    let slots = n + 2;
    let mut outputs: Vec<Arg> = (0..slots).map(s).collect();
    outputs.extend([i(1), c(0.125)]);
    Program {
        name: "all".into(),
        inputs: vec!["x".into(), "y".into(), "z".into()],
        instrs: program,
        outputs,
        slots,
        slot_names: vec![None; slots as usize],
    }
}

#[test]
fn every_operation_gives_the_interpreters_bits() {
    let p = every_operation();
    let (want, got) = both(&p, &[0.3, 1.7, -0.4]);
    assert_eq!(f64_bits(&got), f64_bits(&want));
    let jets = [
        Jet::new(0.3, 0.2, -1.1),
        Jet::new(1.7, -0.6, 0.4),
        Jet::new(-0.4, 1.3, 0.9),
    ];
    let (want, got) = both(&p, &jets);
    assert_eq!(jet_bits(&got), jet_bits(&want));
    // a select on a negative condition takes its other branch
    let (want, got) = both(&p, &[-0.3, -1.7, 0.4]);
    assert_eq!(f64_bits(&got), f64_bits(&want));
}

/// A long dependent chain reads each value once: the tape needs few registers, and
/// still agrees.
#[test]
fn a_long_program_reuses_registers_and_agrees() {
    let mut g = Graph::new();
    let x = g.var("x");
    let y = g.var("y");
    let mut e = x;
    let mut outs = Vec::new();
    for k in 0..20_000 {
        let s = g.sin(e);
        let t = g.mul(s, y);
        e = g.add(t, x);
        if k % 5000 == 0 {
            outs.push(e);
        }
    }
    outs.push(e);
    let vars = [g.var_id("x").unwrap(), g.var_id("y").unwrap()];
    let p = g.lower("f", &vars, &outs).unwrap();
    let enc = encode(&p);
    assert!(!enc.wide);
    assert!(enc.registers < 16, "{} registers", enc.registers);
    let (want, got) = both(&p, &[0.3, 0.9]);
    assert_eq!(f64_bits(&got), f64_bits(&want));
}

/// More than 65 535 distinct constants need four-byte indices.
#[test]
fn a_program_with_many_constants_has_wide_indices_and_agrees() {
    let mut g = Graph::new();
    let x = g.var("x");
    let terms: Vec<_> = (0..70_000)
        .map(|k| {
            // the sine keeps the sum from collecting the terms into one product
            let scaled = g.scale(1.0 + k as f64 * 1e-6, x);
            g.sin(scaled)
        })
        .collect();
    let s = g.sum(terms);
    let p = g.lower("f", &[g.var_id("x").unwrap()], &[s]).unwrap();
    let enc = encode(&p);
    assert!(
        enc.wide && enc.consts.len() > 65_535,
        "{}",
        enc.consts.len()
    );
    let (want, got) = both(&p, &[0.7]);
    assert_eq!(f64_bits(&got), f64_bits(&want));
}
