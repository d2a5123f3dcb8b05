//! Tool motions: the tool's pose as a function of time.

use crate::ik::IkError;
use crate::{Jet, Pose, Scalar};

/// A tool motion over `[0, duration]`.
///
/// `pose` is generic over the scalar: on [`Jet`]s of time it gives the pose with its exact
/// first and second time derivatives, from which the IK computes exact joint rates and
/// accelerations. It may fail (three point laws that do not describe the rigid tool).
///
/// ```
/// use kidym_runtime::{motion::ToolMotion, Pose, Scalar};
/// struct Line;
/// impl ToolMotion for Line {
///     fn duration(&self) -> f64 { 2.0 }
///     fn pose<S: Scalar>(&self, t: S) -> Result<Pose<S>, kidym_runtime::ik::IkError> {
///         let z = S::cst(0.0);
///         Ok(Pose { position: [t * 0.1 + 0.4, z, z + 0.5], orientation: [S::cst(1.0), z, z, z] })
///     }
/// }
/// let p = Line.pose(kidym_runtime::Jet::variable(1.0)).unwrap();
/// assert_eq!(p.position[0].d1, 0.1);
/// ```
pub trait ToolMotion {
    /// The motion's duration, s.
    fn duration(&self) -> f64;
    /// The tool's pose at time `t`.
    fn pose<S: Scalar>(&self, t: S) -> Result<Pose<S>, IkError>;
}

/// A motion from a closure on jets (a closure cannot be generic; jets carry `f64` too).
///
/// ```
/// use kidym_runtime::{motion::{FnMotion, ToolMotion}, Jet, Pose, Scalar};
/// let m = FnMotion::new(3.0, |t: Jet| Pose {
///     position: [t.sin(), Jet::constant(0.0), Jet::constant(1.0)],
///     orientation: [Jet::constant(1.0), Jet::constant(0.0), Jet::constant(0.0), Jet::constant(0.0)],
/// });
/// let p = m.pose(Jet::variable(0.0)).unwrap();
/// assert_eq!(p.position[0].d1, 1.0);
/// ```
pub struct FnMotion<F> {
    duration: f64,
    law: F,
}

impl<F: Fn(Jet) -> Pose<Jet>> FnMotion<F> {
    /// A motion of `duration` seconds following `law`.
    pub fn new(duration: f64, law: F) -> Self {
        FnMotion { duration, law }
    }

    /// The pose on jets.
    pub fn pose_jet(&self, t: Jet) -> Pose<Jet> {
        (self.law)(t)
    }
}

impl<F: Fn(Jet) -> Pose<Jet>> ToolMotion for FnMotion<F> {
    fn duration(&self) -> f64 {
        self.duration
    }
    fn pose<S: Scalar>(&self, t: S) -> Result<Pose<S>, IkError> {
        // Evaluate on a jet of t and keep what S can hold: its value (S = f64) or, for
        // jets, value and derivatives through the chain rule on t's own derivatives.
        let j = (self.law)(Jet::variable(t.value()));
        let conv = |x: Jet| S::compose(x, t);
        Ok(Pose {
            position: j.position.map(conv),
            orientation: j.orientation.map(conv),
        })
    }
}
