//! The whole pipeline: model text → validated model → mechanics → lowered functions.

use crate::mech::Mechanics;
use crate::model::{self, Diagnostic, Diagnostics, Model};
use crate::sym::{ExprId, OpCount, Program, VarId};

/// A group of inputs of a generated function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArgGroup {
    /// Time `t`, s.
    Time,
    /// The coordinates `q`.
    Coordinates,
    /// Their rates `q̇`.
    Rates,
    /// Their accelerations `q̈`.
    Accelerations,
    /// A tool pose `x, y, z, qw, qx, qy, qz`.
    Pose,
    /// A previous joint vector (IK: the free wrist angle at the singularity, the turn).
    Hint,
    /// One previous joint vector per configuration.
    Hints(usize),
    /// Three points of the tool, absolute frame.
    Points,
}

impl ArgGroup {
    /// The argument's name in generated code.
    pub fn name(self) -> &'static str {
        match self {
            ArgGroup::Time => "t",
            ArgGroup::Coordinates => "q",
            ArgGroup::Rates => "qd",
            ArgGroup::Accelerations => "qdd",
            ArgGroup::Pose => "pose",
            ArgGroup::Hint => "hint",
            ArgGroup::Hints(_) => "hints",
            ArgGroup::Points => "points",
        }
    }
}

/// What a generated function returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// One number.
    Scalar,
    /// `[S; n]`.
    Vector(usize),
    /// One `Pose<S>` (7 numbers).
    Pose,
    /// `[Pose<S>; n]`.
    Poses(usize),
    /// `[[S; 3]; n]`.
    Points(usize),
    /// `[Twist<S>; n]` (6 numbers each).
    Twists(usize),
    /// `[[S; n]; 6]`: a geometric Jacobian (rows: linear, then angular velocity).
    Jacobian(usize),
    /// `Result<[S; 6], IkError>` from six angles and six margins; `refine`: then Newton.
    Ik {
        /// Whether the analytic solution is refined by Newton's method.
        refine: bool,
    },
    /// `[Result<[S; 6], IkError>; n]`, every configuration.
    IkAll {
        /// How many configurations.
        n: usize,
        /// Whether the analytic solutions are refined by Newton's method.
        refine: bool,
    },
    /// `Result<Pose<S>, IkError>` from a pose and two margins.
    PointsPose,
    /// `Result<Pose<S>, IkError>` of a motion's pose law (7 numbers).
    MotionPose,
    /// `Result<Pose<S>, IkError>` of a motion's point laws (9 numbers, through
    /// `tool_pose_from_points`).
    MotionPoints,
}

/// One generated function: its signature, documentation and program.
#[derive(Clone, Debug, PartialEq)]
pub struct Function {
    /// Its name in the generated module.
    pub name: String,
    /// Its documentation.
    pub doc: String,
    /// Its inputs, in order.
    pub args: Vec<ArgGroup>,
    /// Its result.
    pub shape: Shape,
    /// The instruction list.
    pub program: Program,
}

impl Function {
    /// Operation counts of the function.
    pub fn op_count(&self) -> OpCount {
        OpCount::of(&self.program)
    }
}

/// A compiled model: the typed model and its generated functions.
#[derive(Clone, Debug, PartialEq)]
pub struct Compiled {
    /// The validated model.
    pub model: Model,
    /// The model file's text (the macro `include_str!`s the file itself).
    pub source: String,
    /// The index of the tool body (the last body), whose pose `forward_kinematics` returns.
    pub tool: usize,
    /// The inverse kinematics, if the model has `[ik]`.
    pub ik: Option<crate::ik::Ik>,
    /// The functions, in the order they are emitted.
    pub functions: Vec<Function>,
}

impl Compiled {
    /// The function named `name`.
    pub fn function(&self, name: &str) -> Option<&Function> {
        self.functions.iter().find(|f| f.name == name)
    }
}

/// Compiles a model text; `file` names it in messages.
///
/// ```
/// let text = "[model]\nname = \"p\"\ncoordinates = [\"x\"]\n[[body]]\nname = \"cart\"\nframe = \"tx(x)\"\nmass = 2\n[[element]]\nkind = \"drive\"\nname = \"F\"\ncoordinate = \"x\"\n";
/// let c = kidym_compiler::compile("p.toml", text).unwrap();
/// let id = c.function("inverse_dynamics").unwrap();
/// // F = m ẍ for a cart on a horizontal rail: one multiplication.
/// assert_eq!(id.op_count().mul, 1);
/// ```
pub fn compile(file: &str, source: &str) -> Result<Compiled, Diagnostics> {
    let model = model::parse_model(file, source)?;
    derive(model, source).map_err(|mut d| {
        d.sort_by_key(|d| d.span.as_ref().map_or(usize::MAX, |s| s.start));
        Diagnostics::new(file, source, d)
    })
}

/// Reads and compiles a model file.
pub fn compile_file(path: &std::path::Path) -> Result<Compiled, Diagnostics> {
    let name = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(text) => compile(&name, &text),
        Err(e) => Err(Diagnostics::new(
            &name,
            "",
            vec![
                Diagnostic::whole_file(format!("cannot read model file `{name}`: {e}"))
                    .help("give the path of a model file (.toml)"),
            ],
        )),
    }
}

