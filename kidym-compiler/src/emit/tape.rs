//! The table-driven form of very big functions: the program as data for
//! `kidym_runtime::tape::run`.
//!
//! Straight-line code, even with registers, costs rustc time and memory per instruction:
//! the Coriolis matrix of a 200-joint chain has 1.3 million. A function of more than
//! [`TAPE`] instructions, and the biggest of the others above [`BIG`] while they have more
//! than [`MODEL_BUDGET`] in all ([`taped`]), is therefore emitted as a byte string of its instructions (in
//! program order, on the registers of [`super::registers`], so the register file stays
//! small), a table of its constants and one call of the runtime's evaluator, which runs the
//! same `Scalar` operations in the same order as the interpreter: the same bits.

use super::function::{Context, float};
use super::names::ident;
use super::registers::{BIG, Registers};
use crate::catalogue::{Function, Shape};
use crate::sym::{Arg, Func, Instr, Op, Program};
use kidym_runtime::tape::{Tape, op};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;
use std::collections::{HashMap, HashSet};

/// Functions with more instructions than this are table-driven.
pub const TAPE: usize = 16_384;

/// The most instructions a model's register-form functions (those above [`BIG`]) may have
/// in all: rustc builds straight-line code at roughly a millisecond per instruction in the
/// dev profile (docs/generated-code.md), so the register form is kept only where its total
/// stays within this budget.
pub const MODEL_BUDGET: usize = 32_768;

/// Which of `functions` are table-driven, in their order.
///
/// Every function of more than [`TAPE`] instructions is. Of the others above [`BIG`], the
/// biggest become tapes, one after another, until those left have at most [`MODEL_BUDGET`]
/// instructions in all: the compile cost stays bounded while the small, often-called
/// functions (inverse dynamics beside a model's Coriolis matrix) keep straight-line code.
/// Ties go to the function listed first, so the choice is the same on every build.
pub(super) fn taped(functions: &[Function]) -> Vec<bool> {
    let size = |f: &Function| f.program.instrs.len();
    let mut taped: Vec<bool> = functions.iter().map(|f| size(f) > TAPE).collect();
    let mut rest: Vec<usize> = (0..functions.len())
        .filter(|&k| !taped[k] && size(&functions[k]) > BIG)
        .collect();
    let mut left: usize = rest.iter().map(|&k| size(&functions[k])).sum();
    // stable: among equal sizes the first listed stays first
    rest.sort_by_key(|&k| core::cmp::Reverse(size(&functions[k])));
    for k in rest {
        if left <= MODEL_BUDGET {
            break;
        }
        taped[k] = true;
        left -= size(&functions[k]);
    }
    taped
}

/// Whether the function `name` of the compiled model `c` is emitted table-driven (`None`
/// if the model has no such function).
pub fn is_table_driven(c: &crate::catalogue::Compiled, name: &str) -> Option<bool> {
    let k = c.functions.iter().position(|f| f.name == name)?;
    Some(taped(&c.functions)[k])
}

/// A program encoded for `kidym_runtime::tape::run` (owned; [`Encoded::tape`] borrows it).
#[derive(Clone, Debug, PartialEq)]
pub struct Encoded {
    /// The instructions.
    pub code: Vec<u8>,
    /// The constants; the first `lifted` are loaded into registers.
    pub consts: Vec<f64>,
    /// The program's inputs.
    pub inputs: usize,
    /// Constants loaded into registers.
    pub lifted: usize,
    /// Four-byte indices.
    pub wide: bool,
    /// The size of the register file: inputs, lifted constants and allocated registers.
    pub registers: usize,
}

impl Encoded {
    /// The tape, for `kidym_runtime::tape::run`.
    pub fn tape(&self) -> Tape<'_> {
        Tape {
            code: &self.code,
            consts: &self.consts,
            inputs: self.inputs,
            lifted: self.lifted,
            wide: self.wide,
        }
    }
}

/// The constants an instruction reads as numbers of type `S` (not through a mixed
/// operator): the rule of `Program::run`, where only a constant right operand of `+ − · /`
/// is an `f64`.
fn lifted_operands(i: &Instr) -> Vec<f64> {
    let args: &[Arg] = match i.op {
        Op::Select => &[i.a, i.b, i.c],
        Op::Neg | Op::Call(_) | Op::SinCos | Op::Add | Op::Sub | Op::Mul | Op::Div => &[i.a],
        Op::Atan2 | Op::Pow => &[i.a, i.b],
    };
    args.iter()
        .filter_map(|a| match a {
            Arg::Const(c) => Some(*c),
            _ => None,
        })
        .collect()
}

