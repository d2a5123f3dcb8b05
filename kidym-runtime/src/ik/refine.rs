//! Newton refinement on the exact forward kinematics, for wrists that miss Pieper's
//! condition slightly.

use super::IkError;
use super::finish::fit;
use crate::{Pose, Scalar};

/// How far (rad) Newton refinement may move a shoulder, elbow or middle wrist joint from
/// the idealised solution and still be in the same configuration. The wrist's miss moves
/// them by about miss / arm length (~1e-2 rad for millimetres); a neighbouring
/// configuration differs by far more except near the boundary between them.
pub const SAME_CONFIGURATION: f64 = 0.5;

/// The largest change (rad) of any joint in one Newton step; a longer step is shortened
/// along its own direction. Converging steps are far shorter (a miss of millimetres moves
/// the joints by ~1e-2 rad in all), so this only bounds the steps that a nearly singular
/// Jacobian would make huge (unbounded, one moved a joint by 729 rad), which would carry
/// the iteration whole turns away or onto another configuration.
pub const MAX_STEP: f64 = 0.25;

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
/// On jets, two more steps carry the derivatives to convergence too. Each step is at most
/// `MAX_STEP` = 0.25 rad in every joint (a damped Newton step: a longer one is scaled down). A
/// joint counts as moved by its angle wrapped into (−π, π] (a whole turn is the same
/// posture): more than [`SAME_CONFIGURATION`] in joints 1, 2, 3 or 5 is
/// [`IkError::LeftConfiguration`]. The result is
/// wrapped into `ranges` nearest `hint` as [`finish`](crate::ik::finish) does (next to the wrist singularity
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
                .map(|i| wrapped(q[i].value() - start[i]).abs())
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
        let longest = dq.iter().map(|x| x.value().abs()).fold(0.0, f64::max);
        // scaled on values only, so a converging step (on jets too) is left exact
        let damp = if longest > MAX_STEP {
            MAX_STEP / longest
        } else {
            1.0
        };
        for i in 0..6 {
            q[i] = q[i] + dq[i] * damp;
        }
        done = it as u32 + 1;
    }
    Err(IkError::NoConvergence {
        iterations: done,
        residual,
    })
}

/// `x` moved by whole turns into (−π, π].
fn wrapped(x: f64) -> f64 {
    use core::f64::consts::PI;
    let r = x - 2.0 * PI * libm::round(x / (2.0 * PI));
    if r <= -PI { r + 2.0 * PI } else { r }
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

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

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

    /// A stand-in arm whose tool turns about z by q1 and sits at (q2, q3, q4).
    fn turning_about_z(q: &[f64; 6]) -> Pose<f64> {
        Pose {
            position: [q[1], q[2], q[3]],
            orientation: [libm::cos(q[0] / 2.0), 0.0, 0.0, libm::sin(q[0] / 2.0)],
        }
    }

    #[test]
    fn a_whole_turn_is_the_same_configuration() {
        // The Jacobian's first answer sends q1 twelve turns away (as a nearly singular one
        // can); the posture is the same, so the result is not "left the configuration"
        // (which compared unwrapped angles: 75.3 rad), and it is wrapped near the hint.
        let target = turning_about_z(&[0.1, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let calls = core::cell::Cell::new(0);
        let jacobian = |q: &[f64; 6]| {
            calls.set(calls.get() + 1);
            let mut j = identity(q);
            // rows 0–2 linear (q2, q3, q4), row 5 the turn about z (q1)
            j[0] = [0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
            j[1] = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
            j[2] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0];
            j[3] = [0.0, 0.0, 0.0, 0.0, 1.0, 0.0];
            j[4] = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
            j[5] = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
            if calls.get() == 1 {
                // dq1 = 0.1 / j → 0.1 + 24π
                j[5][0] = 0.1 / (0.1 + 24.0 * PI);
            }
            j
        };
        let (q, _) = refine(
            [0.0; 6],
            &target,
            turning_about_z,
            jacobian,
            400,
            &[None; 6],
            &[0.0; 6],
        )
        .unwrap();
        assert!((q[0] - 0.1).abs() < 1e-12, "{q:?}");
        // a joint that truly moves half a turn has left it, wrapped or not
        let far = turning_about_z(&[3.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        match refine(
            [0.0; 6],
            &far,
            turning_about_z,
            jacobian,
            400,
            &[None; 6],
            &[0.0; 6],
        ) {
            Err(IkError::LeftConfiguration { by }) => assert!((by - 3.0).abs() < 1e-12, "{by}"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn steps_are_damped() {
        // A Jacobian 1000 times too small at the start asks for a step of 400 rad; it is
        // cut to MAX_STEP instead, and Newton still converges.
        let target = cartesian(&[0.4, 0.0, 0.0, 0.0, 0.0, 0.0]);
        // the last q1 seen and the longest step between two evaluations
        let (last, longest) = (core::cell::Cell::new(0.0), core::cell::Cell::new(0.0f64));
        let fk = |q: &[f64; 6]| {
            longest.set(longest.get().max((q[0] - last.get()).abs()));
            last.set(q[0]);
            cartesian(q)
        };
        let small = |q: &[f64; 6]| {
            let mut j = identity(q);
            if q[0].abs() < 1e-9 {
                j[0][0] = 1e-3;
            }
            j
        };
        let (q, report) = refine([0.0; 6], &target, fk, small, 30, &[None; 6], &[0.0; 6])
            .unwrap_or_else(|e| panic!("{e}"));
        assert!((q[0] - 0.4).abs() < 1e-13, "{q:?}");
        let longest = longest.get();
        assert!(
            longest <= MAX_STEP * (1.0 + 1e-15),
            "a step of {longest} rad"
        );
        assert!(report.iterations >= 2, "{report:?}");
    }

    #[test]
    fn wrapping_into_a_half_open_turn() {
        assert_eq!(wrapped(0.3), 0.3);
        assert!((wrapped(24.0 * PI + 0.1) - 0.1).abs() < 1e-13);
        assert!((wrapped(-24.0 * PI - 0.1) + 0.1).abs() < 1e-13);
        assert!((wrapped(PI) - PI).abs() < 1e-15);
        assert!((wrapped(-PI) - PI).abs() < 1e-15);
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