/// A function before lowering: name, doc, arguments, shape, output expressions.
type Derived = (&'static str, String, Vec<ArgGroup>, Shape, Vec<ExprId>);

fn derive(model: Model, source: &str) -> Result<Compiled, Vec<Diagnostic>> {
    let nb = model.bodies.len();
    let np = model.points.len();
    let dof = model.dof();
    let tool = model.ik.as_ref().map_or(nb.saturating_sub(1), |ik| ik.tool);
    let mut m = Mechanics::new(&model);
    let mut out: Vec<Derived> = Vec::new();
    use ArgGroup::*;
    let id = m.inverse_dynamics();
    out.push(("inverse_dynamics", "Inverse dynamics: the drive values (N·m or N, in the order of the coordinates) that realise the accelerations `qdd` at the state `(t, q, qd)`, with gravity and every element of the model.".into(), vec![Time, Coordinates, Rates, Accelerations], Shape::Vector(dof), id));
    let rb = m.rigid_body_dynamics();
    out.push(("rigid_body_dynamics", "Inverse dynamics of the rigid bodies alone, `M(q) q̈ + C(q, q̇) q̇ + g(q)`: gravity and inertia, without springs, dampers, friction, rotors or given forces.".into(), vec![Coordinates, Rates, Accelerations], Shape::Vector(dof), rb));
    let ke = m.kinetic_energy();
    out.push((
        "kinetic_energy",
        "Kinetic energy of the bodies and the rotors, J.".into(),
        vec![Coordinates, Rates],
        Shape::Scalar,
        vec![ke],
    ));
    let pe = m.potential_energy();
    out.push((
        "potential_energy",
        "Potential energy of gravity (zero at the absolute origin) and of the springs, J.".into(),
        vec![Coordinates],
        Shape::Scalar,
        vec![pe],
    ));
    let dp = m.dissipated_power();
    out.push(("dissipated_power", "Power dissipated by dampers, friction and the rotors' motor-side friction, W (never negative).".into(), vec![Coordinates, Rates], Shape::Scalar, vec![dp]));
    let ep = m.external_power();
    out.push((
        "external_power",
        "Power of the given forces and moments (`force` elements) on the bodies, W.".into(),
        vec![Time, Coordinates, Rates],
        Shape::Scalar,
        vec![ep],
    ));
    let fk = if nb > 0 {
        m.body_pose(tool).to_vec()
    } else {
        Vec::new()
    };
    let tool_name = model.bodies.get(tool).map_or("", |b| b.name.as_str());
    out.push((
        "forward_kinematics",
        format!("Pose of the tool body `{tool_name}` in the absolute frame."),
        vec![Coordinates],
        Shape::Pose,
        fk,
    ));
    let poses: Vec<ExprId> = (0..nb).flat_map(|b| m.body_pose(b)).collect();
    out.push((
        "body_poses",
        "Poses of every body frame in the absolute frame, in the order of `BODIES`.".into(),
        vec![Coordinates],
        Shape::Poses(nb),
        poses,
    ));
    let pts: Vec<ExprId> = model
        .points
        .iter()
        .flat_map(|p| m.point_position(p.body, p.at))
        .collect();
    out.push((
        "points",
        "Positions of the named points in the absolute frame, in the order of `POINTS`, m.".into(),
        vec![Coordinates],
        Shape::Points(np),
        pts,
    ));
    let tw: Vec<ExprId> = m.body_twists(false).into_iter().flatten().collect();
    out.push((
        "body_twists",
        "Velocity of the origin and angular velocity of every body frame, absolute frame.".into(),
        vec![Coordinates, Rates],
        Shape::Twists(nb),
        tw,
    ));
    let acc: Vec<ExprId> = m.body_twists(true).into_iter().flatten().collect();
    let jac: Vec<ExprId> = if nb > 0 {
        m.tool_jacobian(tool).into_iter().flatten().collect()
    } else {
        Vec::new()
    };
    out.push((
        "jacobian",
        format!("Geometric Jacobian of the tool body `{tool_name}`'s frame: rows vx, vy, vz, ωx, ωy, ωz (absolute frame), one column per coordinate, so that the tool's twist is `J(q) q̇`."),
        vec![Coordinates],
        Shape::Jacobian(dof),
        jac,
    ));
    out.push((
        "body_accelerations",
        "Acceleration of the origin and angular acceleration of every body frame, absolute frame."
            .into(),
        vec![Coordinates, Rates, Accelerations],
        Shape::Twists(nb),
        acc,
    ));

    let mut functions = Vec::new();
    for (name, doc, args, shape, outputs) in out {
        let inputs: Vec<VarId> = args
            .iter()
            .flat_map(|a| match a {
                Time => vec![m.t_var()],
                Coordinates => m.q_vars(),
                Rates => m.qd_vars(),
                Accelerations => m.qdd_vars(),
                Pose | Hint | Hints(_) | Points => unreachable!("mechanics functions take states"),
            })
            .collect();
        let program = m.g.lower(name, &inputs, &outputs).map_err(|e| {
            Diagnostic::whole_file(format!(
                "internal error: `{name}` depends on `{}`, which is not one of its inputs",
                e.0
            ))
            .help("this is a bug in kidym; please report it with the model file")
        })?;
        functions.push(Function {
            name: name.to_string(),
            doc,
            args,
            shape,
            program,
        });
    }
    // The IK's and the motions' problems are independent: both are reported.
    let (ik, motions) = match (
        crate::ik::derive_functions(&model, &m.tree),
        crate::motion::derive_functions(&model, &m.tree),
    ) {
        (Err(mut e), Err(more)) => {
            e.extend(more);
            return Err(e);
        }
        (Err(e), _) | (_, Err(e)) => return Err(e),
        (Ok(ik), Ok(motions)) => (ik, motions),
    };
    let ik = match ik {
        Some((ik, f)) => {
            functions.extend(f);
            Some(ik)
        }
        None => None,
    };
    functions.extend(motions);
    drop(m);
    Ok(Compiled {
        model,
        source: source.to_string(),
        tool,
        ik,
        functions,
    })
}
