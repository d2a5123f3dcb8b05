//! Every entry of the catalogue paired with its derivation: mechanics, IK, motions.

use super::constants::Constants;
use super::table::{self, ArgGroup, CATALOGUE, Entry, Kind, Presence, Shape};
use crate::ids::BodyId;
use crate::ik::{self, Ik};
use crate::mech::Mechanics;
use crate::model::{Diagnostic, Model, MotionLaw};
use crate::motion;
use crate::sym::{ExprId, OpCount, Program, VarId};

/// One generated function: its catalogue entry, its name and documentation for this model,
/// and its program.
#[derive(Clone, Debug, PartialEq)]
pub struct Function {
    /// What the catalogue says of it (arguments, shape).
    pub entry: &'static Entry,
    /// Its name in the generated module (`ik_lun`, `motion_spiral`, ...).
    pub name: String,
    /// Its documentation, with the model's names filled in.
    pub doc: String,
    /// The instruction list.
    pub program: Program,
}

impl Function {
    /// Its inputs, in order.
    pub fn args(&self) -> &'static [ArgGroup] {
        self.entry.args
    }

    /// Its result.
    pub fn shape(&self) -> Shape {
        self.entry.shape
    }

    /// Operation counts of the function.
    pub fn op_count(&self) -> OpCount {
        OpCount::of(&self.program)
    }
}

/// What [`derive()`] makes of a model.
#[derive(Clone, Debug, PartialEq)]
pub struct Derived {
    /// The functions, in the catalogue's order.
    pub functions: Vec<Function>,
    /// The inverse kinematics, if the model has `[ik]`.
    pub ik: Option<Ik>,
    /// The numbers both back ends need.
    pub constants: Constants,
}

/// Derives every function of the catalogue that `model` has.
pub fn derive(model: &Model) -> Result<Derived, Vec<Diagnostic>> {
    let mut m = Mechanics::new(model);
    // The IK's and the motions' problems are independent: both are reported.
    let (ik, motions) = match (
        ik::derive_programs(model, &m.tree),
        motion::derive_programs(model, &m.tree),
    ) {
        (Err(mut e), Err(more)) => {
            e.extend(more);
            return Err(e);
        }
        (Err(e), _) | (_, Err(e)) => return Err(e),
        (Ok(ik), Ok(motions)) => (ik, motions),
    };
    let constants = Constants::new(model, ik.as_ref().map(|p| &p.ik));
    // the programs move into their functions; the IK's constants stay
    let (ik, mut ik_programs) = match ik {
        Some(p) => (Some(p.ik), Some((p.configurations, Some(p.all), p.points))),
        None => (None, None),
    };
    let mut motions = motions.into_iter();
    let tool = constants.tool;
    let tool_name = model
        .bodies
        .get(tool.index())
        .map_or("", |b| b.name.as_str());
    let fill = |doc: &str, name: &str| doc.replace("{tool}", tool_name).replace("{name}", name);
    let mut functions = Vec::new();
    for entry in CATALOGUE {
        let function = |name: String, doc: String, program: Program| Function {
            entry,
            name,
            doc,
            program,
        };
        match entry.presence {
            Presence::Always => {
                let program = mechanics(&mut m, entry, tool)?;
                let doc = fill(entry.doc, "");
                functions.push(function(entry.name.to_string(), doc, program));
            }
            Presence::WithIk | Presence::WithIkPoints => {
                let (Some(ik), Some((configurations, all, points))) = (&ik, &mut ik_programs)
                else {
                    continue;
                };
                match entry.kind {
                    Kind::Ik => {
                        let programs = std::mem::take(configurations);
                        for (c, program) in ik.names.iter().zip(programs) {
                            let doc = fill(entry.doc, c);
                            functions.push(function(entry.name_for(c), doc, program));
                        }
                    }
                    Kind::IkAll => {
                        let Some(program) = all.take() else { continue };
                        let doc = fill(entry.doc, "");
                        functions.push(function(entry.name.into(), doc, program));
                    }
                    Kind::ToolPoseFromPoints => {
                        let (Some(program), Some(pts)) =
                            (points.take(), model.ik.as_ref().and_then(|s| s.points))
                        else {
                            continue;
                        };
                        let names: Vec<&str> =
                            pts.iter().map(|&i| model.points[i].name.as_str()).collect();
                        let doc = fill(entry.doc, "").replace("{points}", &names.join(", "));
                        functions.push(function(entry.name.into(), doc, program));
                    }
                    _ => unreachable!("{:?} is not an IK function", entry.kind),
                }
            }
            // both kinds of motion at the first of their entries, in the model's order
            Presence::PerMotion if entry.kind == Kind::PoseMotion => {
                for (motion, program) in model.motions.iter().zip(motions.by_ref()) {
                    let entry = table::entry(match motion.law {
                        MotionLaw::Pose(_) => Kind::PoseMotion,
                        MotionLaw::Points(_) => Kind::PointsMotion,
                    });
                    let doc = fill(entry.doc, &motion.name)
                        .replace("{duration}", &motion.duration.to_string());
                    functions.push(Function {
                        entry,
                        name: entry.name_for(&motion.name),
                        doc,
                        program,
                    });
                }
            }
            Presence::PerMotion => {}
        }
    }
    not_finite(&functions)?;
    Ok(Derived {
        functions,
        ik,
        constants,
    })
}

