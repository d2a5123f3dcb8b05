//! Forward kinematics: poses of bodies and points, twists and accelerations.

use super::Mechanics;
use super::spatial::{self, Iso, M3, Q4, V3};
use super::tree::Attachment;
use crate::ids::BodyId;
use crate::sym::{ExprId, VarId};
use std::collections::HashMap;

impl Mechanics<'_> {
    /// Orientation (matrix, quaternion) and origin of an attachment in the absolute frame.
    pub fn attachment_frame(&mut self, at: Attachment) -> (M3, V3, Q4) {
        let (r, p, q) = match at.node {
            Some(k) => self.world_frame(k),
            None => {
                let g = &mut self.g;
                let e = spatial::mconst(g, &Iso::IDENTITY.r);
                (
                    e,
                    spatial::zero3(g),
                    spatial::qconst(g, [1.0, 0.0, 0.0, 0.0]),
                )
            }
        };
        let g = &mut self.g;
        let wr = spatial::mm_const_right(g, &r, &at.offset.r);
        let off = spatial::mv_const(g, &r, at.offset.p);
        let wp = spatial::vadd(g, p, off);
        let oq = spatial::qconst(g, at.offset.q);
        let wq = spatial::qmul(g, q, oq);
        (wr, wp, wq)
    }

    /// Pose of body `b`: `[x, y, z, qw, qx, qy, qz]`.
    pub fn body_pose(&mut self, b: BodyId) -> [ExprId; 7] {
        let at = self.tree.bodies[b];
        let (_, p, q) = self.attachment_frame(at);
        let body = &self.model.bodies[b].name;
        self.g.name3(p, &format!("p_{body}"));
        for (e, c) in q.into_iter().zip(["w", "x", "y", "z"]) {
            self.g.name(e, format!("o_{body}_{c}"));
        }
        [p[0], p[1], p[2], q[0], q[1], q[2], q[3]]
    }

    /// Position of a point fixed in body `b` at `at` (body frame), in the absolute frame.
    pub fn point_position(&mut self, b: BodyId, at: [f64; 3]) -> V3 {
        let att = self.tree.bodies[b];
        let (r, p) = match att.node {
            Some(k) => {
                let (r, p, _) = self.world_frame(k);
                (r, p)
            }
            None => {
                let g = &mut self.g;
                (spatial::mconst(g, &Iso::IDENTITY.r), spatial::zero3(g))
            }
        };
        let local = att.offset.apply(at);
        let g = &mut self.g;
        let off = spatial::mv_const(g, &r, local);
        spatial::vadd(g, p, off)
    }

    /// Seeds of the time derivative along a motion: `q → q̇`, `q̇ → q̈`, `t → 1`.
    pub fn time_seeds(&mut self) -> HashMap<VarId, ExprId> {
        let mut seeds = HashMap::new();
        let (qv, qdv, qddv) = (self.q_vars(), self.qd_vars(), self.qdd_vars());
        for i in 0..qv.len() {
            seeds.insert(qv[i], self.qd[i]);
            seeds.insert(qdv[i], self.qdd[i]);
        }
        let one = self.g.one();
        seeds.insert(self.t_var(), one);
        let _ = qddv;
        seeds
    }

    /// Twists of every body frame in the absolute frame, `[vx, vy, vz, ωx, ωy, ωz]` each,
    /// and (if `accelerations`) their time derivatives instead.
    pub fn body_twists(&mut self, accelerations: bool) -> Vec<[ExprId; 6]> {
        let poses: Vec<[ExprId; 7]> = BodyId::all(self.model.bodies.len())
            .map(|b| self.body_pose(b))
            .collect();
        let seeds = self.time_seeds();
        let flat: Vec<ExprId> = poses.iter().flatten().copied().collect();
        let rates = self.g.directional_all(&flat, &seeds);
        let mut twists = Vec::new();
        for (b, pose) in poses.iter().enumerate() {
            let d = &rates[7 * b..7 * b + 7];
            let q = [pose[3], pose[4], pose[5], pose[6]];
            let qd = [d[3], d[4], d[5], d[6]];
            // ω = 2 q̇ ⊗ q̄ (vector part)
            let g = &mut self.g;
            let conj = [q[0], g.neg(q[1]), g.neg(q[2]), g.neg(q[3])];
            let w = spatial::qmul(g, qd, conj);
            let omega = [g.scale(2.0, w[1]), g.scale(2.0, w[2]), g.scale(2.0, w[3])];
            let body = &self.model.bodies[b].name;
            g.name3([d[0], d[1], d[2]], &format!("v_{body}"));
            g.name3(omega, &format!("omega_{body}"));
            twists.push([d[0], d[1], d[2], omega[0], omega[1], omega[2]]);
        }
        if !accelerations {
            return twists;
        }
        let flat: Vec<ExprId> = twists.iter().flatten().copied().collect();
        let acc = self.g.directional_all(&flat, &seeds);
        acc.chunks(6)
            .map(|c| [c[0], c[1], c[2], c[3], c[4], c[5]])
            .collect()
    }
}

impl Mechanics<'_> {
    /// Geometric Jacobian of body `b`'s frame: six rows (linear velocity of the origin, then
    /// angular velocity, absolute frame), one column per coordinate.
    pub fn tool_jacobian(&mut self, b: BodyId) -> [Vec<ExprId>; 6] {
        let at = self.tree.bodies[b];
        let (_, p, _) = self.attachment_frame(at);
        let dof = self.model.dof();
        let zero = self.g.zero();
        let mut rows: [Vec<ExprId>; 6] = std::array::from_fn(|_| vec![zero; dof]);
        let mut k = at.node;
        while let Some(node) = k {
            let n = self.tree.nodes[node].clone();
            let (r, o, _) = self.world_frame(node);
            let g = &mut self.g;
            let axis = n.axis.map(|x| x * n.scale);
            let u = spatial::mv_const(g, &r, axis);
            let col = match n.kind {
                crate::model::JointKind::Revolute => {
                    let d = spatial::vsub(g, p, o);
                    let v = spatial::cross(g, u, d);
                    [v[0], v[1], v[2], u[0], u[1], u[2]]
                }
                crate::model::JointKind::Prismatic => [u[0], u[1], u[2], zero, zero, zero],
            };
            for (row, x) in rows.iter_mut().zip(col) {
                // a mimic joint's column adds to its leader's
                let c = n.coordinate;
                row[c] = if row[c] == zero {
                    x
                } else {
                    self.g.add(row[c], x)
                };
            }
            k = n.parent;
        }
        rows
    }
}
