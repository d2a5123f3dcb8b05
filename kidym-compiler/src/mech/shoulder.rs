//! Newton–Euler next to a revolute root (the shoulder of an arm): what the pass can leave
//! out of the vectors it builds there, because the root reads its moment along one axis.

use super::Mechanics;
use super::spatial::{self, CM3};
use crate::geom;
use crate::ids::NodeId;
use crate::model::JointKind;
use crate::sym::ExprId;

impl Mechanics<'_> {
    /// The children of a vertical root whose own weight the pass keeps out of the moment
    /// it hands to the root: a revolute root whose axis is exactly parallel to gravity,
    /// a revolute child whose origin lies on that axis (a PUMA 560's shoulder). The child's
    /// origin then accelerates with the weight's `−g` alone, so its moment `h × a` is
    /// perpendicular to the root's axis and drops out of the root's drive (gravity has no
    /// moment about a vertical axis); it enters the child's own drive only. The root's
    /// moment is read only along its axis, so the other components never matter.
    pub(super) fn on_vertical_root(&self, folded: &[bool]) -> Vec<bool> {
        let nodes = &self.tree.nodes;
        let parallel = |a: [f64; 3], b: [f64; 3]| geom::cross(a, b) == [0.0; 3];
        (NodeId::all(nodes.len()))
            .map(|k| {
                let node = &nodes[k];
                let Some(p) = node.parent else { return false };
                let root = &nodes[p];
                let gravity = root.before.inverse_rotate(self.model.gravity);
                root.parent.is_none()
                    && !folded[k.index()]
                    && root.kind == JointKind::Revolute
                    && node.kind == JointKind::Revolute
                    && parallel(gravity, root.axis)
                    && parallel(node.before.p, root.axis)
            })
            .collect()
    }

    /// The revolute children of a revolute root (not folded): their own `I α + ω × I ω`
    /// goes to the drives as two numbers ([`Mechanics::shoulder_drives`]), not as a vector.
    pub(super) fn root_children(&self, folded: &[bool]) -> Vec<bool> {
        let nodes = &self.tree.nodes;
        (NodeId::all(nodes.len()))
            .map(|k| {
                let node = &nodes[k];
                node.parent.is_some_and(|p| {
                    nodes[p].parent.is_none() && nodes[p].kind == JointKind::Revolute
                }) && node.kind == JointKind::Revolute
                    && !folded[k.index()]
            })
            .collect()
    }

    /// The components of a root child's own `N = I α + ω × I ω` (its composite `I` about
    /// its origin) along the root's axis and its own: `(v·N, e·N)`.
    ///
    /// With `v` the root's axis in the child's frame, `e` the child's axis and `w = v × e`,
    /// `ω = q̇ₚ v + θ̇ e` and `α = q̈ₚ v + θ̈ e + q̇ₚ θ̇ w`; the gyroscopic term projects as
    /// `v·(ω × I ω) = θ̇ w·I ω` and `e·(ω × I ω) = −q̇ₚ w·I ω`, so with `A = v·I v`,
    /// `B = e·I v`, `C = w·I v`, `D = e·I w`, `E = e·I e`:
    /// `v·N = q̈ₚ A + θ̈ B + 2 q̇ₚ θ̇ C + θ̇² D` and `e·N = q̈ₚ B + θ̈ E − q̇ₚ² C`.
    /// Four scalar products replace `I α`, `I ω` and a cross product, and the vector `N`
    /// the root would project is never built.
    pub(super) fn shoulder_drives(
        &mut self,
        k: NodeId,
        p: NodeId,
        inertia: &CM3,
    ) -> (ExprId, ExprId) {
        let (e, up) = (self.tree.nodes[k].axis, self.tree.nodes[p].axis);
        let e_ie = geom::dot(e, geom::mat_vec(inertia, e));
        let (r_mat, _) = self.joint(k);
        let (_, rate_p, accel_p) = self.joint_amount(p);
        let (_, rate, accel) = self.joint_amount(k);
        let g = &mut self.g;
        let upc = spatial::vconst(g, up);
        let v = spatial::mtv(g, &r_mat, upc);
        let w = spatial::cross_const(g, v, e);
        let iv = spatial::cmv(g, inertia, v);
        let iw = spatial::cmv(g, inertia, w);
        let a = spatial::dot(g, v, iv);
        let b = spatial::dot_const(g, e, iv);
        let c = spatial::dot(g, w, iv);
        let d = spatial::dot_const(g, e, iw);
        let qa = g.mul(accel_p, a);
        let tb = g.mul(accel, b);
        let rr = g.mul(rate_p, rate);
        let rc = g.mul(rr, c);
        let rc2 = g.scale(2.0, rc);
        let tt = g.mul(rate, rate);
        let td = g.mul(tt, d);
        let to_root = g.sum([qa, tb, rc2, td]);
        let pb = g.mul(accel_p, b);
        let te = g.scale(e_ie, accel);
        let pp = g.mul(rate_p, rate_p);
        let pc = g.mul(pp, c);
        let s = g.add(pb, te);
        let to_self = g.sub(s, pc);
        (to_root, to_self)
    }
}
