//! Inverse dynamics: symbolic recursive Newton–Euler over the joint tree.
//!
//! Every vector lives in the frame of its node. The forward pass carries angular velocity
//! ω, angular acceleration α and the acceleration `a` of the node origin, with gravity
//! entered as an upward acceleration of the base (`a₀ = −g`); the backward pass sums force
//! `F` and moment `N` (about the node origin) from the leaves down, and the drive of a joint
//! is the component of `N` (revolute) or `F` (prismatic) along its axis. Each node costs a
//! bounded number of operations, so the generated size grows linearly with the number of
//! joints (see `tests/op_counts.rs`).
//!
//! The elements (springs, dampers, Coulomb friction, rotors) add their terms per coordinate;
//! given forces enter the node where their body is attached.

use super::Mechanics;
use super::spatial::{self, CM3, V3};
use crate::ids::{CoordinateId, NodeId};
use crate::model::{ForceFrame, JointKind};
use crate::sym::{ExprId, Func};

/// Motion of a node, in its own frame.
#[derive(Clone, Copy, Debug)]
pub struct NodeMotion {
    /// Angular velocity.
    pub omega: V3,
    /// Angular acceleration.
    pub alpha: V3,
    /// Acceleration of the origin (gravity included as a base acceleration).
    pub acc: V3,
}

/// A given force and moment acting on a node, in the node's frame.
#[derive(Clone, Copy, Debug)]
pub struct NodeLoad {
    /// The node.
    pub node: NodeId,
    /// Point of application, node frame.
    pub point: V3,
    /// Force, node frame.
    pub force: V3,
    /// Moment, node frame.
    pub moment: V3,
}

