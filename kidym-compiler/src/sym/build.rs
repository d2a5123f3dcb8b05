//! Constructors that simplify as they build.
//!
//! Every constructor folds constant operands and applies the identities that are exact in
//! floating point or cost nothing to trust: `x+0`, `x·0`, `x·1`, `x·(−1)`, `−(−x)`,
//! `a+(−b) → a−b`, negation pulled out of products, constants gathered in chains of `+` and
//! `·`, `sin`/`cos` of `x + c` expanded so that one `sin_cos(x)` serves every offset.
//! `x² + y²` of a pair turned by an angle reads the pair's own squares (`rotated.rs`).
//! The cancellations `x + (y − x) → y` and `(x + y) − x → y` are exact algebra that rounds
//! differently (by an ulp of the larger operand at most): the composite inertias of the mass
//! matrix would otherwise add and subtract the same terms.
//! Negation is kept at the top of an expression where it is absorbed by the next `+`/`−`.

use super::graph::{ExprId, Func, Graph, Node};

pub use crate::geom::exact_sin_cos;

// # Leaves
impl Graph {
    /// The constant `v`. Non-finite values are allowed here; callers that fold user input
    /// check [`Graph::const_value`] for finiteness.
    pub fn cst(&mut self, v: f64) -> ExprId {
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Node::Const(v.to_bits()))
    }

    /// The constant 0.
    pub fn zero(&mut self) -> ExprId {
        self.cst(0.0)
    }

    /// The constant 1.
    pub fn one(&mut self) -> ExprId {
        self.cst(1.0)
    }
}

// # Arithmetic
impl Graph {
    /// `a + b`.
    pub fn add(&mut self, a: ExprId, b: ExprId) -> ExprId {
        match (self.node(a), self.node(b)) {
            (Node::Const(x), Node::Const(y)) => {
                return self.cst(f64::from_bits(x) + f64::from_bits(y));
            }
            (Node::Neg(x), Node::Neg(y)) => {
                let s = self.add(x, y);
                return self.neg(s);
            }
            (_, Node::Neg(y)) => return self.sub(a, y),
            (Node::Neg(x), _) => return self.sub(b, x),
            _ => {}
        }
        if self.is_const(a, 0.0) {
            return b;
        }
        if self.is_const(b, 0.0) {
            return a;
        }
        if a == b {
            return self.scale(2.0, a);
        }
        // x + (y − x) → y, either way round
        match (self.node(a), self.node(b)) {
            (_, Node::Sub(y, x)) if x == a => return y,
            (Node::Sub(y, x), _) if x == b => return y,
            _ => {}
        }
        // (c1 + x) + c2 → (c1 + c2) + x
        if let (Some(c2), Some((c1, x))) = (self.const_value(b), self.const_plus(a)) {
            let c = self.cst(c1 + c2);
            return self.add(c, x);
        }
        if let (Some(c1), Some((c2, x))) = (self.const_value(a), self.const_plus(b)) {
            let c = self.cst(c1 + c2);
            return self.add(c, x);
        }
        if let Some(s) = self.rotated_squares(a, b) {
            return s;
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Add(a, b))
    }

    /// `a − b`.
    pub fn sub(&mut self, a: ExprId, b: ExprId) -> ExprId {
        match (self.node(a), self.node(b)) {
            (Node::Const(x), Node::Const(y)) => {
                return self.cst(f64::from_bits(x) - f64::from_bits(y));
            }
            (_, Node::Neg(y)) => return self.add(a, y),
            (Node::Neg(x), _) => {
                let s = self.add(x, b);
                return self.neg(s);
            }
            _ => {}
        }
        if a == b {
            return self.zero();
        }
        if self.is_const(b, 0.0) {
            return a;
        }
        // (x + y) − x → y, (x − y) − x → −y
        match self.node(a) {
            Node::Add(x, y) if x == b => return y,
            Node::Add(x, y) if y == b => return x,
            Node::Sub(x, y) if x == b => return self.neg(y),
            _ => {}
        }
        if self.is_const(a, 0.0) {
            return self.neg(b);
        }
        if let Some(c) = self.const_value(b) {
            let m = self.cst(-c);
            return self.add(a, m);
        }
        self.intern(Node::Sub(a, b))
    }

