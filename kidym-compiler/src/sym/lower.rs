//! Lowering a set of expressions to a straight-line instruction list.
//!
//! The [`Program`] is what both back ends run: the emitter prints one `let` per instruction,
//! the interpreter executes the same instructions in the same order through the same
//! [`kidym_runtime::Scalar`] operations, so they agree bit for bit.

use super::graph::{ExprId, Func, Graph, Node, VarId};
use std::collections::HashMap;

/// An operand: the result of an earlier instruction, an input, or a constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Arg {
    /// Result slot of an earlier instruction.
    Slot(u32),
    /// Input number `i` of the program.
    Input(u32),
    /// A constant.
    Const(f64),
}

/// What an instruction computes.
///
/// Evaluation rule shared by both back ends: for `Add`, `Sub`, `Mul` and `Div` a constant
/// right operand uses the mixed operator (`x * 0.5`), a constant left operand is lifted with
/// `Scalar::cst`; every other constant operand is lifted with `Scalar::cst`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// `a + b` (a constant operand is always `b`).
    Add,
    /// `a − b`.
    Sub,
    /// `a · b` (a constant operand is always `b`).
    Mul,
    /// `a / b`.
    Div,
    /// `−a`.
    Neg,
    /// `f(a)`.
    Call(Func),
    /// `atan2(a, b)`.
    Atan2,
    /// `a ^ b`.
    Pow,
    /// `sin a` into `dst` and `cos a` into `dst + 1`, in one call.
    SinCos,
    /// `if c > 0 { a } else { b }`, deciding on the value of `c`.
    Select,
}

/// One instruction: `dst ← op(a, b)` (`b` is ignored by one-operand ops; [`Op::Select`]
/// reads `c` too: `dst ← if c > 0 { a } else { b }`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instr {
    /// The operation.
    pub op: Op,
    /// Result slot (and `dst + 1` for [`Op::SinCos`]).
    pub dst: u32,
    /// First operand.
    pub a: Arg,
    /// Second operand.
    pub b: Arg,
    /// The condition of [`Op::Select`] (equal to `a` otherwise).
    pub c: Arg,
}

/// A lowered function: named inputs, instructions, outputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    /// The function's name (`inverse_dynamics`, ...).
    pub name: String,
    /// Names of the inputs, in order (model variable names: `q1`, `q1_v`, `t`, ...).
    pub inputs: Vec<String>,
    /// Instructions in execution order.
    pub instrs: Vec<Instr>,
    /// The results.
    pub outputs: Vec<Arg>,
    /// Number of result slots.
    pub slots: u32,
    /// The name of each slot's value where the mechanics gave it one
    /// ([`Graph::name`]); the emitter uses it for the slot's `let`.
    pub slot_names: Vec<Option<String>>,
}

impl Program {
    /// The first constant operand or output that is not a finite number, if any: a model
    /// whose numbers fold to infinity or NaN (a product beyond `f64`, a constant division
    /// by zero) has no code to generate.
    pub fn non_finite_constant(&self) -> Option<f64> {
        let operands = self.instrs.iter().flat_map(|i| [i.a, i.b, i.c]);
        operands
            .chain(self.outputs.iter().copied())
            .find_map(|a| match a {
                Arg::Const(c) if !c.is_finite() => Some(c),
                _ => None,
            })
    }
}

/// An output depends on a variable that is not an input of the program.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MissingInput(pub String);

