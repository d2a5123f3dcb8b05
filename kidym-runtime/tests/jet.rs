//! `Jet` against `num-dual`'s `Dual2_64` (value, first and second derivative), against finite
//! differences, and against `f64` bit for bit.

use kidym_runtime::{Jet, Scalar};
use num_dual::{Dual2_64, DualNum};

/// SplitMix64: small, deterministic, good enough to spread test points.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[lo, hi)`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    /// A jet with value in `[lo, hi)` and random rates (the seeds of the chain rule).
    fn jet(&mut self, lo: f64, hi: f64) -> Jet {
        Jet::new(
            self.uniform(lo, hi),
            self.uniform(-2.0, 2.0),
            self.uniform(-2.0, 2.0),
        )
    }
}

const N: usize = 2000;
const TOL: f64 = 1e-12;

fn dual(j: Jet) -> Dual2_64 {
    Dual2_64::new(j.v, j.d1, j.d2)
}

// `abs` and `signum` come from num-traits' `Signed`, a supertrait of `DualNum`.
fn dual_abs<D: DualNum>(x: &D) -> D {
    x.abs()
}
fn dual_signum<D: DualNum>(x: &D) -> D {
    x.signum()
}

/// Agreement of one part, relative to `scale` or to the part itself, whichever is larger
/// (exact equality covers zeros and infinities).
fn close(a: f64, b: f64, scale: f64) -> bool {
    a == b || (a - b).abs() <= TOL * a.abs().max(b.abs()).max(scale)
}

/// The value must agree to `TOL` relative; the derivative parts to `TOL` relative to the
/// largest part of the jet. (A pointwise relative bound is out of reach where a derivative
/// is a difference of much larger terms: `d²/dt² a^2.5` is `3.75 √a a'² + 2.5 a^1.5 a''`,
/// two terms of size 15 that may cancel to 2e-4, leaving both codes' rounding of the terms,
/// ~1e-15, as an error of 1e-11 relative to the result.)
#[track_caller]
fn assert_agrees(what: &str, inputs: &[Jet], j: Jet, d: Dual2_64) {
    let scale = d.re.abs().max(d.v1.abs()).max(d.v2.abs());
    let ok = close(j.v, d.re, 0.0) && close(j.d1, d.v1, scale) && close(j.d2, d.v2, scale);
    assert!(
        ok,
        "{what} at {inputs:?}: jet {j:?}, num-dual ({}, {}, {})",
        d.re, d.v1, d.v2
    );
}

/// One-argument methods: name, jet method, num-dual method, range of the value.
type Unary = (
    &'static str,
    fn(Jet) -> Jet,
    fn(Dual2_64) -> Dual2_64,
    f64,
    f64,
);

fn unary_cases() -> Vec<Unary> {
    vec![
        ("sin", Jet::sin, |x| x.sin(), -10.0, 10.0),
        ("cos", Jet::cos, |x| x.cos(), -10.0, 10.0),
        (
            "sin_cos.0",
            |x| x.sin_cos().0,
            |x| x.sin_cos().0,
            -10.0,
            10.0,
        ),
        (
            "sin_cos.1",
            |x| x.sin_cos().1,
            |x| x.sin_cos().1,
            -10.0,
            10.0,
        ),
        ("tan", Jet::tan, |x| x.tan(), -1.4, 1.4),
        ("asin", Jet::asin, |x| x.asin(), -0.99, 0.99),
        ("acos", Jet::acos, |x| x.acos(), -0.99, 0.99),
        ("atan", Jet::atan, |x| x.atan(), -5.0, 5.0),
        ("sqrt", Jet::sqrt, |x| x.sqrt(), 0.01, 10.0),
        ("exp", Jet::exp, |x| x.exp(), -5.0, 5.0),
        ("ln", Jet::ln, |x| x.ln(), 0.01, 10.0),
        ("abs", Jet::abs, |x| dual_abs(&x), -5.0, 5.0),
        ("sign", Jet::sign, |x| dual_signum(&x), -5.0, 5.0),
        ("neg", |x| -x, |x| -x, -5.0, 5.0),
        ("+ c", |x| x + 0.7, |x| x + 0.7, -5.0, 5.0),
        ("- c", |x| x - 0.7, |x| x - 0.7, -5.0, 5.0),
        ("* c", |x| x * -1.3, |x| x * -1.3, -5.0, 5.0),
        ("/ c", |x| x / 0.3, |x| x / 0.3, -5.0, 5.0),
        (
            "powf(2.5)",
            |x| x.powf(Jet::cst(2.5)),
            |x| x.powf(2.5),
            0.1,
            5.0,
        ),
        (
            "powf(-1.5)",
            |x| x.powf(Jet::cst(-1.5)),
            |x| x.powf(-1.5),
            0.1,
            5.0,
        ),
        (
            "powf(3)",
            |x| x.powf(Jet::cst(3.0)),
            |x| x.powi(3),
            -5.0,
            5.0,
        ),
        (
            "powf(-2)",
            |x| x.powf(Jet::cst(-2.0)),
            |x| x.powi(-2),
            -5.0,
            5.0,
        ),
        ("powf(1)", |x| x.powf(Jet::cst(1.0)), |x| x, -5.0, 5.0),
        (
            "powf(0)",
            |x| x.powf(Jet::cst(0.0)),
            |x| x.powi(0),
            -5.0,
            5.0,
        ),
    ]
}

