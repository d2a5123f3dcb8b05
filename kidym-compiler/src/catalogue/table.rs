//! The catalogue of generated functions: what each one is called, what it takes, what it
//! returns and what its documentation says — one table, read by the emitter
//! ([`crate::emit`]) and the interpreter ([`crate::eval`]) alike.
//!
//! This module is a leaf: it names shapes and argument groups, not how they are derived.
//! [`super::derive()`] pairs every [`Entry`] with its derivation (mechanics, IK, motions).
//! Adding a function is one entry here plus its derivation there; both back ends then
//! emit and run it from the entry, without further edits.
//!
//! Sizes are not in the table: a shape's lengths come from the model's [`Dims`] (degrees of
//! freedom, bodies, points, configurations), and the names of per-configuration and
//! per-motion functions from [`Entry::name`] with the configuration's or motion's name.

/// A group of inputs of a generated function, in the order the function takes them.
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
    /// A previous joint vector (IK: the free angles at singularities, the turn); the
    /// program reads only the hint coordinates ([`super::IkConstants::hint_coordinates`]).
    Hint,
    /// One previous joint vector per configuration, each read like [`ArgGroup::Hint`].
    Hints,
    /// Three points of the tool, absolute frame.
    Points,
    /// The drive values `τ` (N·m or N), in the order of the coordinates.
    Drives,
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
            ArgGroup::Hints => "hints",
            ArgGroup::Points => "points",
            ArgGroup::Drives => "tau",
        }
    }

    /// How many program inputs the group holds for a model of size `dims`.
    pub fn inputs(self, dims: &Dims) -> usize {
        match self {
            ArgGroup::Time => 1,
            ArgGroup::Hint => dims.hints,
            ArgGroup::Coordinates
            | ArgGroup::Rates
            | ArgGroup::Accelerations
            | ArgGroup::Drives => dims.dof,
            ArgGroup::Pose => 7,
            ArgGroup::Hints => dims.configurations * dims.hints,
            ArgGroup::Points => 9,
        }
    }
}

/// What a generated function returns; the program's outputs are its numbers in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// One number.
    Scalar,
    /// `[S; dof]`, one number per coordinate (or per drive, in the coordinates' order).
    PerCoordinate,
    /// One `Pose<S>`: position, then orientation (w, x, y, z).
    Pose,
    /// `[Pose<S>; bodies]`.
    PosePerBody,
    /// `[[S; 3]; points]`.
    PointPerPoint,
    /// `[Twist<S>; bodies]`: linear, then angular.
    TwistPerBody,
    /// `[[S; dof]; 6]`: a geometric Jacobian (rows: linear, then angular velocity).
    Jacobian,
    /// `[[S; dof]; dof]`: a joint-space matrix (mass matrix, Coriolis matrix), row by row.
    Matrix,
    /// `Result<[S; 6], IkError>` of one configuration: its program computes a
    /// [`kidym_runtime::ik::ClosedForm`] (see [`CLOSED_FORM`]), the runtime finishes it
    /// (and refines it by Newton's method where the model's wrist needs it).
    Ik,
    /// `[Result<[S; 6], IkError>; configurations]`: one [`Shape::Ik`] per configuration.
    IkAll,
    /// `Result<Pose<S>, IkError>` from a [`kidym_runtime::ik::PointsFit`] (see
    /// [`POINTS_FIT`]).
    PointsPose,
    /// `Result<Pose<S>, IkError>` of a motion's pose law: a pose (7 numbers).
    MotionPose,
    /// `Result<Pose<S>, IkError>` of a motion's point laws: three points (9 numbers),
    /// through `tool_pose_from_points`.
    MotionPoints,
}

impl Shape {
    /// How many program outputs the shape holds for a model of size `dims`.
    pub fn outputs(self, dims: &Dims) -> usize {
        match self {
            Shape::Scalar => 1,
            Shape::PerCoordinate => dims.dof,
            Shape::Pose | Shape::MotionPose => 7,
            Shape::PosePerBody => 7 * dims.bodies,
            Shape::PointPerPoint => 3 * dims.points,
            Shape::TwistPerBody => 6 * dims.bodies,
            Shape::Jacobian => 6 * dims.dof,
            Shape::Matrix => dims.dof * dims.dof,
            Shape::Ik => closed_form_len(),
            Shape::IkAll => closed_form_len() * dims.configurations,
            Shape::PointsPose => POINTS_FIT.iter().map(|p| p.1).sum(),
            Shape::MotionPoints => 9,
        }
    }
}

