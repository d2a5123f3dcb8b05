//! `ik_all` with its time derivatives taken symbolically: the closed forms' joint values
//! differentiated along the pose's motion ([`Graph::directional_all`]) at compile time,
//! hash-consed and folded with the values, instead of evaluated on jets at run time.
//!
//! The pose inputs `x, y, z, qw, qx, qy, qz` get a rate (`x_v`, ...) and an acceleration
//! (`x_a`, ...) each; the hints are constants along the motion (as the jets' `ik_all`
//! takes them). The quaternion's normalisation is part of the closed forms, so its
//! derivative is too.

use super::{POSE, all_outputs, family, hint_joints, spherical_setup};
use crate::mech::tree::JointTree;
use crate::model::{Diagnostic, Model, Solver};
use crate::sym::{ExprId, Graph, Program, VarId};
use std::collections::HashMap;

/// How many outputs a configuration has in `ik_all`: six joint values, three excesses,
/// three spreads.
const PER_CONFIGURATION: usize = 12;

/// The program `ik_all_rates`: inputs the pose, its rates, its accelerations, then the
/// hints; outputs `ik_all`'s (each configuration's q, excess, spread), then every
/// configuration's six joint rates, then their six accelerations. `None` for a model
/// without a spherical-wrist IK.
pub fn all_with_rates(model: &Model, tree: &JointTree) -> Result<Option<Program>, Vec<Diagnostic>> {
    build(model, tree, true)
}

/// [`all_with_rates`], or with `second_order` false the joint rates only (no second
/// derivatives): what the first derivatives cost alone.
pub fn build(
    model: &Model,
    tree: &JointTree,
    second_order: bool,
) -> Result<Option<Program>, Vec<Diagnostic>> {
    let Some(spec) = &model.ik else {
        return Ok(None);
    };
    if family::choose(model, tree, spec)? != Solver::SphericalWrist {
        return Ok(None);
    }
    let (arm, names, signs) = spherical_setup(model, tree, spec)?;
    let hints = hint_joints(&arm);
    let mut g = Graph::new();
    let (inputs, values) = all_outputs(&mut g, model, &arm, &names, &signs, &hints);
    let (rates, accelerations, first, second) = seeds(&mut g);
    let q: Vec<ExprId> = values
        .chunks(PER_CONFIGURATION)
        .flat_map(|c| c[..6].to_vec())
        .collect();
    let qd = g.directional_all(&q, &first);
    let qdd = if second_order {
        g.directional_all(&qd, &second)
    } else {
        Vec::new()
    };
    let (pose, hint_inputs) = inputs.split_at(POSE.len());
    let all_inputs: Vec<VarId> = (pose.iter().chain(&rates).chain(&accelerations))
        .chain(hint_inputs)
        .copied()
        .collect();
    let outputs: Vec<ExprId> = values.iter().chain(&qd).chain(&qdd).copied().collect();
    let program = g
        .lower("ik_all_rates", &all_inputs, &outputs)
        .map_err(super::internal)?;
    Ok(Some(program))
}

/// The pose's rate and acceleration variables, and the seeds of the first (pose → rate)
/// and second (also rate → acceleration) time derivatives.
#[allow(clippy::type_complexity)]
fn seeds(
    g: &mut Graph,
) -> (
    Vec<VarId>,
    Vec<VarId>,
    HashMap<VarId, ExprId>,
    HashMap<VarId, ExprId>,
) {
    let (mut rates, mut accelerations) = (Vec::new(), Vec::new());
    let (mut first, mut second) = (HashMap::new(), HashMap::new());
    for n in POSE {
        let v = g.var_id(n).expect("declared");
        let r = g.var(&format!("{n}_v"));
        let a = g.var(&format!("{n}_a"));
        let (rv, av) = (
            g.var_id(&format!("{n}_v")).expect("declared"),
            g.var_id(&format!("{n}_a")).expect("declared"),
        );
        first.insert(v, r);
        second.insert(v, r);
        second.insert(rv, a);
        rates.push(rv);
        accelerations.push(av);
    }
    (rates, accelerations, first, second)
}

#[cfg(test)]
#[path = "rates_tests.rs"]
mod tests;
