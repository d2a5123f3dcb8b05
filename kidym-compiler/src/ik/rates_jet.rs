//! The second variant of the experiment in [`super::rates`]: both time derivatives of every
//! node in one forward pass, by the runtime jets' own formulas (`kidym-runtime/src/jet.rs`:
//! one reciprocal per division, square root and `atan2`; `root_of_square`'s one-sided rate
//! at zero), built as graph nodes, so that hash-consing shares them and the builders fold
//! the parts that are known zeros or constants. This is what the jets compute, less what the
//! compiler can see is zero or repeated.

use crate::sym::{ExprId, Func, Graph, Node, VarId};
use std::collections::{HashMap, HashSet};

/// The first and second time derivatives of a node.
type Parts = (ExprId, ExprId);

/// `(d/dt, d²/dt²)` of each of `roots`, where variable `v` moves with rate `rate[v]` and
/// acceleration `accel[v]` (other variables are constant). `None` if a root reaches a node
/// the IK never builds (`tan`, `asin`, `acos`, `atan`, `exp`, `ln`, `pow`).
pub fn jet_parts(
    g: &mut Graph,
    roots: &[ExprId],
    rate: &HashMap<VarId, ExprId>,
    accel: &HashMap<VarId, ExprId>,
) -> Option<Vec<Parts>> {
    let mut order = Vec::new();
    let mut seen = HashSet::new();
    let mut todo = roots.to_vec();
    while let Some(n) = todo.pop() {
        if seen.insert(n) {
            order.push(n);
            todo.extend(g.node(n).children());
        }
    }
    // children have smaller ids: id order sees every operand's parts first
    order.sort();
    let mut memo: HashMap<ExprId, Parts> = HashMap::new();
    for n in order {
        let p = step(g, n, rate, accel, &memo)?;
        memo.insert(n, p);
    }
    Some(roots.iter().map(|r| memo[r]).collect())
}

fn step(
    g: &mut Graph,
    n: ExprId,
    rate: &HashMap<VarId, ExprId>,
    accel: &HashMap<VarId, ExprId>,
    memo: &HashMap<ExprId, Parts>,
) -> Option<Parts> {
    let d = |x: ExprId| memo[&x];
    let zero = g.zero();
    Some(match g.node(n) {
        Node::Const(_) => (zero, zero),
        Node::Var(v) => (
            rate.get(&v).copied().unwrap_or(zero),
            accel.get(&v).copied().unwrap_or(zero),
        ),
        Node::Add(a, b) => {
            let ((a1, a2), (b1, b2)) = (d(a), d(b));
            (g.add(a1, b1), g.add(a2, b2))
        }
        Node::Sub(a, b) => {
            let ((a1, a2), (b1, b2)) = (d(a), d(b));
            (g.sub(a1, b1), g.sub(a2, b2))
        }
        Node::Neg(a) => {
            let (a1, a2) = d(a);
            (g.neg(a1), g.neg(a2))
        }
        Node::Mul(a, b) => {
            // a'b + ab', a''b + 2a'b' + ab''
            let ((a1, a2), (b1, b2)) = (d(a), d(b));
            let (p, q) = (g.mul(a1, b), g.mul(a, b1));
            let first = g.add(p, q);
            let (p, c, q) = (g.mul(a2, b), g.mul(a1, b1), g.mul(a, b2));
            let c = g.scale(2.0, c);
            let s = g.add(p, c);
            (first, g.add(s, q))
        }
        Node::Div(a, b) => {
            // q' = (a' − q b') r, q'' = (a'' − 2q'b' − q b'') r, r = 1/b
            let ((a1, a2), (b1, b2)) = (d(a), d(b));
            let one = g.one();
            let r = g.div(one, b);
            let qb = g.mul(n, b1);
            let t = g.sub(a1, qb);
            let q1 = g.mul(t, r);
            let c = g.mul(q1, b1);
            let c = g.scale(2.0, c);
            let t = g.sub(a2, c);
            let qb = g.mul(n, b2);
            let t = g.sub(t, qb);
            (q1, g.mul(t, r))
        }
        Node::Call(Func::Sqrt, a) => sqrt_parts(g, n, d(a)),
        Node::Call(Func::RootOfSquare, a) => {
            // the jets' one-sided rate next to a zero of the squared length: √(x''/2), 0
            let (a1, a2) = d(a);
            let (y1, y2) = sqrt_parts(g, n, (a1, a2));
            let tiny = g.cst(-1e-20);
            let above = g.add(a, tiny);
            let a2_pos = g.select(a2, a2, zero);
            let half = g.scale(0.5, a2_pos);
            let side = g.sqrt(half);
            (g.select(above, y1, side), g.select(above, y2, zero))
        }
        Node::Call(Func::Abs, a) => {
            let (a1, a2) = d(a);
            let s = g.call(Func::Sign, a);
            (g.mul(s, a1), g.mul(s, a2))
        }
        Node::Call(Func::Sign, _) => (zero, zero),
        Node::Call(f @ (Func::Sin | Func::Cos), a) => {
            let (a1, a2) = d(a);
            let (s, c) = (g.sin(a), g.cos(a));
            let (f1, f2) = if f == Func::Sin {
                (c, g.neg(s))
            } else {
                (g.neg(s), g.neg(c))
            };
            let sq = g.mul(a1, a1);
            let p = g.mul(f2, sq);
            let q = g.mul(f1, a2);
            (g.mul(f1, a1), g.add(p, q))
        }
        Node::Call(..) | Node::Pow(..) => return None,
        Node::Atan2(y, x) => {
            // θ' = (x y' − y x') r, θ'' = (x y'' − y x'' − 2θ'(x x' + y y')) r, r = 1/(x² + y²)
            let ((y1, y2), (x1, x2)) = (d(y), d(x));
            let (xx, yy) = (g.mul(x, x), g.mul(y, y));
            let den = g.add(xx, yy);
            let one = g.one();
            let r = g.div(one, den);
            let (p, q) = (g.mul(x, y1), g.mul(y, x1));
            let t = g.sub(p, q);
            let t1 = g.mul(t, r);
            let (p, q) = (g.mul(x, y2), g.mul(y, x2));
            let t = g.sub(p, q);
            let (p, q) = (g.mul(x, x1), g.mul(y, y1));
            let s = g.add(p, q);
            let k = g.scale(2.0, t1);
            let k = g.mul(k, s);
            let t = g.sub(t, k);
            (t1, g.mul(t, r))
        }
        Node::Select(c, a, b) => {
            let ((a1, a2), (b1, b2)) = (d(a), d(b));
            (g.select(c, a1, b1), g.select(c, a2, b2))
        }
    })
}

/// `y = √x`: `y' = x' h`, `y'' = (x'' − 2y'²) h`, `h = 0.5/y`.
fn sqrt_parts(g: &mut Graph, y: ExprId, (a1, a2): Parts) -> Parts {
    let half = g.cst(0.5);
    let h = g.div(half, y);
    let y1 = g.mul(a1, h);
    let sq = g.mul(y1, y1);
    let sq = g.scale(2.0, sq);
    let t = g.sub(a2, sq);
    (y1, g.mul(t, h))
}
