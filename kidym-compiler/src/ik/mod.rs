//! Analytic inverse kinematics, derived from the model: one closed-form function per
//! configuration.
//!
//! - [`geometry`]: which arms the spherical-wrist solver fits, and their constants;
//! - [`subproblems`]: the geometric subproblems, symbolically;
//! - [`derive`](mod@derive): the solution chain for one configuration (three root signs);
//! - [`configs`]: what the signs are called (shoulder, elbow, wrist);
//! - [`points`]: the tool pose from three of its points; matrix → quaternion;
//! - [`three_parallel`]: the second family (axes 2, 3, 4 parallel: the UR layout);
//! - [`family`]: which solver a model gets (`solver = "auto"`: the first family that fits);
//! - `rates`, `rates_jet` (tests only): symbolic time derivatives of `ik_all`, an
//!   experiment measured against the jets (docs/generated-code.md).
//!
//! [`derive_programs`] produces the programs the function catalogue
//! ([`crate::catalogue`]) turns into `ik_<configuration>` for each configuration, `ik_all`
//! computing every configuration at once (sharing what they share), and
//! `tool_pose_from_points` when `[ik] points` are given.

pub mod configs;
pub mod derive;
pub mod family;
pub mod geometry;
pub mod points;
#[cfg(test)]
mod rates;
#[cfg(test)]
mod rates_jet;
pub mod subproblems;
pub mod three_parallel;

use crate::ids::CoordinateId;
use crate::ids::{BodyId, PointId};
use crate::mech::spatial::V3;
use crate::mech::tree::JointTree;
use crate::model::{Diagnostic, Elbow, IkSpec, Model, Shoulder, Solver, Wrist};
use crate::sym::{ExprId, Graph, Program, VarId};
use derive::{Signs, solve};
use geometry::Arm;

/// The IK of a model: its programs and what the runtime needs to finish them.
#[derive(Clone, Debug, PartialEq)]
pub struct Ik {
    /// The family solved (never [`Solver::Auto`]: the one it chose).
    pub solver: Solver,
    /// The spherical-wrist arm's constants (`None` for another family).
    pub arm: Option<Arm>,
    /// The coordinates whose previous values (the hint) fix the free angles at
    /// singularities: joint 4's (spherical wrist); joints 1 and 6's (three parallel).
    pub hints: Vec<CoordinateId>,
    /// Names of the configurations, in order.
    pub names: Vec<String>,
    /// Root signs of each configuration.
    pub signs: Vec<Signs>,
    /// Whether solutions are refined by Newton's method (the wrist axes miss slightly).
    pub refine: bool,
}

impl Ik {
    /// For each configuration, the one with the same shoulder and elbow and the other wrist
    /// branch (where a motion through the wrist singularity continues).
    pub fn wrist_twins(&self) -> Vec<Option<usize>> {
        self.signs
            .iter()
            .map(|s| {
                self.signs.iter().position(|t| {
                    t.shoulder == s.shoulder && t.elbow == s.elbow && t.wrist == -s.wrist
                })
            })
            .collect()
    }

    /// The reach margin above which a pose is out of reach: rounding for an exact wrist;
    /// ten times the idealised arm's deviation ([`Arm::deviation`]) where Newton
    /// refinement corrects it.
    pub fn reach_tolerance(&self) -> f64 {
        if self.refine {
            let deviation = self.arm.as_ref().map_or(0.0, Arm::deviation);
            (10.0 * deviation).max(kidym_runtime::ik::REACH_TOLERANCE)
        } else {
            kidym_runtime::ik::REACH_TOLERANCE
        }
    }
}

/// The input names of the pose-based programs.
const POSE: [&str; 7] = ["x", "y", "z", "qw", "qx", "qy", "qz"];
/// The names of the free-angle hint inputs, by joint (chain order): joint 1's angle with
/// the wrist point on axis 1, joint 4's at the wrist singularity.
pub const HINT: [&str; 6] = ["hint1", "hint2", "hint3", "hint4", "hint5", "hint6"];

/// The IK programs of a model with `[ik]`.
#[derive(Clone, Debug, PartialEq)]
pub struct IkPrograms {
    /// The IK's constants and configurations.
    pub ik: Ik,
    /// One program per configuration, in the order of [`Ik::names`]: a pose and the hint
    /// coordinate in, a [`kidym_runtime::ik::ClosedForm`] out.
    pub configurations: Vec<Program>,
    /// Every configuration at once: a pose and one hint per configuration in, one
    /// closed form per configuration out.
    pub all: Program,
    /// The tool pose from the three `[ik] points` (a [`kidym_runtime::ik::PointsFit`]).
    pub points: Option<Program>,
}

