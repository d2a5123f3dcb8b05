//! The three-point input: the tool's pose from the positions of three of its points, and a
//! robust rotation-matrix-to-quaternion conversion — both straight-line.
//!
//! The paper finds the tool's orientation as a finite rotation from point displacements,
//! which degenerates when a displacement vanishes or two are parallel. Here a frame is built
//! on the triangle of the three points (origin P1, x along P1→P2, z normal to the triangle)
//! in the absolute frame and in the tool's frame; the rotation registers one onto the other.
//! It is defined for every non-degenerate triangle.

use super::subproblems::TINY;
use crate::mech::spatial::{self, M3, V3};
use crate::sym::{ExprId, Func, Graph};

/// The tool pose `(R, p)` from three points given in the absolute frame (`world`) whose
/// coordinates in the tool frame are `body`, with two margins: the largest disagreement of
/// a mutual distance with the rigid tool (m), and the sine of the triangle's angle at P1
/// (near 0: the points are collinear).
pub fn pose_from_points(
    g: &mut Graph,
    body: [[f64; 3]; 3],
    world: [V3; 3],
) -> (M3, V3, [ExprId; 2]) {
    let fw = triangle_frame(g, world);
    let bv = body.map(|b| spatial::vconst(g, b));
    let fb = triangle_frame(g, bv);
    // R = F_w F_bᵀ (F_b constant)
    let r = [0, 1, 2].map(|i| {
        [0, 1, 2].map(|j| {
            let terms: Vec<ExprId> = (0..3).map(|k| g.mul(fw.0[i][k], fb.0[j][k])).collect();
            g.sum(terms)
        })
    });
    let rb1 = spatial::mv_const(g, &r, body[0]);
    let p = spatial::vsub(g, world[0], rb1);
    let mut excess = g.zero();
    for (a, b) in [(0, 1), (0, 2), (1, 2)] {
        let d = spatial::vsub(g, world[b], world[a]);
        let d2 = spatial::dot(g, d, d);
        let dn = g.sqrt(d2);
        let len = (0..3)
            .map(|k| (body[b][k] - body[a][k]).powi(2))
            .sum::<f64>()
            .sqrt();
        let l = g.cst(-len);
        let e = g.add(dn, l);
        let e = g.call(Func::Abs, e);
        let more = g.sub(e, excess);
        excess = g.select(more, e, excess);
    }
    (r, p, [excess, fw.1])
}

/// The frame of a triangle (columns e1, e2, e3 as rows of the transpose: `f[i][k]` is
/// component i of e_k) and the sine of its angle at the first point.
fn triangle_frame(g: &mut Graph, p: [V3; 3]) -> (M3, ExprId) {
    let a = spatial::vsub(g, p[1], p[0]);
    let b = spatial::vsub(g, p[2], p[0]);
    let n = spatial::cross(g, a, b);
    let a2 = spatial::dot(g, a, a);
    let n2 = spatial::dot(g, n, n);
    let b2 = spatial::dot(g, b, b);
    let an = g.sqrt(a2);
    let nn = g.sqrt(n2);
    let one = g.one();
    let ia = g.guarded_div(one, an, TINY);
    let inn = g.guarded_div(one, nn, TINY);
    let e1 = spatial::vmul(g, ia, a);
    let e3 = spatial::vmul(g, inn, n);
    let e2 = spatial::cross(g, e3, e1);
    let f = [0, 1, 2].map(|i| [e1[i], e2[i], e3[i]]);
    let ab = g.mul(a2, b2);
    let abn = g.sqrt(ab);
    let sine = g.guarded_div(nn, abn, TINY);
    (f, sine)
}

/// The unit quaternion `[w, x, y, z]` (w ≥ 0) of a rotation matrix, by Shepperd's method:
/// from whichever of w, x, y, z is largest, chosen with selections, so it is accurate for
/// every rotation.
pub fn matrix_quaternion(g: &mut Graph, r: &M3) -> [ExprId; 4] {
    let d = [r[0][0], r[1][1], r[2][2]];
    let t = g.sum(d);
    let diff = |g: &mut Graph, i: usize, j: usize| g.sub(r[i][j], r[j][i]);
    let add = |g: &mut Graph, i: usize, j: usize| g.add(r[i][j], r[j][i]);
    let (s21, s02, s10) = (diff(g, 2, 1), diff(g, 0, 2), diff(g, 1, 0));
    let (a01, a02, a12) = (add(g, 0, 1), add(g, 0, 2), add(g, 1, 2));
    // 4·(largest component)² for each candidate: 1 + t, 1 + 2 r_ii − t
    let one = g.one();
    let big = [
        g.add(one, t),
        {
            let k = g.scale(2.0, d[0]);
            let u = g.sub(k, t);
            g.add(one, u)
        },
        {
            let k = g.scale(2.0, d[1]);
            let u = g.sub(k, t);
            g.add(one, u)
        },
        {
            let k = g.scale(2.0, d[2]);
            let u = g.sub(k, t);
            g.add(one, u)
        },
    ];
    // Each candidate as [w, x, y, z] = [big, pairs...] / (2 √big)
    let numer = [
        [big[0], s21, s02, s10],
        [s21, big[1], a01, a02],
        [s02, a01, big[2], a12],
        [s10, a02, a12, big[3]],
    ];
    let cands: Vec<[ExprId; 4]> = (0..4)
        .map(|c| {
            let m = g.call(Func::Abs, big[c]);
            let root = g.sqrt(m);
            let den = g.scale(2.0, root);
            let inv = g.guarded_div(one, den, TINY);
            numer[c].map(|x| g.mul(x, inv))
        })
        .collect();
    let pick = |g: &mut Graph, c: ExprId, a: [ExprId; 4], b: [ExprId; 4]| {
        [0, 1, 2, 3].map(|k| g.select(c, a[k], b[k]))
    };
    let c01 = g.sub(big[0], big[1]);
    let q01 = pick(g, c01, cands[0], cands[1]);
    let b01 = g.select(c01, big[0], big[1]);
    let c23 = g.sub(big[2], big[3]);
    let q23 = pick(g, c23, cands[2], cands[3]);
    let b23 = g.select(c23, big[2], big[3]);
    let c = g.sub(b01, b23);
    let q = pick(g, c, q01, q23);
    let neg = q.map(|x| g.neg(x));
    pick(g, q[0], q, neg)
}
