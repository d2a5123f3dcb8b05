//! Second-order jets: numbers that carry their first and second time derivatives.

use core::cmp::Ordering;
use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::Scalar;

mod pair;

/// A number together with its first and second derivative with respect to time.
///
/// Evaluating code written against [`Scalar`] on jets of the inputs gives every result with
/// its exact first and second time derivatives (forward-mode automatic differentiation
/// truncated after the second order): joint rates and accelerations without finite
/// differences. Each operation applies the second-order chain rule
/// `y = f(x)`: `y.v = f(x.v)`, `y.d1 = f'(x.v) x.d1`, `y.d2 = f''(x.v) x.d1² + f'(x.v) x.d2`.
///
/// **Values match `f64` bit for bit.** The value part of every operation is computed by the
/// very `f64` operation or `f64` [`Scalar`] method (the `libm` functions), so a jet evaluation
/// takes the same branches and produces the same values as a plain one.
///
/// **Derivatives** are the chain rule's formulas in a fixed order of operations, so every
/// build gives the same bits — on x86-64 the two derivative parts of `+`, `−` and `×` share
/// one SSE2 register, in the same order. The exception is a build with FMA enabled
/// (`-C target-cpu=native` on most x86-64): there a product's derivative parts are fused
/// multiply-adds, one rounding fewer, and may differ from other builds' in the last bits.
///
/// **Singular points.** Where a derivative is infinite — `sqrt` at 0, `asin`/`acos` at ±1,
/// `atan2` at the origin, `ln` at 0 — the derivative parts come out infinite or NaN instead of
/// a wrong finite number. Callers detect singular boundaries by checking
/// [`Jet::is_finite`]. This holds for constant jets too (`0 · ∞` is NaN): a jet cannot tell a
/// constant from a motion that is momentarily at rest.
///
/// **Comparisons** (`<`, `<=`, `partial_cmp`) look at the value only, so branches go the same
/// way as on `f64`; `==` (derived) compares all three parts. So `partial_cmp` may return
/// `Some(Equal)` for two jets that are not `==` (same value, different rates).
///
/// ```
/// use kidym_runtime::{Jet, Scalar};
/// // d/dt sin(t²) = 2t cos(t²),  d²/dt² sin(t²) = 2 cos(t²) − 4t² sin(t²)
/// let t = Jet::variable(0.5);
/// let y = (t * t).sin();
/// let (s, c) = (0.25_f64.sin(), 0.25_f64.cos());
/// assert_eq!(y.v, Scalar::sin(0.25));
/// assert!((y.d1 - c).abs() < 1e-15);
/// assert!((y.d2 - (2.0 * c - s)).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Jet {
    /// The value.
    pub v: f64,
    /// The first time derivative.
    pub d1: f64,
    /// The second time derivative.
    pub d2: f64,
}

impl Jet {
    /// The jet with value `v`, first derivative `d1` and second derivative `d2`.
    ///
    /// ```
    /// use kidym_runtime::Jet;
    /// // x(t) = 3 + 2t + t²/2 at t = 0
    /// let x = Jet::new(3.0, 2.0, 1.0);
    /// assert_eq!((x * x).d2, 2.0 * 2.0 * 2.0 + 2.0 * 3.0 * 1.0);
    /// ```
    #[inline(always)]
    pub const fn new(v: f64, d1: f64, d2: f64) -> Self {
        Jet { v, d1, d2 }
    }

    /// The constant `v`: both derivatives zero.
    ///
    /// ```
    /// use kidym_runtime::Jet;
    /// let c = Jet::constant(2.0);
    /// assert_eq!(c * Jet::variable(5.0), Jet::new(10.0, 2.0, 0.0));
    /// ```
    #[inline(always)]
    pub const fn constant(v: f64) -> Self {
        Jet {
            v,
            d1: 0.0,
            d2: 0.0,
        }
    }

    /// Time itself at the instant `t`: first derivative 1, second 0.
    ///
    /// ```
    /// use kidym_runtime::{Jet, Scalar};
    /// let t = Jet::variable(2.0);
    /// let e = (t * 3.0).exp(); // d/dt = 3 e^{3t}, d²/dt² = 9 e^{3t}
    /// assert_eq!(e.v, Scalar::exp(6.0));
    /// assert_eq!((e.d1, e.d2), (3.0 * e.v, 9.0 * e.v));
    /// ```
    #[inline(always)]
    pub const fn variable(t: f64) -> Self {
        Jet {
            v: t,
            d1: 1.0,
            d2: 0.0,
        }
    }

