//! The interpreter: runs a [`Program`] at run time.
//!
//! It executes the same instructions, in the same order and through the same
//! [`Scalar`] operations as the code `kidym::model!` generates, so both give the same bits.
//! [`Interpreted`] wraps a whole compiled model behind the runtime's [`kidym_runtime::Model`]
//! trait, which is how the CLI runs a model file without recompiling.

mod interpreted;

pub use interpreted::Interpreted;

use crate::sym::{Arg, Op, Program};
use kidym_runtime::Scalar;

/// Runs `program` on `inputs`, writing its results to `outputs`.
///
/// `slots` is scratch space, resized as needed (keep it between calls to avoid allocating).
/// `inputs` and `outputs` must have the program's lengths.
///
/// ```
/// use kidym_compiler::sym::Graph;
/// let mut g = Graph::new();
/// let x = g.var("x");
/// let s = g.sin(x);
/// let e = g.scale(2.0, s);
/// let p = g.lower("f", &[g.var_id("x").unwrap()], &[e]).unwrap();
/// let mut out = [0.0];
/// kidym_compiler::eval::run(&p, &[0.5_f64], &mut Vec::new(), &mut out);
/// assert_eq!(out[0], 2.0 * 0.5_f64.sin());
/// ```
pub fn run<S: Scalar>(program: &Program, inputs: &[S], slots: &mut Vec<S>, outputs: &mut [S]) {
    slots.clear();
    slots.resize(program.slots as usize, S::cst(0.0));
    let get = |slots: &[S], a: Arg| match a {
        Arg::Slot(i) => slots[i as usize],
        Arg::Input(i) => inputs[i as usize],
        Arg::Const(c) => S::cst(c),
    };
    for ins in &program.instrs {
        let d = ins.dst as usize;
        let v = match (ins.op, ins.a, ins.b) {
            (Op::SinCos, a, _) => {
                let (s, c) = get(slots, a).sin_cos();
                slots[d] = s;
                slots[d + 1] = c;
                continue;
            }
            // Constant operands: the mixed operators on the right, `cst` on the left — the
            // rule the emitter follows too.
            (Op::Add, a, Arg::Const(c)) => get(slots, a) + c,
            (Op::Sub, a, Arg::Const(c)) => get(slots, a) - c,
            (Op::Mul, a, Arg::Const(c)) => get(slots, a) * c,
            (Op::Div, a, Arg::Const(c)) => get(slots, a) / c,
            (Op::Add, a, b) => get(slots, a) + get(slots, b),
            (Op::Sub, a, b) => get(slots, a) - get(slots, b),
            (Op::Mul, a, b) => get(slots, a) * get(slots, b),
            (Op::Div, a, b) => get(slots, a) / get(slots, b),
            (Op::Neg, a, _) => -get(slots, a),
            (Op::Call(f), a, _) => f.apply(get(slots, a)),
            (Op::Atan2, a, b) => get(slots, a).atan2(get(slots, b)),
            (Op::Pow, a, b) => get(slots, a).powf(get(slots, b)),
            (Op::Select, a, b) => {
                if get(slots, ins.c).value() > 0.0 {
                    get(slots, a)
                } else {
                    get(slots, b)
                }
            }
        };
        slots[d] = v;
    }
    for (o, &a) in outputs.iter_mut().zip(&program.outputs) {
        *o = get(slots, a);
    }
}
