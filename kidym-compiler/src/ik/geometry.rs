//! The geometry an arm must have for the spherical-wrist solver, read off its joint tree.
//!
//! The family: six revolute joints in a chain; axes 1 and 2 not parallel; axes 2 and 3
//! parallel; axes 4, 5, 6 through one point, the wrist point W (Pieper's condition). Any
//! frame sequence, offsets and axis directions. Everything is checked at the zero pose; the
//! conditions then hold at every pose (each is kept by the joints' own rotations).

use crate::mech::spatial::Iso;
use crate::mech::tree::JointTree;
use crate::model::{Diagnostic, IkSpec, JointKind, Model};

/// The constants of an arm of the family, in the joint frames of [`JointTree`].
#[derive(Clone, Debug, PartialEq)]
pub struct Arm {
    /// Coordinate of joint i (chain order).
    pub coordinates: [usize; 6],
    /// Joint i turns by `scale[i] · q` (±1).
    pub scale: [f64; 6],
    /// Constant transform from joint i−1's frame to the frame just before joint i.
    pub before: [Iso; 6],
    /// Joint axes, in their own frames.
    pub axis: [[f64; 3]; 6],
    /// The tool body's frame in joint 6's frame.
    pub tool: Iso,
    /// The wrist point in joint 3's frame.
    pub w3: [f64; 3],
    /// The wrist point in joint 6's frame.
    pub w6: [f64; 3],
    /// Largest distance between two wrist axes at the zero pose, m (0 for an exact wrist).
    pub miss: f64,
    /// The absolute "up" used to name configurations: axis 1, pointing against gravity.
    pub up: [f64; 3],
}

