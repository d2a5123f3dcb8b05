//! The three-parallel solver: closed-form IK for 6R arms whose axes 2, 3, 4 are parallel
//! (the Universal Robots layout), one straight-line program per configuration.
//!
//! - [`geometry`]: which arms it fits (every failing condition, and by how much), their
//!   constants;
//! - [`derive`](mod@derive): one configuration's solution chain (three root signs), the free angles;
//! - [`configs`]: what shoulder left/right, elbow up/down, wrist flip mean.
//!
//! The programs have the interface of the spherical-wrist solver's (a pose and the hint in,
//! a [`kidym_runtime::ik::ClosedForm`] out), with two hint inputs: the previous values of
//! joints 1 and 6, which fix them where they are free.

pub mod configs;
pub mod derive;
pub mod geometry;

use super::derive::quaternion_matrix;
use super::{Ik, IkPrograms, POSE, assign_signs, internal, name_outputs, points_program};
use crate::mech::spatial::V3;
use crate::mech::tree::JointTree;
use crate::model::{Diagnostic, IkSpec, Model, Shoulder, Solver};
use crate::sym::{ExprId, Graph, VarId};
use geometry::Arm;

/// The names of the hint inputs: the previous angles of joints 1 and 6.
pub const HINTS: [&str; 2] = ["hint1", "hint6"];

/// Derives the IK programs of a three-parallel arm.
pub fn derive_programs(
    model: &Model,
    tree: &JointTree,
    spec: &IkSpec,
) -> Result<IkPrograms, Vec<Diagnostic>> {
    let arm = Arm::new(model, tree, spec).map_err(|f| Arm::diagnostics(spec, f))?;
    let zero_side = configs::classify(&arm, &[0.0; 6])
        .0
        .unwrap_or(Shoulder::Right);
    let (names, signs) = assign_signs(spec, configs::sign_map(&arm), zero_side)?;
    let mut g = Graph::new();
    let pv: Vec<ExprId> = POSE.iter().map(|n| g.var(n)).collect();
    let rt = quaternion_matrix(&mut g, [pv[3], pv[4], pv[5], pv[6]]);
    let pt: V3 = [pv[0], pv[1], pv[2]];
    let hint_angles = |g: &mut Graph, names: [&str; 2]| {
        let h = names.map(|n| g.var(n));
        [g.scale(arm.scale[0], h[0]), g.scale(arm.scale[5], h[1])]
    };
    let hints = hint_angles(&mut g, HINTS);
    let inputs: Vec<VarId> = POSE
        .iter()
        .chain(HINTS.iter())
        .map(|n| g.var_id(n).expect("declared"))
        .collect();
    let mut configurations = Vec::new();
    for (name, s) in names.iter().zip(&signs) {
        let sol = derive::solve(&mut g, &arm, &rt, pt, hints, *s);
        let outputs = raw_outputs(&arm, &sol);
        name_outputs(&mut g, model, &outputs, "");
        let program = g
            .lower(&format!("ik_{name}"), &inputs, &outputs)
            .map_err(internal)?;
        configurations.push(program);
    }
    let mut all = Vec::new();
    let mut all_names: Vec<String> = POSE.iter().map(|n| n.to_string()).collect();
    for (c, s) in signs.iter().enumerate() {
        let hn = HINTS.map(|h| format!("{h}_{c}"));
        let h = hint_angles(&mut g, [hn[0].as_str(), hn[1].as_str()]);
        all_names.extend(hn);
        let sol = derive::solve(&mut g, &arm, &rt, pt, h, *s);
        let outputs = raw_outputs(&arm, &sol);
        name_outputs(&mut g, model, &outputs, &format!("_{}", names[c]));
        all.extend_from_slice(&outputs);
    }
    let all_inputs: Vec<VarId> = all_names
        .iter()
        .map(|n| g.var_id(n).expect("declared"))
        .collect();
    let all = g.lower("ik_all", &all_inputs, &all).map_err(internal)?;
    let points = points_program(model, tree, spec)?;
    Ok(IkPrograms {
        ik: Ik {
            solver: Solver::ThreeParallel,
            arm: None,
            hints: vec![arm.coordinates[0], arm.coordinates[5]],
            names,
            signs,
            refine: false,
        },
        configurations,
        all,
        points,
    })
}

/// q in coordinate order, then the six margins.
fn raw_outputs(arm: &Arm, sol: &derive::Solution) -> Vec<ExprId> {
    let mut q = sol.q;
    for (i, &c) in arm.coordinates.iter().enumerate() {
        q[c] = sol.q[i];
    }
    q.iter().chain(sol.status.iter()).copied().collect()
}
