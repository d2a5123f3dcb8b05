//! A branch-light `atan2` for `f64`: the inverse kinematics' most frequent call (20 per
//! `ik_all` of a six-axis arm), where `libm`'s branching on the argument's range took about
//! half of the time on random poses.
//!
//! One division reduces `|y| / |x|` to `|t| ≤ 1/2`: `t = |y|/|x|` (offset 0, ratios up to
//! 1/2), `t = (|y| − |x|)/(|y| + |x|)` (offset π/4, ratios 1/2 to 2, where the difference is
//! exact) or `t = −|x|/|y|` (offset π/2), chosen by two comparisons;
//! `atan t = t + t·t²·P(t²)` with a degree-12 polynomial fitted on `[0, 1/4]` (least squares
//! on Chebyshev nodes in 50-digit arithmetic, mpmath; relative error of the fit 9·10⁻¹⁹, far
//! below the 1.1·10⁻¹⁶ of rounding); the offset is added as a
//! two-part constant. Quadrants and the sign of `y` by selects. Zeros, infinities, NaN and
//! arguments beyond 10³⁰⁰ (where `|x| + |y|` could overflow) go to `libm::atan2`, which
//! defines those cases; a solver's inputs never take that branch, so it stays predicted.
//! Accuracy: measured against `libm::atan2` by the tests below: at most 2 ulp apart, 13 % of
//! random arguments differ at all, 0.07 % by 2 ulp.

/// The polynomial `P(z)` of `atan t = t + t z P(z)`, `z = t²`, `|t| ≤ 1/2`, lowest degree
/// first.
const P: [f64; 13] = [
    -0.3333333333333333,
    0.1999999999999951,
    -0.14285714285603243,
    0.11111111101218353,
    -0.09090908631869019,
    0.07692294974053462,
    -0.06666439433808748,
    0.058796139661525026,
    -0.05240323840202828,
    0.04628960510483861,
    -0.038091290434468725,
    0.02504413334455908,
    -0.009240823931354782,
];

/// The offsets 0, π/4, π/2 (for `x ≥ 0`) and π, 3π/4, π/2 (for `x < 0`): leading parts
/// (the last equals the third).
const OFFSET_HI: [f64; 6] = [
    0.0,
    core::f64::consts::FRAC_PI_4,
    core::f64::consts::FRAC_PI_2,
    core::f64::consts::PI,
    3.0 * core::f64::consts::FRAC_PI_4,
    core::f64::consts::FRAC_PI_2,
];

/// The trailing parts of [`OFFSET_HI`] (the exact offset minus its `f64`).
const OFFSET_LO: [f64; 6] = [
    0.0,
    3.061_616_997_868_383e-17,
    6.123_233_995_736_766e-17,
    1.224_646_799_147_353_2e-16,
    9.184_850_993_605_148e-17,
    6.123_233_995_736_766e-17,
];

/// Whether the kernel handles `(y, x)`: `|x| + |y|` positive and below 10³⁰⁰ (NaN fails
/// both comparisons; zeros, infinities and huge arguments fail one).
#[inline(always)]
fn in_range(y: f64, x: f64) -> bool {
    let sum = x.abs() + y.abs();
    sum > 0.0 && sum < 1e300
}

/// The sign bit of an `f64`.
const SIGN: u64 = 1 << 63;

/// `atan2(y, x)` for arguments [`in_range`], without a branch (garbage, not UB, beyond): the
/// reduction, offset and signs by selects and sign-bit flips, so that [`atan2_n`]'s loop
/// over its arguments becomes SIMD lanes.
#[inline(always)]
fn kernel(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let small = ay <= 0.5 * ax;
    let large = ax <= 0.5 * ay;
    let num = if small {
        ay
    } else if large {
        -ax
    } else {
        ay - ax
    };
    let den = if small {
        ax
    } else if large {
        ay
    } else {
        ay + ax
    };
    let t = num / den;
    let z = t * t;
    let mut p = P[12];
    for &c in P[..12].iter().rev() {
        p = p * z + c;
    }
    let atan_t = t + t * z * p;
    // x < 0 (and −0.0): π − (offset + atan t). The offsets by selects, not a load from an
    // index that SIMD lanes would have to gather; negations as sign-bit flips (`-v` is
    // exactly that), by the sign bits of x and then y.
    let negative_x = x.is_sign_negative();
    let (hi, lo) = if small {
        if negative_x {
            (OFFSET_HI[3], OFFSET_LO[3])
        } else {
            (OFFSET_HI[0], OFFSET_LO[0])
        }
    } else if large {
        (OFFSET_HI[2], OFFSET_LO[2])
    } else if negative_x {
        (OFFSET_HI[4], OFFSET_LO[4])
    } else {
        (OFFSET_HI[1], OFFSET_LO[1])
    };
    let s = f64::from_bits(atan_t.to_bits() ^ (x.to_bits() & SIGN));
    let r = hi + (lo + s);
    f64::from_bits(r.to_bits() ^ (y.to_bits() & SIGN))
}

