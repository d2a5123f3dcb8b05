//! Every opcode of the tape evaluator, in both index widths, on `f64` and on jets: the
//! results must be the bits of the same `Scalar` operations written out directly.

extern crate std;

use super::{Tape, op, run};
use crate::{Jet, Scalar};
use std::vec::Vec;

/// An assembled tape: code, the registers to output at its end, the width of its indices.
struct Asm {
    code: Vec<u8>,
    outputs: Vec<usize>,
    wide: bool,
}

impl Asm {
    fn idx(buf: &mut Vec<u8>, wide: bool, i: usize) {
        if wide {
            buf.extend_from_slice(&(i as u32).to_le_bytes());
        } else {
            buf.extend_from_slice(&(i as u16).to_le_bytes());
        }
    }
    /// One instruction: opcode, then its indices.
    fn ins(&mut self, opcode: u8, indices: &[usize]) {
        self.code.push(opcode);
        for &i in indices {
            Self::idx(&mut self.code, self.wide, i);
        }
    }
    fn out(&mut self, r: usize) {
        self.outputs.push(r);
    }
    /// The code with a store of every output at its end.
    fn finished(&self) -> Vec<u8> {
        let mut a = Asm {
            code: self.code.clone(),
            outputs: Vec::new(),
            wide: self.wide,
        };
        for (k, &r) in self.outputs.iter().enumerate() {
            a.ins(op::STORE, &[k, r]);
        }
        a.code
    }
}

/// Inputs x, y, z in registers 0–2; the lifted constant 2.5 in 3; constants[1] = −0.75.
/// Writes each opcode's result to a register of its own from 4 on and outputs all of them.
fn program(wide: bool) -> Asm {
    let mut a = Asm {
        code: Vec::new(),
        outputs: Vec::new(),
        wide,
    };
    let (x, y, z, c) = (0, 1, 2, 3);
    let mut next = 4;
    let mut emit = |a: &mut Asm, opcode: u8, operands: &[usize]| {
        let mut v = std::vec![next];
        v.extend_from_slice(operands);
        a.ins(opcode, &v);
        a.out(next);
        next += 1;
    };
    for o in [op::ADD, op::SUB, op::MUL, op::DIV, op::ATAN2, op::POW] {
        emit(&mut a, o, &[x, y]);
    }
    for o in [op::ADD_C, op::SUB_C, op::MUL_C, op::DIV_C] {
        emit(&mut a, o, &[y, 1]);
    }
    // a lifted constant as a left operand: S::cst(2.5) − z
    emit(&mut a, op::SUB, &[c, z]);
    for o in op::SIN..=op::SIGN {
        emit(&mut a, o, &[x]);
    }
    emit(&mut a, op::NEG, &[z]);
    // the select both ways: on y > 0 and on z < 0
    emit(&mut a, op::SELECT, &[y, x, z]);
    emit(&mut a, op::SELECT, &[z, x, y]);
    // sin_cos writes two registers; then a value overwrites a register it reads (the
    // outputs are read at the end: the sine's register holds the product)
    let (s, co) = (next, next + 1);
    a.ins(op::SIN_COS, &[s, co, y]);
    a.out(co);
    a.ins(op::MUL, &[s, s, co]);
    a.out(s);
    a
}

/// The same computations written out directly.
fn direct<S: Scalar>(x: S, y: S, z: S) -> Vec<S> {
    let c = S::cst(2.5);
    let k = -0.75;
    let mut v = std::vec![
        x + y,
        x - y,
        x * y,
        x / y,
        x.atan2(y),
        x.powf(y),
        y + k,
        y - k,
        y * k,
        y / k,
        c - z,
        x.sin(),
        x.cos(),
        x.tan(),
        x.asin(),
        x.acos(),
        x.atan(),
        x.sqrt(),
        x.root_of_square(),
        x.exp(),
        x.ln(),
        x.abs(),
        x.sign(),
        -z,
        if y.value() > 0.0 { x } else { z },
        if z.value() > 0.0 { x } else { y },
    ];
    let (s, co) = y.sin_cos();
    v.extend([co, s * co]);
    v
}

fn evaluate<S: Scalar>(asm: &Asm, inputs: &[S; 3]) -> Vec<S> {
    let code = asm.finished();
    let tape = Tape {
        code: &code,
        consts: &[2.5, -0.75],
        inputs: 3,
        lifted: 1,
        wide: asm.wide,
    };
    let n = asm.outputs.len();
    let mut regs = std::vec![S::cst(f64::NAN); 64];
    let mut out = std::vec![S::cst(0.0); n];
    run(&tape, inputs, &mut regs, &mut out);
    out
}

#[test]
fn every_opcode_gives_the_bits_of_its_scalar_operation_on_f64() {
    let (x, y, z) = (0.3, 1.7, -0.4);
    let want: Vec<u64> = direct(x, y, z).iter().map(|v| v.to_bits()).collect();
    assert_eq!(want.len(), 28);
    for wide in [false, true] {
        let got: Vec<u64> = evaluate(&program(wide), &[x, y, z])
            .iter()
            .map(|v| v.to_bits())
            .collect();
        assert_eq!(got, want, "wide = {wide}");
    }
}

#[test]
fn every_opcode_gives_the_bits_of_its_scalar_operation_on_jets() {
    let (x, y, z) = (
        Jet::new(0.3, 0.2, -1.1),
        Jet::new(1.7, -0.6, 0.4),
        Jet::new(-0.4, 1.3, 0.9),
    );
    let bits = |j: &Jet| [j.v.to_bits(), j.d1.to_bits(), j.d2.to_bits()];
    let want: Vec<[u64; 3]> = direct(x, y, z).iter().map(bits).collect();
    for wide in [false, true] {
        let got: Vec<[u64; 3]> = evaluate(&program(wide), &[x, y, z])
            .iter()
            .map(bits)
            .collect();
        assert_eq!(got, want, "wide = {wide}");
    }
}
