//! Each lane of [`JetLanes`] against [`Jet`], to the bit in all three parts.

use super::*;
use crate::test_rng::Rng;

/// Whether two jets have the same bits in every part, or are NaN in the same parts (Rust
/// leaves the sign and payload of a NaN result unspecified: the compiler may swap the
/// operands of a product).
fn same(a: Jet, b: Jet) -> bool {
    let bits = |x: f64, y: f64| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan());
    bits(a.v, b.v) && bits(a.d1, b.d1) && bits(a.d2, b.d2)
}

/// Random jets, every fifth part an awkward number: zeros of both signs, tiny, huge,
/// infinite, NaN, ±1 (the edges of `asin`), angles far beyond the trigonometric kernels'
/// range.
fn jet(rng: &mut Rng) -> Jet {
    const EDGES: [f64; 12] = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        1e-300,
        -1e-21,
        1e300,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        3e5,
        -2e9,
    ];
    let mut part = || {
        if rng.unit() < 0.2 {
            EDGES[(rng.unit() * EDGES.len() as f64) as usize]
        } else {
            (rng.unit() - 0.5) * 8.0
        }
    };
    Jet::new(part(), part(), part())
}

fn lanes(rng: &mut Rng) -> ([Jet; LANES], JetLanes) {
    let j: [Jet; LANES] = core::array::from_fn(|_| jet(rng));
    (j, JetLanes::from_jets(j))
}

#[test]
fn every_operation_is_jet_s_in_every_lane() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    type Unary = (&'static str, fn(JetLanes) -> JetLanes, fn(Jet) -> Jet);
    let unary: [Unary; 14] = [
        ("neg", |x| -x, |x| -x),
        ("sin", Scalar::sin, Scalar::sin),
        ("cos", Scalar::cos, Scalar::cos),
        ("sin_cos.1", |x| x.sin_cos().1, |x| x.sin_cos().1),
        ("sqrt", Scalar::sqrt, Scalar::sqrt),
        (
            "root_of_square",
            Scalar::root_of_square,
            Scalar::root_of_square,
        ),
        ("abs", Scalar::abs, Scalar::abs),
        ("sign", Scalar::sign, Scalar::sign),
        ("tan", Scalar::tan, Scalar::tan),
        ("asin", Scalar::asin, Scalar::asin),
        ("acos", Scalar::acos, Scalar::acos),
        ("atan", Scalar::atan, Scalar::atan),
        ("exp", Scalar::exp, Scalar::exp),
        ("ln", Scalar::ln, Scalar::ln),
    ];
    type Binary = (
        &'static str,
        fn(JetLanes, JetLanes) -> JetLanes,
        fn(Jet, Jet) -> Jet,
    );
    let binary: [Binary; 6] = [
        ("+", |a, b| a + b, |a, b| a + b),
        ("-", |a, b| a - b, |a, b| a - b),
        ("*", |a, b| a * b, |a, b| a * b),
        ("/", |a, b| a / b, |a, b| a / b),
        ("atan2", Scalar::atan2, Scalar::atan2),
        ("powf", Scalar::powf, Scalar::powf),
    ];
    for _ in 0..20_000 {
        let (a, la) = lanes(&mut rng);
        let (b, lb) = lanes(&mut rng);
        let c = jet(&mut rng).v;
        for (name, fl, fj) in unary {
            let got = fl(la);
            for (i, &x) in a.iter().enumerate() {
                assert!(same(got.lane(i), fj(x)), "{name} {x:?}: {:?}", got.lane(i));
            }
        }
        for (name, fl, fj) in binary {
            let got = fl(la, lb);
            for i in 0..LANES {
                let want = fj(a[i], b[i]);
                assert!(same(got.lane(i), want), "{name} {:?} {:?}", a[i], b[i]);
            }
        }
        type Mixed = (JetLanes, fn(Jet, f64) -> Jet);
        let mixed: [Mixed; 4] = [
            (la + c, |x, c| x + c),
            (la - c, |x, c| x - c),
            (la * c, |x, c| x * c),
            (la / c, |x, c| x / c),
        ];
        for (k, (got, f)) in mixed.into_iter().enumerate() {
            for (i, &x) in a.iter().enumerate() {
                assert!(same(got.lane(i), f(x, c)), "mixed {k} {x:?} {c}");
            }
        }
        // the batched forms, as generated code calls them
        let (s, co) = JetLanes::sin_cos_n([la, lb]);
        let t = JetLanes::atan2_n([la, lb], [lb, la]);
        for i in 0..LANES {
            let ((sa, ca), (sb, cb)) = (a[i].sin_cos(), b[i].sin_cos());
            assert!(same(s[0].lane(i), sa) && same(co[0].lane(i), ca));
            assert!(same(s[1].lane(i), sb) && same(co[1].lane(i), cb));
            assert!(same(t[0].lane(i), a[i].atan2(b[i])));
            assert!(same(t[1].lane(i), b[i].atan2(a[i])));
            assert!(same(
                JetLanes::compose(a[0], lb).lane(i),
                Jet::compose(a[0], b[i])
            ));
        }
        assert_eq!(la.value().to_bits(), a[0].v.to_bits());
        let most = (0..LANES).fold([0.0f64; 2], |m, i| {
            let r = a[i].rates();
            [m[0].max(r[0]), m[1].max(r[1])]
        });
        assert_eq!(la.rates(), most);
    }
}

/// The edges where the derivatives are singular, one per lane: `sqrt` at 0, `atan2` at
/// the origin, `asin` at 1, a division by zero.
#[test]
fn singular_points_are_jet_s_too() {
    let a = [
        Jet::new(0.0, 1.0, 0.0),
        Jet::new(0.0, 0.0, 0.0),
        Jet::new(1.0, 0.5, 0.1),
        Jet::new(-0.0, -2.0, 3.0),
    ];
    let la = JetLanes::from_jets(a);
    let zero = JetLanes::cst(0.0);
    for (i, &x) in a.iter().enumerate() {
        assert!(same(la.sqrt().lane(i), x.sqrt()));
        assert!(same(la.atan2(zero).lane(i), x.atan2(Jet::constant(0.0))));
        assert!(same(la.asin().lane(i), x.asin()));
        assert!(same((la / zero).lane(i), x / Jet::constant(0.0)));
        assert!(same(la.root_of_square().lane(i), x.root_of_square()));
    }
    assert!(!la.sqrt().lane(0).is_finite());
}