/// Lines of the joint axes at the zero pose: (point, unit direction), absolute frame.
pub fn zero_pose_axes(tree: &JointTree) -> Vec<([f64; 3], [f64; 3])> {
    let mut frames: Vec<Iso> = Vec::new();
    let mut out = Vec::new();
    for n in &tree.nodes {
        let f = match n.parent {
            Some(p) => frames[p].then(&n.before),
            None => n.before,
        };
        out.push((f.p, f.rotate(n.axis)));
        frames.push(f);
    }
    out
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Distance between two lines (point, unit direction).
fn line_distance(a: ([f64; 3], [f64; 3]), b: ([f64; 3], [f64; 3])) -> f64 {
    let n = cross(a.1, b.1);
    let d = sub(b.0, a.0);
    if norm(n) < 1e-12 {
        norm(cross(d, a.1))
    } else {
        dot(d, n).abs() / norm(n)
    }
}

/// The point nearest (least squares) to three lines.
fn nearest_point(lines: &[([f64; 3], [f64; 3])]) -> [f64; 3] {
    // Σ (I − u uᵀ)(x − o) = 0
    let mut a = nalgebra::Matrix3::zeros();
    let mut b = nalgebra::Vector3::zeros();
    for (o, u) in lines {
        let u = nalgebra::Vector3::from(*u);
        let p = nalgebra::Matrix3::identity() - u * u.transpose();
        a += p;
        b += p * nalgebra::Vector3::from(*o);
    }
    let x = a.lu().solve(&b).unwrap_or_default();
    [x[0], x[1], x[2]]
}

impl Arm {
    /// Checks that the model belongs to the family and reads off its constants; the error
    /// says which condition fails and by how much.
    pub fn new(model: &Model, tree: &JointTree, spec: &IkSpec) -> Result<Arm, Diagnostic> {
        let fail = |msg: String, help: &str| {
            Err(Diagnostic::new(msg, spec.span.clone())
                .label("this solver does not fit the robot")
                .help(help.to_string()))
        };
        let family = "the spherical-wrist solver covers six revolute joints in a chain with axes 2 and 3 parallel and axes 4, 5, 6 through one point (PUMA, KUKA, ABB, Fanuc, Stäubli layouts)";
        if model.dof() != 6 {
            return fail(
                format!(
                    "the spherical-wrist solver needs 6 coordinates; the model has {}",
                    model.dof()
                ),
                family,
            );
        }
        let name = |i: usize| model.coordinates[tree.nodes[i].coordinate].name.clone();
        for (i, n) in tree.nodes.iter().enumerate() {
            if n.kind != JointKind::Revolute {
                return fail(
                    format!("joint {} (`{}`) is prismatic", i + 1, name(i)),
                    family,
                );
            }
            let want = if i == 0 { None } else { Some(i - 1) };
            if n.parent != want {
                let parent = n.parent.map_or("the base".to_string(), |p| {
                    format!("joint {} (`{}`)", p + 1, name(p))
                });
                return fail(
                    format!(
                        "the joints are not one chain: joint {} (`{}`) is carried by {parent}",
                        i + 1,
                        name(i)
                    ),
                    family,
                );
            }
            if n.scale.abs() != 1.0 {
                return fail(
                    format!("joint {} turns by {}·{}", i + 1, n.scale, name(i)),
                    "the solver needs each joint angle to be ±(its coordinate) plus a constant",
                );
            }
        }
        let tool_at = tree.bodies[spec.tool];
        if tool_at.node != Some(5) {
            return fail(
                format!(
                    "the tool body `{}` does not move with joint 6 (`{}`)",
                    model.bodies[spec.tool].name,
                    name(5)
                ),
                "[ik] tool names a body fixed to the last link",
            );
        }
        let axes = zero_pose_axes(tree);
        let angle = |a: usize, b: usize| norm(cross(axes[a].1, axes[b].1)).asin();
        if angle(0, 1) < 1e-9 {
            return fail("axes 1 and 2 are parallel".into(), family);
        }
        if angle(1, 2) > 1e-9 {
            return fail(
                format!(
                    "axes 2 and 3 are not parallel: they differ by {:.3e} rad at the zero pose",
                    angle(1, 2)
                ),
                family,
            );
        }
        for (a, b) in [(3, 4), (4, 5)] {
            if angle(a, b) < 1e-9 {
                return fail(format!("axes {} and {} are parallel", a + 1, b + 1), family);
            }
        }
        let mut miss: f64 = 0.0;
        let mut worst = (4, 6);
        for (a, b) in [(3, 4), (4, 5), (3, 5)] {
            let d = line_distance(axes[a], axes[b]);
            if d > miss {
                miss = d;
                worst = (a + 1, b + 1);
            }
        }
        let w = nearest_point(&axes[3..6]);
        let lengths = tree
            .nodes
            .iter()
            .map(|n| norm(n.before.p))
            .fold(0.0, f64::max)
            .max(1.0);
        if miss > spec.tolerance.max(1e-12 * lengths) {
            return fail(
                format!(
                    "axes {} and {} miss each other by {:.3e} m at the zero pose (tolerance {:.1e} m)",
                    worst.0, worst.1, miss, spec.tolerance
                ),
                "the three wrist axes must meet in one point; if they miss by a little, raise [ik] tolerance and the solution is refined by Newton's method",
            );
        }
        let mut frames: Vec<Iso> = Vec::new();
        for n in &tree.nodes {
            let f = match n.parent {
                Some(p) => frames[p].then(&n.before),
                None => n.before,
            };
            frames.push(f);
        }
        let local = |f: &Iso, p: [f64; 3]| {
            let d = sub(p, f.p);
            [0, 1, 2].map(|i| (0..3).map(|k| f.r[k][i] * d[k]).sum::<f64>())
        };
        let g = model.gravity;
        let a1 = axes[0].1;
        let up = if dot(a1, g) > 1e-9 * norm(g) {
            a1.map(|x| -x)
        } else {
            a1
        };
        Ok(Arm {
            coordinates: [0, 1, 2, 3, 4, 5].map(|i| tree.nodes[i].coordinate),
            scale: [0, 1, 2, 3, 4, 5].map(|i| tree.nodes[i].scale),
            before: [0, 1, 2, 3, 4, 5].map(|i| tree.nodes[i].before),
            axis: [0, 1, 2, 3, 4, 5].map(|i| tree.nodes[i].axis),
            tool: tool_at.offset,
            w3: local(&frames[2], w),
            w6: local(&frames[5], w),
            miss,
            up,
        })
    }

    /// Whether the wrist axes miss each other (the analytic solution is then refined).
    pub fn needs_refinement(&self) -> bool {
        self.miss > 1e-11
    }
}