    /// `−a`.
    pub fn neg(&mut self, a: ExprId) -> ExprId {
        match self.node(a) {
            Node::Const(x) => self.cst(-f64::from_bits(x)),
            Node::Neg(x) => x,
            Node::Sub(x, y) => self.intern(Node::Sub(y, x)),
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// `a · b`.
    pub fn mul(&mut self, a: ExprId, b: ExprId) -> ExprId {
        match (self.node(a), self.node(b)) {
            (Node::Const(x), Node::Const(y)) => {
                return self.cst(f64::from_bits(x) * f64::from_bits(y));
            }
            (Node::Const(x), _) => return self.scale(f64::from_bits(x), b),
            (_, Node::Const(y)) => return self.scale(f64::from_bits(y), a),
            (Node::Neg(x), Node::Neg(y)) => return self.mul(x, y),
            (Node::Neg(x), _) => {
                let p = self.mul(x, b);
                return self.neg(p);
            }
            (_, Node::Neg(y)) => {
                let p = self.mul(a, y);
                return self.neg(p);
            }
            _ => {}
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Mul(a, b))
    }

    /// `c · a` for a constant `c`.
    pub fn scale(&mut self, c: f64, a: ExprId) -> ExprId {
        if c == 0.0 {
            return self.zero();
        }
        if c == 1.0 {
            return a;
        }
        if c == -1.0 {
            return self.neg(a);
        }
        match self.node(a) {
            Node::Const(x) => return self.cst(c * f64::from_bits(x)),
            Node::Neg(x) => return self.scale(-c, x),
            _ => {}
        }
        if c < 0.0 {
            let p = self.scale(-c, a);
            return self.neg(p);
        }
        // c1 · (c2 · x) → (c1 c2) · x
        if let Some((c2, y)) = self.const_times(a) {
            return self.scale(c * c2, y);
        }
        let k = self.cst(c);
        let (p, q) = if k <= a { (k, a) } else { (a, k) };
        self.intern(Node::Mul(p, q))
    }

    /// `a / b`. Division by a constant becomes multiplication by its reciprocal.
    pub fn div(&mut self, a: ExprId, b: ExprId) -> ExprId {
        match (self.node(a), self.node(b)) {
            (Node::Const(x), Node::Const(y)) => {
                return self.cst(f64::from_bits(x) / f64::from_bits(y));
            }
            (_, Node::Const(y)) => return self.scale(1.0 / f64::from_bits(y), a),
            (Node::Neg(x), _) => {
                let q = self.div(x, b);
                return self.neg(q);
            }
            (_, Node::Neg(y)) => {
                let q = self.div(a, y);
                return self.neg(q);
            }
            _ => {}
        }
        if self.is_const(a, 0.0) {
            return self.zero();
        }
        if a == b {
            return self.one();
        }
        self.intern(Node::Div(a, b))
    }

    /// `a ^ n` for an integer `n`, by repeated multiplication (`x²` is `x·x`).
    pub fn powi(&mut self, a: ExprId, n: i32) -> ExprId {
        if n == 0 {
            return self.one();
        }
        if n < 0 {
            let p = self.powi(a, -n);
            let one = self.one();
            return self.div(one, p);
        }
        let mut result: Option<ExprId> = None;
        let mut base = a;
        let mut n = n as u32;
        while n > 0 {
            if n & 1 == 1 {
                result = Some(match result {
                    None => base,
                    Some(r) => self.mul(r, base),
                });
            }
            n >>= 1;
            if n > 0 {
                base = self.mul(base, base);
            }
        }
        result.unwrap_or(a)
    }

    /// `a ^ b`: small integer constant exponents multiply out, `^0.5` is a square root.
    pub fn pow(&mut self, a: ExprId, b: ExprId) -> ExprId {
        if let Some(e) = self.const_value(b) {
            if e.fract() == 0.0 && e.abs() <= 64.0 {
                return self.powi(a, e as i32);
            }
            if e == 0.5 {
                return self.call(Func::Sqrt, a);
            }
            if let Some(x) = self.const_value(a) {
                return self.cst(x.powf(e));
            }
        }
        self.intern(Node::Pow(a, b))
    }

    /// `if c > 0 { a } else { b }`.
    pub fn select(&mut self, c: ExprId, a: ExprId, b: ExprId) -> ExprId {
        if a == b {
            return a;
        }
        if let Some(v) = self.const_value(c) {
            return if v > 0.0 { a } else { b };
        }
        self.intern(Node::Select(c, a, b))
    }

    /// `a / b` where `b` may vanish: `b` is replaced by `tiny` when `|b| ≤ tiny`, so that
    /// the quotient stays finite at degenerate inputs.
    pub fn guarded_div(&mut self, a: ExprId, b: ExprId, tiny: f64) -> ExprId {
        let mag = self.call(Func::Abs, b);
        let t = self.cst(tiny);
        let margin = self.sub(mag, t);
        let den = self.select(margin, b, t);
        self.div(a, den)
    }

    /// `atan2(y, x)`.
    pub fn atan2(&mut self, y: ExprId, x: ExprId) -> ExprId {
        if let (Some(a), Some(b)) = (self.const_value(y), self.const_value(x)) {
            return self.cst(a.atan2(b));
        }
        self.intern(Node::Atan2(y, x))
    }

    /// `f(a)`.
    pub fn call(&mut self, f: Func, a: ExprId) -> ExprId {
        if let Some(x) = self.const_value(a) {
            let (s, c) = exact_sin_cos(x);
            let v = match f {
                Func::Sin => s,
                Func::Cos => c,
                Func::Tan => s / c,
                _ => f.apply(x),
            };
            return self.cst(v);
        }
        match (f, self.node(a)) {
            (Func::Sin | Func::Tan | Func::Asin | Func::Atan, Node::Neg(x)) => {
                let v = self.call(f, x);
                return self.neg(v);
            }
            (Func::Cos | Func::Abs, Node::Neg(x)) => return self.call(f, x),
            (Func::Sign, Node::Neg(x)) => {
                let v = self.call(f, x);
                return self.neg(v);
            }
            (Func::Sin | Func::Cos, Node::Add(..)) if self.const_plus(a).is_some() => {
                // sin(x + c) = sin x cos c + cos x sin c; cos(x + c) = cos x cos c − sin x sin c
                let (c, x) = self.const_plus(a).unwrap_or((0.0, a));
                let (sc, cc) = exact_sin_cos(c);
                let sx = self.call(Func::Sin, x);
                let cx = self.call(Func::Cos, x);
                return if f == Func::Sin {
                    let p = self.scale(cc, sx);
                    let q = self.scale(sc, cx);
                    self.add(p, q)
                } else {
                    let p = self.scale(cc, cx);
                    let q = self.scale(sc, sx);
                    self.sub(p, q)
                };
            }
            _ => {}
        }
        self.intern(Node::Call(f, a))
    }

    /// `sin a`.
    pub fn sin(&mut self, a: ExprId) -> ExprId {
        self.call(Func::Sin, a)
    }

    /// `cos a`.
    pub fn cos(&mut self, a: ExprId) -> ExprId {
        self.call(Func::Cos, a)
    }

    /// `√a`.
    pub fn sqrt(&mut self, a: ExprId) -> ExprId {
        self.call(Func::Sqrt, a)
    }

    /// Sum of several terms (0 for none).
    pub fn sum(&mut self, terms: impl IntoIterator<Item = ExprId>) -> ExprId {
        let mut acc: Option<ExprId> = None;
        for t in terms {
            acc = Some(match acc {
                None => t,
                Some(a) => self.add(a, t),
            });
        }
        acc.unwrap_or_else(|| self.zero())
    }

    /// If `e` is `c + x` with a constant `c`, the pair.
    fn const_plus(&self, e: ExprId) -> Option<(f64, ExprId)> {
        match self.node(e) {
            Node::Add(a, b) => self.const_pair(a, b),
            _ => None,
        }
    }

    /// If `e` is `c · x` with a constant `c`, the pair.
    pub(crate) fn const_times(&self, e: ExprId) -> Option<(f64, ExprId)> {
        match self.node(e) {
            Node::Mul(a, b) => self.const_pair(a, b),
            _ => None,
        }
    }

    /// The constant and the other operand of a commutative pair, either way round.
    fn const_pair(&self, a: ExprId, b: ExprId) -> Option<(f64, ExprId)> {
        match (self.const_value(a), self.const_value(b)) {
            (Some(c), None) => Some((c, b)),
            (None, Some(c)) => Some((c, a)),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn identities_fold() {
        let mut g = Graph::new();
        let x = g.var("x");
        let zero = g.zero();
        let one = g.one();
        assert_eq!(g.add(x, zero), x);
        assert_eq!(g.mul(x, one), x);
        assert_eq!(g.mul(x, zero), zero);
        let n = g.neg(x);
        assert_eq!(g.neg(n), x);
        let y = g.var("y");
        // Commutative operands are ordered: x+y and y+x are one node.
        assert_eq!(g.add(x, y), g.add(y, x));
        assert_eq!(g.mul(x, y), g.mul(y, x));
        // a + (−b) is a − b.
        let ny = g.neg(y);
        let s = g.add(x, ny);
        assert_eq!(g.node(s), Node::Sub(x, y));
    }

    #[test]
    fn constants_fold_through_trig() {
        let mut g = Graph::new();
        let h = g.cst(FRAC_PI_2);
        let c = g.cos(h);
        assert_eq!(g.const_value(c), Some(0.0));
        let s = g.sin(h);
        assert_eq!(g.const_value(s), Some(1.0));
    }

    #[test]
    fn offset_angles_share_one_sin_cos() {
        let mut g = Graph::new();
        let q = g.var("q");
        let h = g.cst(-FRAC_PI_2);
        let a = g.add(q, h);
        // cos(q − π/2) = sin q exactly
        let c = g.cos(a);
        assert_eq!(c, g.sin(q));
    }

    #[test]
    fn constant_chains_gather() {
        let mut g = Graph::new();
        let x = g.var("x");
        let a = g.scale(2.0, x);
        let b = g.scale(3.0, a);
        assert_eq!(b, g.scale(6.0, x));
        let c1 = g.cst(1.0);
        let c2 = g.cst(2.0);
        let p = g.add(x, c1);
        let q = g.add(p, c2);
        let c3 = g.cst(3.0);
        assert_eq!(q, g.add(x, c3));
    }

    #[test]
    fn integer_powers_multiply_out() {
        let mut g = Graph::new();
        let x = g.var("x");
        let three = g.cst(3.0);
        let p = g.pow(x, three);
        let x2 = g.mul(x, x);
        assert_eq!(p, g.mul(x2, x));
    }
}
