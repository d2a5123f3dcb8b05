//! A closed-form solution handed over by the generated code, and what it is worth: reach,
//! rates near singular boundaries, ranges and turns, continuity along a motion.

use super::IkError;
use super::error::Boundary;
use crate::{Pose, Scalar};
use core::f64::consts::PI;

/// One configuration's closed-form solution, as a generated IK function (or the
/// interpreter) computes it, before [`finish`] decides whether it is one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosedForm<S> {
    /// The six joint values, in coordinate order (any turn; [`finish`] picks it).
    pub q: [S; 6],
    /// How far the pose lies beyond the shoulder, elbow and wrist boundaries (m, m, cosine
    /// units): positive is out of reach, zero or below within it.
    pub excess: [S; 3],
    /// The spread at each boundary: the sine of the half-angle between the subproblem's
    /// two roots (0 on the boundary, where the rates are unbounded).
    pub spread: [S; 3],
}

/// The tool pose computed from three of its points, as `tool_pose_from_points` (or the
/// interpreter) computes it, before [`pose_from_points`] decides whether it is one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointsFit<S> {
    /// The tool frame's origin, absolute frame.
    pub position: [S; 3],
    /// Its orientation (w, x, y, z).
    pub orientation: [S; 4],
    /// The largest disagreement of the points' mutual distances with the rigid tool's, m.
    pub disagreement: S,
    /// The sine of the points' triangle angle at the first point (0: collinear).
    pub sine: S,
}

/// A reach margin above this (m, or cosine units) is out of reach; below, on the boundary.
pub const REACH_TOLERANCE: f64 = 1e-12;

/// Rates and accelerations above these (rad/s, rad/s²) are taken as a singularity
/// blowing up: two orders of magnitude beyond what any manipulator does (tens of rad/s,
/// about a thousand rad/s²).
pub const MAX_RATE: [f64; 2] = [1e3, 1e5];

/// A spread (sine of the half-angle between a subproblem's two roots) below this is near
/// enough to its singular boundary for rates above [`MAX_RATE`] to be the boundary's
/// doing; above, they are the motion's. Next to a boundary a joint rate grows like
/// (tool speed) / (radius · spread) and an acceleration like the square of that over the
/// spread, and a spread of 0.1 is within radius · 0.005 of the shoulder or elbow boundary
/// (under a millimetre for arm radii up to 0.2 m) or 6° from the straight wrist: rates of
/// 1e3 rad/s above it take tool speeds of tens of m/s or turns of 100 rad/s — the
/// motion's doing. (With 1e-6 here, a wrist that nears the shoulder boundary was "too
/// fast" until 18 µm before it.)
pub const SINGULAR_SPREAD: f64 = 0.1;

/// How far from 1 a pose quaternion's norm may be (rounding of a normalised quaternion is
/// ~1e-16; a pose read from text with six digits is ~1e-6).
pub const QUATERNION_TOLERANCE: f64 = 1e-6;

/// Checks that `pose`'s orientation is a unit quaternion (within [`QUATERNION_TOLERANCE`])
/// and its numbers finite: the closed forms read a rotation matrix off the quaternion,
/// which is a rotation only for unit norm.
///
/// ```
/// use kidym_runtime::{ik, Pose};
/// let ok = Pose { position: [0.1, 0.2, 0.3], orientation: [1.0, 0.0, 0.0, 0.0] };
/// assert!(ik::check_pose(&ok).is_ok());
/// let bad = Pose { orientation: [1.0, 1.0, 0.0, 0.0], ..ok };
/// assert!(matches!(ik::check_pose(&bad), Err(ik::IkError::NotUnitQuaternion { .. })));
/// let nan = Pose { position: [f64::NAN, 0.0, 0.0], ..ok };
/// assert_eq!(ik::check_pose(&nan), Err(ik::IkError::NotFinite));
/// ```
#[inline]
pub fn check_pose<S: Scalar>(pose: &Pose<S>) -> Result<(), IkError> {
    let q = pose.orientation.map(|x| x.value());
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    let p = pose.position.map(|x| x.value());
    // each coordinate, not their sum: 1e308 + 1e308 overflows, yet the pose is finite
    let finite = p[0].is_finite() && p[1].is_finite() && p[2].is_finite();
    // |n² − 1| ≈ 2 |n − 1|: no square root on the good path
    if finite && (n2 - 1.0).abs() <= 2.0 * QUATERNION_TOLERANCE {
        return Ok(());
    }
    if !(finite && q.iter().all(|x| x.is_finite())) {
        return Err(IkError::NotFinite);
    }
    // finite parts whose squares overflow (1e200) or underflow (1e-300): the norm scaled,
    // so that the message gives it
    Err(IkError::NotUnitQuaternion {
        norm: scaled_norm(q),
    })
}

