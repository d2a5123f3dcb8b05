//! Running a [`Program`] on numbers: the evaluation rule both back ends share.
//!
//! The interpreter ([`crate::eval`]) runs every generated function through this; the
//! compiler itself runs programs here at compile time too (naming the IK configurations),
//! without the interpreter's model wrapper.

use super::lower::{Arg, Op, Program};
use kidym_runtime::Scalar;

impl Program {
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
    /// p.run( &[0.5_f64], &mut Vec::new(), &mut out);
    /// assert_eq!(out[0], 2.0 * 0.5_f64.sin());
    /// ```
    pub fn run<S: Scalar>(&self, inputs: &[S], slots: &mut Vec<S>, outputs: &mut [S]) {
        let program = self;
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
}
