//! Mechanics derived from a model, as expressions in one graph.
//!
//! [`Mechanics`] owns the [`Graph`] and the model's variables (coordinates `q`, rates `q_v`,
//! accelerations `q_a`, time `t`) and derives, on demand:
//!
//! - [`kinematics`]: poses of every body frame and named point, body twists and
//!   accelerations (by symbolic time derivatives of the poses);
//! - [`dynamics`]: inverse dynamics by a symbolic recursive Newton–Euler pass over the
//!   [`tree::JointTree`], plus springs, dampers, friction, rotors and given forces (next
//!   to a revolute root, `shoulder.rs`: the moments the root reads along its axis only);
//! - [`energy`]: kinetic and potential energy, dissipated and external power;
//! - [`mass_matrix`]: the mass matrix by the composite-rigid-body algorithm, gravity and bias
//!   vectors, the Coriolis matrix;
//! - [`coriolis`]: the Coriolis matrix, by a recursion over the tree or from the Christoffel
//!   symbols of the mass matrix;
//! - [`forward`]: forward dynamics through a straight-line factorisation of the mass matrix
//!   or by the articulated-body algorithm ([`aba`]).
//!
//! The joint frames are built once and shared by everything else.

pub mod aba;
pub mod choice;
pub mod coriolis;
pub mod dynamics;
pub mod energy;
pub mod forward;
pub mod kinematics;
pub mod mass_matrix;
mod shoulder;
pub mod spatial;
pub mod spatial6;
pub mod tree;

use crate::ids::NodeId;
use crate::model::{JointKind, Model};
use crate::sym::{ExprId, Graph, VarId};
use spatial::{M3, Q4, V3};
use tree::JointTree;

/// The symbolic state of a model: graph, variables and joint frames.
pub struct Mechanics<'m> {
    /// The model.
    pub model: &'m Model,
    /// The expression graph everything is built in.
    pub g: Graph,
    /// The joint tree.
    pub tree: JointTree,
    /// Coordinates.
    pub q: Vec<ExprId>,
    /// Rates.
    pub qd: Vec<ExprId>,
    /// Accelerations.
    pub qdd: Vec<ExprId>,
    /// Time.
    pub t: ExprId,
    /// The drive values `τ` of forward dynamics, created on first use (see
    /// [`Mechanics::tau_vars`]).
    pub tau: Vec<ExprId>,
    /// Per node: rotation from node frame to parent node frame, and the node origin in the
    /// parent node frame.
    joints: Vec<(M3, V3)>,
    /// Per node, built on first use: orientation and origin in the absolute frame.
    world: Vec<Option<(M3, V3, Q4)>>,
}

impl<'m> Mechanics<'m> {
    /// Sets up the variables and joint frames of `model`.
    pub fn new(model: &'m Model) -> Self {
        let mut g = Graph::new();
        let names: Vec<&str> = model.coordinates.iter().map(|c| c.name.as_str()).collect();
        let q: Vec<ExprId> = names.iter().map(|n| g.var(n)).collect();
        let qd: Vec<ExprId> = names.iter().map(|n| g.var(&format!("{n}_v"))).collect();
        let qdd: Vec<ExprId> = names.iter().map(|n| g.var(&format!("{n}_a"))).collect();
        let t = g.var("t");
        let tree = JointTree::new(model);
        let mut m = Mechanics {
            model,
            g,
            tree,
            q,
            qd,
            qdd,
            t,
            tau: Vec::new(),
            joints: Vec::new(),
            world: Vec::new(),
        };
        for k in NodeId::all(m.tree.nodes.len()) {
            let j = m.joint_frame(k);
            m.joints.push(j);
        }
        m.world = vec![None; m.tree.nodes.len()];
        m
    }

    /// The variables of `q`, in order.
    pub fn q_vars(&self) -> Vec<VarId> {
        self.vars(&self.q)
    }

    /// The variables of `q̇`, in order.
    pub fn qd_vars(&self) -> Vec<VarId> {
        self.vars(&self.qd)
    }

    /// The variables of `q̈`, in order.
    pub fn qdd_vars(&self) -> Vec<VarId> {
        self.vars(&self.qdd)
    }

