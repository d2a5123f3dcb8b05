//! Poses and twists: what kinematic functions return.

use crate::Scalar;

/// Position and orientation of a frame in the absolute frame OXYZ.
///
/// The orientation is a unit quaternion `[w, x, y, z]`. Generated forward kinematics builds
/// it as the product of the half-angle quaternions of the elementary rotations, so it is a
/// continuous function of the coordinates; `q` and `−q` are the same orientation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose<S> {
    /// Origin of the frame, m.
    pub position: [S; 3],
    /// Unit quaternion `[w, x, y, z]` that turns the absolute frame into this one.
    pub orientation: [S; 4],
}

/// Velocity (or acceleration) of a frame in the absolute frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Twist<S> {
    /// Velocity (acceleration) of the frame's origin, m/s (m/s²).
    pub linear: [S; 3],
    /// Angular velocity (acceleration), rad/s (rad/s²).
    pub angular: [S; 3],
}

impl<S: Scalar> Pose<S> {
    /// Builds a pose from the seven numbers `x, y, z, qw, qx, qy, qz` in that order.
    ///
    /// ```
    /// use kidym_runtime::Pose;
    /// let p = Pose::from_array([1.0, 2.0, 3.0, 1.0, 0.0, 0.0, 0.0]);
    /// assert_eq!(p.position, [1.0, 2.0, 3.0]);
    /// assert_eq!(p.to_array()[3], 1.0);
    /// ```
    pub fn from_array(a: [S; 7]) -> Self {
        Pose {
            position: [a[0], a[1], a[2]],
            orientation: [a[3], a[4], a[5], a[6]],
        }
    }

    /// The seven numbers `x, y, z, qw, qx, qy, qz`.
    pub fn to_array(&self) -> [S; 7] {
        let [x, y, z] = self.position;
        let [w, i, j, k] = self.orientation;
        [x, y, z, w, i, j, k]
    }

    /// The rotation matrix of the orientation (rows), `R = [[r11, r12, r13], ...]`, such that
    /// a vector `v` given in this frame is `R v` in the absolute frame.
    pub fn rotation(&self) -> [[S; 3]; 3] {
        let [w, x, y, z] = self.orientation;
        let two = S::cst(2.0);
        let one = S::cst(1.0);
        [
            [
                one - two * (y * y + z * z),
                two * (x * y - w * z),
                two * (x * z + w * y),
            ],
            [
                two * (x * y + w * z),
                one - two * (x * x + z * z),
                two * (y * z - w * x),
            ],
            [
                two * (x * z - w * y),
                two * (y * z + w * x),
                one - two * (x * x + y * y),
            ],
        ]
    }
}

impl<S: Scalar> Twist<S> {
    /// Builds a twist from `vx, vy, vz, wx, wy, wz`.
    pub fn from_array(a: [S; 6]) -> Self {
        Twist {
            linear: [a[0], a[1], a[2]],
            angular: [a[3], a[4], a[5]],
        }
    }

    /// The six numbers `vx, vy, vz, wx, wy, wz`.
    pub fn to_array(&self) -> [S; 6] {
        let [a, b, c] = self.linear;
        let [d, e, f] = self.angular;
        [a, b, c, d, e, f]
    }
}

#[cfg(test)]
mod tests {
    use super::Pose;

    #[test]
    fn rotation_of_quarter_turn_about_z() {
        let h = core::f64::consts::FRAC_1_SQRT_2;
        let p = Pose::from_array([0.0, 0.0, 0.0, h, 0.0, 0.0, h]);
        let r = p.rotation();
        // x axis of the frame points along absolute y.
        assert!((r[0][0]).abs() < 1e-15 && (r[1][0] - 1.0).abs() < 1e-15);
    }
}
