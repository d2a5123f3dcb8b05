//! Symbolic 3-vectors, 3×3 matrices and quaternions over the expression graph, and their
//! constant (`f64`) counterparts.
//!
//! Products with constant operands go through [`Graph::scale`], so zeros and ones of
//! axis-aligned frames fold away and the generated code keeps only what is needed.

use crate::sym::{ExprId, Graph};

/// A symbolic 3-vector.
pub type V3 = [ExprId; 3];
/// A symbolic 3×3 matrix (rows).
pub type M3 = [[ExprId; 3]; 3];
/// A symbolic quaternion `[w, x, y, z]`.
pub type Q4 = [ExprId; 4];

/// A constant 3×3 matrix (rows).
pub type CM3 = crate::geom::Mat3;

/// The zero vector.
pub fn zero3(g: &mut Graph) -> V3 {
    let z = g.zero();
    [z, z, z]
}

/// A constant vector as nodes.
pub fn vconst(g: &mut Graph, v: [f64; 3]) -> V3 {
    [g.cst(v[0]), g.cst(v[1]), g.cst(v[2])]
}

/// `a + b`.
pub fn vadd(g: &mut Graph, a: V3, b: V3) -> V3 {
    [g.add(a[0], b[0]), g.add(a[1], b[1]), g.add(a[2], b[2])]
}

/// `a − b`.
pub fn vsub(g: &mut Graph, a: V3, b: V3) -> V3 {
    [g.sub(a[0], b[0]), g.sub(a[1], b[1]), g.sub(a[2], b[2])]
}

/// `c · a` for a constant `c`.
pub fn vscale(g: &mut Graph, c: f64, a: V3) -> V3 {
    [g.scale(c, a[0]), g.scale(c, a[1]), g.scale(c, a[2])]
}

/// `s · a` for a symbolic scalar `s`.
pub fn vmul(g: &mut Graph, s: ExprId, a: V3) -> V3 {
    [g.mul(s, a[0]), g.mul(s, a[1]), g.mul(s, a[2])]
}

/// `s · c` for a symbolic scalar `s` and a constant vector `c`.
pub fn vconst_mul(g: &mut Graph, s: ExprId, c: [f64; 3]) -> V3 {
    [g.scale(c[0], s), g.scale(c[1], s), g.scale(c[2], s)]
}

/// `a · b`.
pub fn dot(g: &mut Graph, a: V3, b: V3) -> ExprId {
    let p: Vec<ExprId> = (0..3).map(|i| g.mul(a[i], b[i])).collect();
    g.sum(p)
}

/// `c · a` for a constant vector `c`.
pub fn dot_const(g: &mut Graph, c: [f64; 3], a: V3) -> ExprId {
    let p: Vec<ExprId> = (0..3).map(|i| g.scale(c[i], a[i])).collect();
    g.sum(p)
}

/// `a × b`.
pub fn cross(g: &mut Graph, a: V3, b: V3) -> V3 {
    [0, 1, 2].map(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let p = g.mul(a[j], b[k]);
        let q = g.mul(a[k], b[j]);
        g.sub(p, q)
    })
}

/// `a × c` for a constant vector `c`.
pub fn cross_const(g: &mut Graph, a: V3, c: [f64; 3]) -> V3 {
    [0, 1, 2].map(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let p = g.scale(c[k], a[j]);
        let q = g.scale(c[j], a[k]);
        g.sub(p, q)
    })
}

/// `U = [α]× + [ω]×[ω]×`, so that `U r = α × r + ω × (ω × r)` for any `r`: built once
/// per frame, it serves every offset (children's joints, the centre of mass) with one
/// matrix–vector product instead of three cross products each.
pub fn u_matrix(g: &mut Graph, w: V3, a: V3) -> M3 {
    let sq = w.map(|x| g.mul(x, x));
    let xy = g.mul(w[0], w[1]);
    let yz = g.mul(w[1], w[2]);
    let xz = g.mul(w[0], w[2]);
    let d0 = g.add(sq[1], sq[2]);
    let d1 = g.add(sq[0], sq[2]);
    let d2 = g.add(sq[0], sq[1]);
    [
        [g.neg(d0), g.sub(xy, a[2]), g.add(xz, a[1])],
        [g.add(xy, a[2]), g.neg(d1), g.sub(yz, a[0])],
        [g.sub(xz, a[1]), g.add(yz, a[0]), g.neg(d2)],
    ]
}

/// The products `ωᵢ ωⱼ` (`i ≤ j`) in the order `xx, yy, zz, xy, yz, xz`.
const PRODUCTS: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2)];

/// The position of `ωᵢ ωⱼ` in [`PRODUCTS`].
fn product_index(i: usize, j: usize) -> usize {
    let (i, j) = (i.min(j), i.max(j));
    (PRODUCTS.iter().position(|&p| p == (i, j))).unwrap_or(0)
}

