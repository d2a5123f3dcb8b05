//! Symbolic derivatives.

use super::graph::{ExprId, Func, Graph, Node, VarId};
use std::collections::HashMap;

impl Graph {
    /// `∂e/∂v`.
    ///
    /// ```
    /// use kidym_compiler::sym::Graph;
    /// let mut g = Graph::new();
    /// let x = g.var("x");
    /// let s = g.sin(x);
    /// let e = g.mul(x, s); // x sin x
    /// let v = g.var_id("x").unwrap();
    /// let d = g.diff(e, v); // sin x + x cos x
    /// let c = g.cos(x);
    /// let xc = g.mul(x, c);
    /// assert_eq!(d, g.add(s, xc));
    /// ```
    pub fn diff(&mut self, e: ExprId, v: VarId) -> ExprId {
        let one = self.one();
        self.directional(e, &HashMap::from([(v, one)]))
    }

    /// The directional derivative `Σ_v ∂e/∂v · seeds[v]`, in one forward pass.
    ///
    /// With `seeds` mapping each coordinate to its rate (and each rate to its acceleration)
    /// this is the time derivative `de/dt` along the motion.
    pub fn directional(&mut self, e: ExprId, seeds: &HashMap<VarId, ExprId>) -> ExprId {
        let mut memo = HashMap::new();
        self.directional_memo(e, seeds, &mut memo)
    }

    /// [`Graph::directional`] of several expressions sharing one memo (shared
    /// subexpressions are differentiated once).
    pub fn directional_all(
        &mut self,
        es: &[ExprId],
        seeds: &HashMap<VarId, ExprId>,
    ) -> Vec<ExprId> {
        let mut memo = HashMap::new();
        es.iter()
            .map(|&e| self.directional_memo(e, seeds, &mut memo))
            .collect()
    }

    fn directional_memo(
        &mut self,
        root: ExprId,
        seeds: &HashMap<VarId, ExprId>,
        memo: &mut HashMap<ExprId, ExprId>,
    ) -> ExprId {
        // Children have smaller ids, so visiting the reachable nodes in id order sees every
        // operand's derivative before it is needed: no recursion, any depth.
        let mut todo = vec![root];
        let mut order = Vec::new();
        let mut seen = std::collections::HashSet::new();
        while let Some(n) = todo.pop() {
            if memo.contains_key(&n) || !seen.insert(n) {
                continue;
            }
            order.push(n);
            todo.extend(self.node(n).children());
        }
        order.sort();
        for n in order {
            let d = self.derivative_step(n, seeds, memo);
            memo.insert(n, d);
        }
        memo[&root]
    }

    fn derivative_step(
        &mut self,
        n: ExprId,
        seeds: &HashMap<VarId, ExprId>,
        memo: &HashMap<ExprId, ExprId>,
    ) -> ExprId {
        let d = |x: ExprId| memo[&x];
        match self.node(n) {
            Node::Const(_) => self.zero(),
            Node::Var(v) => match seeds.get(&v) {
                Some(&s) => s,
                None => self.zero(),
            },
            Node::Add(a, b) => self.add(d(a), d(b)),
            Node::Sub(a, b) => self.sub(d(a), d(b)),
            Node::Neg(a) => self.neg(d(a)),
            Node::Mul(a, b) => {
                let p = self.mul(d(a), b);
                let q = self.mul(a, d(b));
                self.add(p, q)
            }
            Node::Div(a, b) => {
                // (a' − (a/b) b') / b
                let q = self.mul(n, d(b));
                let num = self.sub(d(a), q);
                self.div(num, b)
            }
            Node::Call(f, a) => {
                let da = d(a);
                if self.is_const(da, 0.0) {
                    return da;
                }
                let k = match f {
                    Func::Sin => self.cos(a),
                    Func::Cos => {
                        let s = self.sin(a);
                        self.neg(s)
                    }
                    Func::Tan => {
                        // 1 + tan²
                        let t2 = self.mul(n, n);
                        let one = self.one();
                        self.add(one, t2)
                    }
                    Func::Asin | Func::Acos => {
                        // ±1/√(1 − a²)
                        let a2 = self.mul(a, a);
                        let one = self.one();
                        let r = self.sub(one, a2);
                        let s = self.sqrt(r);
                        let inv = self.div(one, s);
                        if f == Func::Asin { inv } else { self.neg(inv) }
                    }
                    Func::Atan => {
                        let a2 = self.mul(a, a);
                        let one = self.one();
                        let r = self.add(one, a2);
                        self.div(one, r)
                    }
                    Func::Sqrt | Func::RootOfSquare => {
                        let two = self.scale(2.0, n);
                        let one = self.one();
                        self.div(one, two)
                    }
                    Func::Exp => n,
                    Func::Ln => {
                        let one = self.one();
                        self.div(one, a)
                    }
                    Func::Abs => self.call(Func::Sign, a),
                    Func::Sign => return self.zero(),
                };
                self.mul(k, da)
            }
            Node::Atan2(y, x) => {
                // (x y' − y x') / (x² + y²)
                let p = self.mul(x, d(y));
                let q = self.mul(y, d(x));
                let num = self.sub(p, q);
                let x2 = self.mul(x, x);
                let y2 = self.mul(y, y);
                let den = self.add(x2, y2);
                self.div(num, den)
            }
            Node::Select(c, a, b) => self.select(c, d(a), d(b)),
            Node::Pow(a, b) => {
                // a^b (b' ln a + b a'/a)
                let la = self.call(Func::Ln, a);
                let p = self.mul(d(b), la);
                let r = self.div(d(a), a);
                let q = self.mul(b, r);
                let s = self.add(p, q);
                self.mul(n, s)
            }
        }
    }
}