/// `atan2(y, x)` in [−π, π], within 2 ulp of `libm::atan2` (which handles the special
/// cases); the same bits as one lane of [`atan2_n`].
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    if !in_range(y, x) {
        return libm::atan2(y, x);
    }
    kernel(y, x)
}

/// `atan2(y[i], x[i])` of `N` pairs, each the same bits as [`atan2`] of it: the kernel in a
/// loop the compiler vectorises, then `libm` for any pair out of the kernel's range.
///
/// When `N` is not a multiple of [`BATCH`], the last pairs go through the kernel as a chunk
/// padded with `(1, 1)`, as `sin_cos_n` does: one loop over all `N` vectorised well only for
/// some `N`.
#[inline(always)]
pub fn atan2_n<const N: usize>(y: [f64; N], x: [f64; N]) -> [f64; N] {
    if N.is_multiple_of(BATCH) {
        whole(y, x)
    } else {
        padded(y, x)
    }
}

/// [`atan2_n`] of a multiple of [`BATCH`] pairs: one loop over the arrays, inlined or not as
/// the compiler sees fit.
#[inline]
fn whole<const N: usize>(y: [f64; N], x: [f64; N]) -> [f64; N] {
    let mut r = [0.0; N];
    for ((r, &y), &x) in r.iter_mut().zip(&y).zip(&x) {
        *r = kernel(y, x);
    }
    out_of_range(&y, &x, &mut r);
    r
}

/// [`atan2_n`] of other numbers of pairs: the whole chunks in one loop, the rest padded;
/// always inlined.
#[inline(always)]
fn padded<const N: usize>(y: [f64; N], x: [f64; N]) -> [f64; N] {
    let mut r = [0.0; N];
    let full = N / BATCH * BATCH;
    for ((r, &y), &x) in r[..full].iter_mut().zip(&y[..full]).zip(&x[..full]) {
        *r = kernel(y, x);
    }
    // (1, 1) is in the kernel's range
    let (mut ys, mut xs) = ([1.0; BATCH], [1.0; BATCH]);
    ys[..N - full].copy_from_slice(&y[full..]);
    xs[..N - full].copy_from_slice(&x[full..]);
    let mut rest = [0.0; BATCH];
    for ((r, &y), &x) in rest.iter_mut().zip(&ys).zip(&xs) {
        *r = kernel(y, x);
    }
    r[full..].copy_from_slice(&rest[..N - full]);
    out_of_range(&y, &x, &mut r);
    r
}

/// `libm` for the pairs out of the kernel's range (none, in a solver's use: the branch stays
/// predicted).
#[inline(always)]
fn out_of_range<const N: usize>(y: &[f64; N], x: &[f64; N], r: &mut [f64; N]) {
    // `|` rather than `||`: one pass, no early exit to get in the way of vectorising
    if y.iter()
        .zip(x)
        .fold(false, |any, (&y, &x)| any | !in_range(y, x))
    {
        for ((r, &y), &x) in r.iter_mut().zip(y).zip(x) {
            if !in_range(y, x) {
                *r = libm::atan2(y, x);
            }
        }
    }
}

/// Pairs per chunk: two SSE2 registers, or one AVX register, of `f64`.
const BATCH: usize = 4;

#[cfg(test)]
mod tests {
    extern crate std;
    use super::{atan2, atan2_n};
    use std::eprintln;

    /// Distance in units in the last place between two finite `f64` of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        assert_eq!(a.is_sign_negative(), b.is_sign_negative(), "{a} vs {b}");
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    use crate::test_rng::Rng;

