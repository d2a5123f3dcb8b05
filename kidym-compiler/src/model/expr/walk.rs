//! Walking resolved trees: moving spans, resolving names, evaluating.

use super::{BinOp, Expr, ExprKind, Function, Span, Symbol};

// # Walking resolved trees
impl Expr {
    /// Moves every span by `offset` bytes (from the string into the file).
    pub fn shift(&mut self, offset: usize) {
        self.span = self.span.start + offset..self.span.end + offset;
        match &mut self.kind {
            ExprKind::Num(_) | ExprKind::Name(_) => {}
            ExprKind::Neg(e) => e.shift(offset),
            ExprKind::Binary(_, a, b) => {
                a.shift(offset);
                b.shift(offset);
            }
            ExprKind::Call(_, args) => args.iter_mut().for_each(|a| a.shift(offset)),
        }
    }

    /// Resolves every name with `lookup`; the first name it rejects is returned as an error
    /// together with its span.
    pub fn resolve<E>(
        &mut self,
        lookup: &mut impl FnMut(&str, &Span) -> Result<Symbol, E>,
    ) -> Result<(), E> {
        match &mut self.kind {
            ExprKind::Num(_) => Ok(()),
            ExprKind::Name(sym) => {
                if let Symbol::Unresolved(name) = sym {
                    *sym = lookup(name, &self.span)?;
                }
                Ok(())
            }
            ExprKind::Neg(e) => e.resolve(lookup),
            ExprKind::Binary(_, a, b) => {
                a.resolve(lookup)?;
                b.resolve(lookup)
            }
            ExprKind::Call(_, args) => args.iter_mut().try_for_each(|a| a.resolve(lookup)),
        }
    }

    /// Whether no name in the tree is a coordinate, time or a motion helper (helpers count
    /// as varying: they are laws of time).
    pub fn is_constant(&self) -> bool {
        match &self.kind {
            ExprKind::Num(_) => true,
            ExprKind::Name(s) => matches!(s, Symbol::Const(_)),
            ExprKind::Neg(e) => e.is_constant(),
            ExprKind::Binary(_, a, b) => a.is_constant() && b.is_constant(),
            ExprKind::Call(_, args) => args.iter().all(Expr::is_constant),
        }
    }

    /// Evaluates a resolved tree on numbers (or jets): coordinates from `q`, time `t`.
    pub fn eval<S: kidym_runtime::Scalar>(&self, q: &[S], t: S) -> S {
        self.eval_in(q, t, &[])
    }

    /// The innermost constant part of a resolved tree whose value is not finite (`1/0`,
    /// `sqrt(-1)`, `2^10000`, the factor of a long product where it overflows), with its
    /// span and value: a constant of the model folded to infinity or NaN.
    /// Products count as the graph folds them: `q1 * 2^1000 * 2^100` gathers its constant
    /// factors into one, infinite.
    pub fn non_finite_part(&self) -> Option<(Span, f64)> {
        self.folded().err()
    }

    /// One walk: `(Some(v), v)` for a constant part of finite value `v`; `(None, f)` for a
    /// varying one, `f` the product of the constant factors of its product (or quotient)
    /// chain as the graph gathers them (1 if it is not a product); `Err` for the innermost
    /// part whose value or gathered factor is not finite.
    fn folded(&self) -> Result<(Option<f64>, f64), (Span, f64)> {
        let bad = |v: f64| Err((self.span.clone(), v));
        let children: Vec<(Option<f64>, f64)> = match &self.kind {
            ExprKind::Num(_) | ExprKind::Name(_) => Vec::new(),
            ExprKind::Neg(a) => vec![a.folded()?],
            ExprKind::Binary(_, a, b) => vec![a.folded()?, b.folded()?],
            ExprKind::Call(_, args) => args.iter().map(Expr::folded).collect::<Result<_, _>>()?,
        };
        let value = match &self.kind {
            ExprKind::Num(v) | ExprKind::Name(Symbol::Const(v)) => Some(*v),
            ExprKind::Name(_) => None,
            _ => children
                .iter()
                .map(|c| c.0)
                .collect::<Option<Vec<f64>>>()
                .map(|v| self.with_operands(&v).eval::<f64>(&[], 0.0)),
        };
        if let Some(v) = value {
            return if v.is_finite() {
                Ok((Some(v), v))
            } else {
                bad(v)
            };
        }
        let factor = match (&self.kind, children.as_slice()) {
            (ExprKind::Binary(BinOp::Mul, ..), [a, b]) => a.1 * b.1,
            (ExprKind::Binary(BinOp::Div, ..), [a, b]) => a.1 / b.1,
            (ExprKind::Neg(_), [a]) => a.1,
            _ => 1.0,
        };
        if factor.is_finite() {
            Ok((None, factor))
        } else {
            bad(factor)
        }
    }

    /// This node with its operands replaced by the numbers `v`.
    fn with_operands(&self, v: &[f64]) -> Expr {
        let kind = match &self.kind {
            ExprKind::Neg(_) => ExprKind::Neg(Box::new(num(v[0]))),
            ExprKind::Binary(op, _, _) => {
                ExprKind::Binary(*op, Box::new(num(v[0])), Box::new(num(v[1])))
            }
            ExprKind::Call(f, _) => ExprKind::Call(*f, v.iter().map(|&x| num(x)).collect()),
            other => other.clone(),
        };
        Expr {
            kind,
            span: self.span.clone(),
        }
    }

    /// Like [`Expr::eval`], with the values of the motion's helpers (a helper without one is
    /// NaN, which validation rules out).
    pub fn eval_in<S: kidym_runtime::Scalar>(&self, q: &[S], t: S, helpers: &[S]) -> S {
        let eval = |e: &Expr| e.eval_in(q, t, helpers);
        match &self.kind {
            ExprKind::Num(v) => S::cst(*v),
            ExprKind::Name(Symbol::Const(v)) => S::cst(*v),
            ExprKind::Name(Symbol::Coordinate(i)) => q[*i],
            ExprKind::Name(Symbol::Time) => t,
            ExprKind::Name(Symbol::Helper(i)) => {
                helpers.get(*i).copied().unwrap_or_else(|| S::cst(f64::NAN))
            }
            ExprKind::Name(Symbol::Unresolved(_)) => S::cst(f64::NAN),
            ExprKind::Neg(e) => -eval(e),
            ExprKind::Binary(op, a, b) => {
                let (a, b) = (eval(a), eval(b));
                match op {
                    BinOp::Add => a + b,
                    BinOp::Sub => a - b,
                    BinOp::Mul => a * b,
                    BinOp::Div => a / b,
                    BinOp::Pow => a.powf(b),
                }
            }
            ExprKind::Call(f, args) => {
                let x = eval(&args[0]);
                match f {
                    Function::Sin => x.sin(),
                    Function::Cos => x.cos(),
                    Function::Tan => x.tan(),
                    Function::Asin => x.asin(),
                    Function::Acos => x.acos(),
                    Function::Atan => x.atan(),
                    Function::Atan2 => x.atan2(eval(&args[1])),
                    Function::Sqrt => x.sqrt(),
                    Function::Exp => x.exp(),
                    Function::Ln => x.ln(),
                    Function::Abs => x.abs(),
                    Function::Deg => x * (std::f64::consts::PI / 180.0),
                }
            }
        }
    }
}

/// A number literal without a place (an operand already evaluated).
fn num(v: f64) -> Expr {
    Expr {
        kind: ExprKind::Num(v),
        span: 0..0,
    }
}
