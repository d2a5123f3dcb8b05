//! Inverse kinematics at run time: the status of a closed-form solution, angle ranges,
//! Newton refinement, continuity along a motion.
//!
//! Generated IK functions (and the interpreter) compute the six angles of a configuration
//! together with its margins in one straight-line program; [`finish`] turns them into a
//! `Result`, so both back ends decide alike.

use crate::{Pose, Scalar};
use core::f64::consts::PI;
use core::fmt;

/// Where a configuration fails or becomes singular.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Boundary {
    /// Joint 1: the wrist point is inside the cylinder of the shoulder offset about axis 1.
    Shoulder,
    /// Joint 3: the wrist point is too far from (or too near to) the shoulder.
    Elbow,
    /// Joint 5: the orientation asks for an angle between axes 4 and 6 the wrist lacks.
    Wrist,
}

/// Why a configuration has no joint values for a pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IkError {
    /// The pose is out of reach at `boundary`, by `by` (m for shoulder and elbow, cosine
    /// units for the wrist).
    OutOfReach {
        /// Which subproblem has no solution.
        boundary: Boundary,
        /// By how much.
        by: f64,
    },
    /// The pose lies (within rounding) on a singular boundary where the joint rates are
    /// unbounded: the values are defined but their rates are not.
    Singular {
        /// Which boundary.
        boundary: Boundary,
        /// The largest rate magnitude found (rad/s or rad/s², possibly infinite).
        rate: f64,
    },
    /// The three given points disagree with the rigid tool by `by` m (largest mutual
    /// distance error).
    NotRigid {
        /// The disagreement, m.
        by: f64,
    },
    /// The three given points are (nearly) collinear: `sine` of the triangle's angle.
    Collinear {
        /// The sine of the angle at the first point.
        sine: f64,
    },
    /// The joint rates (or accelerations) exceed [`MAX_RATE`] away from any singular
    /// boundary: the tool motion asks more of the arm than any manipulator does.
    TooFast {
        /// The largest rate magnitude found (rad/s or rad/s²).
        rate: f64,
    },
    /// The pose's orientation is not a unit quaternion (its norm is `norm`): the pose is
    /// not a rigid placement, so there is nothing to solve.
    NotUnitQuaternion {
        /// The quaternion's norm.
        norm: f64,
    },
    /// The pose (or the three points it is made from) holds a number that is not finite:
    /// there is nothing to solve. On jets, a rate or acceleration counts too (a motion law
    /// whose derivative is infinite at this time).
    NotFinite,
    /// Newton refinement converged, but onto another configuration's solution: a shoulder,
    /// elbow or the middle wrist joint moved `by` rad from the idealised solution.
    LeftConfiguration {
        /// The largest move of those joints, rad.
        by: f64,
    },
    /// Newton refinement did not converge.
    NoConvergence {
        /// Iterations done.
        iterations: u32,
        /// Pose error at the end (m + rad).
        residual: f64,
    },
}

impl fmt::Display for Boundary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Boundary::Shoulder => "shoulder",
            Boundary::Elbow => "elbow",
            Boundary::Wrist => "wrist",
        })
    }
}

impl fmt::Display for IkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IkError::OutOfReach {
                boundary: Boundary::Wrist,
                by,
            } => write!(
                f,
                "out of reach: the wrist cannot turn so far (cosine short by {by:.3e})"
            ),
            IkError::OutOfReach { boundary, by } => {
                write!(f, "out of reach at the {boundary} by {by:.3e} m")
            }
            IkError::Singular { boundary, rate } => write!(
                f,
                "singular at the {boundary}: rates unbounded ({rate:.3e})"
            ),
            IkError::NotRigid { by } => write!(
                f,
                "the three points disagree with the rigid tool by {by:.3e} m"
            ),
            IkError::Collinear { sine } => {
                write!(f, "the three points are collinear (sine {sine:.3e})")
            }
            IkError::TooFast { rate } => write!(
                f,
                "too fast: joint rates {rate:.3e} away from any singularity (rad/s or rad/s²)"
            ),
            IkError::NotUnitQuaternion { norm } => write!(
                f,
                "the orientation is not a unit quaternion (norm {norm:.6e}); normalise it"
            ),
            IkError::NotFinite => f.write_str(
                "the pose is not finite (a coordinate, or on jets a rate or acceleration, is infinite or not a number)",
            ),
            IkError::LeftConfiguration { by } => write!(
                f,
                "Newton refinement left the configuration (an arm joint moved {by:.3e} rad)"
            ),
            IkError::NoConvergence {
                iterations,
                residual,
            } => write!(
                f,
                "Newton refinement did not converge: residual {residual:.3e} after {iterations} iterations"
            ),
        }
    }
}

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