/// The result of a closed-form solution. An excess above `reach_tolerance`
/// ([`REACH_TOLERANCE`] for an exact wrist; more where Newton refinement will correct an
/// idealised wrist) is out of reach. Angles are moved by multiples of 2π into `ranges`
/// where they fit, as near to `hint` as possible (so a motion stays continuous), else as
/// near to `hint` as possible. The `pose` the solution was computed from is checked first
/// ([`check_pose`]): a closed form fed a non-unit quaternion gives joint values for some
/// other pose.
#[inline]
pub fn finish<S: Scalar>(
    solution: &ClosedForm<S>,
    pose: &Pose<S>,
    ranges: &[Option<(f64, f64)>; 6],
    hint: &[f64; 6],
    reach_tolerance: f64,
) -> Result<[S; 6], IkError> {
    check_pose(pose)?;
    finish_checked(solution, pose, ranges, hint, reach_tolerance)
}

/// The boundaries of a closed form's `excess` and `spread`, in their order.
const BOUNDARIES: [Boundary; 3] = [Boundary::Shoulder, Boundary::Elbow, Boundary::Wrist];

/// The reach checks of [`finish_checked`], one after the other: which boundary a solution
/// lies beyond, and by how much (`Ok` if none).
fn out_of_reach<S: Scalar>(
    solution: &ClosedForm<S>,
    pose: &Pose<S>,
    reach_tolerance: f64,
) -> Result<(), IkError> {
    if solution.excess.iter().any(|e| !e.value().is_finite()) {
        // A position so far (beyond ~1e154 m) that the squares of the closed forms
        // overflow: out of reach by its distance from the base, which any arm's reach
        // does not change in f64.
        let d = scaled_norm(pose.position.map(|x| x.value()));
        if d > FAR {
            return Err(IkError::OutOfReach {
                boundary: Boundary::Elbow,
                by: d,
            });
        }
    }
    for (k, b) in BOUNDARIES.iter().enumerate() {
        let by = solution.excess[k].value();
        if by > reach_tolerance || !by.is_finite() {
            let by = if by.is_finite() { by } else { f64::INFINITY };
            return Err(IkError::OutOfReach { boundary: *b, by });
        }
    }
    Ok(())
}

/// [`finish`] of a solution whose `pose` has passed [`check_pose`] already: what a
/// generated `ik_all` calls for each configuration after checking the one pose once.
pub fn finish_checked<S: Scalar>(
    solution: &ClosedForm<S>,
    pose: &Pose<S>,
    ranges: &[Option<(f64, f64)>; 6],
    hint: &[f64; 6],
    reach_tolerance: f64,
) -> Result<[S; 6], IkError> {
    // the common case, every excess finite and within the tolerance, in one branch: the
    // checks one after the other only otherwise (they pass it alike)
    // (finite: at most f64::MAX in size, which NaN is not; compared as numbers, not bits)
    let within = (solution.excess.iter()).fold(true, |ok, e| {
        ok & (e.value().abs() <= f64::MAX) & (e.value() <= reach_tolerance)
    });
    if !within {
        out_of_reach(solution, pose, reach_tolerance)?;
    }
    // One pass without early exits (`|`, not `||`) over the twelve rates, branch-free
    // (`within_rates` is `!beyond_max_rate(rates)`, without the selects of jets' `rates`);
    // the culprit is looked for only when there is one.
    let too_fast = solution
        .q
        .iter()
        .fold(false, |any, x| any | !x.within_rates(MAX_RATE));
    if too_fast {
        for i in 0..6 {
            let rates = solution.q[i].rates();
            if beyond_max_rate(rates) {
                let rate = rates[0].max(rates[1]);
                // the boundary whose spread is smallest; unbounded rates are its doing only
                // near it
                let k = (0..3)
                    .min_by(|&a, &b| {
                        (solution.spread[a].value()).total_cmp(&solution.spread[b].value())
                    })
                    .unwrap_or(0);
                if solution.spread[k].value() > SINGULAR_SPREAD {
                    return Err(IkError::TooFast { rate });
                }
                return Err(IkError::Singular {
                    boundary: BOUNDARIES[k],
                    rate,
                });
            }
        }
    }
    // Every joint checked before any is fitted (fitting cannot fail), and the six fits
    // written straight into the result: copying a `[Jet; 6]` in and out was a sixth of a
    // jet `ik_all` (callgrind).
    let f = |i: usize| fit(solution.q[i], ranges[i], hint[i]);
    Ok([f(0), f(1), f(2), f(3), f(4), f(5)])
}