/// Which products `ωᵢ ωⱼ` the product `U r` of [`u_matrix`] with a constant `r` needs:
/// column `j` (for `rⱼ ≠ 0`) holds `ωᵢ ωⱼ` off the diagonal and `ωₖ²` (`k ≠ j`) on it.
pub fn products_of_u(r: [f64; 3]) -> [bool; 6] {
    let mut used = [false; 6];
    for j in (0..3).filter(|&j| r[j] != 0.0) {
        for i in 0..3 {
            if i != j {
                used[product_index(i, j)] = true;
                used[product_index(i, i)] = true;
            }
        }
    }
    used
}

/// The gyroscopic moment `ω × (I ω)` for a constant symmetric `I`, in the cheaper of two
/// forms: `I ω` then a cross product, or a combination of the products `ωᵢ ωⱼ` with
/// constant coefficients, `Σ εᵢⱼₖ Iₖₗ ωⱼ ωₗ` — for a diagonal `I` two or three terms,
/// `(I_zz − I_yy) ω_y ω_z` and its cycles. `shared` marks the products built anyway (by
/// [`u_matrix`]), which the second form gets for free.
pub fn gyroscopic(g: &mut Graph, w: V3, inertia: &CM3, shared: &[bool; 6]) -> V3 {
    let eps = |i: usize, j: usize, k: usize| -> f64 {
        if (i, j, k) == (0, 1, 2) || (i, j, k) == (1, 2, 0) || (i, j, k) == (2, 0, 1) {
            1.0
        } else if (i, j, k) == (0, 2, 1) || (i, j, k) == (2, 1, 0) || (i, j, k) == (1, 0, 2) {
            -1.0
        } else {
            0.0
        }
    };
    // coefficient of product p in component i
    let mut coef = [[0.0; 6]; 3];
    for (i, row) in coef.iter_mut().enumerate() {
        for (p, &(j, l)) in PRODUCTS.iter().enumerate() {
            let mut c: f64 = (0..3).map(|k| eps(i, j, k) * inertia[k][l]).sum();
            if j != l {
                c += (0..3).map(|k| eps(i, l, k) * inertia[k][j]).sum::<f64>();
            }
            row[p] = c;
        }
    }
    let terms = |n: usize| 2 * n - n.min(1);
    let mut needed = [false; 6];
    let mut products_form = 0;
    for row in &coef {
        let n = row.iter().filter(|&&c| c != 0.0).count();
        products_form += terms(n);
        for (p, &c) in row.iter().enumerate() {
            needed[p] |= c != 0.0;
        }
    }
    products_form += (0..6).filter(|&p| needed[p] && !shared[p]).count();
    let iw_form: usize = (inertia.iter())
        .map(|row| terms(row.iter().filter(|&&c| c != 0.0).count()))
        .sum::<usize>()
        + 9;
    if products_form >= iw_form {
        let iw = cmv(g, inertia, w);
        return cross(g, w, iw);
    }
    coef.map(|row| {
        let parts: Vec<ExprId> = (PRODUCTS.iter().zip(row))
            .filter(|&(_, c)| c != 0.0)
            .map(|(&(j, l), c)| {
                let p = g.mul(w[j], w[l]);
                g.scale(c, p)
            })
            .collect();
        g.sum(parts)
    })
}

/// `M a`.
pub fn mv(g: &mut Graph, m: &M3, a: V3) -> V3 {
    let mut out = [a[0]; 3];
    for (i, row) in m.iter().enumerate() {
        let p: Vec<ExprId> = (0..3).map(|j| g.mul(row[j], a[j])).collect();
        out[i] = g.sum(p);
    }
    out
}

/// `Mᵀ a`.
pub fn mtv(g: &mut Graph, m: &M3, a: V3) -> V3 {
    let mut out = [a[0]; 3];
    for (i, o) in out.iter_mut().enumerate() {
        let p: Vec<ExprId> = (0..3).map(|j| g.mul(m[j][i], a[j])).collect();
        *o = g.sum(p);
    }
    out
}

/// `C a` for a constant matrix `C`.
pub fn cmv(g: &mut Graph, c: &CM3, a: V3) -> V3 {
    let mut out = [a[0]; 3];
    for (i, row) in c.iter().enumerate() {
        let p: Vec<ExprId> = (0..3).map(|j| g.scale(row[j], a[j])).collect();
        out[i] = g.sum(p);
    }
    out
}

/// `A B`.
pub fn mm(g: &mut Graph, a: &M3, b: &M3) -> M3 {
    let mut out = *a;
    for i in 0..3 {
        for j in 0..3 {
            let p: Vec<ExprId> = (0..3).map(|k| g.mul(a[i][k], b[k][j])).collect();
            out[i][j] = g.sum(p);
        }
    }
    out
}

/// `C B` for a constant matrix `C`.
pub fn cmm(g: &mut Graph, c: &CM3, b: &M3) -> M3 {
    let mut out = *b;
    for i in 0..3 {
        for j in 0..3 {
            let p: Vec<ExprId> = (0..3).map(|k| g.scale(c[i][k], b[k][j])).collect();
            out[i][j] = g.sum(p);
        }
    }
    out
}