#[test]
fn unary_methods_agree_with_num_dual() {
    let mut rng = Rng(1);
    for (name, f, g, lo, hi) in unary_cases() {
        for _ in 0..N {
            let x = rng.jet(lo, hi);
            assert_agrees(name, &[x], f(x), g(dual(x)));
        }
    }
}

/// Two-argument operations: name, jet op, num-dual op, range of both values.
type Binary = (
    &'static str,
    fn(Jet, Jet) -> Jet,
    fn(Dual2_64, Dual2_64) -> Dual2_64,
    f64,
    f64,
);

fn binary_cases() -> Vec<Binary> {
    vec![
        ("+", |a, b| a + b, |a, b| a + b, -5.0, 5.0),
        ("-", |a, b| a - b, |a, b| a - b, -5.0, 5.0),
        ("*", |a, b| a * b, |a, b| a * b, -5.0, 5.0),
        ("/", |a, b| a / b, |a, b| a / b, 0.2, 5.0),
        ("powf", Jet::powf, |a, b| a.powd(b), 0.1, 3.0),
    ]
}

#[test]
fn binary_operations_agree_with_num_dual() {
    let mut rng = Rng(2);
    for (name, f, g, lo, hi) in binary_cases() {
        for _ in 0..N {
            let (a, b) = (rng.jet(lo, hi), rng.jet(lo, hi));
            assert_agrees(name, &[a, b], f(a, b), g(dual(a), dual(b)));
        }
    }
    // Division by negative denominators too.
    for _ in 0..N {
        let (a, b) = (rng.jet(-5.0, 5.0), rng.jet(-5.0, -0.2));
        assert_agrees("/", &[a, b], a / b, dual(a) / dual(b));
    }
}

#[test]
fn atan2_agrees_with_num_dual_away_from_the_y_axis() {
    // num-dual computes atan2's derivatives through atan(y/x), which loses accuracy as x → 0
    // and is NaN at x = 0; compare where that formula is well conditioned.
    let mut rng = Rng(3);
    for _ in 0..N {
        let (y, x) = (rng.jet(-5.0, 5.0), rng.jet(0.3, 5.0));
        let x = if rng.next_u64() & 1 == 0 { x } else { -x };
        assert_agrees("atan2", &[y, x], y.atan2(x), dual(y).atan2(dual(x)));
    }
}

#[test]
fn atan2_is_smooth_across_the_y_axis() {
    // Near and at x = 0, use atan2(y, x) = ±π/2 − atan2(x, y): derivatives of opposite sign.
    let mut rng = Rng(4);
    for i in 0..N {
        let y = rng.jet(0.3, 5.0);
        let y = if i % 2 == 0 { y } else { -y };
        let x = Jet {
            v: if i % 3 == 0 {
                0.0
            } else {
                rng.uniform(-0.1, 0.1)
            },
            ..rng.jet(0.0, 1.0)
        };
        let th = y.atan2(x);
        let r = dual(x).atan2(dual(y));
        assert_agrees(
            "atan2 (swapped)",
            &[y, x],
            -th,
            Dual2_64::new(-th.v, r.v1, r.v2),
        );
        assert!(th.is_finite());
    }
    // And num-dual's own atan2 at x = 0 is not finite (atan(y/0)): ours is the right one.
    let r = dual(Jet::new(1.0, 0.3, 0.2)).atan2(dual(Jet::new(0.0, 0.5, 0.1)));
    assert!(!(r.v1.is_finite() && r.v2.is_finite()));
}