/// Whether a joint's rate or acceleration exceeds [`MAX_RATE`] (without a branch).
#[inline(always)]
fn beyond_max_rate(r: [f64; 2]) -> bool {
    (r[0] > MAX_RATE[0]) | (r[1] > MAX_RATE[1])
}

/// A pose farther than this from the base (m) is out of reach by its distance (where the
/// closed forms overflow, from ~1e154 m on).
const FAR: f64 = 1e100;

/// `|v|` without overflow or underflow of the squares (a position, a quaternion).
fn scaled_norm<const N: usize>(v: [f64; N]) -> f64 {
    let m = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    // summed from the first square on, as `s0² + s1² + …` is
    let sum = v.iter().map(|x| x / m).fold(0.0, |a, s| a + s * s);
    m * libm::sqrt(sum)
}

/// `x + 2πk` inside `range` and nearest to `near` (or nearest to `near` if none fits).
#[inline]
pub fn fit<S: Scalar>(x: S, range: Option<(f64, f64)>, near: f64) -> S {
    const TURN: f64 = 2.0 * PI;
    const PER_TURN: f64 = 1.0 / TURN;
    let v = x.value();
    // within half a turn of the hint: no whole turn toward it (the rounding below gives
    // +0, and the shift by +0 is kept, for its bits: −0 + 0 is +0); only after the common
    // case, which does not need it
    let near_hint = || (near - v).abs() * PER_TURN < 0.5;
    if let Some((lo, hi)) = range {
        // the common case: a range narrower than a turn that already holds the angle
        if hi - lo < TURN && lo <= v && v <= hi {
            return x;
        }
        // a wider range that holds it: 0 lies between the turns that fit, so the clamp
        // keeps the hint's 0
        if near_hint() && lo <= v && v <= hi {
            return x.shifted(0.0);
        }
        let k_lo = ceil((lo - v) * PER_TURN);
        let k_hi = floor((hi - v) * PER_TURN);
        if k_lo <= k_hi {
            let k = round((near - v) * PER_TURN).clamp(k_lo, k_hi);
            return x.shifted(TURN * k);
        }
    }
    if near_hint() {
        return x.shifted(0.0);
    }
    x.shifted(TURN * round((near - v) * PER_TURN))
}

/// Round half to even, without a libm call (exact for |x| < 2⁵¹; the sum with 1.5·2⁵²
/// leaves no fraction bits).
#[inline]
fn round(x: f64) -> f64 {
    const MAGIC: f64 = 6_755_399_441_055_744.0;
    if x.abs() < 2_251_799_813_685_248.0 {
        (x + MAGIC) - MAGIC
    } else {
        x
    }
}

#[inline]
fn floor(x: f64) -> f64 {
    let r = round(x);
    if r > x { r - 1.0 } else { r }
}

#[inline]
fn ceil(x: f64) -> f64 {
    let r = round(x);
    if r < x { r + 1.0 } else { r }
}

/// The status of the three-point input: the pose, unless the points are not finite,
/// (nearly) collinear, or disagree with the rigid tool by more than `tolerance` (m).
pub fn pose_from_points<S: Scalar>(fit: &PointsFit<S>, tolerance: f64) -> Result<Pose<S>, IkError> {
    let sine = fit.sine.value();
    let p = fit.position.map(|x| x.value());
    // guarded divisions keep the sine finite for finite points
    if !(sine.is_finite() && p.iter().all(|x| x.is_finite())) {
        return Err(IkError::NotFinite);
    }
    if sine <= 1e-6 {
        return Err(IkError::Collinear { sine });
    }
    let by = fit.disagreement.value();
    if by.is_nan() || by > tolerance {
        return Err(IkError::NotRigid { by });
    }
    Ok(Pose {
        position: fit.position,
        orientation: fit.orientation,
    })
}

