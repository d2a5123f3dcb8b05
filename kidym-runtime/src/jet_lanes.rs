//! Four second-order jets computed side by side: one evaluation of straight-line code on
//! jets for four inputs (four samples of a motion), the parts of the jets as [`Lanes`].

use core::cmp::Ordering;
use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::{Jet, LANES, Lanes, Scalar};

/// Four [`Jet`]s, value, first and second derivative each as [`Lanes`] (structure of
/// arrays, so that the arithmetic runs as packed SIMD instructions).
///
/// **Each lane is the [`Jet`] result bit for bit**: the arithmetic, `sqrt`, `sin_cos` and
/// `atan2` (and their batched forms) apply `Jet`'s formulas to the parts in the same order
/// of `f64` operations (which [`Lanes`] rounds lane by lane as `f64` does), with the values
/// of the batched `f64` kernels, the same bits as `f64`'s one-angle functions; every other
/// [`Scalar`] method is `Jet`'s own on each lane. As for [`Lanes`], code that branches must
/// not run on them: [`Scalar::value`] is lane 0's value.
///
/// ```
/// use kidym_runtime::{Jet, JetLanes, Scalar};
/// let t = [0.1, 0.2, 0.3, 0.4].map(Jet::variable);
/// let y = (JetLanes::from_jets(t) * 2.0).sin();
/// for i in 0..4 {
///     assert_eq!(y.lane(i), (t[i] * 2.0).sin());
/// }
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct JetLanes {
    /// The values.
    pub v: Lanes,
    /// The first time derivatives.
    pub d1: Lanes,
    /// The second time derivatives.
    pub d2: Lanes,
}

impl JetLanes {
    /// The four jets `j`, one per lane.
    #[inline(always)]
    pub fn from_jets(j: [Jet; LANES]) -> Self {
        JetLanes {
            v: Lanes(j.map(|x| x.v)),
            d1: Lanes(j.map(|x| x.d1)),
            d2: Lanes(j.map(|x| x.d2)),
        }
    }

    /// Lane `i`'s jet (`i < LANES`).
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Jet {
        Jet::new(self.v.0[i], self.d1.0[i], self.d2.0[i])
    }

    /// `Jet`'s method `f` on each lane.
    #[inline(always)]
    fn per_lane(self, f: impl Fn(Jet) -> Jet) -> Self {
        JetLanes::from_jets(core::array::from_fn(|i| f(self.lane(i))))
    }

    /// `f(self)` from `f0 = f(v)`, `f1 = f'(v)`, `f2 = f''(v)` (`Jet`'s chain rule).
    #[inline(always)]
    fn chain(self, f0: Lanes, f1: Lanes, f2: Lanes) -> Self {
        JetLanes {
            v: f0,
            d1: f1 * self.d1,
            d2: f2 * (self.d1 * self.d1) + f1 * self.d2,
        }
    }
}

/// `atan2(y, x)` with values `v`: `Jet`'s `atan2_rates` on lanes.
#[inline(always)]
fn atan2_rates(y: JetLanes, x: JetLanes, v: Lanes) -> JetLanes {
    let r = Lanes::splat(1.0) / (x.v * x.v + y.v * y.v);
    let t1 = (x.v * y.d1 - y.v * x.d1) * r;
    let t2 = (x.v * y.d2 - y.v * x.d2 - t1 * 2.0 * (x.v * x.d1 + y.v * y.d1)) * r;
    JetLanes { v, d1: t1, d2: t2 }
}

impl Add for JetLanes {
    type Output = JetLanes;
    #[inline(always)]
    fn add(self, b: JetLanes) -> JetLanes {
        JetLanes {
            v: self.v + b.v,
            d1: self.d1 + b.d1,
            d2: self.d2 + b.d2,
        }
    }
}

impl Sub for JetLanes {
    type Output = JetLanes;
    #[inline(always)]
    fn sub(self, b: JetLanes) -> JetLanes {
        JetLanes {
            v: self.v - b.v,
            d1: self.d1 - b.d1,
            d2: self.d2 - b.d2,
        }
    }
}

impl Mul for JetLanes {
    type Output = JetLanes;
    #[inline(always)]
    fn mul(self, b: JetLanes) -> JetLanes {
        // `Jet`'s product fuses its derivative parts where FMA is enabled: lane by lane there
        #[cfg(target_feature = "fma")]
        {
            JetLanes::from_jets(core::array::from_fn(|i| self.lane(i) * b.lane(i)))
        }
        #[cfg(not(target_feature = "fma"))]
        JetLanes {
            v: self.v * b.v,
            d1: self.d1 * b.v + self.v * b.d1,
            d2: self.d2 * b.v + (self.d1 * b.d1) * 2.0 + self.v * b.d2,
        }
    }
}

