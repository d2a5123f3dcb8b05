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
