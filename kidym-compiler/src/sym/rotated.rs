//! Lengths that a rotation keeps: `x² + y²` of a pair turned by a joint angle is the
//! pair's `p² + q²` before the turn (`sin² θ + cos² θ = 1`), so where the unturned squares
//! exist already (a velocity's components, squared for the parent) the turned ones are not
//! needed. The recursions square the components of angular velocities frame after frame;
//! they find the sum the parent built.

use super::graph::{ExprId, Func, Graph, Node};

impl Graph {
    /// `x² + y² → p² + q²` when `(x, y)` is `(p, q)` turned by an angle θ —
    /// `x = ±cos θ·p ± sin θ·q`, `y = ±cos θ·q ∓ sin θ·p` with the cross terms cancelling, or
    /// `x = ±sin θ·q`, `y = ±cos θ·q` — and `p²` and `q²` are built already: a rotation keeps
    /// lengths (`sin² + cos² = 1`), so the length before the joint serves the one after it.
    /// Only existing squares are reused, so the sum costs one addition either way and the
    /// rotated squares may fall away. Exact algebra that rounds differently (by ulps).
    pub(super) fn rotated_squares(&mut self, a: ExprId, b: ExprId) -> Option<ExprId> {
        let (Node::Mul(x, x2), Node::Mul(y, y2)) = (self.node(a), self.node(b)) else {
            return None;
        };
        if x != x2 || y != y2 {
            return None;
        }
        let (rx, ry) = (self.trig_form(x)?, self.trig_form(y)?);
        if rx.0 != ry.0 {
            return None;
        }
        let (p, q) = match (rx.1, rx.2, ry.1, ry.2) {
            // x = σ₁ cos·p + σ₂ sin·q, y = τ₁ cos·q + τ₂ sin·p, σ₁σ₂ = −τ₁τ₂
            (Some((p, s1)), Some((q, s2)), Some((q2, t1)), Some((p2, t2)))
                if p2 == p && q2 == q && (s1 != s2) == (t1 == t2) =>
            {
                (Some(p), q)
            }
            // x = ±sin·q, y = ±cos·q (or the other way round)
            (None, Some((q, _)), Some((q2, _)), None)
            | (Some((q, _)), None, None, Some((q2, _)))
                if q == q2 =>
            {
                (None, q)
            }
            _ => return None,
        };
        let qq = self.find(&Node::Mul(q, q))?;
        match p {
            None => Some(qq),
            Some(p) => {
                let pp = self.find(&Node::Mul(p, p))?;
                Some(self.add(pp, qq))
            }
        }
    }

    /// `e` as `cos θ · p + sin θ · q` with either part absent: `(θ, (p, negated), (q,
    /// negated))`, read from a sum or difference of at most two products with `cos θ` and
    /// `sin θ` (a negation on a product or on the whole flips its sign).
    #[allow(clippy::type_complexity)]
    fn trig_form(
        &self,
        e: ExprId,
    ) -> Option<(ExprId, Option<(ExprId, bool)>, Option<(ExprId, bool)>)> {
        // one product: (θ, is_sin, partner, negated)
        let term = |t: ExprId, neg: bool| -> Option<(ExprId, bool, ExprId, bool)> {
            let (t, neg) = match self.node(t) {
                Node::Neg(u) => (u, !neg),
                _ => (t, neg),
            };
            let Node::Mul(u, v) = self.node(t) else {
                return None;
            };
            let trig = |w: ExprId| match self.node(w) {
                Node::Call(Func::Sin, th) => Some((th, true)),
                Node::Call(Func::Cos, th) => Some((th, false)),
                _ => None,
            };
            match (trig(u), trig(v)) {
                (Some((th, s)), _) => Some((th, s, v, neg)),
                (None, Some((th, s))) => Some((th, s, u, neg)),
                _ => None,
            }
        };
        let (e, neg) = match self.node(e) {
            Node::Neg(u) => (u, true),
            _ => (e, false),
        };
        let terms = match self.node(e) {
            Node::Add(t1, t2) => vec![term(t1, neg)?, term(t2, neg)?],
            Node::Sub(t1, t2) => vec![term(t1, neg)?, term(t2, !neg)?],
            _ => vec![term(e, neg)?],
        };
        let theta = terms[0].0;
        let (mut c, mut s) = (None, None);
        for (th, is_sin, partner, negated) in terms {
            let slot = if is_sin { &mut s } else { &mut c };
            if th != theta || slot.is_some() {
                return None;
            }
            *slot = Some((partner, negated));
        }
        Some((theta, c, s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(c p − s q, s p + c q)` and the squares of `p` and `q` built beforehand.
    fn turned(g: &mut Graph, signs: [bool; 2]) -> (ExprId, ExprId, ExprId, ExprId) {
        let (p, q, th) = (g.var("p"), g.var("q"), g.var("th"));
        let (s, c) = (g.sin(th), g.cos(th));
        let (cp, sq, sp, cq) = (g.mul(c, p), g.mul(s, q), g.mul(s, p), g.mul(c, q));
        let x = if signs[0] {
            g.sub(cp, sq)
        } else {
            g.add(cp, sq)
        };
        let y = if signs[1] {
            g.add(sp, cq)
        } else {
            g.sub(cq, sp)
        };
        (p, q, x, y)
    }

    #[test]
    fn a_turned_pair_has_the_length_of_the_pair() {
        for signs in [[true, true], [false, false]] {
            let mut g = Graph::new();
            let (p, q, x, y) = turned(&mut g, signs);
            let (pp, qq) = (g.mul(p, p), g.mul(q, q));
            let before = g.add(pp, qq);
            let (xx, yy) = (g.mul(x, x), g.mul(y, y));
            assert_eq!(g.add(xx, yy), before, "{signs:?}");
            assert_eq!(g.add(yy, xx), before, "{signs:?}");
        }
    }

    #[test]
    fn only_a_rotation_with_existing_squares_is_rewritten() {
        // (c p + s q)² + (s p + c q)² keeps its cross terms 4 c s p q: not a length
        let mut g = Graph::new();
        let (p, q, x, y) = turned(&mut g, [false, true]);
        let (pp, qq) = (g.mul(p, p), g.mul(q, q));
        let before = g.add(pp, qq);
        let (xx, yy) = (g.mul(x, x), g.mul(y, y));
        assert_ne!(g.add(xx, yy), before);
        // a rotation, but q² was never built: building it would not save anything
        let mut g = Graph::new();
        let (p, _, x, y) = turned(&mut g, [true, true]);
        let _ = g.mul(p, p);
        let (xx, yy) = (g.mul(x, x), g.mul(y, y));
        let sum = g.add(xx, yy);
        assert_eq!(g.node(sum), Node::Add(xx.min(yy), xx.max(yy)));
    }

    #[test]
    fn sine_and_cosine_of_one_factor_give_its_square() {
        let mut g = Graph::new();
        let (q, th) = (g.var("q"), g.var("th"));
        let (s, c) = (g.sin(th), g.cos(th));
        let qq = g.mul(q, q);
        let (x, y) = (g.mul(q, s), g.mul(c, q));
        let (xx, yy) = (g.mul(x, x), g.mul(y, y));
        assert_eq!(g.add(xx, yy), qq);
        // different angles: no identity
        let ph = g.var("ph");
        let c2 = g.cos(ph);
        let z = g.mul(c2, q);
        let zz = g.mul(z, z);
        assert_ne!(g.add(xx, zz), qq);
    }
}