impl Div for JetLanes {
    type Output = JetLanes;
    #[inline(always)]
    fn div(self, b: JetLanes) -> JetLanes {
        let q = self.v / b.v;
        let r = Lanes::splat(1.0) / b.v;
        let q1 = (self.d1 - q * b.d1) * r;
        let q2 = (self.d2 - (q1 * b.d1) * 2.0 - q * b.d2) * r;
        JetLanes {
            v: q,
            d1: q1,
            d2: q2,
        }
    }
}

impl Neg for JetLanes {
    type Output = JetLanes;
    #[inline(always)]
    fn neg(self) -> JetLanes {
        JetLanes {
            v: -self.v,
            d1: -self.d1,
            d2: -self.d2,
        }
    }
}

impl Add<f64> for JetLanes {
    type Output = JetLanes;
    #[inline(always)]
    fn add(self, c: f64) -> JetLanes {
        JetLanes {
            v: self.v + c,
            ..self
        }
    }
}

impl Sub<f64> for JetLanes {
    type Output = JetLanes;
    #[inline(always)]
    fn sub(self, c: f64) -> JetLanes {
        JetLanes {
            v: self.v - c,
            ..self
        }
    }
}

impl Mul<f64> for JetLanes {
    type Output = JetLanes;
    #[inline(always)]
    fn mul(self, c: f64) -> JetLanes {
        JetLanes {
            v: self.v * c,
            d1: self.d1 * c,
            d2: self.d2 * c,
        }
    }
}

impl Div<f64> for JetLanes {
    type Output = JetLanes;
    #[inline(always)]
    fn div(self, c: f64) -> JetLanes {
        JetLanes {
            v: self.v / c,
            d1: self.d1 / c,
            d2: self.d2 / c,
        }
    }
}

impl PartialOrd for JetLanes {
    /// By value, where every lane agrees ([`Lanes`]' order).
    fn partial_cmp(&self, other: &JetLanes) -> Option<Ordering> {
        self.v.partial_cmp(&other.v)
    }
}

impl Scalar for JetLanes {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        JetLanes {
            v: Lanes::splat(v),
            d1: Lanes::splat(0.0),
            d2: Lanes::splat(0.0),
        }
    }
    /// Lane 0's value (see [`JetLanes`]: code that branches must not run on lanes).
    #[inline(always)]
    fn value(self) -> f64 {
        self.v.0[0]
    }
    #[inline(always)]
    fn sin(self) -> Self {
        self.sin_cos().0
    }
    #[inline(always)]
    fn cos(self) -> Self {
        self.sin_cos().1
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        (self.chain(s, c, -s), self.chain(c, -s, -c))
    }
    #[inline(always)]
    fn sin_cos_n<const N: usize>(x: [Self; N]) -> ([Self; N], [Self; N]) {
        let sc = x.map(JetLanes::sin_cos);
        (sc.map(|p| p.0), sc.map(|p| p.1))
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        atan2_rates(self, x, self.v.atan2(x.v))
    }
    #[inline(always)]
    fn atan2_n<const N: usize>(y: [Self; N], x: [Self; N]) -> [Self; N] {
        core::array::from_fn(|j| y[j].atan2(x[j]))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let y = self.v.sqrt();
        let h = Lanes::splat(0.5) / y;
        let y1 = self.d1 * h;
        let y2 = (self.d2 - (y1 * y1) * 2.0) * h;
        JetLanes {
            v: y,
            d1: y1,
            d2: y2,
        }
    }
    // the rest: `Jet`'s own on each lane
    #[inline(always)]
    fn tan(self) -> Self {
        self.per_lane(Scalar::tan)
    }
    #[inline(always)]
    fn asin(self) -> Self {
        self.per_lane(Scalar::asin)
    }
    #[inline(always)]
    fn acos(self) -> Self {
        self.per_lane(Scalar::acos)
    }
    #[inline(always)]
    fn atan(self) -> Self {
        self.per_lane(Scalar::atan)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        self.per_lane(Scalar::exp)
    }
    #[inline(always)]
    fn ln(self) -> Self {
        self.per_lane(Scalar::ln)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.per_lane(Scalar::abs)
    }
    #[inline(always)]
    fn sign(self) -> Self {
        self.per_lane(Scalar::sign)
    }
    #[inline(always)]
    fn powf(self, e: Self) -> Self {
        JetLanes::from_jets(core::array::from_fn(|i| self.lane(i).powf(e.lane(i))))
    }
    #[inline(always)]
    fn root_of_square(self) -> Self {
        self.per_lane(Scalar::root_of_square)
    }
    /// The largest over the lanes of `Jet`'s rates.
    fn rates(self) -> [f64; 2] {
        (0..LANES).fold([0.0; 2], |m, i| {
            let r = self.lane(i).rates();
            [m[0].max(r[0]), m[1].max(r[1])]
        })
    }
    #[inline(always)]
    fn compose(x: Jet, t: Self) -> Self {
        t.per_lane(|t| Jet::compose(x, t))
    }
}

#[cfg(test)]
#[path = "jet_lanes_tests.rs"]
mod tests;