/// The fields of [`kidym_runtime::ik::ClosedForm`] in the order a configuration's program
/// computes them, with their lengths: the six joint values (coordinate order), then the
/// shoulder, elbow and wrist excess (reach margins), then their spreads.
pub const CLOSED_FORM: [(&str, usize); 3] = [("q", 6), ("excess", 3), ("spread", 3)];

/// The fields of [`kidym_runtime::ik::PointsFit`] in the order `tool_pose_from_points`'s
/// program computes them: the pose's position and orientation, the rigid-tool
/// disagreement (m) and the sine of the points' triangle angle.
pub const POINTS_FIT: [(&str, usize); 4] = [
    ("position", 3),
    ("orientation", 4),
    ("disagreement", 1),
    ("sine", 1),
];

const fn closed_form_len() -> usize {
    CLOSED_FORM[0].1 + CLOSED_FORM[1].1 + CLOSED_FORM[2].1
}

/// The sizes of a model that shapes and argument groups depend on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dims {
    /// Degrees of freedom.
    pub dof: usize,
    /// Bodies.
    pub bodies: usize,
    /// Named points.
    pub points: usize,
    /// IK configurations (0 without `[ik]`).
    pub configurations: usize,
    /// Coordinates of a hint the IK programs read (0 without `[ik]`).
    pub hints: usize,
}

/// Which derivation an entry is made from (the key [`super::derive()`] dispatches on).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// Inverse dynamics with every element.
    InverseDynamics,
    /// Inverse dynamics of the rigid bodies alone.
    RigidBodyDynamics,
    /// Kinetic energy.
    KineticEnergy,
    /// Potential energy.
    PotentialEnergy,
    /// Dissipated power.
    DissipatedPower,
    /// External power.
    ExternalPower,
    /// The tool body's pose.
    ForwardKinematics,
    /// Every body's pose.
    BodyPoses,
    /// Every named point's position.
    Points,
    /// Every body's twist.
    BodyTwists,
    /// The tool's geometric Jacobian.
    Jacobian,
    /// Every body's acceleration.
    BodyAccelerations,
    /// The joint-space mass matrix.
    MassMatrix,
    /// The gravity vector.
    GravityVector,
    /// The bias forces (Coriolis, centrifugal, gravity).
    BiasForces,
    /// The Coriolis matrix (the Christoffel symbols' `C`).
    CoriolisMatrix,
    /// Forward dynamics with every element.
    ForwardDynamics,
    /// One IK configuration (one function per configuration).
    Ik,
    /// Every IK configuration at once.
    IkAll,
    /// The tool pose from three tool points.
    ToolPoseFromPoints,
    /// A motion given by a pose law (one function per such motion).
    PoseMotion,
    /// A motion given by three point laws (one function per such motion).
    PointsMotion,
}

/// When a model has an entry's function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Presence {
    /// Every model.
    Always,
    /// Models with `[ik]`: one function per configuration when the name has `{}`.
    WithIk,
    /// Models with `[ik] points`.
    WithIkPoints,
    /// One function per `[[motion]]`.
    PerMotion,
}

/// One generated function (or family of functions) of the catalogue.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Entry {
    /// Which derivation makes it.
    pub kind: Kind,
    /// Its name in the generated module; `{}` stands for a configuration's or motion's name.
    pub name: &'static str,
    /// Its inputs, in order.
    pub args: &'static [ArgGroup],
    /// Its result.
    pub shape: Shape,
    /// When a model has it.
    pub presence: Presence,
    /// Its documentation; `{tool}`, `{name}`, `{points}` and `{duration}` are filled in
    /// from the model.
    pub doc: &'static str,
}

impl Entry {
    /// The function's name for a configuration or motion named `instance` (ignored by
    /// entries without `{}`).
    pub fn name_for(&self, instance: &str) -> String {
        self.name.replace("{}", instance)
    }
}

use ArgGroup::{Accelerations as Qdd, Coordinates as Q, Drives as Tau, Rates as Qd, Time as T};