    /// The variables of the drive values `τ`, in coordinate order, created on first use —
    /// after every other variable, so the functions without them are built as before. Each
    /// is `<coordinate>_tau`, with `_` appended until it names no other variable (a
    /// coordinate may itself be called `q1_tau`).
    pub fn tau_vars(&mut self) -> Vec<VarId> {
        if self.tau.len() != self.q.len() {
            let model = self.model;
            self.tau = (model.coordinates.iter())
                .map(|c| {
                    let mut name = format!("{}_tau", c.name);
                    while self.g.var_id(&name).is_some() {
                        name.push('_');
                    }
                    self.g.var(&name)
                })
                .collect();
        }
        self.vars(&self.tau)
    }

    /// The variable of `t`.
    pub fn t_var(&self) -> VarId {
        self.vars(&[self.t])[0]
    }

    fn vars(&self, ids: &[ExprId]) -> Vec<VarId> {
        ids.iter()
            .map(|&e| match self.g.node(e) {
                crate::sym::Node::Var(v) => v,
                other => unreachable!("input nodes are variables, found {other:?}"),
            })
            .collect()
    }

    /// The joint amount `scale · q` of node `k` and its first two time derivatives.
    pub fn joint_amount(&mut self, k: NodeId) -> (ExprId, ExprId, ExprId) {
        let n = &self.tree.nodes[k];
        let (c, s) = (n.coordinate, n.scale);
        let a = self.g.scale(s, self.q[c]);
        let v = self.g.scale(s, self.qd[c]);
        let w = self.g.scale(s, self.qdd[c]);
        (a, v, w)
    }

    /// Rotation node → parent node and node origin in the parent node frame.
    fn joint_frame(&mut self, k: NodeId) -> (M3, V3) {
        let (amount, _, _) = self.joint_amount(k);
        let n = self.tree.nodes[k].clone();
        let g = &mut self.g;
        match n.kind {
            JointKind::Revolute => {
                let c = g.cos(amount);
                let s = g.sin(amount);
                let rot = spatial::rotation(g, n.axis, c, s);
                let r = spatial::cmm(g, &n.before.r, &rot);
                (r, spatial::vconst(g, n.before.p))
            }
            JointKind::Prismatic => {
                let r = spatial::mconst(g, &n.before.r);
                let along = spatial::vconst_mul(g, amount, n.before.rotate(n.axis));
                let p = spatial::vconst(g, n.before.p);
                (r, spatial::vadd(g, p, along))
            }
        }
    }

    /// Rotation and origin of node `k` relative to its parent node.
    pub fn joint(&self, k: NodeId) -> (M3, V3) {
        self.joints[k]
    }

    /// Orientation (matrix and quaternion) and origin of node `k` in the absolute frame.
    pub fn world_frame(&mut self, k: NodeId) -> (M3, V3, Q4) {
        if let Some(w) = self.world[k] {
            return w;
        }
        let (r, p) = self.joints[k];
        let n = self.tree.nodes[k].clone();
        let (pr, pp, pq) = match n.parent {
            Some(parent) => self.world_frame(parent),
            None => {
                let g = &mut self.g;
                let e = spatial::mconst(g, &spatial::Iso::IDENTITY.r);
                (
                    e,
                    spatial::zero3(g),
                    spatial::qconst(g, [1.0, 0.0, 0.0, 0.0]),
                )
            }
        };
        let (amount, _, _) = self.joint_amount(k);
        let g = &mut self.g;
        let wr = spatial::mm(g, &pr, &r);
        let rp = spatial::mv(g, &pr, p);
        let wp = spatial::vadd(g, pp, rp);
        let before = spatial::qconst(g, n.before.q);
        let q1 = spatial::qmul(g, pq, before);
        let wq = match n.kind {
            JointKind::Revolute => {
                let half = g.scale(0.5, amount);
                let (c, s) = (g.cos(half), g.sin(half));
                let u = spatial::vconst_mul(g, s, n.axis);
                spatial::qmul(g, q1, [c, u[0], u[1], u[2]])
            }
            JointKind::Prismatic => q1,
        };
        self.world[k] = Some((wr, wp, wq));
        (wr, wp, wq)
    }
}