/// The opcode of a one-operand function.
fn call(f: Func) -> u8 {
    match f {
        Func::Sin => op::SIN,
        Func::Cos => op::COS,
        Func::Tan => op::TAN,
        Func::Asin => op::ASIN,
        Func::Acos => op::ACOS,
        Func::Atan => op::ATAN,
        Func::Sqrt => op::SQRT,
        Func::RootOfSquare => op::ROOT_OF_SQUARE,
        Func::Exp => op::EXP,
        Func::Ln => op::LN,
        Func::Abs => op::ABS,
        Func::Sign => op::SIGN,
    }
}

/// Encodes `p`: every instruction in program order, on the registers of
/// `Registers::new` after the inputs and lifted constants.
pub fn encode(p: &Program) -> Encoded {
    let regs = Registers::stored(p);
    let mut consts: Vec<f64> = Vec::new();
    let mut index: HashMap<u64, usize> = HashMap::new();
    let mut intern = |consts: &mut Vec<f64>, c: f64| {
        *index.entry(c.to_bits()).or_insert_with(|| {
            consts.push(c);
            consts.len() - 1
        })
    };
    let out_consts = p.outputs.iter().filter_map(|a| match a {
        Arg::Const(c) => Some(*c),
        _ => None,
    });
    for c in p.instrs.iter().flat_map(lifted_operands).chain(out_consts) {
        intern(&mut consts, c);
    }
    let lifted = consts.len();
    let k = p.inputs.len();
    let base = k + lifted;
    let registers = base + regs.count();
    // the mixed operators' constants, after the lifted ones (shared where equal)
    for i in &p.instrs {
        if let (Op::Add | Op::Sub | Op::Mul | Op::Div, Arg::Const(c)) = (i.op, i.b) {
            intern(&mut consts, c);
        }
    }
    let wide = [registers, consts.len(), p.outputs.len()]
        .iter()
        .any(|&n| n > usize::from(u16::MAX));
    let mut intern = |c: f64| intern(&mut consts, c);
    let mut reg = |a: Arg| match a {
        Arg::Slot(s) => base + regs.of(s) as usize,
        Arg::Input(i) => i as usize,
        Arg::Const(c) => k + intern(c),
    };
    let put = |buf: &mut Vec<u8>, i: usize| {
        if wide {
            buf.extend_from_slice(&(i as u32).to_le_bytes());
        } else {
            buf.extend_from_slice(&(i as u16).to_le_bytes());
        }
    };
    let mut code = Vec::with_capacity(p.instrs.len() * 7);
    // each output is stored as soon as its value exists: inputs and constants first
    let mut stored_at: Vec<Vec<usize>> = vec![Vec::new(); p.slots as usize];
    for (o, &a) in p.outputs.iter().enumerate() {
        match a {
            Arg::Slot(s) => stored_at[s as usize].push(o),
            _ => {
                code.push(op::STORE);
                put(&mut code, o);
                put(&mut code, reg(a));
            }
        }
    }
    for i in &p.instrs {
        let d = base + regs.of(i.dst) as usize;
        let (opcode, operands): (u8, Vec<usize>) = match (i.op, i.b) {
            (Op::SinCos, _) => {
                let cos = base + regs.of(i.dst + 1) as usize;
                (op::SIN_COS, vec![cos, reg(i.a)])
            }
            (Op::Select, _) => (op::SELECT, vec![reg(i.c), reg(i.a), reg(i.b)]),
            (Op::Add | Op::Sub | Op::Mul | Op::Div, Arg::Const(c)) => {
                let opcode = match i.op {
                    Op::Add => op::ADD_C,
                    Op::Sub => op::SUB_C,
                    Op::Mul => op::MUL_C,
                    _ => op::DIV_C,
                };
                // a constant's index in the table: not shifted by the inputs
                (opcode, vec![reg(i.a), reg(Arg::Const(c)) - k])
            }
            (Op::Add, _) => (op::ADD, vec![reg(i.a), reg(i.b)]),
            (Op::Sub, _) => (op::SUB, vec![reg(i.a), reg(i.b)]),
            (Op::Mul, _) => (op::MUL, vec![reg(i.a), reg(i.b)]),
            (Op::Div, _) => (op::DIV, vec![reg(i.a), reg(i.b)]),
            (Op::Atan2, _) => (op::ATAN2, vec![reg(i.a), reg(i.b)]),
            (Op::Pow, _) => (op::POW, vec![reg(i.a), reg(i.b)]),
            (Op::Neg, _) => (op::NEG, vec![reg(i.a)]),
            (Op::Call(f), _) => (call(f), vec![reg(i.a)]),
        };
        code.push(opcode);
        put(&mut code, d);
        for r in operands {
            put(&mut code, r);
        }
        let written = if i.op == Op::SinCos { 2 } else { 1 };
        for slot in i.dst..i.dst + written {
            for &o in &stored_at[slot as usize] {
                code.push(op::STORE);
                put(&mut code, o);
                put(&mut code, base + regs.of(slot) as usize);
            }
        }
    }
    Encoded {
        code,
        consts,
        inputs: k,
        lifted,
        wide,
        registers,
    }
}