/// Among candidate joint vectors, the one nearest to `previous` once each angle is moved by
/// whole turns toward it — how a motion stays continuous where branches meet (at the wrist
/// singularity the path continues in the other wrist branch). Returns it unwrapped.
pub fn nearest<S: Scalar>(
    previous: &[f64; 6],
    candidates: impl IntoIterator<Item = [S; 6]>,
) -> Option<[S; 6]> {
    let mut best: Option<([S; 6], f64)> = None;
    for c in candidates {
        let u: [S; 6] = core::array::from_fn(|i| {
            let v = c[i].value();
            c[i].shifted(unwrap_near(v, previous[i]) - v)
        });
        let d: f64 = (0..6)
            .map(|i| (u[i].value() - previous[i]).abs())
            .fold(0.0, f64::max);
        if best.as_ref().is_none_or(|b| d < b.1) {
            best = Some((u, d));
        }
    }
    best.map(|b| b.0)
}

/// `x + 2πk` nearest to `reference`: unwrapping an angle along a motion.
pub fn unwrap_near(x: f64, reference: f64) -> f64 {
    x + 2.0 * PI * round((reference - x) * (0.5 / PI))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Finite poses whose sums or squares overflow are not "not finite" (a position of
    /// 1e308 in two axes, a quaternion of parts 1e200 said so), and the norm in the
    /// message is the true one, also where its square underflows.
    #[test]
    fn check_pose_names_huge_and_tiny_poses_for_what_they_are() {
        let pose = |p: [f64; 3], q: [f64; 4]| Pose {
            position: p,
            orientation: q,
        };
        let unit = [1.0, 0.0, 0.0, 0.0];
        assert_eq!(check_pose(&pose([1e308, 1e308, 1e308], unit)), Ok(()));
        for (q, want) in [
            ([1e200, 1e200, 0.0, 0.0], 1e200 * core::f64::consts::SQRT_2),
            ([1e-300, 0.0, 0.0, 0.0], 1e-300),
            ([0.0; 4], 0.0),
            ([2.0, 0.0, 0.0, 0.0], 2.0),
        ] {
            match check_pose(&pose([0.5, 0.0, 0.5], q)) {
                Err(IkError::NotUnitQuaternion { norm }) => {
                    assert!((norm - want).abs() <= 1e-15 * want, "{q:?}: {norm}")
                }
                other => panic!("{q:?}: {other:?}"),
            }
        }
        for bad in [f64::NAN, f64::INFINITY] {
            assert_eq!(
                check_pose(&pose([0.0, bad, 0.0], unit)),
                Err(IkError::NotFinite)
            );
            assert_eq!(
                check_pose(&pose([0.0; 3], [1.0, 0.0, bad, 0.0])),
                Err(IkError::NotFinite)
            );
        }
    }

    #[test]
    fn rounding_without_libm() {
        for &x in &[
            0.0,
            0.4,
            0.5,
            1.5,
            2.5,
            -0.5,
            -1.5,
            -2.7,
            3.2,
            1e15 + 0.5,
            -7.0,
        ] {
            assert_eq!(round(x), libm::rint(x), "{x}");
            assert_eq!(floor(x), libm::floor(x), "{x}");
            assert_eq!(ceil(x), libm::ceil(x), "{x}");
        }
    }

    #[test]
    fn fit_prefers_the_range_then_the_hint() {
        assert!((fit(-3.0, Some((-0.5, 4.0)), 0.0) - (-3.0 + 2.0 * PI)).abs() < 1e-15);
        assert_eq!(fit(1.0, Some((-4.0, 4.0)), 0.0), 1.0);
        // a range wider than 2π: the representative nearest to the hint
        assert!((fit(1.0, Some((-10.0, 10.0)), 6.0) - (1.0 + 2.0 * PI)).abs() < 1e-15);
        assert!((unwrap_near(3.1, -3.1) - (3.1 - 2.0 * PI)).abs() < 1e-15);
    }

    /// `fit` as it was before its shortcuts for an angle within half a turn of the hint:
    /// the shortcuts give the same bits.
    fn fit_in_full(x: f64, range: Option<(f64, f64)>, near: f64) -> f64 {
        const TURN: f64 = 2.0 * PI;
        const PER_TURN: f64 = 1.0 / TURN;
        if let Some((lo, hi)) = range {
            if hi - lo < TURN && lo <= x && x <= hi {
                return x;
            }
            let k_lo = ceil((lo - x) * PER_TURN);
            let k_hi = floor((hi - x) * PER_TURN);
            if k_lo <= k_hi {
                let k = round((near - x) * PER_TURN).clamp(k_lo, k_hi);
                return x + TURN * k;
            }
        }
        x + TURN * round((near - x) * PER_TURN)
    }

    #[test]
    fn fit_s_shortcuts_keep_the_bits() {
        let mut rng = crate::test_rng::Rng(0x5151_7a7a_0101_3c3c);
        let ranges = [
            None,
            Some((-PI, PI)),
            Some((-1.5 * PI, 1.5 * PI)),
            Some((-10.0, 10.0)),
            Some((-3.0, 0.5)),
            Some((0.2, 30.0)),
        ];
        let edges = [
            0.0,
            -0.0,
            PI,
            -PI,
            0.5 * PI,
            1e-300,
            f64::NAN,
            f64::INFINITY,
        ];
        let pick = |rng: &mut crate::test_rng::Rng| {
            if rng.unit() < 0.15 {
                edges[(rng.unit() * edges.len() as f64) as usize]
            } else {
                (rng.unit() - 0.5) * 40.0
            }
        };
        for _ in 0..200_000 {
            let x = pick(&mut rng);
            // hints near the angle (the shortcut) and far from it
            let near = if rng.unit() < 0.5 {
                x + (rng.unit() - 0.5) * 6.4
            } else {
                pick(&mut rng)
            };
            for r in ranges {
                let (got, want) = (fit(x, r, near), fit_in_full(x, r, near));
                assert!(
                    got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                    "fit({x:e}, {r:?}, {near:e}) = {got:e}, not {want:e}"
                );
            }
        }
    }

    /// A jet's `within_rates` against `beyond_max_rate` of its `rates`, which the search for
    /// the culprit uses: the same verdict, NaN and infinite derivatives included.
    #[test]
    fn within_rates_is_not_beyond_max_rate() {
        use crate::Jet;
        let edges = [
            0.0,
            -0.0,
            1e3,
            -1e3,
            1e5,
            -1e5,
            1e3 + 1e-9,
            -1e5 - 1e-6,
            5e4,
            f64::MAX,
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
            f64::from_bits(1),
        ];
        for &d1 in &edges {
            for &d2 in &edges {
                let x = Jet::new(0.3, d1, d2);
                assert_eq!(
                    x.within_rates(MAX_RATE),
                    !beyond_max_rate(x.rates()),
                    "{d1:e} {d2:e}"
                );
                // f64 carries no rates: always within
                assert!(0.3f64.within_rates(MAX_RATE));
            }
        }
    }

    #[test]
    fn finish_tells_too_fast_from_singular_and_unreachable() {
        use crate::Jet;
        let ranges = [None; 6];
        let pose = Pose::from_array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0].map(Jet::cst));
        let mut raw = ClosedForm {
            q: [Jet::cst(0.0); 6],
            excess: [-1.0; 3].map(Jet::cst),
            spread: [0.5, 0.5, 0.3].map(Jet::cst),
        };
        raw.q[2] = Jet::new(0.1, 5e3, 0.0);
        assert_eq!(
            finish(&raw, &pose, &ranges, &[0.0; 6], REACH_TOLERANCE),
            Err(IkError::TooFast { rate: 5e3 })
        );
        raw.spread[2] = Jet::cst(1e-9);
        assert!(matches!(
            finish(&raw, &pose, &ranges, &[0.0; 6], REACH_TOLERANCE),
            Err(IkError::Singular {
                boundary: Boundary::Wrist,
                ..
            })
        ));
        // a position so far that the closed forms overflow: out of reach by its distance
        let far = Pose::from_array([3e200, 4e200, 0.0, 1.0, 0.0, 0.0, 0.0].map(Jet::cst));
        let mut overflowed = raw;
        overflowed.excess = [f64::NAN, f64::INFINITY, -1.0].map(Jet::cst);
        match finish(&overflowed, &far, &ranges, &[0.0; 6], REACH_TOLERANCE) {
            Err(IkError::OutOfReach {
                boundary: Boundary::Elbow,
                by,
            }) => assert!((by / 5e200 - 1.0).abs() < 1e-15, "{by}"),
            other => panic!("{other:?}"),
        }
        raw.excess[1] = Jet::cst(f64::NAN);
        assert_eq!(
            finish(&raw, &pose, &ranges, &[0.0; 6], REACH_TOLERANCE),
            Err(IkError::OutOfReach {
                boundary: Boundary::Elbow,
                by: f64::INFINITY
            })
        );
    }
}
