//! `Jet`'s `+`, `−`, `×` with the two derivatives as one SSE2 register (x86-64), or as plain
//! `f64` elsewhere: the same operations in the same order, so the same bits either way (but
//! for the fused products of FMA builds, see [`Jet`]). The value is always a scalar `f64`
//! operation of its own, so its bits are `f64`'s. Two derivatives per instruction took the
//! PUMA 560's `ik_all` on jets from 13 290 to 12 091 machine instructions (callgrind).

use super::Jet;

#[cfg(target_arch = "x86_64")]
mod imp {
    use super::Jet;
    use core::arch::x86_64::{
        __m128d, _mm_add_pd, _mm_cvtsd_f64, _mm_mul_pd, _mm_set_pd, _mm_set1_pd, _mm_sub_pd,
        _mm_unpackhi_pd, _mm_unpacklo_pd,
    };
    // SAFETY (every `unsafe` below): SSE2 is part of every x86-64 target (its
    // baseline), the only requirement of these intrinsics; they touch no memory.

    /// `(d1, d2)` as one register.
    #[inline(always)]
    fn d(j: Jet) -> __m128d {
        unsafe { _mm_set_pd(j.d2, j.d1) }
    }

    /// The jet of value `v` and derivatives `d`.
    #[inline(always)]
    fn jet(v: f64, d: __m128d) -> Jet {
        unsafe { Jet::new(v, _mm_cvtsd_f64(d), _mm_cvtsd_f64(_mm_unpackhi_pd(d, d))) }
    }

    #[inline(always)]
    pub fn add(a: Jet, b: Jet) -> Jet {
        jet(a.v + b.v, unsafe { _mm_add_pd(d(a), d(b)) })
    }

    #[inline(always)]
    pub fn sub(a: Jet, b: Jet) -> Jet {
        jet(a.v - b.v, unsafe { _mm_sub_pd(d(a), d(b)) })
    }

    #[inline(always)]
    pub fn scale(a: Jet, c: f64) -> Jet {
        jet(a.v * c, unsafe { _mm_mul_pd(d(a), _mm_set1_pd(c)) })
    }

    /// `(a'b + [−0, 2a'b']) + ab'`: the `−0` adds nothing to the first derivative (it is
    /// the identity of `+`, signed zeros included), so each part is summed as in the
    /// scalar form. Built with FMA (`-C target-cpu=native` on most x86-64 since 2013),
    /// both sums are fused multiply-adds instead: one rounding fewer per part, so the
    /// derivatives may differ from other builds' in the last bits (the values cannot).
    #[inline(always)]
    pub fn mul(a: Jet, b: Jet) -> Jet {
        unsafe {
            let (ad, bd) = (d(a), d(b));
            let p = _mm_mul_pd(ad, bd);
            let cross = _mm_unpacklo_pd(_mm_set1_pd(-0.0), p);
            let (bv, av) = (_mm_set1_pd(b.v), _mm_set1_pd(a.v));
            #[cfg(target_feature = "fma")]
            let d = {
                use core::arch::x86_64::_mm_fmadd_pd;
                _mm_fmadd_pd(av, bd, _mm_fmadd_pd(ad, bv, _mm_add_pd(cross, cross)))
            };
            #[cfg(not(target_feature = "fma"))]
            let d = _mm_add_pd(
                _mm_add_pd(_mm_mul_pd(ad, bv), _mm_add_pd(cross, cross)),
                _mm_mul_pd(av, bd),
            );
            jet(a.v * b.v, d)
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod imp {
    use super::Jet;

    #[inline(always)]
    pub fn add(a: Jet, b: Jet) -> Jet {
        Jet::new(a.v + b.v, a.d1 + b.d1, a.d2 + b.d2)
    }

    #[inline(always)]
    pub fn sub(a: Jet, b: Jet) -> Jet {
        Jet::new(a.v - b.v, a.d1 - b.d1, a.d2 - b.d2)
    }

    #[inline(always)]
    pub fn scale(a: Jet, c: f64) -> Jet {
        Jet::new(a.v * c, a.d1 * c, a.d2 * c)
    }

    #[inline(always)]
    pub fn mul(a: Jet, b: Jet) -> Jet {
        Jet::new(
            a.v * b.v,
            a.d1 * b.v + a.v * b.d1,
            a.d2 * b.v + 2.0 * (a.d1 * b.d1) + a.v * b.d2,
        )
    }
}

pub use imp::{add, mul, scale, sub};