/// How far (rad) Newton refinement may move a shoulder, elbow or middle wrist joint from
/// the idealised solution and still be in the same configuration. The wrist's miss moves
/// them by about miss / arm length (~1e-2 rad for millimetres); a neighbouring
/// configuration differs by far more except near the boundary between them.
pub const SAME_CONFIGURATION: f64 = 0.5;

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
    let finite = (p[0] + p[1] + p[2]).is_finite();
    // |n² − 1| ≈ 2 |n − 1|: no square root on the good path
    if finite && (n2 - 1.0).abs() <= 2.0 * QUATERNION_TOLERANCE {
        return Ok(());
    }
    if !(finite && n2.is_finite()) {
        return Err(IkError::NotFinite);
    }
    Err(IkError::NotUnitQuaternion {
        norm: libm::sqrt(n2),
    })
}

/// The result of a closed-form solution. An excess above `reach_tolerance`
/// ([`REACH_TOLERANCE`] for an exact wrist; more where Newton refinement will correct an
/// idealised wrist) is out of reach. Angles are moved by multiples of 2π into `ranges`
/// where they fit, as near to `hint` as possible (so a motion stays continuous), else as
/// near to `hint` as possible. The `pose` the solution was computed from is checked first
/// ([`check_pose`]): a closed form fed a non-unit quaternion gives joint values for some
/// other pose.
pub fn finish<S: Scalar>(
    solution: &ClosedForm<S>,
    pose: &Pose<S>,
    ranges: &[Option<(f64, f64)>; 6],
    hint: &[f64; 6],
    reach_tolerance: f64,
) -> Result<[S; 6], IkError> {
    check_pose(pose)?;
    let boundaries = [Boundary::Shoulder, Boundary::Elbow, Boundary::Wrist];
    for (k, b) in boundaries.iter().enumerate() {
        let by = solution.excess[k].value();
        if by > reach_tolerance || !by.is_finite() {
            let by = if by.is_finite() { by } else { f64::INFINITY };
            return Err(IkError::OutOfReach { boundary: *b, by });
        }
    }
    let mut q = solution.q;
    for i in 0..6 {
        let rates = solution.q[i].rates();
        if rates[0] > MAX_RATE[0] || rates[1] > MAX_RATE[1] {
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
                boundary: boundaries[k],
                rate,
            });
        }
        q[i] = fit(solution.q[i], ranges[i], hint[i]);
    }
    Ok(q)
}