/// How the refusal of non-finite constants starts (`compile` then looks for the number
/// to blame).
const NON_FINITE: &str = "the model's numbers fold to a value that is not finite";

/// Whether `d` is the refusal of functions whose constants fold to infinity or NaN.
pub fn is_non_finite_refusal(d: &Diagnostic) -> bool {
    d.message.starts_with(NON_FINITE)
}

/// Refuses functions whose constants fold to infinity or NaN (their values would be
/// meaningless), naming them. Forward dynamics is exempt: a model with a joint that moves
/// no mass has a singular mass matrix, so its forward dynamics is undefined (non-finite
/// at run time, as documented) while everything else about the model is fine.
fn not_finite(functions: &[Function]) -> Result<(), Vec<Diagnostic>> {
    let bad: Vec<(&str, f64)> = (functions.iter())
        .filter(|f| f.entry.kind != Kind::ForwardDynamics)
        .filter_map(|f| Some((f.name.as_str(), f.program.non_finite_constant()?)))
        .collect();
    let Some(&(_, value)) = bad.first() else {
        return Ok(());
    };
    let names: Vec<String> = bad.iter().map(|(n, _)| format!("`{n}`")).collect();
    Err(vec![Diagnostic::whole_file(format!(
        "{NON_FINITE} ({value}) in {}",
        names.join(", ")
    ))
    .help("a number of the model is too large for f64 once multiplied out (a mass, an inertia or a length near 1e308), or a constant expression divides by zero or takes sqrt, ln, acos or asin outside its domain; give values of physical size")])
}

/// The program of a mechanics entry.
fn mechanics(m: &mut Mechanics, entry: &Entry, tool: BodyId) -> Result<Program, Vec<Diagnostic>> {
    let nb = m.tree.bodies.len();
    let has_tool = nb > 0;
    let outputs: Vec<ExprId> = match entry.kind {
        Kind::InverseDynamics => m.inverse_dynamics(),
        Kind::RigidBodyDynamics => m.rigid_body_dynamics(),
        Kind::KineticEnergy => vec![m.kinetic_energy()],
        Kind::PotentialEnergy => vec![m.potential_energy()],
        Kind::DissipatedPower => vec![m.dissipated_power()],
        Kind::ExternalPower => vec![m.external_power()],
        Kind::ForwardKinematics if has_tool => m.body_pose(tool).to_vec(),
        Kind::BodyPoses => BodyId::all(nb).flat_map(|b| m.body_pose(b)).collect(),
        Kind::Points => {
            let model = m.model;
            let mut out = Vec::new();
            for p in &model.points {
                let v = m.point_position(p.body, p.at);
                m.g.name3(v, &p.name);
                out.extend(v);
            }
            out
        }
        Kind::BodyTwists => m.body_twists(false).into_iter().flatten().collect(),
        Kind::Jacobian if has_tool => m.tool_jacobian(tool).into_iter().flatten().collect(),
        Kind::BodyAccelerations => m.body_twists(true).into_iter().flatten().collect(),
        Kind::MassMatrix => m.mass_matrix().into_iter().flatten().collect(),
        Kind::GravityVector => m.gravity_vector(),
        Kind::BiasForces => m.bias_forces(),
        Kind::CoriolisMatrix => m.coriolis_matrix().into_iter().flatten().collect(),
        Kind::ForwardDynamics => m.forward_dynamics(),
        Kind::ForwardKinematics | Kind::Jacobian => Vec::new(),
        k => unreachable!("{k:?} is not a mechanics function"),
    };
    let inputs: Vec<VarId> = entry
        .args
        .iter()
        .flat_map(|a| match a {
            ArgGroup::Time => vec![m.t_var()],
            ArgGroup::Coordinates => m.q_vars(),
            ArgGroup::Rates => m.qd_vars(),
            ArgGroup::Accelerations => m.qdd_vars(),
            ArgGroup::Drives => m.tau_vars(),
            other => unreachable!("mechanics functions take states, not {other:?}"),
        })
        .collect();
    m.g.lower(entry.name, &inputs, &outputs).map_err(|e| {
        vec![
            Diagnostic::whole_file(format!(
                "internal error: `{}` depends on `{}`, which is not one of its inputs",
                entry.name, e.0
            ))
            .help("this is a bug in kidym; please report it with the model file"),
        ]
    })
}
