//! Numeric (`f64`) geometry for everything computed at compile time: 3-vectors, 3×3
//! matrices, constant rigid transforms.
//!
//! One module serves validation (the tool points' triangle), the joint tree's folded
//! constant transforms and the IK's geometry, so that the same quantity is computed the
//! same way — bit for bit — wherever it is needed. The symbolic counterparts live in
//! [`crate::mech::spatial`]; the reference implementation uses nalgebra on purpose (an
//! independent path).

use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_4};

/// A 3×3 matrix (rows).
pub type Mat3 = [[f64; 3]; 3];

/// `a − b`.
pub fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `a · b`.
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a × b`.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `|a|`.
pub fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// `s a`.
pub fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    a.map(|x| x * s)
}

/// `Mᵀ`.
pub fn transpose(m: &Mat3) -> Mat3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[j][i]))
}

/// `M v`.
pub fn mat_vec(m: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| dot(m[i], v))
}

/// A unit vector perpendicular to the unit vector `u`.
pub fn perpendicular(u: [f64; 3]) -> [f64; 3] {
    let e = if u[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let v = sub(e, scale(u, dot(e, u)));
    scale(v, 1.0 / norm(v))
}

/// `a + b`.
pub fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `Mᵀ v`.
pub fn transpose_vec(m: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| (0..3).map(|k| m[k][i] * v[k]).sum())
}

/// The distance of the points `a` and `b`.
pub fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm(sub(b, a))
}

/// Sine and cosine of a constant, exact at multiples of π/4: at multiples of π/2 so that
/// `rx(pi/2)` yields a rotation matrix with true zeros (which then fold away), and at odd
/// multiples of π/4 (the half angles of those rotations, in their quaternions) both
/// `±√2/2` rounded once, as the angle written in the model means. (`f64` sine and cosine of
/// the rounded angle differ in the last bit, so the quaternion's products could not be
/// shared.)
pub fn exact_sin_cos(c: f64) -> (f64, f64) {
    let k = (c / FRAC_PI_4).round();
    if (c - k * FRAC_PI_4).abs() <= 4.0 * f64::EPSILON * c.abs().max(1.0) {
        let r = FRAC_1_SQRT_2;
        match (k as i64).rem_euclid(8) {
            0 => (0.0, 1.0),
            1 => (r, r),
            2 => (1.0, 0.0),
            3 => (r, -r),
            4 => (0.0, -1.0),
            5 => (-r, -r),
            6 => (-1.0, 0.0),
            _ => (-r, r),
        }
    } else {
        (c.sin(), c.cos())
    }
}

/// A constant rigid transform: `x_parent = r x_child + p`, with `q` the quaternion of `r`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Iso {
    /// Rotation (rows).
    pub r: Mat3,
    /// Translation.
    pub p: [f64; 3],
    /// Unit quaternion of `r`, `[w, x, y, z]`.
    pub q: [f64; 4],
}

impl Iso {
    /// The identity.
    pub const IDENTITY: Iso = Iso {
        r: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        p: [0.0; 3],
        q: [1.0, 0.0, 0.0, 0.0],
    };

    /// A shift by `d` along the unit axis `u`.
    pub fn shift(u: [f64; 3], d: f64) -> Iso {
        Iso {
            p: [u[0] * d, u[1] * d, u[2] * d],
            ..Iso::IDENTITY
        }
    }

    /// A rotation by `a` about the unit axis `u` (exact at multiples of π/2).
    pub fn rotation(u: [f64; 3], a: f64) -> Iso {
        let (s, c) = exact_sin_cos(a);
        let (sh, ch) = exact_sin_cos(a / 2.0);
        let mut r = [[0.0; 3]; 3];
        let skew = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]];
        for i in 0..3 {
            for j in 0..3 {
                let id = if i == j { 1.0 } else { 0.0 };
                r[i][j] = c * id + s * skew[i][j] + (1.0 - c) * u[i] * u[j];
            }
        }
        Iso {
            r,
            p: [0.0; 3],
            q: [ch, sh * u[0], sh * u[1], sh * u[2]],
        }
    }

    /// `self ∘ other` (apply `other` first, in `self`'s child frame).
    pub fn then(&self, other: &Iso) -> Iso {
        let r = [0, 1, 2]
            .map(|i| [0, 1, 2].map(|j| (0..3).map(|k| self.r[i][k] * other.r[k][j]).sum()));
        let p = self.apply(other.p);
        let [aw, ax, ay, az] = self.q;
        let [bw, bx, by, bz] = other.q;
        let q = [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ];
        Iso { r, p, q }
    }

    /// `r v + p`.
    pub fn apply(&self, v: [f64; 3]) -> [f64; 3] {
        let mut out = self.p;
        for (i, o) in out.iter_mut().enumerate() {
            *o += (0..3).map(|k| self.r[i][k] * v[k]).sum::<f64>();
        }
        out
    }

    /// `r v`.
    pub fn rotate(&self, v: [f64; 3]) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (i, o) in out.iter_mut().enumerate() {
            *o = (0..3).map(|k| self.r[i][k] * v[k]).sum();
        }
        out
    }

    /// `rᵀ v`: a direction of the parent frame in the child frame.
    pub fn inverse_rotate(&self, v: [f64; 3]) -> [f64; 3] {
        transpose_vec(&self.r, v)
    }

    /// `rᵀ (v − p)`: a point of the parent frame in the child frame.
    pub fn inverse_apply(&self, v: [f64; 3]) -> [f64; 3] {
        transpose_vec(&self.r, sub(v, self.p))
    }

    /// Whether the rotation is the identity (exactly).
    pub fn is_pure_shift(&self) -> bool {
        self.r == Iso::IDENTITY.r
    }
}
