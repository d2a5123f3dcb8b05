//! The scalar type of generated code.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A real number as generated code sees it.
///
/// Generated functions are generic over `S: Scalar`, so the same straight-line code runs on
/// plain `f64` and on jets (numbers that carry their time derivatives along). Every operation
/// the symbolic engine can emit maps to one method or operator here, which is what lets the
/// interpreter and the generated code agree to the last bit: both call exactly these.
///
/// Mixed operations with an `f64` constant (`x * 0.4318`) are operators of their own, so a jet
/// multiplied by a constant costs a scaling, not a full jet product.
///
/// ```
/// use kidym_runtime::Scalar;
/// fn hypot<S: Scalar>(x: S, y: S) -> S {
///     (x * x + y * y).sqrt()
/// }
/// assert_eq!(hypot(3.0, 4.0), 5.0);
/// ```
pub trait Scalar:
    Copy
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// The constant `v` (all derivatives zero).
    fn cst(v: f64) -> Self;
    /// The value, without derivatives.
    fn value(self) -> f64;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Sine and cosine of one angle, computed together.
    fn sin_cos(self) -> (Self, Self);
    /// The sines and cosines of `N` angles, computed together: generated code computes all
    /// the angles whose inputs are ready in one call, which `f64` runs as SIMD lanes. Each
    /// result is the same as [`Scalar::sin_cos`] of its angle, bit for bit.
    #[inline(always)]
    fn sin_cos_n<const N: usize>(x: [Self; N]) -> ([Self; N], [Self; N]) {
        let sc = x.map(Self::sin_cos);
        (sc.map(|p| p.0), sc.map(|p| p.1))
    }
    /// Tangent.
    fn tan(self) -> Self;
    /// Arcsine, in [−π/2, π/2].
    fn asin(self) -> Self;
    /// Arccosine, in [0, π].
    fn acos(self) -> Self;
    /// Arctangent, in (−π/2, π/2).
    fn atan(self) -> Self;
    /// Four-quadrant arctangent of `self / x`, in (−π, π].
    fn atan2(self, x: Self) -> Self;
    /// `atan2(y[i], x[i])` of `N` pairs, computed together: generated code computes all the
    /// angles whose inputs are ready in one call, which `f64` runs as SIMD lanes. Each
    /// result is the same as [`Scalar::atan2`] of its pair, bit for bit.
    #[inline(always)]
    fn atan2_n<const N: usize>(y: [Self; N], x: [Self; N]) -> [Self; N] {
        let mut i = 0;
        y.map(|y| {
            let r = y.atan2(x[i]);
            i += 1;
            r
        })
    }
    /// Square root.
    fn sqrt(self) -> Self;
    /// Exponential.
    fn exp(self) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// −1, 0 or 1 by the sign of the value (0 at 0); its derivatives are zero.
    fn sign(self) -> Self;
    /// `self` raised to a real power.
    fn powf(self, e: Self) -> Self;
    /// `√x` of a squared length `x = |w|²` (dimensionless, such as a squared sine), which
    /// may touch zero. For `f64` it is `sqrt`. On jets at `x ≈ 0` (below 1e-20), where
    /// `sqrt`'s derivative is infinite, the rate is the one-sided limit `√(ẍ/2)` = |ẇ| and
    /// the acceleration 0, so that a path through (or staying on) the zero keeps finite
    /// rates.
    fn root_of_square(self) -> Self {
        self.sqrt()
    }
    /// The magnitudes of the first and second time derivatives the number carries
    /// (`[0, 0]` for `f64`), infinite where one is not finite: how callers notice rates
    /// blowing up.
    fn rates(self) -> [f64; 2] {
        [0.0; 2]
    }
    /// Whether both [`Scalar::rates`] are at most `max`'s: `false` where a derivative is not
    /// finite. The default compares `rates` itself; jets compare their derivatives' sizes
    /// directly (a NaN or infinite one fails the comparison just as its infinite rate does),
    /// which needs no select per derivative.
    fn within_rates(self, max: [f64; 2]) -> bool {
        let r = self.rates();
        (r[0] <= max[0]) & (r[1] <= max[1])
    }
    /// The number with its value moved by `c` and its derivatives kept.
    fn shifted(self, c: f64) -> Self {
        self + c
    }
    /// `x(t)` for a function `x` known as a jet in `t` at `t.value()`: for `f64` its value,
    /// for jets the chain rule through `t`'s own derivatives.
    fn compose(x: crate::Jet, t: Self) -> Self;
}

