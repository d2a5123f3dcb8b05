//! An experiment (test-only; docs/generated-code.md reports it): `ik_all` with its time
//! derivatives taken symbolically at compile time — the closed forms' joint values
//! differentiated along the pose's motion, hash-consed and folded with the values —
//! instead of evaluated on jets at run time. Measured, it is not worth a generated
//! function: see the counts in `rates_tests.rs`.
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

/// How the derivatives are built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// The joint rates only: [`Graph::directional_all`] once.
    RatesOnly,
    /// Rates and accelerations: [`Graph::directional_all`] of the values, then of the rates.
    Directional,
    /// Rates and accelerations in one pass by the jets' formulas
    /// ([`super::rates_jet::jet_parts`]).
    JetFormulas,
}

/// The program `ik_all_rates`, its derivatives built as `variant` says: inputs the pose,
/// its rates, its accelerations, then the hints; outputs `ik_all`'s (each configuration's
/// q, excess, spread), then every configuration's six joint rates, then (but for
/// [`Variant::RatesOnly`]) their six accelerations. `None` for a model without a
/// spherical-wrist IK.
pub fn build(
    model: &Model,
    tree: &JointTree,
    variant: Variant,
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
    let Seeds {
        rates,
        accelerations,
        first,
        second,
        accel,
    } = seeds(&mut g);
    let q: Vec<ExprId> = values
        .chunks(PER_CONFIGURATION)
        .flat_map(|c| c[..6].to_vec())
        .collect();
    let (qd, qdd) = match variant {
        Variant::RatesOnly => (g.directional_all(&q, &first), Vec::new()),
        Variant::Directional => {
            let qd = g.directional_all(&q, &first);
            let qdd = g.directional_all(&qd, &second);
            (qd, qdd)
        }
        Variant::JetFormulas => {
            let parts = super::rates_jet::jet_parts(&mut g, &q, &first, &accel)
                .expect("the IK builds no tan, asin, acos, atan, exp, ln or pow");
            parts.into_iter().unzip()
        }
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

/// The pose's rate and acceleration variables and the seeds of its time derivatives.
struct Seeds {
    /// `x_v`, ..., `qz_v`.
    rates: Vec<VarId>,
    /// `x_a`, ..., `qz_a`.
    accelerations: Vec<VarId>,
    /// The first time derivative's: pose → rate.
    first: HashMap<VarId, ExprId>,
    /// The second's, of expressions in the pose and its rates: pose → rate, rate →
    /// acceleration.
    second: HashMap<VarId, ExprId>,
    /// Pose → acceleration (the jets' second part).
    accel: HashMap<VarId, ExprId>,
}

fn seeds(g: &mut Graph) -> Seeds {
    let mut s = Seeds {
        rates: Vec::new(),
        accelerations: Vec::new(),
        first: HashMap::new(),
        second: HashMap::new(),
        accel: HashMap::new(),
    };
    for n in POSE {
        let v = g.var_id(n).expect("declared");
        let (rn, an) = (format!("{n}_v"), format!("{n}_a"));
        let (r, a) = (g.var(&rn), g.var(&an));
        let (rv, av) = (g.var_id(&rn), g.var_id(&an));
        let (rv, av) = (rv.expect("declared"), av.expect("declared"));
        s.first.insert(v, r);
        s.second.insert(v, r);
        s.second.insert(rv, a);
        s.accel.insert(v, a);
        s.rates.push(rv);
        s.accelerations.push(av);
    }
    s
}

#[cfg(test)]
#[path = "rates_tests.rs"]
mod tests;

#[cfg(test)]
#[path = "rates_harness.rs"]
mod harness;
