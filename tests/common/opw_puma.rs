//! RTB's `Puma560()` for rs-opw-kinematics (`benches/ik_peers_notes.md`), shared by
//! `tests/ik_peers.rs` and `benches/ik.rs`.
use rs_opw_kinematics::glam::{DQuat, DVec3};
use rs_opw_kinematics::kinematic_traits::Pose;
use rs_opw_kinematics::kinematics_impl::OPWKinematics;
use rs_opw_kinematics::parameters::opw_kinematics::Parameters;
use std::f64::consts::FRAC_PI_2;

/// RTB's `Puma560()` (standard DH) as OPW parameters: the angles in and out are RTB's
/// (and our model's) q, the pose is link 6's DH frame; no base or tool transform.
pub fn solver() -> OPWKinematics {
    OPWKinematics::new(Parameters {
        a1: 0.0,            // shoulder axis 2 meets base axis 1
        a2: 0.0203,         // RTB a3 (forearm axis offset from the elbow)
        b: -0.15005,        // RTB d3 (shoulder offset; -y at q = 0)
        c1: 26.45 * 0.0254, // RTB d1 (pedestal: shoulder height)
        c2: 0.4318,         // RTB a2 (upper arm)
        c3: 0.4318,         // RTB d4 (forearm, elbow to wrist centre)
        c4: 0.0,            // RTB frame 6 is at the wrist centre
        offsets: [0.0, -FRAC_PI_2, FRAC_PI_2, 0.0, 0.0, 0.0],
        sign_corrections: [1, -1, -1, 1, -1, 1],
        dof: 6,
    })
}

/// Our pose (quaternion `[w, x, y, z]`) as the crate's (glam's `from_xyzw`: w last).
#[inline]
pub fn pose(p: &kidym::runtime::Pose<f64>) -> Pose {
    let [w, x, y, z] = p.orientation;
    Pose::from_parts(DVec3::from_array(p.position), DQuat::from_xyzw(x, y, z, w))
}