    /// Whether the value and both derivatives are finite.
    ///
    /// A non-finite derivative part marks a singular point of the computation (an infinite
    /// rate), for example `sqrt` of a quantity passing through zero:
    ///
    /// ```
    /// use kidym_runtime::{Jet, Scalar};
    /// assert!(Jet::variable(0.25).sqrt().is_finite());
    /// assert!(!Jet::variable(0.0).sqrt().is_finite());
    /// assert!(!Jet::new(1.0, 0.5, 0.0).acos().is_finite());
    /// ```
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.v.is_finite() && self.d1.is_finite() && self.d2.is_finite()
    }

    /// `f(self)` from `f0 = f(v)`, `f1 = f'(v)`, `f2 = f''(v)`.
    #[inline(always)]
    fn chain(self, f0: f64, f1: f64, f2: f64) -> Self {
        Jet {
            v: f0,
            d1: f1 * self.d1,
            d2: f2 * (self.d1 * self.d1) + f1 * self.d2,
        }
    }
}

impl Add for Jet {
    type Output = Jet;
    #[inline(always)]
    fn add(self, b: Jet) -> Jet {
        pair::add(self, b)
    }
}

impl Sub for Jet {
    type Output = Jet;
    #[inline(always)]
    fn sub(self, b: Jet) -> Jet {
        pair::sub(self, b)
    }
}

impl Mul for Jet {
    type Output = Jet;
    /// `(ab)' = a'b + ab'`, `(ab)'' = a''b + 2a'b' + ab''`, summed in that order.
    #[inline(always)]
    fn mul(self, b: Jet) -> Jet {
        pair::mul(self, b)
    }
}

impl Div for Jet {
    type Output = Jet;
    /// From `a = q b`: `q' = (a' − q b') / b`, `q'' = (a'' − 2q'b' − q b'') / b` — by one
    /// factor `1/b` rather than powers of it, for accuracy, and one division for both
    /// derivatives (the value is `f64` division, so it keeps its bits).
    #[inline(always)]
    fn div(self, b: Jet) -> Jet {
        let q = self.v / b.v;
        let r = 1.0 / b.v;
        let q1 = (self.d1 - q * b.d1) * r;
        let q2 = (self.d2 - 2.0 * (q1 * b.d1) - q * b.d2) * r;
        Jet::new(q, q1, q2)
    }
}

impl Neg for Jet {
    type Output = Jet;
    #[inline(always)]
    fn neg(self) -> Jet {
        Jet::new(-self.v, -self.d1, -self.d2)
    }
}

// Mixed operations with a constant: a shift touches the value only, a scaling all three parts.

impl Add<f64> for Jet {
    type Output = Jet;
    #[inline(always)]
    fn add(self, c: f64) -> Jet {
        Jet {
            v: self.v + c,
            ..self
        }
    }
}

impl Sub<f64> for Jet {
    type Output = Jet;
    #[inline(always)]
    fn sub(self, c: f64) -> Jet {
        Jet {
            v: self.v - c,
            ..self
        }
    }
}

impl Mul<f64> for Jet {
    type Output = Jet;
    #[inline(always)]
    fn mul(self, c: f64) -> Jet {
        pair::scale(self, c)
    }
}

impl Div<f64> for Jet {
    type Output = Jet;
    /// Divides each part by `c` (not a multiplication by `1/c`, which would round the value
    /// differently from `f64` division).
    #[inline(always)]
    fn div(self, c: f64) -> Jet {
        Jet::new(self.v / c, self.d1 / c, self.d2 / c)
    }
}

impl PartialOrd for Jet {
    /// Orders by value only, as `f64` would (see [`Jet`] on how this differs from `==`).
    #[inline(always)]
    fn partial_cmp(&self, other: &Jet) -> Option<Ordering> {
        self.v.partial_cmp(&other.v)
    }
}

