//! A branch-free `sin_cos` for `f64`, one angle or several at once: the trigonometry of
//! forward kinematics, dynamics and inverse kinematics, where `libm::sincos` (which branches
//! on the argument's range and on the quadrant) took about half of the time of the PUMA
//! 560's `forward_kinematics`.
//!
//! `|x|` is reduced to `r = |x| − n·π/2`, `|r| ≤ π/4` (with `n` rounded through the
//! `1.5·2⁵²` trick), by a three-part π/2 whose first two parts have 33 significant bits, so
//! that `n·P1` and `n·P2` are exact for `n < 2²⁰`; the reduction keeps its rounding error
//! as a second word `e` (Fast2Sum). On `[−π/4, π/4]`: `sin r = r + r·z·S(z)` and
//! `cos r = 1 − z/2 + z²·C(z)`, `z = r²`, with degree-5 polynomials fitted for relative
//! error (weighted least squares on Chebyshev nodes in 50-digit arithmetic, mpmath; error of
//! the fits with their `f64` coefficients below 5·10⁻¹⁸, against 1.1·10⁻¹⁶ of rounding);
//! `1 − z/2` is summed with its rounding error and `e` enters to first order. Quadrant and
//! the sign of `x` are applied by a select and sign-bit flips, so that [`sin_cos_n`]'s loop
//! over its angles has no branch and the compiler turns it into SIMD lanes.
//!
//! Angles beyond ±10⁵ rad (far outside any joint's range), infinities and NaN go to
//! `libm::sincos`. Accuracy: measured against `libm::sincos` by the tests below: at most
//! 1 ulp apart; 1.7 % of random angles in [−4π, 4π] differ at all (the figures the
//! test prints).

use core::f64::consts::FRAC_2_PI;

/// `|x|` up to which the reduction is accurate (`n < 2²⁰` keeps `n·P1` exact; 10⁵ leaves the
/// error of `n·P3` far below an ulp).
const LIMIT: f64 = 1.0e5;
/// `1.5·2⁵²`: adding it rounds a number below 2⁵¹ to an integer, held in the low bits.
const ROUND: f64 = 6_755_399_441_055_744.0;
/// π/2 to 33 significant bits.
const P1: f64 = 1.570_796_326_734_125_6;
/// The next 33 bits of π/2.
const P2: f64 = 6.077_100_506_303_966e-11;
/// The rest: `π/2 − P1 − P2`.
const P3: f64 = 2.022_266_248_795_950_6e-21;
/// `S(z)` of `sin r = r + r z S(z)`, lowest degree first.
const S: [f64; 6] = [
    -0.1666666666666663,
    0.008333333333321907,
    -0.00019841269829452244,
    2.755731358095979e-06,
    -2.505074222357712e-08,
    1.5895943103357368e-10,
];
/// `C(z)` of `cos r = 1 − z/2 + z² C(z)`, lowest degree first.
const C: [f64; 6] = [
    0.04166666666666659,
    -0.0013888888888872505,
    2.480158728855358e-05,
    -2.755731410296429e-07,
    2.0875691483269687e-09,
    -1.1358093609276402e-11,
];

/// Horner's scheme, highest degree last in `p`.
#[inline(always)]
fn horner(p: &[f64; 6], z: f64) -> f64 {
    let mut acc = p[5];
    for &c in p[..5].iter().rev() {
        acc = acc * z + c;
    }
    acc
}

/// `(sin x, cos x)` for `|x| ≤ LIMIT`, without a branch (garbage, not UB, beyond).
#[inline(always)]
fn kernel(x: f64) -> (f64, f64) {
    let ax = x.abs();
    let t = ax * FRAC_2_PI + ROUND;
    let quadrant = t.to_bits() & 3;
    let n = t - ROUND;
    // exact: n·P1 has at most 53 bits and lies within a factor 2 of ax (Sterbenz)
    let a = ax - n * P1;
    let w = n * P2;
    let r = a - w;
    let e = ((a - r) - w) - n * P3;
    let z = r * r;
    let sin = r + (r * z * horner(&S, z) + e * (1.0 - 0.5 * z));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    let cos = one_minus + (((1.0 - one_minus) - hz) + (z * z * horner(&C, z) - e * r));
    // quadrant 1: (cos, −sin), 2: (−sin, −cos), 3: (−cos, sin); sin(−x) = −sin x
    let odd = quadrant & 1 != 0;
    let (s, c) = if odd { (cos, sin) } else { (sin, cos) };
    let s_flip = ((quadrant & 2) << 62) ^ (x.to_bits() & (1 << 63));
    let c_flip = ((quadrant + 1) & 2) << 62;
    (
        f64::from_bits(s.to_bits() ^ s_flip),
        f64::from_bits(c.to_bits() ^ c_flip),
    )
}

