//! The joint tree: the model's bodies regrouped around its joints.
//!
//! Each joint (one per coordinate) starts a *node*: the frame right after its elementary
//! transform. Everything between two joints is constant and folded into one [`Iso`]; every
//! body is rigidly attached to the last joint above it, and the mass properties of all bodies
//! attached to one node are combined into one composite at compile time. The recursive
//! Newton–Euler pass then runs over nodes only — one per degree of freedom, plus one per
//! mimic joint (a body with `mimic = true`, whose node moves with another joint's
//! coordinate) — whatever the number of bodies or elementary transforms in the file.

use super::spatial::{CM3, Iso};
use crate::ids::{CoordinateId, NodeId};
use crate::model::{JointKind, Model, StepKind};

/// One joint and the composite rigid body that moves with it.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// The coordinate of the joint.
    pub coordinate: CoordinateId,
    /// The parent node (`None`: the absolute frame).
    pub parent: Option<NodeId>,
    /// Constant transform from the parent node's frame to the frame just before the joint
    /// (including the joint's constant offset).
    pub before: Iso,
    /// Unit joint axis, the same in the frames before and after the joint.
    pub axis: [f64; 3],
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The joint amount is `scale · q` (after the offset in `before`).
    pub scale: f64,
    /// Composite mass, kg.
    pub mass: f64,
    /// Composite first moment `m c` in the node frame, kg·m.
    pub first_moment: [f64; 3],
    /// Composite inertia about the node origin, node frame, kg·m².
    pub inertia: CM3,
    /// Child nodes.
    pub children: Vec<NodeId>,
}

/// Where a body (or anything fixed in it) sits: a node frame and a constant offset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attachment {
    /// The node the body moves with (`None`: fixed to the absolute frame).
    pub node: Option<NodeId>,
    /// Body frame relative to the node frame.
    pub offset: Iso,
}

/// The joint tree of a model.
#[derive(Clone, Debug, PartialEq)]
pub struct JointTree {
    /// Nodes, parents before children.
    pub nodes: Vec<Node>,
    /// The node of each coordinate (`None` only for a coordinate without a joint, which
    /// validation refuses).
    pub node_of: Vec<Option<NodeId>>,
    /// The attachment of each body.
    pub bodies: Vec<Attachment>,
}

impl JointTree {
    /// Builds the tree of a validated model.
    pub fn new(model: &Model) -> Self {
        let mut nodes: Vec<Node> = Vec::new();
        let mut node_of = vec![None; model.dof()];
        let mut bodies: Vec<Attachment> = Vec::new();
        for body in &model.bodies {
            let mut at = match body.parent {
                Some(p) => bodies[p],
                None => Attachment {
                    node: None,
                    offset: Iso::IDENTITY,
                },
            };
            for step in &body.frame {
                let constant = |v: f64| match step.motion {
                    StepKind::Shift => Iso::shift(step.axis, v),
                    StepKind::Rotate => Iso::rotation(step.axis, v),
                };
                at.offset = at.offset.then(&constant(step.value.offset));
                if let Some(c) = step.value.coordinate {
                    let k = NodeId::new(nodes.len());
                    nodes.push(Node {
                        coordinate: c,
                        parent: at.node,
                        before: at.offset,
                        axis: step.axis,
                        kind: match step.motion {
                            StepKind::Shift => JointKind::Prismatic,
                            StepKind::Rotate => JointKind::Revolute,
                        },
                        scale: step.value.scale,
                        mass: 0.0,
                        first_moment: [0.0; 3],
                        inertia: [[0.0; 3]; 3],
                        children: Vec::new(),
                    });
                    if let Some(p) = at.node {
                        nodes[p].children.push(k);
                    }
                    // a mimic's node moves with the coordinate; the coordinate's own is the leader's
                    if !body.mimic {
                        node_of[c] = Some(k);
                    }
                    at = Attachment {
                        node: Some(k),
                        offset: Iso::IDENTITY,
                    };
                }
            }
            bodies.push(at);
            if let Some(k) = at.node {
                add_mass(
                    &mut nodes[k],
                    &at.offset,
                    body.mass,
                    body.center,
                    &body.inertia,
                );
            }
        }
        JointTree {
            nodes,
            node_of,
            bodies,
        }
    }
}

/// Adds a body's mass properties, given in a frame `offset` from the node, to the node.
fn add_mass(node: &mut Node, offset: &Iso, m: f64, center: [f64; 3], central: &CM3) {
    let c = offset.apply(center);
    let r = &offset.r;
    // R J Rᵀ, then the parallel-axis term m (|c|² E − c cᵀ).
    let c2: f64 = c.iter().map(|x| x * x).sum();
    for i in 0..3 {
        for j in 0..3 {
            let mut rot = 0.0;
            for k in 0..3 {
                for l in 0..3 {
                    rot += r[i][k] * central[k][l] * r[j][l];
                }
            }
            let shift = m * (if i == j { c2 } else { 0.0 } - c[i] * c[j]);
            node.inertia[i][j] += rot + shift;
        }
        node.first_moment[i] += m * c[i];
    }
    node.mass += m;
}