impl Graph {
    /// Lowers `outputs` to a program whose inputs are `inputs`, in that order.
    ///
    /// Only nodes reachable from the outputs are lowered; each becomes one slot, and a `sin`
    /// and `cos` of the same argument share one [`Op::SinCos`].
    pub fn lower(
        &self,
        name: &str,
        inputs: &[VarId],
        outputs: &[ExprId],
    ) -> Result<Program, MissingInput> {
        let Some(&top) = outputs.iter().max() else {
            return Ok(Program {
                name: name.to_string(),
                inputs: inputs
                    .iter()
                    .map(|&v| self.var_name(v).to_string())
                    .collect(),
                instrs: Vec::new(),
                outputs: Vec::new(),
                slots: 0,
                slot_names: Vec::new(),
            });
        };
        let mut live = vec![false; top.0 as usize + 1];
        for o in outputs {
            live[o.0 as usize] = true;
        }
        for i in (0..live.len()).rev() {
            if live[i] {
                for c in self.node(ExprId(i as u32)).children() {
                    live[c.0 as usize] = true;
                }
            }
        }
        let input_of: HashMap<VarId, u32> = inputs
            .iter()
            .enumerate()
            .map(|(i, &v)| (v, i as u32))
            .collect();
        let mut args: HashMap<ExprId, Arg> = HashMap::new();
        let mut instrs = Vec::new();
        let mut slots = 0u32;
        let mut slot_names: Vec<Option<String>> = Vec::new();
        let mut named = |slot: u32, id: ExprId| {
            let k = slot as usize;
            if slot_names.len() <= k {
                slot_names.resize(k + 1, None);
            }
            slot_names[k] = self.name_of(id).map(str::to_string);
        };
        for (i, &is_live) in live.iter().enumerate() {
            let id = ExprId(i as u32);
            if !is_live || args.contains_key(&id) {
                continue;
            }
            let node = self.node(id);
            let arg = |x: ExprId| args[&x];
            let (op, a, b) = match node {
                Node::Const(bits) => {
                    args.insert(id, Arg::Const(f64::from_bits(bits)));
                    continue;
                }
                Node::Var(v) => {
                    let Some(&k) = input_of.get(&v) else {
                        return Err(MissingInput(self.var_name(v).to_string()));
                    };
                    args.insert(id, Arg::Input(k));
                    continue;
                }
                Node::Call(f @ (Func::Sin | Func::Cos), x) => {
                    let partner = if f == Func::Sin { Func::Cos } else { Func::Sin };
                    match self.find(&Node::Call(partner, x)) {
                        Some(p) if (p.0 as usize) < live.len() && live[p.0 as usize] => {
                            let (s, c) = if f == Func::Sin { (id, p) } else { (p, id) };
                            instrs.push(Instr {
                                op: Op::SinCos,
                                dst: slots,
                                a: arg(x),
                                b: arg(x),
                                c: arg(x),
                            });
                            args.insert(s, Arg::Slot(slots));
                            args.insert(c, Arg::Slot(slots + 1));
                            named(slots, s);
                            named(slots + 1, c);
                            slots += 2;
                            continue;
                        }
                        _ => (Op::Call(f), arg(x), arg(x)),
                    }
                }
                Node::Call(f, x) => (Op::Call(f), arg(x), arg(x)),
                Node::Neg(x) => (Op::Neg, arg(x), arg(x)),
                Node::Add(x, y) => commuted(Op::Add, arg(x), arg(y)),
                Node::Mul(x, y) => commuted(Op::Mul, arg(x), arg(y)),
                Node::Sub(x, y) => (Op::Sub, arg(x), arg(y)),
                Node::Div(x, y) => (Op::Div, arg(x), arg(y)),
                Node::Atan2(x, y) => (Op::Atan2, arg(x), arg(y)),
                Node::Pow(x, y) => (Op::Pow, arg(x), arg(y)),
                Node::Select(c, x, y) => {
                    instrs.push(Instr {
                        op: Op::Select,
                        dst: slots,
                        a: arg(x),
                        b: arg(y),
                        c: arg(c),
                    });
                    args.insert(id, Arg::Slot(slots));
                    named(slots, id);
                    slots += 1;
                    continue;
                }
            };
            instrs.push(Instr {
                op,
                dst: slots,
                a,
                b,
                c: a,
            });
            args.insert(id, Arg::Slot(slots));
            named(slots, id);
            slots += 1;
        }
        slot_names.resize(slots as usize, None);
        Ok(Program {
            name: name.to_string(),
            inputs: inputs
                .iter()
                .map(|&v| self.var_name(v).to_string())
                .collect(),
            instrs,
            outputs: outputs.iter().map(|o| args[o]).collect(),
            slots,
            slot_names,
        })
    }
}

/// Puts a constant operand of a commutative operation on the right.
fn commuted(op: Op, a: Arg, b: Arg) -> (Op, Arg, Arg) {
    if matches!(a, Arg::Const(_)) {
        (op, b, a)
    } else {
        (op, a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_subexpressions_get_one_slot_and_sin_cos_fuse() {
        let mut g = Graph::new();
        let q = g.var("q");
        let s = g.sin(q);
        let c = g.cos(q);
        let p = g.mul(s, c);
        let o1 = g.add(p, s);
        let o2 = g.scale(3.0, p);
        let v = g.var_id("q").unwrap();
        let prog = g.lower("f", &[v], &[o1, o2]).unwrap();
        // sin_cos, s·c, +s, ·3
        assert_eq!(prog.instrs.len(), 4);
        assert_eq!(prog.instrs[0].op, Op::SinCos);
        assert_eq!(prog.instrs[3].b, Arg::Const(3.0));
    }

    #[test]
    fn missing_input_is_reported() {
        let mut g = Graph::new();
        let q = g.var("q");
        let r = g.var("r");
        let e = g.add(q, r);
        let v = g.var_id("q").unwrap();
        assert_eq!(g.lower("f", &[v], &[e]), Err(MissingInput("r".into())));
    }
}