impl Mechanics<'_> {
    /// The forward pass: velocities and accelerations of every node, in its frame, or for
    /// a node marked in `before` in the frame just before its joint (see
    /// `Mechanics::before_frame_nodes`).
    pub fn node_motions(&mut self, before: &[bool]) -> Vec<NodeMotion> {
        let n = self.tree.nodes.len();
        let mut out: Vec<NodeMotion> = Vec::with_capacity(n);
        let gravity = self.model.gravity;
        for k in NodeId::all(n) {
            let node = self.tree.nodes[k].clone();
            let (r_mat, r) = self.joint(k);
            let (_, rate, accel) = self.joint_amount(k);
            let g = &mut self.g;
            let parent = match node.parent {
                Some(p) => out[p],
                None => NodeMotion {
                    omega: spatial::zero3(g),
                    alpha: spatial::zero3(g),
                    acc: spatial::vconst(g, [-gravity[0], -gravity[1], -gravity[2]]),
                },
            };
            // the frame before the joint differs from the parent's by a constant rotation
            let r_mat = if before[k.index()] {
                spatial::mconst(g, &node.before.r)
            } else {
                r_mat
            };
            let wr = spatial::mtv(g, &r_mat, parent.omega);
            let ar = spatial::mtv(g, &r_mat, parent.alpha);
            // α × r + ω × (ω × r) = U r, with U shared by every child and the body itself.
            let u_parent = spatial::u_matrix(g, parent.omega, parent.alpha);
            let ur_p = spatial::mv(g, &u_parent, r);
            let at = spatial::vadd(g, parent.acc, ur_p);
            let mut acc = spatial::mtv(g, &r_mat, at);
            let u = node.axis;
            let (omega, alpha) = match node.kind {
                JointKind::Revolute => {
                    let ur = spatial::vconst_mul(g, rate, u);
                    let omega = spatial::vadd(g, wr, ur);
                    let cor = spatial::cross(g, wr, ur);
                    let ua = spatial::vconst_mul(g, accel, u);
                    let alpha = spatial::vadd(g, ar, cor);
                    (omega, spatial::vadd(g, alpha, ua))
                }
                JointKind::Prismatic => {
                    let ur = spatial::vconst_mul(g, rate, u);
                    let cor = spatial::cross(g, wr, ur);
                    let cor = spatial::vscale(g, 2.0, cor);
                    let ua = spatial::vconst_mul(g, accel, u);
                    acc = spatial::vadd(g, acc, cor);
                    acc = spatial::vadd(g, acc, ua);
                    (wr, ar)
                }
            };
            let label = self.node_label(k);
            self.g.name3(omega, &format!("w_{label}"));
            self.g.name3(alpha, &format!("dw_{label}"));
            self.g.name3(acc, &format!("a_{label}"));
            out.push(NodeMotion { omega, alpha, acc });
        }
        out
    }

    /// What a node's values are called in generated code: the first body that moves with
    /// it (its values are in that body's joint frame), else its coordinate.
    pub fn node_label(&self, k: NodeId) -> String {
        let first = (self.tree.bodies.iter()).position(|b| b.node == Some(k));
        match first {
            Some(b) => self.model.bodies[b].name.clone(),
            None => self.model.coordinates[self.tree.nodes[k].coordinate]
                .name
                .clone(),
        }
    }

    /// The given forces of the model, expressed in the frames of the nodes they act on.
    pub fn node_loads(&mut self) -> Vec<NodeLoad> {
        let mut loads = Vec::new();
        for f in self.model.forces.clone() {
            let at = self.tree.bodies[f.body];
            let Some(k) = at.node else { continue };
            let q = self.q.clone();
            let comps: Vec<ExprId> = f
                .force
                .iter()
                .chain(f.moment.iter())
                .map(|e| e.to_graph(&mut self.g, &q, Some(self.t)))
                .collect();
            let (fv, mv) = (
                [comps[0], comps[1], comps[2]],
                [comps[3], comps[4], comps[5]],
            );
            let (force, moment) = match f.frame {
                ForceFrame::Body => (
                    spatial::cmv(&mut self.g, &at.offset.r, fv),
                    spatial::cmv(&mut self.g, &at.offset.r, mv),
                ),
                ForceFrame::World => {
                    let (wr, _, _) = self.world_frame(k);
                    (
                        spatial::mtv(&mut self.g, &wr, fv),
                        spatial::mtv(&mut self.g, &wr, mv),
                    )
                }
            };
            let point = spatial::vconst(&mut self.g, at.offset.apply(f.at));
            loads.push(NodeLoad {
                node: k,
                point,
                force,
                moment,
            });
        }
        loads
    }

    /// The drive values of the rigid bodies alone (`M(q) q̈ + C(q, q̇) q̇ + g(q)`), without
    /// any element; one per coordinate.
    pub fn rigid_body_dynamics(&mut self) -> Vec<ExprId> {
        self.newton_euler(&[])
    }

    /// The drive values with every element of the model; one per coordinate, in
    /// coordinate order.
    pub fn inverse_dynamics(&mut self) -> Vec<ExprId> {
        let loads = self.node_loads();
        let tau = self.newton_euler(&loads);
        tau.into_iter()
            .enumerate()
            .map(|(i, t)| {
                let i = CoordinateId::new(i);
                let extra = self.element_terms(i);
                let drive = self.g.add(t, extra);
                self.g.rename(drive, self.model.drives[i].name.clone());
                drive
            })
            .collect()
    }

    /// Recursive Newton–Euler of the rigid bodies with the given forces `loads`; one drive
    /// value per coordinate.
    ///
    /// A node kept in the frame before its joint that has a parent (see
    /// [`Mechanics::before_frame_nodes`]) is *folded* into the parent: with
    /// `I = A (E − u uᵀ) + C u uᵀ` and `h` on the axis `u`, its force is that of the same body fixed in the
    /// parent, and its moment that one plus the couple `C (θ̈ u + θ̇ ω × u)` (the terms in
    /// `θ̇` of `I α + ω × I ω` reduce to it); its drive is `C (u·α + θ̈)`, `α` the parent's.
    /// Its composite joins the parent's at compile time, so its own motion and wrench
    /// are never built.
    ///
    /// The children of a revolute root may hand their own moment to the drives as two
    /// scalars ([`Mechanics::shoulder_drives`]); whether that is cheaper depends on their
    /// inertias and what the vector form shares, so both passes are built and the one with
    /// fewer operations kept.
    pub(crate) fn newton_euler(&mut self, loads: &[NodeLoad]) -> Vec<ExprId> {
        let any = (self
            .root_children(&vec![false; self.tree.nodes.len()])
            .iter())
        .any(|&b| b);
        if !any {
            return self.newton_euler_pass(loads, false);
        }
        self.cheaper(
            |m| m.newton_euler_pass(loads, false),
            |m| m.newton_euler_pass(loads, true),
        )
    }

    /// One Newton–Euler pass; `scalar_shoulders`: the root children's own moments as the
    /// two components the drives read.
    fn newton_euler_pass(&mut self, loads: &[NodeLoad], scalar_shoulders: bool) -> Vec<ExprId> {
        let before = self.before_frame_nodes(loads);
        let motions = self.node_motions(&before);
        let n = self.tree.nodes.len();
        let folded: Vec<bool> = (NodeId::all(n))
            .map(|k| before[k.index()] && self.tree.nodes[k].parent.is_some())
            .collect();
        let composites = self.folded_composites(&folded);
        let shared = self.shared_products(&composites, &folded);
        let vertical = self.on_vertical_root(&folded);
        let shoulder = match scalar_shoulders {
            true => self.root_children(&folded),
            false => vec![false; n],
        };
        let mut axial: Vec<Option<(ExprId, ExprId)>> = vec![None; n];
        let mut force: Vec<V3> = Vec::with_capacity(n);
        let mut moment: Vec<V3> = Vec::with_capacity(n);
        let mut weight_moment: Vec<Option<V3>> = vec![None; n];
        for (k, mo) in NodeId::all(n).zip(&motions) {
            let (m, h, inertia) = composites[k.index()];
            let g = &mut self.g;
            if folded[k.index()] {
                force.push(spatial::zero3(g));
                moment.push(spatial::zero3(g));
                continue;
            }
            // f = m a + α × h + ω × (ω × h);  n = I α + ω × (I ω) + h × a
            let ma = spatial::vscale(g, m, mo.acc);
            let hv = spatial::vconst(g, h);
            let u = spatial::u_matrix(g, mo.omega, mo.alpha);
            let uh = spatial::mv(g, &u, hv);
            let mut f = spatial::vadd(g, ma, uh);
            let hxa = spatial::cross(g, hv, mo.acc);
            let mut nn = if shoulder[k.index()] {
                spatial::zero3(g)
            } else {
                let ia = spatial::cmv(g, &inertia, mo.alpha);
                let gyro = spatial::gyroscopic(g, mo.omega, &inertia, &shared[k.index()]);
                spatial::vadd(g, ia, gyro)
            };
            if vertical[k.index()] {
                // its origin's acceleration is the weight's alone, along the root's axis
                weight_moment[k.index()] = Some(hxa);
            } else {
                nn = spatial::vadd(g, nn, hxa);
            }
            for l in loads.iter().filter(|l| l.node == k) {
                f = spatial::vsub(g, f, l.force);
                let pxf = spatial::cross(g, l.point, l.force);
                nn = spatial::vsub(g, nn, pxf);
                nn = spatial::vsub(g, nn, l.moment);
            }
            force.push(f);
            moment.push(nn);
            if let (true, Some(p)) = (shoulder[k.index()], self.tree.nodes[k].parent) {
                axial[k.index()] = Some(self.shoulder_drives(k, p, &inertia));
            }
        }
        for k in NodeId::all(n).rev() {
            let Some(p) = self.tree.nodes[k].parent else {
                continue;
            };
            if folded[k.index()] {
                let couple = self.folded_couple(k, motions[p].omega);
                moment[p] = spatial::vadd(&mut self.g, moment[p], couple);
                continue;
            }
            let (r_mat, r) = self.joint(k);
            let g = &mut self.g;
            let r_mat = if before[k.index()] {
                spatial::mconst(g, &self.tree.nodes[k].before.r)
            } else {
                r_mat
            };
            let rf = spatial::mv(g, &r_mat, force[k]);
            let rn = spatial::mv(g, &r_mat, moment[k]);
            let rxf = spatial::cross(g, r, rf);
            force[p] = spatial::vadd(g, force[p], rf);
            let s = spatial::vadd(g, moment[p], rn);
            moment[p] = spatial::vadd(g, s, rxf);
        }
        for k in NodeId::all(n).filter(|k| !folded[k.index()]) {
            let label = self.node_label(k);
            self.g.name3(force[k], &format!("f_{label}"));
            self.g.name3(moment[k], &format!("n_{label}"));
        }
        let mut tau = vec![self.g.zero(); self.model.dof()];
        for k in NodeId::all(n) {
            let node = &self.tree.nodes[k];
            let (u, s, c) = (node.axis, node.scale, node.coordinate);
            let d = match (node.parent, folded[k.index()]) {
                (Some(p), true) => self.folded_drive(k, motions[p].alpha),
                _ => {
                    let along = match node.kind {
                        JointKind::Revolute => moment[k],
                        JointKind::Prismatic => force[k],
                    };
                    let mut d = spatial::dot_const(&mut self.g, u, along);
                    if let Some(hxa) = weight_moment[k.index()] {
                        let w = spatial::dot_const(&mut self.g, u, hxa);
                        d = self.g.add(d, w);
                    }
                    if let Some((_, own)) = axial[k.index()] {
                        d = self.g.add(d, own);
                    }
                    for &ch in &self.tree.nodes[k].children {
                        if let Some((to_root, _)) = axial[ch.index()] {
                            d = self.g.add(d, to_root);
                        }
                    }
                    d
                }
            };
            let own = self.g.scale(s, d);
            // a mimic node adds its joint's load to the coordinate it follows
            let zero = self.g.zero();
            tau[c] = if tau[c] == zero {
                own
            } else {
                self.g.add(tau[c], own)
            };
        }
        for (c, &t) in tau.iter().enumerate() {
            let drive = &self.model.drives[c].name;
            self.g.name(t, format!("rigid_{drive}"));
        }
        tau
    }

    /// Per node, the composite the pass uses: its own, plus those of its folded children
    /// moved into its frame; a folded node's own is left as it is (and not used).
    fn folded_composites(&self, folded: &[bool]) -> Vec<(f64, [f64; 3], CM3)> {
        let nodes = &self.tree.nodes;
        let mut out: Vec<(f64, [f64; 3], CM3)> = (nodes.iter())
            .map(|n| (n.mass, n.first_moment, n.inertia))
            .collect();
        for k in NodeId::all(nodes.len()).filter(|k| folded[k.index()]) {
            let Some(p) = nodes[k].parent else { continue };
            let (m, h, inertia) = nodes[k].composite_in_parent();
            let to = &mut out[p.index()];
            to.0 += m;
            for i in 0..3 {
                to.1[i] += h[i];
                for (t, x) in to.2[i].iter_mut().zip(inertia[i]) {
                    *t += x;
                }
            }
        }
        out
    }

    /// The axis of folded node `k` in its parent's frame and its axial moment of inertia.
    fn folded_axis(&self, k: NodeId) -> ([f64; 3], f64) {
        let node = &self.tree.nodes[k];
        let u = node.axis;
        let iu = crate::geom::mat_vec(&node.inertia, u);
        (node.before.rotate(u), crate::geom::dot(u, iu))
    }

    /// The couple a folded node adds to its parent beyond its rigid composite,
    /// `C (θ̈ v + θ̇ ω × v)` in the parent's frame (`v` its axis there, `ω` the parent's).
    fn folded_couple(&mut self, k: NodeId, omega: V3) -> V3 {
        let (v, axial) = self.folded_axis(k);
        let (_, rate, accel) = self.joint_amount(k);
        let g = &mut self.g;
        // C θ̇ once, rather than C times each component of θ̇ ω × v
        let wv = spatial::cross_const(g, omega, v);
        let c_rate = g.scale(axial, rate);
        let turn = spatial::vmul(g, c_rate, wv);
        let c_accel = g.scale(axial, accel);
        let along = spatial::vconst_mul(g, c_accel, v);
        spatial::vadd(g, along, turn)
    }

    /// The axial moment of a folded node, `C (v·α + θ̈)` (`α` the parent's).
    fn folded_drive(&mut self, k: NodeId, alpha: V3) -> ExprId {
        let (v, axial) = self.folded_axis(k);
        let (_, _, accel) = self.joint_amount(k);
        let g = &mut self.g;
        let va = spatial::dot_const(g, v, alpha);
        let sum = g.add(va, accel);
        g.scale(axial, sum)
    }

    /// The nodes whose values the pass keeps in the frame just before their joint: leaves
    /// whose composite the joint's rotation leaves unchanged
    /// ([`super::tree::Node::invariant_under_joint`]) and on which no given force acts.
    /// Their wrench is the same there, their drive is the same component (the axis is
    /// fixed by the rotation), and the rotation itself, forward and back, is not needed:
    /// the joint's angle drops out of the dynamics (a PUMA 560's axisymmetric flange).
    pub(crate) fn before_frame_nodes(&self, loads: &[NodeLoad]) -> Vec<bool> {
        (NodeId::all(self.tree.nodes.len()))
            .map(|k| {
                let node = &self.tree.nodes[k];
                node.children.is_empty()
                    && node.invariant_under_joint()
                    && !loads.iter().any(|l| l.node == k)
            })
            .collect()
    }

    /// Per node, the products `ωᵢ ωⱼ` its `U` matrix computes anyway (for its first moment
    /// and its children's origins), which the gyroscopic term may share.
    fn shared_products(
        &self,
        composites: &[(f64, [f64; 3], CM3)],
        folded: &[bool],
    ) -> Vec<[bool; 6]> {
        let nodes = &self.tree.nodes;
        (NodeId::all(nodes.len()))
            .map(|k| {
                let node = &nodes[k];
                let mut used = spatial::products_of_u(composites[k.index()].1);
                for &c in node.children.iter().filter(|c| !folded[c.index()]) {
                    let child = &nodes[c];
                    let r = match child.kind {
                        JointKind::Revolute => child.before.p,
                        JointKind::Prismatic => [1.0; 3],
                    };
                    let more = spatial::products_of_u(r);
                    for (u, m) in used.iter_mut().zip(more) {
                        *u |= m;
                    }
                }
                used
            })
            .collect()
    }

    /// Coulomb friction `positive` for a positive rate, `−negative` for a negative one.
    pub fn coulomb(&mut self, rate: ExprId, positive: f64, negative: f64) -> ExprId {
        let s = self.g.call(Func::Sign, rate);
        let odd = self.g.scale(0.5 * (positive + negative), s);
        if positive == negative {
            return odd;
        }
        let s2 = self.g.mul(s, s);
        let even = self.g.scale(0.5 * (positive - negative), s2);
        self.g.add(odd, even)
    }

    /// What the elements on coordinate `i` add to its drive.
    pub(crate) fn element_terms(&mut self, i: CoordinateId) -> ExprId {
        let model = self.model;
        let (q, qd, qdd) = (self.q[i], self.qd[i], self.qdd[i]);
        let mut terms = Vec::new();
        for s in model.springs.iter().filter(|s| s.coordinate == i) {
            let rest = self.g.cst(s.rest);
            let d = self.g.sub(q, rest);
            terms.push(self.g.scale(s.stiffness, d));
        }
        for d in model.dampers.iter().filter(|d| d.coordinate == i) {
            terms.push(self.g.scale(d.coefficient, qd));
        }
        for f in model.frictions.iter().filter(|f| f.coordinate == i) {
            terms.push(self.coulomb(qd, f.positive, f.negative));
        }
        for r in model.rotors.iter().filter(|r| r.coordinate == i) {
            let g2 = r.ratio * r.ratio;
            terms.push(self.g.scale(g2 * r.inertia, qdd));
            terms.push(self.g.scale(g2 * r.viscous, qd));
            let ga = r.ratio.abs();
            terms.push(self.coulomb(qd, ga * r.coulomb_positive, ga * r.coulomb_negative));
        }
        self.g.sum(terms)
    }
}
