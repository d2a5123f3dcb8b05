//! Inverse kinematics at run time: the status of a closed-form solution, angle ranges,
//! Newton refinement, continuity along a motion.
//!
//! Generated IK functions (and the interpreter) compute a configuration's
//! [`ClosedForm`] — six angles and their margins — in one straight-line program;
//! [`finish`] turns it into a `Result`, so both back ends decide alike.
//!
//! - `error`: [`IkError`] and the [`Boundary`] it names;
//! - `finish`: the hand-over types, [`check_pose`], [`finish`] ([`finish_checked`] once the pose
//!   is checked), [`fit`] into ranges,
//!   [`pose_from_points`], continuity ([`nearest`], [`unwrap_near`]);
//! - `refine`: Newton refinement for wrists that miss Pieper's condition, [`solve6`].

mod error;
mod finish;
mod refine;

pub use error::{Boundary, IkError};
pub use finish::{
    ClosedForm, MAX_RATE, PointsFit, QUATERNION_TOLERANCE, REACH_TOLERANCE, SINGULAR_SPREAD,
    check_pose, finish, finish_checked, fit, nearest, pose_from_points, unwrap_near,
};
pub use refine::{Refinement, SAME_CONFIGURATION, refine, solve6};