/// Derives the IK programs of a model with `[ik]` (`None` without).
pub fn derive_programs(
    model: &Model,
    tree: &JointTree,
) -> Result<Option<IkPrograms>, Vec<Diagnostic>> {
    let Some(spec) = &model.ik else {
        return Ok(None);
    };
    if family::choose(model, tree, spec)? == Solver::ThreeParallel {
        return three_parallel::derive_programs(model, tree, spec).map(Some);
    }
    let (arm, names, signs) = spherical_setup(model, tree, spec)?;
    let refine = arm.needs_refinement();
    let hint_joints = hint_joints(&arm);
    let mut configurations = Vec::new();
    // Pose input: x, y, z, qw, qx, qy, qz, then the hints.
    let mut g = Graph::new();
    let pv: Vec<ExprId> = POSE.iter().map(|n| g.var(n)).collect();
    let free = free_angles(&mut g, &arm, &hint_joints, "");
    let rt = derive::quaternion_matrix(&mut g, [pv[3], pv[4], pv[5], pv[6]]);
    let pt: V3 = [pv[0], pv[1], pv[2]];
    let inputs: Vec<VarId> = POSE
        .iter()
        .copied()
        .chain(hint_joints.iter().map(|&j| HINT[j]))
        .map(|n| g.var_id(n).expect("declared"))
        .collect();
    for (name, s) in names.iter().zip(&signs) {
        let sol = solve(&mut g, &arm, &rt, pt, free, *s);
        let outputs = raw_outputs(&arm, &sol);
        name_outputs(&mut g, model, &outputs, "");
        let program = g
            .lower(&format!("ik_{name}"), &inputs, &outputs)
            .map_err(internal)?;
        configurations.push(program);
    }
    let (all_inputs, all) = all_outputs(&mut g, model, &arm, &names, &signs, &hint_joints);
    let all = g.lower("ik_all", &all_inputs, &all).map_err(internal)?;
    let points_program = points_program(model, tree, spec)?;
    Ok(Some(IkPrograms {
        ik: Ik {
            solver: Solver::SphericalWrist,
            hints: hint_joints.iter().map(|&j| arm.coordinates[j]).collect(),
            arm: Some(arm),
            names,
            signs,
            refine,
        },
        configurations,
        all,
        points: points_program,
    }))
}

/// The spherical-wrist arm of a model and its configurations' names and root signs.
fn spherical_setup(
    model: &Model,
    tree: &JointTree,
    spec: &IkSpec,
) -> Result<(Arm, Vec<String>, Vec<Signs>), Vec<Diagnostic>> {
    let arm = Arm::new(model, tree, spec)?;
    // The zero pose's shoulder side, for configurations that leave it open.
    let zero_side = configs::classify(&arm, &[0.0; 3])
        .0
        .unwrap_or(Shoulder::Right);
    let (names, signs) = assign_signs(spec, configs::sign_map(&arm), zero_side)?;
    Ok((arm, names, signs))
}

/// Every configuration at once, each with its own hint (its previous sample), built in
/// `g`: the inputs (the pose, then the hints) and the outputs (each configuration's
/// [`raw_outputs`], named).
fn all_outputs(
    g: &mut Graph,
    model: &Model,
    arm: &Arm,
    names: &[String],
    signs: &[Signs],
    hint_joints: &[usize],
) -> (Vec<VarId>, Vec<ExprId>) {
    let pv: Vec<ExprId> = POSE.iter().map(|n| g.var(n)).collect();
    let rt = derive::quaternion_matrix(g, [pv[3], pv[4], pv[5], pv[6]]);
    let pt: V3 = [pv[0], pv[1], pv[2]];
    let hint_names: Vec<String> = (0..names.len())
        .flat_map(|c| hint_joints.iter().map(move |&j| format!("{}_{c}", HINT[j])))
        .collect();
    let mut all = Vec::new();
    for (c, s) in signs.iter().enumerate() {
        let free = free_angles(g, arm, hint_joints, &format!("_{c}"));
        let sol = solve(g, arm, &rt, pt, free, *s);
        let outputs = raw_outputs(arm, &sol);
        name_outputs(g, model, &outputs, &format!("_{}", names[c]));
        all.extend_from_slice(&outputs);
    }
    let inputs: Vec<VarId> = POSE
        .iter()
        .map(|n| n.to_string())
        .chain(hint_names.iter().cloned())
        .map(|n| g.var_id(&n).expect("declared"))
        .collect();
    (inputs, all)
}

/// The joints (chain order) whose hint values the programs read: joint 1 where the
/// wrist point can lie on axis 1 ([`Arm::shoulder_free`]), and joint 4 (the wrist
/// singularity).
fn hint_joints(arm: &Arm) -> Vec<usize> {
    if arm.shoulder_free() {
        vec![0, 3]
    } else {
        vec![3]
    }
}

/// The free angles' hint inputs (`hint1`, `hint4`, with `suffix`), as joint angles.
fn free_angles(g: &mut Graph, arm: &Arm, joints: &[usize], suffix: &str) -> derive::Free {
    let mut angle = |j: usize| {
        let h = g.var(&format!("{}{suffix}", HINT[j]));
        g.scale(arm.scale[j], h)
    };
    derive::Free {
        shoulder: joints.contains(&0).then(|| angle(0)),
        wrist: angle(3),
    }
}