impl Node {
    /// Whether the node's own composite is unchanged by its joint's rotation: a revolute
    /// joint about a principal axis `e_k`, the first moment on that axis and the inertia
    /// `a E + b e_k e_kᵀ` (the two moments across the axis equal, no products of inertia).
    /// Checked exactly, so that using it changes no value: such a body's wrench is the same
    /// computed in the frame before the joint, where its joint's rotation is not needed.
    pub fn invariant_under_joint(&self) -> bool {
        if self.kind != JointKind::Revolute {
            return false;
        }
        let Some(k) = (0..3).find(|&k| self.axis[k] == 1.0) else {
            return false;
        };
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let m = &self.inertia;
        self.first_moment[i] == 0.0
            && self.first_moment[j] == 0.0
            && m[i][j] == 0.0
            && m[i][k] == 0.0
            && m[j][k] == 0.0
            && m[i][i] == m[j][j]
    }
}

impl Node {
    /// The node's composite (mass, first moment, inertia about the origin) as if it were
    /// fixed in its parent's frame at its joint's zero, in that frame: moved by the constant
    /// transform [`Node::before`]. With `y = p + R x` for a point `x` of the node,
    /// `Σ m (|y|² E − y yᵀ) = R I Rᵀ + m (|p|² E − p pᵀ) + 2 (p·c) E − (p cᵀ + c pᵀ)`,
    /// `c = R h`.
    pub fn composite_in_parent(&self) -> (f64, [f64; 3], CM3) {
        let (r, p, m) = (&self.before.r, self.before.p, self.mass);
        let c = crate::geom::mat_vec(r, self.first_moment);
        let p2: f64 = p.iter().map(|x| x * x).sum();
        let pc: f64 = (0..3).map(|i| p[i] * c[i]).sum();
        let mut inertia = [[0.0; 3]; 3];
        for (i, row) in inertia.iter_mut().enumerate() {
            for (j, out) in row.iter_mut().enumerate() {
                let mut rot = 0.0;
                for k in 0..3 {
                    for l in 0..3 {
                        rot += r[i][k] * self.inertia[k][l] * r[j][l];
                    }
                }
                let diag = if i == j { m * p2 + 2.0 * pc } else { 0.0 };
                *out = rot + diag - m * p[i] * p[j] - (p[i] * c[j] + c[i] * p[j]);
            }
        }
        let h = [0, 1, 2].map(|i| m * p[i] + c[i]);
        (m, h, inertia)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node(axis: [f64; 3], h: [f64; 3], inertia: CM3) -> Node {
        Node {
            coordinate: CoordinateId::new(0),
            parent: None,
            before: Iso::IDENTITY,
            axis,
            kind: JointKind::Revolute,
            scale: 1.0,
            mass: 1.0,
            first_moment: h,
            inertia,
            children: Vec::new(),
        }
    }

    #[test]
    fn only_axisymmetric_bodies_are_invariant_under_their_joint() {
        let sym = [[2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(node([0.0, 0.0, 1.0], [0.0, 0.0, 0.3], sym).invariant_under_joint());
        // centre of mass off the axis
        assert!(!node([0.0, 0.0, 1.0], [0.1, 0.0, 0.3], sym).invariant_under_joint());
        // the same inertia about x: the moments across x (2 and 1) differ
        assert!(!node([1.0, 0.0, 0.0], [0.0; 3], sym).invariant_under_joint());
        let mut skew = sym;
        skew[0][1] = 0.1;
        skew[1][0] = 0.1;
        assert!(!node([0.0, 0.0, 1.0], [0.0; 3], skew).invariant_under_joint());
        let mut prismatic = node([0.0, 0.0, 1.0], [0.0; 3], sym);
        prismatic.kind = JointKind::Prismatic;
        assert!(!prismatic.invariant_under_joint());
    }
    /// The composite moved into the parent frame equals the bodies' own mass properties
    /// added there directly (`add_mass` through the same transform).
    #[test]
    fn composite_in_parent_matches_adding_the_body_there() {
        let central = [[0.3, 0.01, -0.02], [0.01, 0.5, 0.03], [-0.02, 0.03, 0.4]];
        let (m, center) = (2.5, [0.1, -0.2, 0.3]);
        let before = Iso::rotation([1.0, 0.0, 0.0], 0.7).then(&Iso::shift([0.0, 1.0, 0.0], 0.4));
        let mut child = node([0.0, 0.0, 1.0], [0.0; 3], [[0.0; 3]; 3]);
        child.mass = 0.0;
        add_mass(&mut child, &Iso::IDENTITY, m, center, &central);
        child.before = before;
        let mut direct = node([0.0, 0.0, 1.0], [0.0; 3], [[0.0; 3]; 3]);
        direct.mass = 0.0;
        add_mass(&mut direct, &before, m, center, &central);
        let (mm, h, inertia) = child.composite_in_parent();
        assert!((mm - direct.mass).abs() < 1e-15);
        for i in 0..3 {
            assert!((h[i] - direct.first_moment[i]).abs() < 1e-14, "{h:?}");
            for j in 0..3 {
                assert!(
                    (inertia[i][j] - direct.inertia[i][j]).abs() < 1e-14,
                    "{inertia:?}"
                );
            }
        }
    }
}
