//! Model files: the TOML schema, the expression language, validation, diagnostics.
//!
//! [`parse_model`] reads a model text into a [`Model`] — every name resolved, every
//! parameter folded to a number, every joint found — or returns [`Diagnostics`] that quote
//! the file. The typed model is plain data: the mechanics ([`crate::mech`]) derive symbolic
//! expressions from it, the reference implementation (`reference`) computes on it
//! numerically.
//!
//! The format is documented key by key in `docs/model-format.md`.

pub mod defaults;
pub mod diagnostic;
mod elements;
pub mod expr;
mod expr_graph;
pub mod names;
pub mod schema;
mod source;
pub mod suggest;
mod validate;
mod validate_bodies;
mod validate_ik;
mod validate_joints;
mod validate_limits;
mod validate_motion;
mod validate_values;

pub use crate::ids::{BodyId, CoordinateId, PointId};
pub use diagnostic::{Diagnostic, Diagnostics, line_col};
pub use expr::{Expr, ExprKind, Symbol};
pub use validate::{MAX_COORDINATES, parse_model};

/// A validated model.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// `[model] name`; a Rust identifier (the generated module's name).
    pub name: String,
    /// The coordinates, in the order of `[model] coordinates`.
    pub coordinates: Vec<Coordinate>,
    /// Gravitational acceleration in the absolute frame, m/s².
    pub gravity: [f64; 3],
    /// The parameters with their values, in file order.
    pub parameters: Vec<(String, f64)>,
    /// The bodies, parents before children (file order where the tree allows).
    pub bodies: Vec<Body>,
    /// The named points.
    pub points: Vec<Point>,
    /// One drive per coordinate, in coordinate order.
    pub drives: Vec<Drive>,
    /// Springs.
    pub springs: Vec<Spring>,
    /// Dampers.
    pub dampers: Vec<Damper>,
    /// Coulomb friction elements.
    pub frictions: Vec<Friction>,
    /// Drive motors (rotor inertia, gear ratio, motor-side friction).
    pub rotors: Vec<Rotor>,
    /// Given forces and moments on bodies.
    pub forces: Vec<Force>,
    /// `[ik]` and `[configurations]`, if the model asks for inverse kinematics.
    pub ik: Option<IkSpec>,
    /// The tool motions (`[[motion]]`).
    pub motions: Vec<Motion>,
    /// What the file says that is valid but probably not meant (a constant angle of more
    /// than a turn: degrees written as radians). The command-line tool prints them.
    pub warnings: Vec<Diagnostic>,
}

/// A tool motion: the tool's pose over `[0, duration]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// Its name.
    pub name: String,
    /// Its duration, s.
    pub duration: f64,
    /// The `let` helpers in order, resolved: helper `i` is what [`expr::Symbol::Helper`]`(i)`
    /// in the laws and in the later helpers refers to.
    pub helpers: Vec<Expr>,
    /// The law.
    pub law: MotionLaw,
    /// Span of the law in the file (for messages about it).
    pub span: std::ops::Range<usize>,
}

/// How a motion is given.
#[derive(Clone, Debug, PartialEq)]
pub enum MotionLaw {
    /// The positions of the three `[ik] points`, in their order, as expressions of `t`.
    Points(Box<[[Expr; 3]; 3]>),
    /// The tool frame as elementary transforms whose amounts are expressions of `t`.
    Pose(Vec<MotionStep>),
}

/// One elementary transform of a motion's pose law.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionStep {
    /// Shift or rotation.
    pub motion: StepKind,
    /// The unit axis.
    pub axis: [f64; 3],
    /// The amount, an expression of `t`.
    pub amount: Expr,
}

/// What `[ik]` and `[configurations]` ask for.
#[derive(Clone, Debug, PartialEq)]
pub struct IkSpec {
    /// Which closed-form solver `[ik] solver` names.
    pub solver: Solver,
    /// The tool body: its frame's pose is the input.
    pub tool: BodyId,
    /// Three points fixed in the tool (indices into `points`), for the three-point input.
    pub points: Option<[PointId; 3]>,
    /// Largest miss of the wrist axes that Newton refinement may repair, m.
    pub tolerance: f64,
    /// Largest disagreement of three given points with the rigid tool, m.
    pub point_tolerance: f64,
    /// Newton iterations at most.
    pub max_iterations: usize,
    /// The configurations to generate, in order.
    pub configurations: Vec<Configuration>,
    /// Span of `solver = ...`, for messages about the robot's geometry.
    pub span: std::ops::Range<usize>,
}