/// The program of `tool_pose_from_points`, where `[ik] points` are given (any solver).
fn points_program(
    model: &Model,
    tree: &JointTree,
    spec: &crate::model::IkSpec,
) -> Result<Option<Program>, Vec<Diagnostic>> {
    let Some(pts) = spec.points else {
        return Ok(None);
    };
    let mut g = Graph::new();
    let mut names_in = Vec::new();
    let mut world = Vec::new();
    for &p in &pts {
        let n = &model.points[p].name;
        let v: [ExprId; 3] = ["x", "y", "z"].map(|c| {
            names_in.push(format!("{n}_{c}"));
            g.var(&format!("{n}_{c}"))
        });
        world.push(v);
    }
    let tool_at = tree.bodies[spec.tool];
    let body = tool_points(model, tree, spec.tool, pts);
    for &p in &pts {
        if tree.bodies[model.points[p].body].node != tool_at.node {
            return Err(Diagnostic::new(format!("point `{}` does not move with the tool", model.points[p].name), spec.span.clone()).help("the three points of [ik] points are fixed in the tool or a body rigidly attached to it").into());
        }
    }
    let (r, p, status) = points::pose_from_points(&mut g, body, [world[0], world[1], world[2]]);
    let q = points::matrix_quaternion(&mut g, &r);
    let outputs = vec![
        p[0], p[1], p[2], q[0], q[1], q[2], q[3], status[0], status[1],
    ];
    let inputs: Vec<VarId> = names_in
        .iter()
        .map(|n| g.var_id(n).expect("declared"))
        .collect();
    let program = g
        .lower("tool_pose_from_points", &inputs, &outputs)
        .map_err(internal)?;
    Ok(Some(program))
}

/// Each `[configurations]` entry's root signs, from the family's map of (shoulder, elbow)
/// to root signs and the zero pose's shoulder side (for entries that leave it open); two
/// names for one solution are refused. Shared by both families.
pub(super) fn assign_signs(
    spec: &IkSpec,
    map: Result<[[(i8, i8); 2]; 2], String>,
    zero_side: Shoulder,
) -> Result<(Vec<String>, Vec<Signs>), Vec<Diagnostic>> {
    let map = map.map_err(|e| {
        Diagnostic::new(
            format!("cannot name the configurations: {e}"),
            spec.span.clone(),
        )
        .help("this is a bug in kidym or a degenerate arm; please report the model")
    })?;
    let mut names: Vec<String> = Vec::new();
    let mut signs: Vec<Signs> = Vec::new();
    for c in &spec.configurations {
        let sh = c.shoulder.unwrap_or(zero_side);
        let (s, e) = map[sh as usize][matches!(c.elbow, Elbow::Down) as usize];
        let sg = Signs {
            shoulder: s,
            elbow: e,
            wrist: if c.wrist == Wrist::Flip { 1 } else { -1 },
        };
        if let Some(k) = signs.iter().position(|x| *x == sg) {
            let open = if c.shoulder.is_none() {
                &c.name
            } else {
                &names[k]
            };
            return Err(Diagnostic::new(format!("configurations `{}` and `{}` are the same", names[k], c.name), spec.span.clone())
                .label("two names for one solution")
                .help(format!("`{open}` leaves the shoulder open, which means the zero pose's side ({zero_side:?}); give each configuration a different combination of shoulder, elbow and wrist")).into());
        }
        names.push(c.name.clone());
        signs.push(sg);
    }
    Ok((names, signs))
}

/// q in coordinate order, then the six margins.
fn raw_outputs(arm: &Arm, sol: &derive::Solution) -> Vec<ExprId> {
    let mut q = sol.q;
    for (i, &c) in arm.coordinates.iter().enumerate() {
        q[c] = sol.q[i];
    }
    q.iter().chain(sol.status.iter()).copied().collect()
}

/// Names a configuration's outputs after the coordinates and boundaries (`q1`, ...,
/// `excess_elbow`, `spread_wrist`), with `suffix` (the configuration, in `ik_all`).
fn name_outputs(g: &mut Graph, model: &Model, outputs: &[ExprId], suffix: &str) {
    let boundaries = ["shoulder", "elbow", "wrist"];
    let names = (model.coordinates.iter().map(|c| c.name.clone()))
        .chain(boundaries.iter().map(|b| format!("excess_{b}")))
        .chain(boundaries.iter().map(|b| format!("spread_{b}")));
    for (&e, name) in outputs.iter().zip(names) {
        g.rename(e, format!("{name}{suffix}"));
    }
}

fn internal(e: crate::sym::lower::MissingInput) -> Diagnostic {
    Diagnostic::whole_file(format!(
        "internal error: an IK program depends on `{}`",
        e.0
    ))
    .help("this is a bug in kidym; please report it with the model file")
}

/// The coordinates, in the tool body's frame, of the points `pts` (fixed to the tool's link).
pub fn tool_points(
    model: &Model,
    tree: &JointTree,
    tool: BodyId,
    pts: [PointId; 3],
) -> [[f64; 3]; 3] {
    let tool_at = tree.bodies[tool];
    pts.map(|p| {
        let pt = &model.points[p];
        // the point in its link's frame, then in the tool frame (same link)
        let in_node = tree.bodies[pt.body].offset.apply(pt.at);
        tool_at.offset.inverse_apply(in_node)
    })
}