/// Whether `x` takes the fast path (false for NaN).
#[inline(always)]
fn in_range(x: f64) -> bool {
    x.abs() <= LIMIT
}

/// `(sin x, cos x)`, within 1 ulp of `libm::sincos` (which handles huge angles, infinities
/// and NaN); the same bits as one lane of [`sin_cos_n`].
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if !in_range(x) {
        return libm::sincos(x);
    }
    kernel(x)
}

/// The sines and cosines of `N` angles, each the same bits as [`sin_cos`] of it: the
/// kernel in a loop the compiler vectorises, then `libm` for any angle out of range.
///
/// When `N` is not a multiple of [`BATCH`], the last angles go through the kernel as a
/// chunk padded with zeros: one loop over all `N` vectorised well only for some `N` (the
/// ninth angle of the PUMA 560's `forward_kinematics` was scalar code on
/// `target-cpu=native`, all nine on SSE2).
#[inline(always)]
pub fn sin_cos_n<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    if N.is_multiple_of(BATCH) {
        whole(x)
    } else {
        padded(x)
    }
}

/// [`sin_cos_n`] of a multiple of [`BATCH`] angles: one loop over the arrays, inlined or
/// not as the compiler sees fit (out of line, the PUMA 560's `rigid_body_dynamics` and
/// `mass_matrix` ran faster).
#[inline]
fn whole<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    for ((s, c), &x) in s.iter_mut().zip(c.iter_mut()).zip(&x) {
        (*s, *c) = kernel(x);
    }
    out_of_range(&x, &mut s, &mut c);
    (s, c)
}

/// [`sin_cos_n`] of other numbers of angles: the whole chunks in one loop, the rest padded;
/// always inlined (called out of line, the PUMA 560's `forward_kinematics` took 40 %
/// longer).
#[inline(always)]
fn padded<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    let full = N / BATCH * BATCH;
    for ((s, c), &x) in s[..full].iter_mut().zip(&mut c[..full]).zip(&x[..full]) {
        (*s, *c) = kernel(x);
    }
    let mut rest = [0.0; BATCH];
    rest[..N - full].copy_from_slice(&x[full..]);
    let mut rs = [0.0; BATCH];
    let mut rc = [0.0; BATCH];
    for ((s, c), &x) in rs.iter_mut().zip(rc.iter_mut()).zip(&rest) {
        (*s, *c) = kernel(x);
    }
    s[full..].copy_from_slice(&rs[..N - full]);
    c[full..].copy_from_slice(&rc[..N - full]);
    out_of_range(&x, &mut s, &mut c);
    (s, c)
}

/// `libm` for the angles out of the kernel's range (none, in a solver's use: the branch
/// stays predicted).
#[inline(always)]
fn out_of_range<const N: usize>(x: &[f64; N], s: &mut [f64; N], c: &mut [f64; N]) {
    // `|` rather than `||`: one pass, no early exit to get in the way of vectorising
    if x.iter().fold(false, |any, &v| any | !in_range(v)) {
        for ((s, c), &x) in s.iter_mut().zip(c.iter_mut()).zip(x) {
            if !in_range(x) {
                (*s, *c) = libm::sincos(x);
            }
        }
    }
}

/// Angles per chunk: two SSE2 registers, or one AVX register, of `f64`.
const BATCH: usize = 4;

#[cfg(test)]
mod tests {
    extern crate std;
    use super::{sin_cos, sin_cos_n};
    use std::eprintln;

    /// Distance in units in the last place between two finite `f64` (through zero if their
    /// signs differ).
    fn ulps(a: f64, b: f64) -> u64 {
        let key = |v: f64| {
            let i = v.to_bits() as i64;
            if i < 0 { i64::MIN - i } else { i }
        };
        (key(a) as i128 - key(b) as i128).unsigned_abs() as u64
    }