fn composite<S: Scalar>(x: S, y: S) -> S {
    (x.sin() * y).atan2((x * x + 1.0).sqrt()) / (S::cst(1.0) + (-x).exp())
}

fn composite2<S: Scalar>(x: S, y: S) -> S {
    let (s, c) = (x * 0.5).sin_cos();
    let r = (x * x + y * y).sqrt();
    ((s * y - c) / (r + 2.0)).asin() + (y * y + 0.5).ln() * x.atan()
        - (r * 0.1).acos() * (y.abs() + 0.1).powf(x * 0.3)
        + (x / 3.0).tan() * y.sign()
}

#[test]
fn composite_expressions_agree_with_num_dual() {
    let mut rng = Rng(5);
    for _ in 0..N {
        let (x, y) = (rng.jet(-3.0, 3.0), rng.jet(-3.0, 3.0));
        let d = |j: Jet| Dual2_64::new(j.v, j.d1, j.d2);
        assert_agrees(
            "composite",
            &[x, y],
            composite(x, y),
            composite_dual(d(x), d(y)),
        );
        let (x, y) = (rng.jet(-2.0, 2.0), rng.jet(-2.0, 2.0));
        let jet = composite2(x, y);
        let dl = composite2_dual(d(x), d(y));
        assert_agrees("composite2", &[x, y], jet, dl);
    }
}

// The same expressions on num-dual, written out (the orphan rule keeps `Scalar` off `Dual2`).
fn composite_dual(x: Dual2_64, y: Dual2_64) -> Dual2_64 {
    (x.sin() * y).atan2((x * x + 1.0).sqrt()) / ((-x).exp() + 1.0)
}

fn composite2_dual(x: Dual2_64, y: Dual2_64) -> Dual2_64 {
    let (s, c) = (x * 0.5).sin_cos();
    let r = (x * x + y * y).sqrt();
    ((s * y - c) / (r + 2.0)).asin() + (y * y + 0.5).ln() * x.atan()
        - (r * 0.1).acos() * (dual_abs(&y) + 0.1).powd(x * 0.3)
        + (x / 3.0).tan() * dual_signum(&y)
}

/// f(t) along x(t) = sin t, y(t) = t² + 1.
fn along<S: Scalar>(t: S) -> S {
    composite2(t.sin() * 1.5, t * t * 0.4 + 1.0) + composite(t.sin(), t * t + 1.0)
}

#[test]
fn derivatives_match_finite_differences() {
    let mut rng = Rng(6);
    for _ in 0..200 {
        let t0 = rng.uniform(-2.0, 2.0);
        let j = along(Jet::variable(t0));
        let f = |t: f64| along(t);
        // Central differences: errors O(h²) + rounding O(ε/h) resp. O(ε/h²).
        let h1 = 1e-5;
        let fd1 = (f(t0 + h1) - f(t0 - h1)) / (2.0 * h1);
        let h2 = 1e-4;
        let fd2 = (f(t0 + h2) - 2.0 * f(t0) + f(t0 - h2)) / (h2 * h2);
        assert_eq!(j.v, f(t0), "value at t = {t0}");
        assert!(
            (j.d1 - fd1).abs() < 1e-8 * (1.0 + j.d1.abs()),
            "d1 at {t0}: {j:?} vs {fd1}"
        );
        assert!(
            (j.d2 - fd2).abs() < 1e-5 * (1.0 + j.d2.abs()),
            "d2 at {t0}: {j:?} vs {fd2}"
        );
    }
}

#[track_caller]
fn same_bits(what: &str, x: f64, j: f64, f: f64) {
    assert!(
        j.to_bits() == f.to_bits() || (j.is_nan() && f.is_nan()),
        "{what}({x:e}): jet value {j:e} ≠ f64 {f:e}"
    );
}