    #[test]
    fn within_two_ulps_of_libm_over_every_quadrant_and_scale() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let mut worst = 0;
        let mut off = 0usize;
        let mut two = 0usize;
        let n = 400_000;
        for i in 0..n {
            // angles uniform on the circle, radii from 1e-6 to 1e6, and ratios near the
            // reduction's bounds (tan π/8, 1, tan 3π/8) and the axes
            let th = (rng.unit() * 2.0 - 1.0) * core::f64::consts::PI;
            let r = 10f64.powf(rng.unit() * 12.0 - 6.0);
            let (y, x) = match i % 4 {
                0 | 1 => (r * libm::sin(th), r * libm::cos(th)),
                2 => {
                    let b = [0.5, 1.0, 2.0, 1e-9, 0.414_213_562_373_095][i / 4 % 5];
                    let e = 1.0 + (rng.unit() - 0.5) * 1e-6;
                    let sy = if rng.unit() < 0.5 { -1.0 } else { 1.0 };
                    let sx = if rng.unit() < 0.5 { -1.0 } else { 1.0 };
                    (sy * r * b * e, sx * r)
                }
                _ => (r * (rng.unit() - 0.5), r * (rng.unit() - 0.5) * 1e-3),
            };
            let u = ulps(atan2(y, x), libm::atan2(y, x));
            worst = worst.max(u);
            off += usize::from(u > 0);
            two += usize::from(u > 1);
        }
        eprintln!(
            "atan2: at most {worst} ulp from libm::atan2; {off} of {n} results differ ({:.2} %), {two} by 2 ulp",
            100.0 * off as f64 / n as f64
        );
        assert!(worst <= 2, "{worst} ulps");
    }

    #[test]
    fn special_cases_are_libm_s() {
        let specials = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e308,
            -1e-310,
        ];
        for &y in &specials {
            for &x in &specials {
                let (a, b) = (atan2(y, x), libm::atan2(y, x));
                assert!(
                    a.to_bits() == b.to_bits() || ulps(a, b) <= 1,
                    "atan2({y}, {x}): {a} vs {b}"
                );
            }
        }
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan());
        assert_eq!(atan2(-0.0, 2.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(atan2(0.0, -2.0), core::f64::consts::PI);
        assert_eq!(atan2(-0.0, -2.0), -core::f64::consts::PI);
    }
    /// Every lane of `atan2_n` is `atan2` of its pair, bit for bit.
    fn lane_by_lane<const N: usize>(y: [f64; N], x: [f64; N]) {
        let lanes = atan2_n(y, x);
        for i in 0..N {
            let one = atan2(y[i], x[i]);
            assert!(
                lanes[i].to_bits() == one.to_bits() || (lanes[i].is_nan() && one.is_nan()),
                "{N} pairs: atan2({}, {}): lane {} vs {}",
                y[i],
                x[i],
                lanes[i],
                one
            );
        }
    }

    /// `N` random pairs, one of them special in some rounds.
    fn round<const N: usize>(rng: &mut Rng, round: usize) -> ([f64; N], [f64; N]) {
        let specials = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::INFINITY,
            f64::NAN,
            1e308,
            -1e-310,
        ];
        let mut y: [f64; N] = core::array::from_fn(|_| (rng.unit() - 0.5) * 4.0);
        let mut x: [f64; N] = core::array::from_fn(|_| (rng.unit() - 0.5) * 4.0);
        // some rounds carry a special case in one lane, which goes to libm alone
        if round.is_multiple_of(5) {
            y[round % N] = specials[round / 5 % 8];
            x[(round + 3) % N] = specials[round / 40 % 8];
        }
        (y, x)
    }

    #[test]
    fn every_lane_of_atan2_n_is_atan2_bit_for_bit() {
        let mut rng = Rng(0xA7A2_0000_0000_0001);
        // multiples of the chunk width take one loop, other counts a padded chunk as well
        for k in 0..20_000 {
            let (y, x) = round::<7>(&mut rng, k);
            lane_by_lane(y, x);
            if k.is_multiple_of(4) {
                let (y, x) = round::<1>(&mut rng, k);
                lane_by_lane(y, x);
                let (y, x) = round::<8>(&mut rng, k);
                lane_by_lane(y, x);
                let (y, x) = round::<20>(&mut rng, k);
                lane_by_lane(y, x);
            }
        }
    }
}
