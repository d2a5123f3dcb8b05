//! Energies and powers: what the work–energy balance of a motion is made of.
//!
//! Along any motion, `∫ Σ M_i q̇_i dt + ∫ P_ext dt = ΔT + ΔΠ + ∫ P_diss dt`.

use super::Mechanics;
use super::spatial::{self, V3};
use crate::ids::{BodyId, NodeId};
use crate::model::JointKind;
use crate::sym::ExprId;

impl Mechanics<'_> {
    /// Velocities of every node in its own frame: `(v, ω)` of the node origin.
    pub fn node_velocities(&mut self) -> Vec<(V3, V3)> {
        let n = self.tree.nodes.len();
        let mut out: Vec<(V3, V3)> = Vec::with_capacity(n);
        for k in NodeId::all(n) {
            let node = self.tree.nodes[k].clone();
            let (r_mat, r) = self.joint(k);
            let (_, rate, _) = self.joint_amount(k);
            let g = &mut self.g;
            let (pv, pw) = match node.parent {
                Some(p) => out[p],
                None => (spatial::zero3(g), spatial::zero3(g)),
            };
            let wxr = spatial::cross(g, pw, r);
            let vp = spatial::vadd(g, pv, wxr);
            let v = spatial::mtv(g, &r_mat, vp);
            let w = spatial::mtv(g, &r_mat, pw);
            let ur = spatial::vconst_mul(g, rate, node.axis);
            out.push(match node.kind {
                JointKind::Revolute => (v, spatial::vadd(g, w, ur)),
                JointKind::Prismatic => (spatial::vadd(g, v, ur), w),
            });
        }
        out
    }

    /// Kinetic energy of the bodies and the rotors.
    pub fn kinetic_energy(&mut self) -> ExprId {
        let vel = self.node_velocities();
        let mut terms = Vec::new();
        for (k, &(v, w)) in vel.iter().enumerate() {
            let node = &self.tree.nodes[k];
            let (m, h, inertia) = (node.mass, node.first_moment, node.inertia);
            let g = &mut self.g;
            // ½ m v·v + v·(ω × h) + ½ ω·I ω
            let vv = spatial::dot(g, v, v);
            terms.push(g.scale(0.5 * m, vv));
            let hv = spatial::vconst(g, h);
            let wxh = spatial::cross(g, w, hv);
            terms.push(spatial::dot(g, v, wxh));
            let iw = spatial::cmv(g, &inertia, w);
            let wiw = spatial::dot(g, w, iw);
            terms.push(g.scale(0.5, wiw));
        }
        for r in &self.model.rotors {
            let qd = self.qd[r.coordinate];
            let q2 = self.g.mul(qd, qd);
            terms.push(self.g.scale(0.5 * r.ratio * r.ratio * r.inertia, q2));
        }
        self.g.sum(terms)
    }

    /// Potential energy of gravity (zero at the absolute origin) and of the springs.
    pub fn potential_energy(&mut self) -> ExprId {
        let gravity = self.model.gravity;
        let mut terms = Vec::new();
        for b in BodyId::all(self.model.bodies.len()) {
            let body = &self.model.bodies[b];
            if body.mass == 0.0 {
                continue;
            }
            let (m, c) = (body.mass, body.center);
            let p = self.point_position(b, c);
            let gp = spatial::dot_const(&mut self.g, gravity, p);
            terms.push(self.g.scale(-m, gp));
        }
        for s in &self.model.springs {
            let rest = self.g.cst(s.rest);
            let d = self.g.sub(self.q[s.coordinate], rest);
            let d2 = self.g.mul(d, d);
            terms.push(self.g.scale(0.5 * s.stiffness, d2));
        }
        self.g.sum(terms)
    }

    /// Power dissipated by dampers, friction and the rotors' motor-side friction (≥ 0).
    pub fn dissipated_power(&mut self) -> ExprId {
        let model = self.model;
        let mut terms = Vec::new();
        for d in &model.dampers {
            let v = self.qd[d.coordinate];
            let v2 = self.g.mul(v, v);
            terms.push(self.g.scale(d.coefficient, v2));
        }
        for f in &model.frictions {
            let v = self.qd[f.coordinate];
            let c = self.coulomb(v, f.positive, f.negative);
            terms.push(self.g.mul(c, v));
        }
        for r in &model.rotors {
            let v = self.qd[r.coordinate];
            let v2 = self.g.mul(v, v);
            terms.push(self.g.scale(r.ratio * r.ratio * r.viscous, v2));
            let ga = r.ratio.abs();
            let c = self.coulomb(v, ga * r.coulomb_positive, ga * r.coulomb_negative);
            terms.push(self.g.mul(c, v));
        }
        self.g.sum(terms)
    }

    /// Power of the given forces and moments on the bodies.
    pub fn external_power(&mut self) -> ExprId {
        let loads = self.node_loads();
        if loads.is_empty() {
            return self.g.zero();
        }
        let vel = self.node_velocities();
        let mut terms = Vec::new();
        for l in loads {
            let (v, w) = vel[l.node];
            let g = &mut self.g;
            let wxp = spatial::cross(g, w, l.point);
            let vp = spatial::vadd(g, v, wxp);
            terms.push(spatial::dot(g, l.force, vp));
            terms.push(spatial::dot(g, l.moment, w));
        }
        self.g.sum(terms)
    }
}