/// A constant matrix as nodes.
pub fn mconst(g: &mut Graph, c: &CM3) -> M3 {
    let mut out = [[g.zero(); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = g.cst(c[i][j]);
        }
    }
    out
}

/// The rotation by angle `(cos, sin) = (c, s)` about the unit axis `u`. Principal axes give
/// the sparse matrices directly (so that no `1 − c + c` is left to fold).
pub fn rotation(g: &mut Graph, u: [f64; 3], c: ExprId, s: ExprId) -> M3 {
    let one = g.one();
    let zero = g.zero();
    let ns = g.neg(s);
    match u {
        [1.0, 0.0, 0.0] => [[one, zero, zero], [zero, c, ns], [zero, s, c]],
        [0.0, 1.0, 0.0] => [[c, zero, s], [zero, one, zero], [ns, zero, c]],
        [0.0, 0.0, 1.0] => [[c, ns, zero], [s, c, zero], [zero, zero, one]],
        _ => {
            // c I + s [u]× + (1 − c) u uᵀ
            let omc = g.sub(one, c);
            let mut m = [[zero; 3]; 3];
            let skew = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]];
            for i in 0..3 {
                for j in 0..3 {
                    let a = if i == j { c } else { zero };
                    let b = g.scale(skew[i][j], s);
                    let d = g.scale(u[i] * u[j], omc);
                    let ab = g.add(a, b);
                    m[i][j] = g.add(ab, d);
                }
            }
            m
        }
    }
}

/// Quaternion product `a ⊗ b`.
pub fn qmul(g: &mut Graph, a: Q4, b: Q4) -> Q4 {
    let [aw, ax, ay, az] = a;
    let [bw, bx, by, bz] = b;
    let mut term = |terms: [(f64, ExprId, ExprId); 4]| {
        let parts: Vec<ExprId> = terms
            .iter()
            .map(|&(sgn, x, y)| {
                let p = g.mul(x, y);
                g.scale(sgn, p)
            })
            .collect();
        g.sum(parts)
    };
    [
        term([
            (1.0, aw, bw),
            (-1.0, ax, bx),
            (-1.0, ay, by),
            (-1.0, az, bz),
        ]),
        term([(1.0, aw, bx), (1.0, ax, bw), (1.0, ay, bz), (-1.0, az, by)]),
        term([(1.0, aw, by), (-1.0, ax, bz), (1.0, ay, bw), (1.0, az, bx)]),
        term([(1.0, aw, bz), (1.0, ax, by), (-1.0, ay, bx), (1.0, az, bw)]),
    ]
}

/// A constant quaternion as nodes.
pub fn qconst(g: &mut Graph, q: [f64; 4]) -> Q4 {
    [g.cst(q[0]), g.cst(q[1]), g.cst(q[2]), g.cst(q[3])]
}

// # Constant transforms

pub use crate::geom::Iso;

/// `M C` for a constant matrix `C` on the right.
pub fn mm_const_right(g: &mut Graph, m: &M3, c: &CM3) -> M3 {
    let mut out = *m;
    for i in 0..3 {
        for j in 0..3 {
            let p: Vec<ExprId> = (0..3).map(|k| g.scale(c[k][j], m[i][k])).collect();
            out[i][j] = g.sum(p);
        }
    }
    out
}

/// `M c` for a constant vector `c`.
pub fn mv_const(g: &mut Graph, m: &M3, c: [f64; 3]) -> V3 {
    let mut out = [m[0][0]; 3];
    for (i, row) in m.iter().enumerate() {
        let p: Vec<ExprId> = (0..3).map(|j| g.scale(c[j], row[j])).collect();
        out[i] = g.sum(p);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both forms of the gyroscopic moment against `ω × (I ω)` in `f64`, for a full, a
    /// diagonal and an axisymmetric inertia, with and without shared products.
    #[test]
    fn gyroscopic_forms_agree() {
        let full = [[1.0, -0.2, 0.3], [-0.2, 1.5, 0.1], [0.3, 0.1, 0.7]];
        let diag = [[1.0, 0.0, 0.0], [0.0, 1.5, 0.0], [0.0, 0.0, 0.7]];
        let axisym = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.7]];
        let w = [0.3, -1.2, 2.1];
        for inertia in [full, diag, axisym] {
            for shared in [[false; 6], [true; 6]] {
                let mut g = Graph::new();
                let wv = [g.var("x"), g.var("y"), g.var("z")];
                let out = gyroscopic(&mut g, wv, &inertia, &shared);
                let vars: Vec<_> = ["x", "y", "z"]
                    .iter()
                    .map(|n| g.var_id(n).unwrap())
                    .collect();
                let prog = g.lower("gyro", &vars, &out).unwrap();
                let (mut slots, mut got) = (Vec::new(), [0.0; 3]);
                prog.run(&w, &mut slots, &mut got);
                let iw = crate::geom::mat_vec(&inertia, w);
                let want = crate::geom::cross(w, iw);
                for i in 0..3 {
                    assert!(
                        (got[i] - want[i]).abs() < 1e-14,
                        "{inertia:?}: {got:?} {want:?}"
                    );
                }
            }
        }
    }
}
