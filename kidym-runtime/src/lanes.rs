//! Four `f64` numbers computed side by side: one evaluation of straight-line code for four
//! inputs (the inverse dynamics of four configurations at one sample).

use core::cmp::Ordering;
use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::Scalar;

/// The number of lanes of [`Lanes`].
pub const LANES: usize = 4;

/// Four `f64` numbers, each operation applied lane by lane.
///
/// **Each lane is the `f64` result bit for bit**: `+ − × ÷` are the `f64` operators (which
/// the compiler may pack into SIMD instructions: IEEE 754 rounds each lane alike), every
/// [`Scalar`] method is `f64`'s own on each lane. So code generic over [`Scalar`] evaluated
/// on lanes gives what four `f64` evaluations give — as long as it does not branch:
/// [`Scalar::value`] is lane 0's value, and a branch on it would take lane 0's way for all
/// four. The generated modules use lanes only for functions without branches (selects).
///
/// Comparisons hold where they hold in every lane (`partial_cmp` is `None` where the
/// lanes disagree).
///
/// ```
/// use kidym_runtime::{Lanes, Scalar};
/// let x = Lanes([0.1, 0.2, 0.3, 0.4]);
/// let y = (x * x + 1.0).sqrt();
/// for i in 0..4 {
///     assert_eq!(y.0[i].to_bits(), (x.0[i] * x.0[i] + 1.0).sqrt().to_bits());
/// }
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Lanes(pub [f64; LANES]);

impl Lanes {
    /// `v` in every lane.
    #[inline(always)]
    pub const fn splat(v: f64) -> Self {
        Lanes([v; LANES])
    }

    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Lanes(self.0.map(f))
    }

    #[inline(always)]
    fn zip(self, b: Lanes, f: impl Fn(f64, f64) -> f64) -> Self {
        Lanes(core::array::from_fn(|i| f(self.0[i], b.0[i])))
    }
}

/// `a op b` lane by lane: on x86-64 as two SSE2 packed instructions (`addpd` …, which round
/// each lane as the scalar `addsd` … does), elsewhere one lane after the other.
macro_rules! packed {
    ($a:expr, $b:expr, $sse:ident, $op:tt) => {{
        #[cfg(target_arch = "x86_64")]
        {
            use core::arch::x86_64::{_mm_loadu_pd, _mm_storeu_pd, $sse};
            let (a, b): ([f64; LANES], [f64; LANES]) = ($a, $b);
            let mut r = [0.0; LANES];
            // SAFETY: SSE2 is part of every x86-64 target (its baseline), the only
            // requirement of these intrinsics; the unaligned loads and stores stay inside the
            // three arrays of four.
            unsafe {
                let (pa, pb, pr) = (a.as_ptr(), b.as_ptr(), r.as_mut_ptr());
                _mm_storeu_pd(pr, $sse(_mm_loadu_pd(pa), _mm_loadu_pd(pb)));
                _mm_storeu_pd(
                    pr.add(2),
                    $sse(_mm_loadu_pd(pa.add(2)), _mm_loadu_pd(pb.add(2))),
                );
            }
            Lanes(r)
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            Lanes($a).zip(Lanes($b), |x, y| x $op y)
        }
    }};
}

macro_rules! lane_ops {
    ($($tr:ident $f:ident $sse:ident $op:tt),*) => {$(
        impl $tr for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $f(self, b: Lanes) -> Lanes {
                packed!(self.0, b.0, $sse, $op)
            }
        }
        impl $tr<f64> for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $f(self, c: f64) -> Lanes {
                packed!(self.0, [c; LANES], $sse, $op)
            }
        }
    )*};
}

lane_ops!(Add add _mm_add_pd +, Sub sub _mm_sub_pd -, Mul mul _mm_mul_pd *, Div div _mm_div_pd /);

impl Neg for Lanes {
    type Output = Lanes;
    #[inline(always)]
    fn neg(self) -> Lanes {
        self.map(|x| -x)
    }
}

impl PartialOrd for Lanes {
    fn partial_cmp(&self, other: &Lanes) -> Option<Ordering> {
        let first = self.0[0].partial_cmp(&other.0[0])?;
        (1..LANES)
            .all(|i| self.0[i].partial_cmp(&other.0[i]) == Some(first))
            .then_some(first)
    }
}

