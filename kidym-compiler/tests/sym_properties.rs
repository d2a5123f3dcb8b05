//! Properties of the symbolic engine on random expressions: simplification and lowering
//! keep values, derivatives agree with finite differences, and equal subexpressions are
//! one node.

use kidym_compiler::eval::run;
use kidym_compiler::sym::{ExprId, Func, Graph};
use proptest::prelude::*;

/// A random expression over x and y, as a tree we can evaluate directly.
#[derive(Clone, Debug)]
enum E {
    X,
    Y,
    C(f64),
    Add(Box<E>, Box<E>),
    Sub(Box<E>, Box<E>),
    Mul(Box<E>, Box<E>),
    Neg(Box<E>),
    Sin(Box<E>),
    Cos(Box<E>),
    Hyp(Box<E>),
}

fn expr() -> impl Strategy<Value = E> {
    let leaf = prop_oneof![
        Just(E::X),
        Just(E::Y),
        prop_oneof![
            Just(0.0),
            Just(1.0),
            Just(-1.0),
            Just(2.0),
            Just(std::f64::consts::FRAC_PI_2),
            -3.0..3.0f64
        ]
        .prop_map(E::C),
    ];
    leaf.prop_recursive(6, 64, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| E::Add(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| E::Sub(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| E::Mul(Box::new(a), Box::new(b))),
            inner.clone().prop_map(|a| E::Neg(Box::new(a))),
            inner.clone().prop_map(|a| E::Sin(Box::new(a))),
            inner.clone().prop_map(|a| E::Cos(Box::new(a))),
            inner.prop_map(|a| E::Hyp(Box::new(a))),
        ]
    })
}

/// Value and a bound on the magnitudes met on the way (for a rounding tolerance).
fn eval(e: &E, x: f64, y: f64) -> (f64, f64) {
    match e {
        E::X => (x, x.abs()),
        E::Y => (y, y.abs()),
        E::C(c) => (*c, c.abs()),
        E::Add(a, b) | E::Sub(a, b) | E::Mul(a, b) => {
            let ((va, ma), (vb, mb)) = (eval(a, x, y), eval(b, x, y));
            match e {
                E::Add(..) => (va + vb, ma + mb),
                E::Sub(..) => (va - vb, ma + mb),
                _ => (va * vb, ma * mb),
            }
        }
        E::Neg(a) => {
            let (v, m) = eval(a, x, y);
            (-v, m)
        }
        // sin and cos are 1-Lipschitz: errors pass through, magnitudes are at most 1.
        E::Sin(a) => {
            let (v, m) = eval(a, x, y);
            (v.sin(), m.max(1.0))
        }
        E::Cos(a) => {
            let (v, m) = eval(a, x, y);
            (v.cos(), m.max(1.0))
        }
        E::Hyp(a) => {
            let (v, m) = eval(a, x, y);
            ((v * v + 1.0).sqrt(), m.max(1.0))
        }
    }
}

fn build(g: &mut Graph, e: &E) -> ExprId {
    match e {
        E::X => g.var("x"),
        E::Y => g.var("y"),
        E::C(c) => g.cst(*c),
        E::Add(a, b) => {
            let (a, b) = (build(g, a), build(g, b));
            g.add(a, b)
        }
        E::Sub(a, b) => {
            let (a, b) = (build(g, a), build(g, b));
            g.sub(a, b)
        }
        E::Mul(a, b) => {
            let (a, b) = (build(g, a), build(g, b));
            g.mul(a, b)
        }
        E::Neg(a) => {
            let a = build(g, a);
            g.neg(a)
        }
        E::Sin(a) => {
            let a = build(g, a);
            g.sin(a)
        }
        E::Cos(a) => {
            let a = build(g, a);
            g.cos(a)
        }
        E::Hyp(a) => {
            let a = build(g, a);
            let a2 = g.mul(a, a);
            let one = g.one();
            let s = g.add(a2, one);
            g.call(Func::Sqrt, s)
        }
    }
}

fn lowered(g: &mut Graph, outs: &[ExprId]) -> kidym_compiler::sym::Program {
    let x = g.var("x");
    let y = g.var("y");
    let _ = (x, y);
    let vars = [g.var_id("x").unwrap(), g.var_id("y").unwrap()];
    g.lower("f", &vars, outs).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Folding, identities and lowering change a value by rounding only.
    #[test]
    fn simplification_keeps_values(e in expr(), x in -2.0..2.0f64, y in -2.0..2.0f64) {
        let mut g = Graph::new();
        let root = build(&mut g, &e);
        let p = lowered(&mut g, &[root]);
        let mut out = [0.0];
        run(&p, &[x, y], &mut Vec::new(), &mut out);
        let (want, magnitude) = eval(&e, x, y);
        prop_assert!((out[0] - want).abs() <= 1e-12 * (1.0 + magnitude), "{} vs {} for {:?}", out[0], want, e);
    }

    /// d/dx agrees with a central difference.
    #[test]
    fn derivatives_agree_with_differences(e in expr(), x in -2.0..2.0f64, y in -2.0..2.0f64) {
        let mut g = Graph::new();
        let root = build(&mut g, &e);
        let vx = g.var_id("x");
        let d = match vx { Some(v) => g.diff(root, v), None => g.zero() };
        let p = lowered(&mut g, &[d]);
        let mut out = [0.0];
        run(&p, &[x, y], &mut Vec::new(), &mut out);
        let h = 1e-5;
        let (fp, mp) = eval(&e, x + h, y);
        let (fm, mm) = eval(&e, x - h, y);
        let fd = (fp - fm) / (2.0 * h);
        // Truncation O(h²·f'''), rounding O(ε·|f|/h): loose but meaningful.
        let tol = 1e-4 * (1.0 + out[0].abs()) + 1e-9 * (mp + mm) / h;
        prop_assert!((out[0] - fd).abs() <= tol, "{} vs {} for {:?}", out[0], fd, e);
    }

    /// Building the same expression twice gives the same node (hash-consing).
    #[test]
    fn equal_expressions_are_one_node(e in expr()) {
        let mut g = Graph::new();
        let a = build(&mut g, &e);
        let n = g.len();
        let b = build(&mut g, &e);
        prop_assert_eq!(a, b);
        prop_assert_eq!(g.len(), n);
    }
}

#[test]
fn children_come_before_parents() {
    let mut g = Graph::new();
    let x = g.var("x");
    let mut e = x;
    for k in 0..100 {
        let s = g.sin(e);
        let c = g.cst(k as f64);
        e = g.add(s, c);
    }
    for i in 0..g.len() {
        let id = ExprId(i as u32);
        assert!(g.node(id).children().all(|c| c < id));
    }
}