/// The closed-form IK solvers: the families of arms, or the first that fits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Solver {
    /// `spherical-wrist`: axes 2 and 3 parallel, axes 4, 5, 6 through one point.
    SphericalWrist,
    /// `three-parallel`: axes 2, 3, 4 parallel (the UR layout).
    ThreeParallel,
    /// `auto`: the first family the arm belongs to.
    Auto,
}

impl Solver {
    /// The name `[ik] solver` gives it.
    pub fn name(self) -> &'static str {
        match self {
            Solver::SphericalWrist => "spherical-wrist",
            Solver::ThreeParallel => "three-parallel",
            Solver::Auto => "auto",
        }
    }
}

/// One configuration: the three signs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Configuration {
    /// Its name (`lun`, `upper`, ...).
    pub name: String,
    /// Shoulder side; `None`: the side of the zero pose.
    pub shoulder: Option<Shoulder>,
    /// Elbow side.
    pub elbow: Elbow,
    /// Wrist branch.
    pub wrist: Wrist,
}

/// The shoulder sign: on which side of the arm's reach direction the shoulder offset lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shoulder {
    /// Offset to the left of the reach (RTB's `l`).
    Left,
    /// Offset to the right of the reach (RTB's `r`).
    Right,
}

/// The elbow sign: on which side of the shoulder–wrist line the elbow lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Elbow {
    /// Above the line (RTB's `u`).
    Up,
    /// Below it (RTB's `d`).
    Down,
}

/// The wrist branch: the sign of the middle wrist angle from its aligned value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wrist {
    /// Middle wrist angle in (−π, 0) from alignment (RTB's `n`).
    NoFlip,
    /// Middle wrist angle in (0, π) from alignment (RTB's `f`).
    Flip,
}

/// A coordinate and the joint it drives.
#[derive(Clone, Debug, PartialEq)]
pub struct Coordinate {
    /// Its name.
    pub name: String,
    /// The body whose frame contains the coordinate's elementary transform.
    pub body: BodyId,
    /// The index of that transform in the body's frame.
    pub step: usize,
    /// Revolute (a rotation) or prismatic (a shift).
    pub kind: JointKind,
    /// Range of the coordinate (`[limits]`), if given.
    pub range: Option<(f64, f64)>,
    /// Largest |rate| (`[limits]`), if given.
    pub max_rate: Option<f64>,
}

/// Joint types.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// The coordinate is an angle of rotation, rad.
    Revolute,
    /// The coordinate is a shift, m.
    Prismatic,
}

/// A rigid body.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Its name.
    pub name: String,
    /// The parent body, or `None` for the absolute frame (`base`).
    pub parent: Option<BodyId>,
    /// The frame relative to the parent's, as elementary transforms applied left to right.
    pub frame: Vec<Step>,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub center: [f64; 3],
    /// Central inertia tensor in the body frame, kg·m² (rows).
    pub inertia: [[f64; 3]; 3],
    /// The body's one joint follows a coordinate whose own joint is elsewhere (`mimic =
    /// true`): it adds no coordinate; the leader's drive carries its load.
    pub mimic: bool,
}

/// One elementary transform: a shift along, or a rotation about, a unit axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Shift or rotation.
    pub motion: StepKind,
    /// The unit axis, in the frame before the step.
    pub axis: [f64; 3],
    /// The amount (m or rad).
    pub value: Affine,
}

/// Shift or rotation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepKind {
    /// Translation along the axis.
    Shift,
    /// Rotation about the axis (right hand).
    Rotate,
}

/// `scale · q + offset` for a coordinate `q`, or just `offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Affine {
    /// The coordinate, if the step is a joint.
    pub coordinate: Option<CoordinateId>,
    /// d(value)/dq (1 for `rz(q1)`, −1 for `rz(-q1)`).
    pub scale: f64,
    /// The value at q = 0.
    pub offset: f64,
}