/// `Scalar` methods that apply `f64`'s method of the same name to each lane: unary
/// (`sin`), or `binary` (`atan2(self, x)`), lane by lane.
macro_rules! per_lane {
    (binary $($name:ident),*) => {$(
        #[inline(always)]
        fn $name(self, other: Self) -> Self {
            self.zip(other, Scalar::$name)
        }
    )*};
    ($($name:ident),*) => {$(
        #[inline(always)]
        fn $name(self) -> Self {
            self.map(Scalar::$name)
        }
    )*};
}

impl Scalar for Lanes {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        Lanes::splat(v)
    }
    /// Lane 0's value (see [`Lanes`]: code that branches must not run on lanes).
    #[inline(always)]
    fn value(self) -> f64 {
        self.0[0]
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let sc = self.0.map(Scalar::sin_cos);
        (
            Lanes(sc.map(|x| x.0)),
            Lanes(core::array::from_fn(|i| sc[i].1)),
        )
    }
    // the rest: `f64`'s own on each lane (so each lane rounds as the scalar code does)
    per_lane!(
        sin,
        cos,
        tan,
        asin,
        acos,
        atan,
        sqrt,
        exp,
        ln,
        abs,
        sign,
        root_of_square
    );
    per_lane!(binary atan2, powf);
    #[inline(always)]
    fn compose(x: crate::Jet, _t: Self) -> Self {
        Lanes::splat(x.v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every operation of every lane against `f64`'s, to the bit, on awkward inputs too.
    #[test]
    fn each_lane_is_f64_bit_for_bit() {
        let xs = [
            0.3,
            -1.7,
            0.0,
            -0.0,
            1e-300,
            2.5e10,
            f64::NAN,
            f64::INFINITY,
        ];
        let ys = [1.1, 0.0, -2.0, 3.0, -1e-10, 7.0, 1.0, -0.5];
        let same = |what: &str, l: Lanes, f: &dyn Fn(f64, f64) -> f64, a: &[f64], b: &[f64]| {
            for i in 0..LANES {
                let want = f(a[i], b[i]);
                assert_eq!(l.0[i].to_bits(), want.to_bits(), "{what} lane {i}");
            }
        };
        for off in [0, 4] {
            let a = &xs[off..off + 4];
            let b = &ys[off..off + 4];
            let (x, y) = (
                Lanes([a[0], a[1], a[2], a[3]]),
                Lanes([b[0], b[1], b[2], b[3]]),
            );
            same("+", x + y, &|p, q| p + q, a, b);
            same("-", x - y, &|p, q| p - q, a, b);
            same("*", x * y, &|p, q| p * q, a, b);
            same("/", x / y, &|p, q| p / q, a, b);
            same("+c", x + 0.7, &|p, _| p + 0.7, a, b);
            same("*c", x * -3.1, &|p, _| p * -3.1, a, b);
            same("neg", -x, &|p, _| -p, a, b);
            same("sin", x.sin(), &|p, _| Scalar::sin(p), a, b);
            same("cos", x.cos(), &|p, _| Scalar::cos(p), a, b);
            let (s, c) = x.sin_cos();
            same("sin_cos.0", s, &|p, _| Scalar::sin_cos(p).0, a, b);
            same("sin_cos.1", c, &|p, _| Scalar::sin_cos(p).1, a, b);
            same("atan2", x.atan2(y), &|p, q| Scalar::atan2(p, q), a, b);
            same("sqrt", x.sqrt(), &|p, _| Scalar::sqrt(p), a, b);
            same("abs", x.abs(), &|p, _| Scalar::abs(p), a, b);
            same("sign", x.sign(), &|p, _| Scalar::sign(p), a, b);
            same("powf", x.powf(y), &|p, q| Scalar::powf(p, q), a, b);
        }
    }

    #[test]
    fn comparisons_hold_in_every_lane() {
        let a = Lanes([1.0, 2.0, 3.0, 4.0]);
        assert!(a < a + 1.0);
        assert_eq!(a.partial_cmp(&Lanes([1.0, 3.0, 0.0, 4.0])), None);
        // less in three lanes, equal in one: not less
        assert_eq!(a.partial_cmp(&Lanes([2.0, 3.0, 4.0, 4.0])), None);
        assert_eq!(a.value(), 1.0);
    }
}