/// Values through `f64`'s own [`Scalar`] methods (bit-identical results), derivatives by the
/// second-order chain rule.
///
/// ```
/// use kidym_runtime::{Jet, Scalar};
/// // θ(t) = atan2(sin t, cos t) = t for t in (−π, π]
/// let t = Jet::variable(1.2);
/// let (s, c) = t.sin_cos();
/// let th = s.atan2(c);
/// assert!((th.v - 1.2).abs() < 1e-15 && (th.d1 - 1.0).abs() < 1e-15 && th.d2.abs() < 1e-15);
/// ```
impl Scalar for Jet {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        Jet::constant(v)
    }

    #[inline(always)]
    fn value(self) -> f64 {
        self.v
    }

    // `sin` and `cos` take both parts from one `sincos`: libm's `sincos` uses the same argument
    // reduction and kernels as its `sin` and `cos`, so the values agree bit for bit (the test
    // `values_match_f64_bit_for_bit` sweeps the one band where the code paths differ).
    #[inline(always)]
    fn sin(self) -> Self {
        let (s, c) = Scalar::sin_cos(self.v);
        self.chain(s, c, -s)
    }

    #[inline(always)]
    fn cos(self) -> Self {
        let (s, c) = Scalar::sin_cos(self.v);
        self.chain(c, -s, -c)
    }

    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = Scalar::sin_cos(self.v);
        (self.chain(s, c, -s), self.chain(c, -s, -c))
    }

    /// The values' sines and cosines in one batched `f64` call, then each jet's chain rule.
    /// Index loops rather than `array::map`, which the compiler leaves as an out-of-line
    /// call copying the arrays in and out once `N` is large (callgrind, PUMA `ik_all`).
    #[inline(always)]
    fn sin_cos_n<const N: usize>(x: [Self; N]) -> ([Self; N], [Self; N]) {
        let mut v = [0.0; N];
        for i in 0..N {
            v[i] = x[i].v;
        }
        let (s, c) = <f64 as Scalar>::sin_cos_n(v);
        let mut sines = [Jet::constant(0.0); N];
        let mut cosines = [Jet::constant(0.0); N];
        for i in 0..N {
            sines[i] = x[i].chain(s[i], c[i], -s[i]);
            cosines[i] = x[i].chain(c[i], -s[i], -c[i]);
        }
        (sines, cosines)
    }

    /// `tan' = 1 + tan²`, `tan'' = 2 tan (1 + tan²)`.
    #[inline(always)]
    fn tan(self) -> Self {
        let t = Scalar::tan(self.v);
        let f1 = 1.0 + t * t;
        self.chain(t, f1, 2.0 * t * f1)
    }

    /// `asin' = 1/√(1−v²)`, `asin'' = v/(1−v²)^{3/2}`; `1−v²` as `(1−v)(1+v)`, which keeps
    /// its relative accuracy near ±1.
    #[inline(always)]
    fn asin(self) -> Self {
        let w = (1.0 - self.v) * (1.0 + self.v);
        let f1 = 1.0 / Scalar::sqrt(w);
        self.chain(Scalar::asin(self.v), f1, self.v * f1 / w)
    }

    /// `acos = π/2 − asin`: the derivatives of `asin`, negated.
    #[inline(always)]
    fn acos(self) -> Self {
        let w = (1.0 - self.v) * (1.0 + self.v);
        let f1 = -1.0 / Scalar::sqrt(w);
        self.chain(Scalar::acos(self.v), f1, self.v * f1 / w)
    }

    /// `atan' = 1/(1+v²)`, `atan'' = −2v/(1+v²)²`.
    #[inline(always)]
    fn atan(self) -> Self {
        let f1 = 1.0 / (1.0 + self.v * self.v);
        self.chain(Scalar::atan(self.v), f1, -2.0 * self.v * f1 * f1)
    }

    /// `θ = atan2(y, x)`: `θ' = n/r²` with `n = x y' − y x'`, `r² = x² + y²`; then
    /// `θ'' = (n' − θ' (r²)')/r² = (x y'' − y x'' − 2θ'(x x' + y y'))/r²`. Unlike `atan(y/x)`
    /// this is smooth across `x = 0`; at the origin it is non-finite.
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        atan2_rates(self, x, Scalar::atan2(self.v, x.v))
    }

    /// The values' angles in one batched `f64` call, then each pair's derivatives (index
    /// loops, as in `sin_cos_n`).
    #[inline(always)]
    fn atan2_n<const N: usize>(y: [Self; N], x: [Self; N]) -> [Self; N] {
        let (mut yv, mut xv) = ([0.0; N], [0.0; N]);
        for i in 0..N {
            yv[i] = y[i].v;
            xv[i] = x[i].v;
        }
        let v = <f64 as Scalar>::atan2_n(yv, xv);
        let mut r = [Jet::constant(0.0); N];
        for i in 0..N {
            r[i] = atan2_rates(y[i], x[i], v[i]);
        }
        r
    }

    /// From `y² = x`: `y' = x'/(2y)`, `y'' = (x'' − 2y'²)/(2y)`, with one division.
    #[inline(always)]
    fn sqrt(self) -> Self {
        let y = Scalar::sqrt(self.v);
        let h = 0.5 / y;
        let y1 = self.d1 * h;
        let y2 = (self.d2 - 2.0 * (y1 * y1)) * h;
        Jet::new(y, y1, y2)
    }

    #[inline(always)]
    fn exp(self) -> Self {
        let e = Scalar::exp(self.v);
        self.chain(e, e, e)
    }

    /// `y' = x'/x`, `y'' = (x'' − x' y')/x`.
    #[inline(always)]
    fn ln(self) -> Self {
        let y1 = self.d1 / self.v;
        Jet::new(Scalar::ln(self.v), y1, (self.d2 - self.d1 * y1) / self.v)
    }

    /// Derivatives times `sign(v)`: zero at exactly `v = 0`, where `|x|` has a kink unless
    /// `x' = 0`.
    #[inline(always)]
    fn abs(self) -> Self {
        let s = Scalar::sign(self.v);
        Jet::new(Scalar::abs(self.v), s * self.d1, s * self.d2)
    }

    #[inline(always)]
    fn sign(self) -> Self {
        Jet::constant(Scalar::sign(self.v))
    }

    /// A constant exponent `n` takes the power rule, `f' = n aⁿ⁻¹`, `f'' = n(n−1) aⁿ⁻²`
    /// (from the value by division, or by `pow` at `a = 0`); a varying exponent goes through
    /// `aᵉ = exp(e ln a)`, defined for `a > 0`.
    #[inline]
    fn powf(self, e: Self) -> Self {
        let a = self.v;
        let y = Scalar::powf(a, e.v);
        if e.d1 == 0.0 && e.d2 == 0.0 {
            let n = e.v;
            let (f1, f2) = if n == 0.0 {
                (0.0, 0.0)
            } else if n == 1.0 {
                (1.0, 0.0)
            } else if a != 0.0 {
                let q = y / a; // aⁿ⁻¹
                (n * q, n * (n - 1.0) * q / a)
            } else {
                // y/a is 0/0 here: 0ⁿ⁻¹ and 0ⁿ⁻² are 0, 1 or ∞ by the sign of the exponent.
                let p = |k: f64| Scalar::powf(a, k);
                (n * p(n - 1.0), n * (n - 1.0) * p(n - 2.0))
            };
            self.chain(y, f1, f2)
        } else {
            // g = e ln a; y = exp(g): y' = y g', y'' = y (g'² + g'').
            let g = e * self.ln();
            Jet::new(y, y * g.d1, y * (g.d1 * g.d1 + g.d2))
        }
    }
    #[inline]
    fn rates(self) -> [f64; 2] {
        [self.d1, self.d2].map(|d| {
            if d.is_finite() {
                d.abs()
            } else {
                f64::INFINITY
            }
        })
    }
    #[inline(always)]
    fn within_rates(self, max: [f64; 2]) -> bool {
        (self.d1.abs() <= max[0]) & (self.d2.abs() <= max[1])
    }
    #[inline]
    fn compose(x: Jet, t: Self) -> Self {
        // x(t(τ)): x' = x_t t', x'' = x_tt t'² + x_t t''
        Jet::new(x.v, x.d1 * t.d1, x.d2 * t.d1 * t.d1 + x.d1 * t.d2)
    }
    #[inline]
    fn root_of_square(self) -> Self {
        if self.v > 1e-20 {
            return self.sqrt();
        }
        // x = |w|² ≈ |ẇ|² t² next to a zero of w: √x ≈ |ẇ| |t|
        Jet::new(
            <f64 as Scalar>::sqrt(self.v.max(0.0)),
            <f64 as Scalar>::sqrt(0.5 * self.d2.max(0.0)),
            0.0,
        )
    }
}

/// `atan2(y, x)` with value `v` (computed by the caller, alone or in a batch): `θ' = n/r²`
/// with `n = x y' − y x'`, `r² = x² + y²`, and
/// `θ'' = (x y'' − y x'' − 2θ'(x x' + y y'))/r²` (see [`Scalar::atan2`] on [`Jet`]).
#[inline(always)]
fn atan2_rates(y: Jet, x: Jet, v: f64) -> Jet {
    let r = 1.0 / (x.v * x.v + y.v * y.v);
    let t1 = (x.v * y.d1 - y.v * x.d1) * r;
    let t2 = (x.v * y.d2 - y.v * x.d2 - 2.0 * t1 * (x.v * x.d1 + y.v * y.d1)) * r;
    Jet::new(v, t1, t2)
}