/// `x + 2πk` inside `range` and nearest to `near` (or nearest to `near` if none fits).
#[inline]
pub fn fit<S: Scalar>(x: S, range: Option<(f64, f64)>, near: f64) -> S {
    const TURN: f64 = 2.0 * PI;
    const PER_TURN: f64 = 1.0 / TURN;
    let v = x.value();
    if let Some((lo, hi)) = range {
        // the common case: a range narrower than a turn that already holds the angle
        if hi - lo < TURN && lo <= v && v <= hi {
            return x;
        }
        let k_lo = ceil((lo - v) * PER_TURN);
        let k_hi = floor((hi - v) * PER_TURN);
        if k_lo <= k_hi {
            let k = round((near - v) * PER_TURN).clamp(k_lo, k_hi);
            return x.shifted(TURN * k);
        }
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
    if !(sine.is_finite() && (p[0] + p[1] + p[2]).is_finite()) {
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

/// What Newton refinement did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Refinement {
    /// Iterations done.
    pub iterations: u32,
    /// Pose error at the end (m + rad).
    pub residual: f64,
}

/// Newton's method on the exact forward kinematics from `q` (the idealised analytic
/// solution), until the pose error is below `1e-13` (m + rad): `fk` gives the tool pose,
/// `jacobian` its geometric Jacobian (rows: linear then angular velocity, absolute frame).
/// On jets, two more steps carry the derivatives to convergence too. The result is
/// wrapped into `ranges` nearest `hint` as [`finish`] does (next to the wrist singularity
/// Newton may turn joints 4 and 6 by whole turns); a result whose value or rates are not
/// finite is [`IkError::NoConvergence`].
pub fn refine<S: Scalar>(
    mut q: [S; 6],
    target: &Pose<S>,
    fk: impl Fn(&[S; 6]) -> Pose<S>,
    jacobian: impl Fn(&[S; 6]) -> [[S; 6]; 6],
    max_iterations: usize,
    ranges: &[Option<(f64, f64)>; 6],
    hint: &[f64; 6],
) -> Result<([S; 6], Refinement), IkError> {
    let extra = if q[0].rates() == [0.0; 2] && target.position[0].rates() == [0.0; 2] {
        0
    } else {
        2
    };
    let start = q.map(|x| x.value());
    let mut converged_at = None;
    let mut residual = f64::INFINITY;
    let mut done = 0;
    for it in 0..max_iterations + extra {
        let e = pose_error(target, &fk(&q));
        residual = e.iter().map(|x| x.value().abs()).sum();
        if !residual.is_finite() {
            break;
        }
        if converged_at.is_none() && residual < 1e-13 {
            converged_at = Some(it);
        }
        if let Some(c) = converged_at
            && it >= c + extra
        {
            // q5's sign is the wrist branch; q4 and q6 may turn far near the singularity
            let by = [0, 1, 2, 4]
                .map(|i| (q[i].value() - start[i]).abs())
                .into_iter()
                .fold(0.0, f64::max);
            if by > SAME_CONFIGURATION {
                return Err(IkError::LeftConfiguration { by });
            }
            let finite = q.iter().all(|x| {
                let [d1, d2] = x.rates();
                (x.value() + d1 + d2).is_finite()
            });
            if !finite {
                break;
            }
            let q = core::array::from_fn(|i| fit(q[i], ranges[i], hint[i]));
            return Ok((
                q,
                Refinement {
                    iterations: it as u32,
                    residual,
                },
            ));
        }
        let Some(dq) = solve6(jacobian(&q), e) else {
            break;
        };
        for i in 0..6 {
            q[i] = q[i] + dq[i];
        }
        done = it as u32 + 1;
    }
    Err(IkError::NoConvergence {
        iterations: done,
        residual,
    })
}

/// `[p_t − p; log(R_t Rᵀ)]`: the twist that carries `pose` onto `target`.
fn pose_error<S: Scalar>(target: &Pose<S>, pose: &Pose<S>) -> [S; 6] {
    let rt = target.rotation();
    let r = pose.rotation();
    // A = R_t Rᵀ
    let a = [0, 1, 2]
        .map(|i| [0, 1, 2].map(|j| rt[i][0] * r[j][0] + rt[i][1] * r[j][1] + rt[i][2] * r[j][2]));
    let v = [
        (a[2][1] - a[1][2]) * 0.5,
        (a[0][2] - a[2][0]) * 0.5,
        (a[1][0] - a[0][1]) * 0.5,
    ];
    // θ / sin θ, smooth at 0; no square root there, whose derivative is infinite at 0 (on
    // jets a converged error would give NaN rates)
    let s2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    let k = if s2.value() > 1e-16 {
        let s = s2.sqrt();
        let c = (a[0][0] + a[1][1] + a[2][2] - 1.0) * 0.5;
        s.atan2(c) / s
    } else {
        S::cst(1.0) + s2 * (1.0 / 6.0)
    };
    [
        target.position[0] - pose.position[0],
        target.position[1] - pose.position[1],
        target.position[2] - pose.position[2],
        v[0] * k,
        v[1] * k,
        v[2] * k,
    ]
}

/// Solves `A x = b` by Gaussian elimination with partial pivoting (on values).
pub fn solve6<S: Scalar>(mut a: [[S; 6]; 6], mut b: [S; 6]) -> Option<[S; 6]> {
    for col in 0..6 {
        let p = (col..6)
            .max_by(|&i, &j| a[i][col].value().abs().total_cmp(&a[j][col].value().abs()))?;
        let pivot = a[p][col].value().abs();
        if pivot.is_nan() || pivot <= 1e-300 {
            return None;
        }
        a.swap(col, p);
        b.swap(col, p);
        let (top, rest) = a.split_at_mut(col + 1);
        let pivot_row = &top[col];
        for (k, row) in rest.iter_mut().enumerate() {
            let f = row[col] / pivot_row[col];
            for (x, p) in row.iter_mut().zip(pivot_row).skip(col) {
                *x = *x - f * *p;
            }
            b[col + 1 + k] = b[col + 1 + k] - f * b[col];
        }
    }
    let mut x = b;
    for row in (0..6).rev() {
        let mut s = b[row];
        for k in row + 1..6 {
            s = s - a[row][k] * x[k];
        }
        x[row] = s / a[row][row];
    }
    Some(x)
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

    /// A stand-in arm whose tool position is (q1, q2, q3) and whose orientation is fixed.
    fn cartesian(q: &[f64; 6]) -> Pose<f64> {
        Pose {
            position: [q[0], q[1], q[2]],
            orientation: [1.0, 0.0, 0.0, 0.0],
        }
    }

    fn identity(_: &[f64; 6]) -> [[f64; 6]; 6] {
        core::array::from_fn(|i| core::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }))
    }

    #[test]
    fn refine_puts_its_result_into_the_ranges() {
        // a stand-in arm that turns its tool about x by q4: Newton keeps the whole turn it
        // starts with, and the result is wrapped into q4's range
        let turning = |q: &[f64; 6]| Pose {
            position: [q[0], q[1], q[2]],
            orientation: [libm::cos(q[3] / 2.0), libm::sin(q[3] / 2.0), 0.0, 0.0],
        };
        let target = turning(&[0.0, 0.0, 0.0, 0.1, 0.0, 0.0]);
        let mut ranges = [None; 6];
        ranges[3] = Some((-1.0, 1.0));
        let start = [0.0, 0.0, 0.0, 2.0 * PI + 0.1, 0.0, 0.0];
        let (q, _) = refine(start, &target, turning, identity, 30, &ranges, &[0.0; 6]).unwrap();
        assert!((q[3] - 0.1).abs() < 1e-12, "{q:?}");
        let (q, _) = refine(start, &target, turning, identity, 30, &[None; 6], &[7.0; 6]).unwrap();
        assert!(
            (q[3] - (2.0 * PI + 0.1)).abs() < 1e-12,
            "nearest the hint: {q:?}"
        );
    }

    #[test]
    fn refine_rejects_a_solution_of_another_configuration() {
        let near = cartesian(&[0.1, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let (q, r) = refine(
            [0.0; 6], &near, cartesian, identity, 30, &[None; 6], &[0.0; 6],
        )
        .unwrap();
        assert_eq!((q[0], r.iterations), (0.1, 1));
        let far = cartesian(&[0.0, 0.9, 0.0, 0.0, 0.0, 0.0]);
        match refine(
            [0.0; 6], &far, cartesian, identity, 30, &[None; 6], &[0.0; 6],
        ) {
            Err(IkError::LeftConfiguration { by }) => assert_eq!(by, 0.9),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn refine_reports_the_iterations_it_did() {
        let target = cartesian(&[0.1, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let singular = |_: &[f64; 6]| [[0.0; 6]; 6];
        match refine(
            [0.0; 6], &target, cartesian, singular, 30, &[None; 6], &[0.0; 6],
        ) {
            Err(IkError::NoConvergence {
                iterations,
                residual,
            }) => assert_eq!((iterations, residual), (0, 0.1)),
            other => panic!("{other:?}"),
        }
        // a Jacobian half the true one overshoots forever: q ← 2t − q
        let half = |q: &[f64; 6]| identity(q).map(|r| r.map(|x| 0.5 * x));
        match refine([0.0; 6], &target, cartesian, half, 7, &[None; 6], &[0.0; 6]) {
            Err(IkError::NoConvergence { iterations, .. }) => assert_eq!(iterations, 7),
            other => panic!("{other:?}"),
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
        raw.excess[1] = Jet::cst(f64::NAN);
        assert_eq!(
            finish(&raw, &pose, &ranges, &[0.0; 6], REACH_TOLERANCE),
            Err(IkError::OutOfReach {
                boundary: Boundary::Elbow,
                by: f64::INFINITY
            })
        );
    }

    #[test]
    fn solve6_solves() {
        let mut a = [[0.0; 6]; 6];
        for (i, row) in a.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = if i == j {
                    4.0
                } else {
                    1.0 / (1.0 + (i + 2 * j) as f64)
                };
            }
        }
        let x = [1.0, -2.0, 3.0, 0.5, -0.25, 2.0];
        let b = [0, 1, 2, 3, 4, 5].map(|i| (0..6).map(|j| a[i][j] * x[j]).sum());
        let y = solve6(a, b).unwrap();
        for i in 0..6 {
            assert!((x[i] - y[i]).abs() < 1e-14);
        }
    }
}