/// Every generated function, in the order they are emitted.
pub const CATALOGUE: &[Entry] = &[
    Entry {
        kind: Kind::InverseDynamics,
        name: "inverse_dynamics",
        args: &[T, Q, Qd, Qdd],
        shape: Shape::PerCoordinate,
        presence: Presence::Always,
        doc: "Inverse dynamics: the drive values (N·m or N, in the order of the coordinates) that realise the accelerations `qdd` at the state `(t, q, qd)`, with gravity and every element of the model.",
    },
    Entry {
        kind: Kind::RigidBodyDynamics,
        name: "rigid_body_dynamics",
        args: &[Q, Qd, Qdd],
        shape: Shape::PerCoordinate,
        presence: Presence::Always,
        doc: "Inverse dynamics of the rigid bodies alone, `M(q) q̈ + C(q, q̇) q̇ + g(q)`: gravity and inertia, without springs, dampers, friction, rotors or given forces.",
    },
    Entry {
        kind: Kind::KineticEnergy,
        name: "kinetic_energy",
        args: &[Q, Qd],
        shape: Shape::Scalar,
        presence: Presence::Always,
        doc: "Kinetic energy of the bodies and the rotors, J.",
    },
    Entry {
        kind: Kind::PotentialEnergy,
        name: "potential_energy",
        args: &[Q],
        shape: Shape::Scalar,
        presence: Presence::Always,
        doc: "Potential energy of gravity (zero at the absolute origin) and of the springs, J.",
    },
    Entry {
        kind: Kind::DissipatedPower,
        name: "dissipated_power",
        args: &[Q, Qd],
        shape: Shape::Scalar,
        presence: Presence::Always,
        doc: "Power dissipated by dampers, friction and the rotors' motor-side friction, W (never negative).",
    },
    Entry {
        kind: Kind::ExternalPower,
        name: "external_power",
        args: &[T, Q, Qd],
        shape: Shape::Scalar,
        presence: Presence::Always,
        doc: "Power of the given forces and moments (`force` elements) on the bodies, W.",
    },
    Entry {
        kind: Kind::ForwardKinematics,
        name: "forward_kinematics",
        args: &[Q],
        shape: Shape::Pose,
        presence: Presence::Always,
        doc: "Pose of the tool body `{tool}` in the absolute frame.",
    },
    Entry {
        kind: Kind::BodyPoses,
        name: "body_poses",
        args: &[Q],
        shape: Shape::PosePerBody,
        presence: Presence::Always,
        doc: "Poses of every body frame in the absolute frame, in the order of `BODIES`.",
    },
    Entry {
        kind: Kind::Points,
        name: "points",
        args: &[Q],
        shape: Shape::PointPerPoint,
        presence: Presence::Always,
        doc: "Positions of the named points in the absolute frame, in the order of `POINTS`, m.",
    },
    Entry {
        kind: Kind::BodyTwists,
        name: "body_twists",
        args: &[Q, Qd],
        shape: Shape::TwistPerBody,
        presence: Presence::Always,
        doc: "Velocity of the origin and angular velocity of every body frame, absolute frame.",
    },
    Entry {
        kind: Kind::Jacobian,
        name: "jacobian",
        args: &[Q],
        shape: Shape::Jacobian,
        presence: Presence::Always,
        doc: "Geometric Jacobian of the tool body `{tool}`'s frame: rows vx, vy, vz, ωx, ωy, ωz (absolute frame), one column per coordinate, so that the tool's twist is `J(q) q̇`.",
    },
    Entry {
        kind: Kind::BodyAccelerations,
        name: "body_accelerations",
        args: &[Q, Qd, Qdd],
        shape: Shape::TwistPerBody,
        presence: Presence::Always,
        doc: "Acceleration of the origin and angular acceleration of every body frame, absolute frame.",
    },
    Entry {
        kind: Kind::MassMatrix,
        name: "mass_matrix",
        args: &[Q],
        shape: Shape::Matrix,
        presence: Presence::Always,
        doc: "Joint-space mass matrix `M(q)` (kg·m², kg·m or kg), symmetric, with the rotors' reflected inertias `G² Jm` on the diagonal as in inverse dynamics, so that the inertial part of `inverse_dynamics` is `M(q) q̈`. By the composite-rigid-body algorithm over the joint tree; only the upper triangle is computed, the lower one is its mirror.",
    },
    Entry {
        kind: Kind::GravityVector,
        name: "gravity_vector",
        args: &[Q],
        shape: Shape::PerCoordinate,
        presence: Presence::Always,
        doc: "Gravity vector `g(q)`: the drive values that hold the rigid bodies still against gravity, `rigid_body_dynamics(q, 0, 0)` (no springs or other elements).",
    },
    Entry {
        kind: Kind::BiasForces,
        name: "bias_forces",
        args: &[Q, Qd],
        shape: Shape::PerCoordinate,
        presence: Presence::Always,
        doc: "Bias forces `C(q, q̇) q̇ + g(q)` of the rigid bodies: Coriolis, centrifugal and gravity, `rigid_body_dynamics(q, qd, 0)`. Springs, dampers, friction, the rotors' friction and given forces are not included (`forward_dynamics` includes them).",
    },
    Entry {
        kind: Kind::CoriolisMatrix,
        name: "coriolis_matrix",
        args: &[Q, Qd],
        shape: Shape::Matrix,
        presence: Presence::Always,
        doc: "Coriolis matrix `C(q, q̇)` from the Christoffel symbols of `mass_matrix`, `C_ij = Σ_k ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k`: `C q̇ + g = bias_forces` and `Ṁ − 2C` is skew-symmetric.",
    },
    Entry {
        kind: Kind::ForwardDynamics,
        name: "forward_dynamics",
        args: &[T, Q, Qd, Tau],
        shape: Shape::PerCoordinate,
        presence: Presence::Always,
        doc: "Forward dynamics: the accelerations `q̈` that the drive values `tau` (in the order of the coordinates) produce at the state `(t, q, qd)`, with gravity and every element of the model, so that `inverse_dynamics(t, q, qd, q̈) = tau`. Solves `M(q) q̈ = tau − inverse_dynamics(t, q, qd, 0)` in straight-line code: an `Lᵀ D L` factorisation of the mass matrix along the joint tree (no fill-in across branches) or the articulated-body algorithm, whichever takes fewer operations. Coulomb friction enters with `sign(q̇)`, which is 0 at `q̇ = 0`: there it contributes nothing (no sticking). A mass matrix that is singular (a joint moving no mass) gives non-finite values.",
    },
    Entry {
        kind: Kind::Ik,
        name: "ik_{}",
        args: &[ArgGroup::Pose, ArgGroup::Hint],
        shape: Shape::Ik,
        presence: Presence::WithIk,
        doc: "Inverse kinematics of configuration `{name}`: the coordinates that put the tool body `{tool}` at `pose`, or why there are none. `hint` is the previous joint vector along a motion (or any guess): it fixes the free wrist angle at the wrist singularity (and, for an arm without shoulder offset, joint 1 with the wrist point on axis 1) and which turn of each angle is returned.",
    },
    Entry {
        kind: Kind::IkAll,
        name: "ik_all",
        args: &[ArgGroup::Pose, ArgGroup::Hints],
        shape: Shape::IkAll,
        presence: Presence::WithIk,
        doc: "Inverse kinematics of every configuration at once, in the order of `CONFIGURATIONS` (shared subexpressions computed once); `hints[c]` is configuration c's previous joint vector.",
    },
    Entry {
        kind: Kind::ToolPoseFromPoints,
        name: "tool_pose_from_points",
        args: &[ArgGroup::Points],
        shape: Shape::PointsPose,
        presence: Presence::WithIkPoints,
        doc: "The tool's pose from the positions of its points {points} (absolute frame), or why they cannot be the rigid tool's (collinear, or off by more than the point tolerance).",
    },
    Entry {
        kind: Kind::PoseMotion,
        name: "motion_{}",
        args: &[T],
        shape: Shape::MotionPose,
        presence: Presence::PerMotion,
        doc: "The tool's pose in motion `{name}` at time `t` ({duration} s long), from its pose law; on jets of `t`, with its exact velocity and acceleration.",
    },
    Entry {
        kind: Kind::PointsMotion,
        name: "motion_{}",
        args: &[T],
        shape: Shape::MotionPoints,
        presence: Presence::PerMotion,
        doc: "The tool's pose in motion `{name}` at time `t` ({duration} s long), from its three point laws; on jets of `t`, with its exact velocity and acceleration.",
    },
];

/// The catalogue's entry of `kind`.
pub fn entry(kind: Kind) -> &'static Entry {
    CATALOGUE
        .iter()
        .find(|e| e.kind == kind)
        .unwrap_or_else(|| unreachable!("every kind has an entry: {kind:?}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_name_rules_know_every_generated_function() {
        // model/names.rs refuses model names that collide with generated functions; it sits
        // below the catalogue, so this holds the two lists together.
        use crate::model::names::GENERATED_FUNCTIONS;
        for e in CATALOGUE.iter().filter(|e| !e.name.contains("{}")) {
            assert!(
                GENERATED_FUNCTIONS.contains(&e.name),
                "{} not in names.rs",
                e.name
            );
        }
    }

    #[test]
    fn every_kind_has_one_entry_and_names_are_unique() {
        for (i, e) in CATALOGUE.iter().enumerate() {
            assert_eq!(entry(e.kind), e, "{:?} has two entries", e.kind);
            // the two kinds of motion law share the pattern: a motion has one of them
            assert!(
                CATALOGUE[..i]
                    .iter()
                    .all(|f| f.name != e.name || f.presence == Presence::PerMotion),
                "{} twice",
                e.name
            );
        }
    }
}
