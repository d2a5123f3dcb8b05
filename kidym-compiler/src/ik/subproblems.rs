//! Geometric subproblems, symbolically (in the style of Paden–Kahan and IK-Geo).
//!
//! Each returns the angle together with its cosine and sine as rational expressions of the
//! inputs, so that the rotations that follow need no trigonometric calls, and the reach
//! margin of its root, so that callers can tell "out of reach" from a solution. Divisions
//! are guarded: degenerate inputs give finite numbers, and the margins report them.

use crate::mech::spatial::{self, V3};
use crate::sym::{ExprId, Func, Graph};

/// Below this a squared length counts as zero in a guarded division.
pub const TINY: f64 = 1e-150;

/// An angle with its cosine and sine.
#[derive(Clone, Copy, Debug)]
pub struct Angle {
    /// θ, in (−π, π].
    pub theta: ExprId,
    /// cos θ.
    pub cos: ExprId,
    /// sin θ.
    pub sin: ExprId,
}

/// A root of subproblem 4 with its margins.
#[derive(Clone, Copy, Debug)]
pub struct Root {
    /// The angle.
    pub angle: Angle,
    /// `|C| − √(A² + B²)`: positive when the equation has no solution (by that much).
    pub excess: ExprId,
    /// sin ψ, where the two roots are φ ± ψ: zero on the singular boundary where they meet.
    pub spread: ExprId,
    /// `√(A² + B²)`.
    pub radius: ExprId,
}

/// Subproblem 4 (circle and plane): the root `σ` of `hᵀ Rot(k, θ) p = d`.
///
/// With `A = hᵀp − (h·k)(k·p)`, `B = hᵀ(k × p)`, `C = d − (h·k)(k·p)` the equation is
/// `A cos θ + B sin θ = C`, and its roots are `θ = atan2(B, A) ± acos(C/√(A²+B²))`, written
/// here without `acos`: `θ = atan2(B C + σ A S, A C − σ B S)` with `S = √(A² + B² − C²)`.
pub fn circle_plane(g: &mut Graph, h: V3, k: [f64; 3], p: V3, d: ExprId, sigma: f64) -> Root {
    circle_plane_with(g, h, k, p, d, sigma, None)
}

/// [`circle_plane`] with `S = √(A² + B² − C²)` given by the caller, who can compute it
/// without the cancellation of `A² + B² − C²` next to the singular boundary (from a cross
/// product, say).
pub fn circle_plane_with(
    g: &mut Graph,
    h: V3,
    k: [f64; 3],
    p: V3,
    d: ExprId,
    sigma: f64,
    spread: Option<ExprId>,
) -> Root {
    let hk = spatial::dot_const(g, k, h);
    let kp = spatial::dot_const(g, k, p);
    let c0 = g.mul(hk, kp);
    let hp = spatial::dot(g, h, p);
    let a = g.sub(hp, c0);
    let kxp = spatial::cross_const(g, p, k);
    let kxp = [g.neg(kxp[0]), g.neg(kxp[1]), g.neg(kxp[2])];
    let b = spatial::dot(g, h, kxp);
    let c = g.sub(d, c0);
    let a2 = g.mul(a, a);
    let b2 = g.mul(b, b);
    let r2 = g.add(a2, b2);
    let c2 = g.mul(c, c);
    let s = match spread {
        Some(s) => s,
        None => {
            let disc = g.sub(r2, c2);
            let abs_disc = g.call(Func::Abs, disc);
            g.sqrt(abs_disc)
        }
    };
    let ac = g.mul(a, c);
    let bc = g.mul(b, c);
    let bs = g.mul(b, s);
    let as_ = g.mul(a, s);
    let bs = g.scale(sigma, bs);
    let as_ = g.scale(sigma, as_);
    let x = g.sub(ac, bs);
    let y = g.add(bc, as_);
    let one = g.one();
    let inv = g.guarded_div(one, r2, TINY);
    let cos = g.mul(x, inv);
    let sin = g.mul(y, inv);
    let theta = g.atan2(y, x);
    let radius = g.sqrt(r2);
    let abs_c = g.call(Func::Abs, c);
    let excess = g.sub(abs_c, radius);
    let spread = g.guarded_div(s, radius, TINY);
    Root {
        angle: Angle { theta, cos, sin },
        excess,
        spread,
        radius,
    }
}

/// A rotation angle found by subproblem 1, with `|y⊥|²`, which vanishes where the angle is
/// not determined.
#[derive(Clone, Copy, Debug)]
pub struct Turn {
    /// The angle.
    pub angle: Angle,
    /// `|y⊥|²`: the squared length of `y` across the axis.
    pub across: ExprId,
}

/// Subproblem 1 (circle and point): the angle θ with `Rot(k, θ) y = x`, for `x` and `y` of
/// equal length across `k`.
pub fn circle_point(g: &mut Graph, k: [f64; 3], y: V3, x: V3) -> Turn {
    let ky = spatial::dot_const(g, k, y);
    let kx = spatial::dot_const(g, k, x);
    let yx = spatial::dot(g, y, x);
    let kk = g.mul(ky, kx);
    let p = g.sub(yx, kk);
    let yxx = spatial::cross(g, y, x);
    let q = spatial::dot_const(g, k, yxx);
    let yy = spatial::dot(g, y, y);
    let ky2 = g.mul(ky, ky);
    let across = g.sub(yy, ky2);
    let one = g.one();
    let inv = g.guarded_div(one, across, TINY);
    let cos = g.mul(p, inv);
    let sin = g.mul(q, inv);
    let theta = g.atan2(q, p);
    Turn {
        angle: Angle { theta, cos, sin },
        across,
    }
}