/// A local's name that is not one of the function's input names.
fn fresh(base: &str, taken: &HashSet<&str>) -> Ident {
    let mut name = base.to_string();
    while taken.contains(name.as_str()) {
        name.push('_');
    }
    ident(&name)
}

/// The body of a table-driven function (after its arguments' destructuring) and its
/// result: the outputs as expressions, or the whole value where the register file can
/// write straight into the returned array.
pub(super) fn body(f: &Function, cx: &Context<'_>) -> (TokenStream, Outputs) {
    let runtime = cx.runtime;
    let p = &f.program;
    let e = encode(p);
    let taken: HashSet<&str> = p.inputs.iter().map(String::as_str).collect();
    let (table, regs, out, inputs) = (
        fresh("TAPE", &taken),
        fresh("regs", &taken),
        fresh("out", &taken),
        fresh("inputs", &taken),
    );
    let names = p.inputs.iter().map(|n| ident(n));
    let code = Literal::byte_string(&e.code);
    let consts = e.consts.iter().map(|&c| float(c));
    let (k, l, n) = (
        Literal::usize_unsuffixed(e.inputs),
        Literal::usize_unsuffixed(e.lifted),
        Literal::usize_unsuffixed(e.registers),
    );
    let wide = e.wide;
    let doc = format!(
        " Table-driven: the {} instructions of `{}` are data, run by `tape::run` with the same \
         operations in the same order as straight-line code (straight-line code this \
         big, in a model this big, is more than rustc builds in reasonable time; \
         docs/generated-code.md).",
        p.instrs.len(),
        f.name
    );
    let dims = &cx.constants.dims;
    let dof = Literal::usize_unsuffixed(dims.dof);
    let m = p.outputs.len();
    // array results are the output buffer itself; the others are built from its entries
    let (buffer, flat, result) = match f.shape() {
        Shape::PerCoordinate if m == dims.dof => (
            quote!([S::cst(0.0); #dof]),
            quote!(&mut #out),
            Outputs::Value(quote!(#out)),
        ),
        Shape::Matrix if m == dims.dof * dims.dof => (
            quote!([[S::cst(0.0); #dof]; #dof]),
            quote!(#out.as_flattened_mut()),
            Outputs::Value(quote!(#out)),
        ),
        Shape::Jacobian if m == 6 * dims.dof => (
            quote!([[S::cst(0.0); #dof]; 6]),
            quote!(#out.as_flattened_mut()),
            Outputs::Value(quote!(#out)),
        ),
        _ => {
            let each = (0..m).map(|i| {
                let i = Literal::usize_unsuffixed(i);
                quote!(#out[#i])
            });
            let m = Literal::usize_unsuffixed(m);
            (
                quote!([S::cst(0.0); #m]),
                quote!(&mut #out),
                Outputs::Each(each.collect()),
            )
        }
    };
    let body = quote! {
        #[doc = #doc]
        static #table: #runtime::tape::Tape<'static> = #runtime::tape::Tape {
            code: #code,
            consts: &[#(#consts),*],
            inputs: #k,
            lifted: #l,
            wide: #wide,
        };
        let #inputs = [#(#names),*];
        let mut #regs = [S::cst(0.0); #n];
        let mut #out = #buffer;
        #runtime::tape::run(&#table, &#inputs, &mut #regs, #flat);
    };
    (body, result)
}

/// What a table-driven function returns.
pub(super) enum Outputs {
    /// The whole result (an array the evaluator wrote).
    Value(TokenStream),
    /// Each output as an expression, for the shape's usual result.
    Each(Vec<TokenStream>),
}

#[cfg(test)]
#[path = "tape_tests.rs"]
mod tests;