    use crate::test_rng::Rng;

    /// Worst distance to libm over `xs`, and how many results differ at all.
    fn compare(xs: impl Iterator<Item = f64>) -> (u64, usize, usize) {
        let (mut worst, mut off, mut n) = (0, 0, 0);
        for x in xs {
            let (s, c) = sin_cos(x);
            let (ls, lc) = libm::sincos(x);
            let u = ulps(s, ls).max(ulps(c, lc));
            assert!(
                u <= 1,
                "sin_cos({x:e}) = ({s:e}, {c:e}), libm ({ls:e}, {lc:e})"
            );
            worst = worst.max(u);
            off += usize::from(u > 0);
            n += 1;
        }
        (worst, off, n)
    }

    #[test]
    fn within_one_ulp_of_libm_on_joint_angles() {
        let mut rng = Rng(0x5EED_5107_C057_0001);
        let (worst, off, n) = compare(
            (0..1_000_000).map(|_| (rng.unit() * 2.0 - 1.0) * 2.0 * core::f64::consts::TAU),
        );
        eprintln!(
            "sin_cos on [-4π, 4π]: at most {worst} ulp from libm::sincos; {off} of {n} differ ({:.2} %)",
            100.0 * off as f64 / n as f64
        );
    }

    #[test]
    fn within_one_ulp_of_libm_near_quadrant_bounds_tiny_and_large_angles() {
        let mut rng = Rng(0x0DD_BA11);
        let near_bounds = (0..200_000).map(|i| {
            // multiples of π/4 up to 64 turns, nudged by up to ±1e-6
            let k = (i % 512) as f64 - 256.0;
            k * core::f64::consts::FRAC_PI_4 + (rng.unit() - 0.5) * 2e-6
        });
        let mut rng = Rng(0xFEED);
        let scales = (0..200_000).map(move |_| {
            let sign = if rng.unit() < 0.5 { -1.0 } else { 1.0 };
            sign * 10f64.powf(rng.unit() * 25.0 - 20.0)
        });
        let (worst, off, n) = compare(near_bounds.chain(scales));
        eprintln!("sin_cos near kπ/4 and on 1e-20..1e5: at most {worst} ulp; {off} of {n} differ");
    }

    #[test]
    fn special_values_and_zeros_keep_their_sign() {
        for x in [0.0, -0.0, 1e-300, -1e-300, 5e-324] {
            let (s, c) = sin_cos(x);
            assert_eq!(s.to_bits(), x.to_bits(), "{x:e}");
            assert_eq!(c, 1.0);
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan(), "{x}");
        }
        let (s, c) = sin_cos(1e300);
        assert_eq!((s, c), libm::sincos(1e300));
    }

    /// Every lane of `sin_cos_n` is `sin_cos` of its angle, bit for bit.
    fn lane_by_lane<const N: usize>(xs: [f64; N]) {
        let (s, c) = sin_cos_n(xs);
        for (i, &x) in xs.iter().enumerate() {
            let (s1, c1) = sin_cos(x);
            assert!(
                (s[i].to_bits(), c[i].to_bits()) == (s1.to_bits(), c1.to_bits())
                    || (x.is_nan() && s[i].is_nan() && c[i].is_nan()),
                "{N} angles, lane {i}: {x}"
            );
        }
    }

    #[test]
    fn batched_is_lane_by_lane_sin_cos_bit_for_bit() {
        let xs = [
            0.3,
            -1.7,
            3.0,
            100.0,
            2e5,
            f64::NAN,
            -0.0,
            7.0,
            core::f64::consts::FRAC_PI_2,
            -1e-300,
            f64::INFINITY,
            -4.0,
        ];
        // multiples of the chunk width take one loop, other counts a padded chunk as well
        let at = |k: usize| xs[k % xs.len()];
        for shift in 0..xs.len() {
            let x = |i: usize| at(i + shift);
            lane_by_lane::<1>(core::array::from_fn(x));
            lane_by_lane::<3>(core::array::from_fn(x));
            lane_by_lane::<4>(core::array::from_fn(x));
            lane_by_lane::<6>(core::array::from_fn(x));
            lane_by_lane::<8>(core::array::from_fn(x));
            lane_by_lane::<9>(core::array::from_fn(x));
            lane_by_lane::<12>(core::array::from_fn(x));
        }
    }
}