impl Affine {
    /// A constant.
    pub fn constant(v: f64) -> Self {
        Affine {
            coordinate: None,
            scale: 0.0,
            offset: v,
        }
    }

    /// The value for the coordinates `q`.
    pub fn at(&self, q: &[f64]) -> f64 {
        match self.coordinate {
            Some(i) => self.scale * q[i] + self.offset,
            None => self.offset,
        }
    }
}

/// A named point fixed in a body.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Its name.
    pub name: String,
    /// The body.
    pub body: BodyId,
    /// Position in the body frame, m.
    pub at: [f64; 3],
}

/// A drive: the unknown moment (revolute) or force (prismatic) of one coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct Drive {
    /// Its name.
    pub name: String,
    /// The coordinate it acts on.
    pub coordinate: CoordinateId,
    /// Largest |value| (`[limits]`), if given.
    pub bound: Option<f64>,
}

/// A linear spring on a coordinate: moment `stiffness · (q − rest)` against the motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Spring {
    /// The coordinate.
    pub coordinate: CoordinateId,
    /// Stiffness, N·m/rad or N/m.
    pub stiffness: f64,
    /// Rest value of the coordinate.
    pub rest: f64,
}

/// A viscous damper on a coordinate: moment `coefficient · q̇` against the motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Damper {
    /// The coordinate.
    pub coordinate: CoordinateId,
    /// Coefficient, N·m·s/rad or N·s/m.
    pub coefficient: f64,
}

/// Coulomb friction on a coordinate: `positive` against positive rates, `negative` against
/// negative rates (both magnitudes), none at rest.
#[derive(Clone, Debug, PartialEq)]
pub struct Friction {
    /// The coordinate.
    pub coordinate: CoordinateId,
    /// Magnitude for q̇ > 0.
    pub positive: f64,
    /// Magnitude for q̇ < 0.
    pub negative: f64,
}

/// A drive's motor: rotor inertia through a gear, with motor-side friction.
///
/// Reflected to the joint: inertia `G² Jm`, viscous `G² B`, Coulomb `|G| Tc`.
#[derive(Clone, Debug, PartialEq)]
pub struct Rotor {
    /// The coordinate (of the drive the rotor belongs to).
    pub coordinate: CoordinateId,
    /// Rotor inertia Jm, kg·m².
    pub inertia: f64,
    /// Gear ratio G (motor angle per joint angle; its sign does not matter here).
    pub ratio: f64,
    /// Motor-side viscous friction B, N·m·s/rad.
    pub viscous: f64,
    /// Motor-side Coulomb friction for positive joint rates (magnitude), N·m.
    pub coulomb_positive: f64,
    /// Motor-side Coulomb friction for negative joint rates (magnitude), N·m.
    pub coulomb_negative: f64,
    /// Torque constant (N·m/A) and winding resistance (Ω), for the electrical energy.
    pub electric: Option<(f64, f64)>,
}

/// Components of a given force in the absolute frame or in the body frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForceFrame {
    /// Components along the absolute axes.
    World,
    /// Components along the body's axes.
    Body,
}

/// A given force and moment acting on a body at a point; components are expressions of
/// `t` and the coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Force {
    /// The element's name, if any.
    pub name: Option<String>,
    /// The body.
    pub body: BodyId,
    /// Point of application in the body frame, m.
    pub at: [f64; 3],
    /// Force components, N.
    pub force: [Expr; 3],
    /// Moment components, N·m.
    pub moment: [Expr; 3],
    /// Frame of the components.
    pub frame: ForceFrame,
}

impl Model {
    /// The index of the body named `name`.
    pub fn body_index(&self, name: &str) -> Option<BodyId> {
        self.bodies
            .iter()
            .position(|b| b.name == name)
            .map(BodyId::new)
    }

    /// The index of the coordinate named `name`.
    pub fn coordinate_index(&self, name: &str) -> Option<CoordinateId> {
        (self.coordinates.iter().position(|c| c.name == name)).map(CoordinateId::new)
    }

    /// Degrees of freedom.
    pub fn dof(&self) -> usize {
        self.coordinates.len()
    }
}