/// The math functions of `f64`: the `libm` crate's, with and without `std`, so that a
/// generated solver computes the same bits on the robot's `no_std` computer as on the
/// desktop; `sqrt`, `atan2` (in `crate::fast_atan2`) and `sin`, `cos`, `sin_cos` (in
/// `crate::fast_sin_cos`, within 1 ulp of `libm`'s) are kidym's own, for speed, and as
/// portable.
mod f64_math {
    pub use crate::fast_sin_cos::{sin_cos, sin_cos_n};
    pub use libm::{acos, asin, atan, exp, log as ln, pow as powf, tan};
    /// The square root, correctly rounded as IEEE 754 requires (the same bits as
    /// `libm::sqrt`). On x86-64 through the compiler's intrinsic rather than `libm`'s, which
    /// is inline assembly in the legacy SSE encoding: in code built with AVX
    /// (`-C target-cpu=native`) each such instruction pays a transition penalty, which made
    /// the PUMA 560's `ik_all` (20 square roots) about 1.5× slower with that flag.
    #[inline(always)]
    pub fn sqrt(x: f64) -> f64 {
        #[cfg(target_arch = "x86_64")]
        {
            use core::arch::x86_64::{_mm_cvtsd_f64, _mm_set_sd, _mm_sqrt_pd};
            // SAFETY: SSE2 is part of every x86-64 target (its baseline), the only
            // requirement of these intrinsics; they touch no memory.
            unsafe { _mm_cvtsd_f64(_mm_sqrt_pd(_mm_set_sd(x))) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            libm::sqrt(x)
        }
    }
}

impl Scalar for f64 {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sin(self) -> Self {
        f64_math::sin_cos(self).0
    }
    #[inline(always)]
    fn cos(self) -> Self {
        f64_math::sin_cos(self).1
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64_math::sin_cos(self)
    }
    #[inline(always)]
    fn sin_cos_n<const N: usize>(x: [Self; N]) -> ([Self; N], [Self; N]) {
        f64_math::sin_cos_n(x)
    }
    #[inline(always)]
    fn tan(self) -> Self {
        f64_math::tan(self)
    }
    #[inline(always)]
    fn asin(self) -> Self {
        f64_math::asin(self)
    }
    #[inline(always)]
    fn acos(self) -> Self {
        f64_math::acos(self)
    }
    #[inline(always)]
    fn atan(self) -> Self {
        f64_math::atan(self)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        crate::fast_atan2::atan2(self, x)
    }
    #[inline(always)]
    fn atan2_n<const N: usize>(y: [Self; N], x: [Self; N]) -> [Self; N] {
        crate::fast_atan2::atan2_n(y, x)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64_math::sqrt(self)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        f64_math::exp(self)
    }
    #[inline(always)]
    fn ln(self) -> Self {
        f64_math::ln(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        if self < 0.0 { -self } else { self }
    }
    #[inline(always)]
    fn sign(self) -> Self {
        if self > 0.0 {
            1.0
        } else if self < 0.0 {
            -1.0
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn powf(self, e: Self) -> Self {
        f64_math::powf(self, e)
    }
    #[inline(always)]
    fn compose(x: crate::Jet, _t: Self) -> Self {
        x.v
    }
}

#[cfg(test)]
mod tests {
    use super::Scalar;

    #[test]
    fn sign_is_zero_at_zero_and_keeps_nan_out() {
        assert_eq!(Scalar::sign(0.0_f64), 0.0);
        assert_eq!(Scalar::sign(-0.0_f64), 0.0);
        assert_eq!(Scalar::sign(-3.0_f64), -1.0);
        assert_eq!(Scalar::sign(2.0_f64), 1.0);
    }

    #[test]
    fn sqrt_is_libm_s_bit_for_bit() {
        let mut x = 1.0e-310_f64;
        while x < 1.0e300 {
            for y in [x, x * 1.000_000_1, x * 3.7] {
                assert_eq!(Scalar::sqrt(y).to_bits(), libm::sqrt(y).to_bits(), "{y:e}");
            }
            x *= 1.37;
        }
        assert!(Scalar::sqrt(-1.0_f64).is_nan());
        assert_eq!(Scalar::sqrt(-0.0_f64).to_bits(), (-0.0_f64).to_bits());
        assert_eq!(Scalar::sqrt(f64::INFINITY), f64::INFINITY);
    }

    #[test]
    fn sin_cos_matches_separate_calls() {
        for &x in &[0.0, 0.3, -1.7, 3.0, 100.0] {
            let (s, c) = Scalar::sin_cos(x);
            assert_eq!(s, Scalar::sin(x));
            assert_eq!(c, Scalar::cos(x));
        }
    }
}