/// A method on jets and the same method on `f64`.
type UnaryBits = (&'static str, fn(Jet) -> Jet, fn(f64) -> f64);

#[test]
fn values_match_f64_bit_for_bit() {
    let mut rng = Rng(7);
    let unary: [UnaryBits; 16] = [
        ("sin", Jet::sin, Scalar::sin),
        ("cos", Jet::cos, Scalar::cos),
        ("sin_cos.0", |x| x.sin_cos().0, |x| Scalar::sin_cos(x).0),
        ("sin_cos.1", |x| x.sin_cos().1, |x| Scalar::sin_cos(x).1),
        ("tan", Jet::tan, Scalar::tan),
        ("asin", Jet::asin, Scalar::asin),
        ("acos", Jet::acos, Scalar::acos),
        ("atan", Jet::atan, Scalar::atan),
        ("sqrt", Jet::sqrt, Scalar::sqrt),
        ("exp", Jet::exp, Scalar::exp),
        ("ln", Jet::ln, Scalar::ln),
        ("abs", Jet::abs, Scalar::abs),
        ("sign", Jet::sign, Scalar::sign),
        ("neg", |x| -x, |x| -x),
        ("* c", |x| x * 0.4318, |x| x * 0.4318),
        ("/ c", |x| x / 0.4318, |x| x / 0.4318),
    ];
    // Arguments on many scales, both signs, plus special values.
    let mut args: Vec<f64> = (0..20_000)
        .map(|_| {
            let m = rng.uniform(-1.0, 1.0);
            m * 10f64.powf(rng.uniform(-12.0, 6.0))
        })
        .collect();
    args.extend([
        0.0,
        -0.0,
        1.0,
        -1.0,
        f64::INFINITY,
        -f64::INFINITY,
        f64::NAN,
        1e300,
    ]);
    // libm's `sin` and `sincos` take different paths for 2⁻²⁷√2 ≤ |x| < 2⁻²⁶: sweep it.
    let (lo, hi) = (2f64.powi(-27) * 2f64.sqrt(), 2f64.powi(-26));
    args.extend((0..20_000).map(|i| lo + (hi - lo) * i as f64 / 20_000.0));
    args.extend((0..20_000).map(|_| -rng.uniform(lo * 0.99, hi * 1.01)));
    for &x in &args {
        let j = Jet::new(x, rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
        for (name, f, g) in unary {
            same_bits(name, x, f(j).v, g(x));
        }
        let b = rng.uniform(-3.0, 3.0);
        let jb = Jet::new(b, 0.5, -0.25);
        same_bits("+", x, (j + jb).v, x + b);
        same_bits("-", x, (j - jb).v, x - b);
        same_bits("*", x, (j * jb).v, x * b);
        same_bits("/", x, (j / jb).v, x / b);
        same_bits("+ c", x, (j + b).v, x + b);
        same_bits("- c", x, (j - b).v, x - b);
        same_bits("atan2", x, j.atan2(jb).v, Scalar::atan2(x, b));
        same_bits("atan2'", x, jb.atan2(j).v, Scalar::atan2(b, x));
        same_bits("powf", x, j.powf(jb).v, Scalar::powf(x, b));
        same_bits("powf c", x, j.powf(Jet::cst(b)).v, Scalar::powf(x, b));
        same_bits("powf'", x, jb.powf(j).v, Scalar::powf(b, x));
    }
}

#[test]
fn powf_with_a_constant_exponent_at_zero() {
    let x = Jet::new(0.0, 0.5, 0.25);
    // x²: (0, 2·0·x', 2x'² + 0)
    assert_eq!(x.powf(Jet::cst(2.0)), x * x);
    assert_eq!(x.powf(Jet::cst(3.0)), Jet::new(0.0, 0.0, 0.0));
    assert_eq!(x.powf(Jet::cst(1.0)), x);
    assert_eq!(x.powf(Jet::cst(0.0)), Jet::constant(1.0));
    // √x at 0 moving: infinite rate.
    assert!(!x.powf(Jet::cst(0.5)).is_finite());
}

#[test]
fn singular_points_give_non_finite_derivatives() {
    let moving = |v: f64| Jet::new(v, 0.7, 0.1);
    assert!(!moving(0.0).sqrt().is_finite());
    assert!(!moving(1.0).acos().is_finite());
    assert!(!moving(-1.0).acos().is_finite());
    assert!(!moving(1.0).asin().is_finite());
    assert!(!moving(0.0).ln().is_finite());
    assert!(!moving(0.0).atan2(moving(0.0)).is_finite());
    assert!(!Jet::constant(0.0).atan2(Jet::constant(0.0)).is_finite());
    // Just inside, everything is finite (and large).
    let near = moving(1.0 - 1e-12).acos();
    assert!(near.is_finite() && near.d1.abs() > 1e5);
    assert!(moving(1e-100).sqrt().is_finite());
}

#[test]
fn comparisons_look_at_the_value_only() {
    let a = Jet::new(1.0, 5.0, 0.0);
    let b = Jet::new(1.0, -5.0, 3.0);
    assert!(a <= b && b <= a);
    assert_eq!(a.partial_cmp(&b), Some(core::cmp::Ordering::Equal));
    assert_ne!(a, b);
    assert!(Jet::new(0.5, 9.0, 9.0) < Jet::constant(1.0));
    assert_eq!(Jet::default(), Jet::constant(0.0));
    assert_eq!(Jet::cst(2.0).value(), 2.0);
}

#[test]
fn mixed_operations_are_cheap_and_exact() {
    let x = Jet::new(2.0, 3.0, 4.0);
    assert_eq!(x + 1.0, Jet::new(3.0, 3.0, 4.0));
    assert_eq!(x - 1.0, Jet::new(1.0, 3.0, 4.0));
    assert_eq!(x * 2.0, Jet::new(4.0, 6.0, 8.0));
    assert_eq!(x / 2.0, Jet::new(1.0, 1.5, 2.0));
    assert_eq!(x * 2.0, x * Jet::cst(2.0));
    assert_eq!(x + 1.0, x + Jet::cst(1.0));
}

/// Jets whose parts are drawn from awkward values (signed zeros, subnormals, huge values,
/// infinities, NaN) and random ones.
fn awkward_jets(rng: &mut Rng, n: usize) -> Vec<Jet> {
    const AWKWARD: [f64; 10] = [
        0.0,
        -0.0,
        1.0,
        -1.5,
        5e-324,
        1e-300,
        1e300,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ];
    let part = |rng: &mut Rng| {
        let k = (rng.next_u64() % 20) as usize;
        if k < AWKWARD.len() {
            AWKWARD[k]
        } else {
            rng.uniform(-3.0, 3.0)
        }
    };
    (0..n)
        .map(|_| Jet::new(part(rng), part(rng), part(rng)))
        .collect()
}

#[track_caller]
fn same_jet_bits(what: &str, got: Jet, want: [f64; 3]) {
    for (k, (g, w)) in [got.v, got.d1, got.d2].iter().zip(want).enumerate() {
        assert!(
            g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()),
            "{what}: part {k} is {g:e}, the scalar formula gives {w:e} ({got:?})"
        );
    }
}

/// The product rule as `Jet` documents it: summed in this order, or with fused
/// multiply-adds in builds with FMA.
fn product(a: Jet, b: Jet) -> [f64; 3] {
    if cfg!(all(target_arch = "x86_64", target_feature = "fma")) {
        [
            a.v * b.v,
            a.v.mul_add(b.d1, a.d1 * b.v),
            a.v.mul_add(b.d2, a.d2.mul_add(b.v, 2.0 * (a.d1 * b.d1))),
        ]
    } else {
        [
            a.v * b.v,
            a.d1 * b.v + a.v * b.d1,
            a.d2 * b.v + 2.0 * (a.d1 * b.d1) + a.v * b.d2,
        ]
    }
}

/// The arithmetic runs two parts per SIMD register on x86-64; each part must still be the
/// scalar chain rule summed in its documented order, to the bit (signed zeros included), so
/// that a layout change cannot move the derivatives.
#[test]
fn arithmetic_parts_are_the_scalar_formulas_bit_for_bit() {
    let mut rng = Rng(23);
    let jets = awkward_jets(&mut rng, 400);
    for (&a, &b) in jets.iter().zip(jets.iter().rev()) {
        let what = format!("{a:?}, {b:?}");
        same_jet_bits(&what, a + b, [a.v + b.v, a.d1 + b.d1, a.d2 + b.d2]);
        same_jet_bits(&what, a - b, [a.v - b.v, a.d1 - b.d1, a.d2 - b.d2]);
        same_jet_bits(&what, a * b.v, [a.v * b.v, a.d1 * b.v, a.d2 * b.v]);
        same_jet_bits(&what, a * b, product(a, b));
        same_jet_bits(&what, -a, [-a.v, -a.d1, -a.d2]);
    }
}
