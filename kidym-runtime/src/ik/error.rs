//! Why a configuration has no joint values for a pose.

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
    /// The joint rates (or accelerations) exceed [`MAX_RATE`](crate::ik::MAX_RATE) away from any singular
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
