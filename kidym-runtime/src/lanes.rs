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
    /// The four lanes through `f64`'s batched kernel (`sin_cos_n`, the same bits as its
    /// `sin_cos` lane by lane, as SIMD lanes) rather than one call per lane.
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = <f64 as Scalar>::sin_cos_n(self.0);
        (Lanes(s), Lanes(c))
    }
    /// Each angle's four lanes through `f64`'s batched kernel, one out-of-line call per
    /// angle that writes its results in place.
    #[inline(always)]
    fn sin_cos_n<const N: usize>(x: [Self; N]) -> ([Self; N], [Self; N]) {
        let mut s = [Lanes::splat(0.0); N];
        let mut c = [Lanes::splat(0.0); N];
        for j in 0..N {
            sin_cos_into(&x[j], &mut s[j], &mut c[j]);
        }
        (s, c)
    }
    /// The four lanes through `f64`'s batched kernel (`atan2_n`, the same bits as its
    /// `atan2` lane by lane).
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        Lanes(<f64 as Scalar>::atan2_n(self.0, x.0))
    }
    /// Each pair's four lanes through `f64`'s batched kernel.
    #[inline(always)]
    fn atan2_n<const N: usize>(y: [Self; N], x: [Self; N]) -> [Self; N] {
        core::array::from_fn(|j| y[j].atan2(x[j]))
    }
    // the rest: `f64`'s own on each lane (so each lane rounds as the scalar code does)
    #[inline(always)]
    fn sin(self) -> Self {
        self.sin_cos().0
    }
    #[inline(always)]
    fn cos(self) -> Self {
        self.sin_cos().1
    }
    per_lane!(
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
    per_lane!(binary powf);
    #[inline(always)]
    fn compose(x: crate::Jet, _t: Self) -> Self {
        Lanes::splat(x.v)
    }
}

/// The sine and cosine of one angle's four lanes, `f64`'s `sin_cos_n` kernel, written in
/// place and out of line. Through `array::map` each angle was such a call too (a `try_map`
/// closure left out of line in the generated `inverse_dynamics_many`), its lanes copied in
/// and out; inlined, or all angles in one call's loop, the caller's spills or an
/// out-of-line kernel cost more (callgrind).
#[inline(never)]
fn sin_cos_into(x: &Lanes, s: &mut Lanes, c: &mut Lanes) {
    let (sx, cx) = <f64 as Scalar>::sin_cos_n(x.0);
    (*s, *c) = (Lanes(sx), Lanes(cx));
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

    /// The batched trigonometry of lanes (`f64`'s SIMD kernels) against `f64`'s one-angle
    /// `sin_cos` and `atan2` on each lane, to the bit: random angles in and beyond the
    /// kernels' range, zeros of both signs, infinities and NaN.
    #[test]
    fn batched_trigonometry_is_f64_s_per_lane() {
        let mut rng = crate::test_rng::Rng(0x1a2b_3c4d);
        let specials = [
            0.0,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
            1e-310,
            3e5,
            -1e9,
        ];
        let mut pick = |k: usize| -> f64 {
            match k % 5 {
                0 => specials[(rng.unit() * specials.len() as f64) as usize],
                1 => (rng.unit() - 0.5) * 2e6,
                _ => (rng.unit() - 0.5) * 30.0,
            }
        };
        for round in 0..4000 {
            let x: [Lanes; 3] =
                core::array::from_fn(|j| Lanes(core::array::from_fn(|i| pick(round + 3 * j + i))));
            let y: [Lanes; 3] = core::array::from_fn(|j| {
                Lanes(core::array::from_fn(|i| pick(round * 7 + j + 2 * i)))
            });
            let (s, c) = Lanes::sin_cos_n(x);
            let a = Lanes::atan2_n(y, x);
            for j in 0..3 {
                let (s1, c1) = x[j].sin_cos();
                for i in 0..LANES {
                    let (ws, wc) = Scalar::sin_cos(x[j].0[i]);
                    let wa = Scalar::atan2(y[j].0[i], x[j].0[i]);
                    for (got, want) in [(s, ws), (c, wc)].map(|(l, w)| (l[j].0[i], w)) {
                        assert_eq!(got.to_bits(), want.to_bits(), "sin_cos_n {:e}", x[j].0[i]);
                    }
                    assert_eq!(s1.0[i].to_bits(), ws.to_bits());
                    assert_eq!(c1.0[i].to_bits(), wc.to_bits());
                    assert_eq!(x[j].sin().0[i].to_bits(), ws.to_bits());
                    assert_eq!(x[j].cos().0[i].to_bits(), wc.to_bits());
                    assert_eq!(
                        a[j].0[i].to_bits(),
                        wa.to_bits(),
                        "atan2_n {:e} {:e}",
                        y[j].0[i],
                        x[j].0[i]
                    );
                    assert_eq!(y[j].atan2(x[j]).0[i].to_bits(), wa.to_bits());
                }
            }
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
