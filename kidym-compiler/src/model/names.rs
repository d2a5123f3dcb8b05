//! The name rules of a model file, in one table: which names each section may not use, and
//! why.
//!
//! A name ends up in one of three places, and each place has its own collisions:
//!
//! - in expressions (parameters, `let` helpers): the built-in `t`, `pi` and the functions;
//! - as a Rust identifier in the generated module: the model name is the module's name;
//!   coordinates are the variables that generated functions bind in one `let` pattern — a
//!   pattern that names a constant, unit struct or enum variant in scope matches it instead
//!   of binding, so a coordinate may not be a Rust keyword, a variant of the prelude
//!   (`None`, `Some`, `Ok`, `Err`) or an item of the generated module (`DOF`, `Model`, ...);
//!   configurations become `ik_<name>` (and `ik_<name>_refined`) beside `ik_all`; motions
//!   become `motion_<name>`, which no other generated function starts with;
//! - in CSV columns: a coordinate's rate and acceleration are `<name>_v` and `<name>_a`.
//!
//! Names the generated code derives itself (`s_q1`/`c_q1` for sine and cosine of `q1`,
//! numbered temporaries) are chosen by the emitter to avoid every input, so they need no
//! rule here. Bodies, points, drives and elements appear only as strings (and points as the
//! inputs `<point>_x`, `_y`, `_z`, which collide with nothing); they only need to be
//! identifiers.

use super::expr::Function;

/// Rust keywords (strict, reserved and weak), which cannot name a module or a variable of
/// generated code; `_` is the wildcard pattern.
pub const RUST_KEYWORDS: &[&str] = &[
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for",
    "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return",
    "self", "Self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
    "while", "async", "await", "dyn", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "gen", "_",
];

/// Enum variants of Rust's prelude: in a pattern they match instead of binding.
pub const PRELUDE_VARIANTS: &[&str] = &["None", "Some", "Ok", "Err"];

/// Names built into expressions besides the functions ([`Function::ALL`]).
pub const EXPRESSION_CONSTANTS: &[&str] = &["t", "pi"];

/// The constants and types of the generated module (`emit/module.rs`): in a pattern they
/// match instead of binding.
pub const GENERATED_ITEMS: &[&str] = &[
    "NAME",
    "DOF",
    "COORDINATES",
    "DRIVES",
    "BODIES",
    "POINTS",
    "TOOL",
    "GRAVITY",
    "RANGES",
    "MAX_RATES",
    "DRIVE_BOUNDS",
    "CONFIGURATIONS",
    "POINT_TOLERANCE",
    "MAX_ITERATIONS",
    "IK_REACH_TOLERANCE",
    "WRIST_TWINS",
    "MOTORS",
    "MOTIONS",
    "DURATIONS",
    "SOURCE",
    "Model",
    "Motion",
];

/// The functions of the generated module other than `ik_<configuration>` and
/// `motion_<name>` (`compile.rs`, `ik/mod.rs`, `emit/module.rs`).
pub const GENERATED_FUNCTIONS: &[&str] = &[
    "inverse_dynamics",
    "rigid_body_dynamics",
    "kinetic_energy",
    "potential_energy",
    "dissipated_power",
    "external_power",
    "forward_kinematics",
    "body_poses",
    "points",
    "body_twists",
    "jacobian",
    "body_accelerations",
    "mass_matrix",
    "gravity_vector",
    "bias_forces",
    "coriolis_matrix",
    "forward_dynamics",
    "ik_all",
    "tool_pose_from_points",
    "motion",
    "arr",
];

/// Crates the generated code or its user refer to by name: a module of that name beside
/// them makes their paths ambiguous.
pub const CRATES: &[&str] = &[
    "kidym",
    "kidym_runtime",
    "kidym_macros",
    "kidym_compiler",
    "core",
    "std",
    "alloc",
];

/// Suffixes of the CSV columns of a coordinate's rate and acceleration.
pub const RATE_SUFFIXES: &[&str] = &["_v", "_a"];

/// What a name names: each kind has its own rules.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NameKind {
    /// `[model] name`: the generated module.
    Model,
    /// A coordinate: variables of generated functions, CSV columns.
    Coordinate,
    /// A parameter: a name in expressions, folded to a number.
    Parameter,
    /// A body: a string of `BODIES`; `base` is the absolute frame.
    Body,
    /// A point: a string of `POINTS`, and the inputs `<name>_x`, `_y`, `_z`.
    Point,
    /// A drive: a string of `DRIVES`.
    Drive,
    /// A configuration: `ik_<name>`.
    Configuration,
    /// A motion: `motion_<name>`.
    Motion,
}

/// Why a name is refused: the rest of the message after "… name `x`", the label under it,
/// and what to do.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Refusal {
    /// "is a Rust keyword", ...
    pub reason: String,
    /// The label at the name.
    pub label: String,
    /// The help.
    pub help: String,
}

/// Whether `name` is a plain identifier (`[A-Za-z_][A-Za-z0-9_]*`).
pub fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Whether `name` is built into expressions (`t`, `pi`, a function).
pub fn is_builtin(name: &str) -> bool {
    EXPRESSION_CONSTANTS.contains(&name) || Function::by_name(name).is_some()
}

/// The first rule of `kind` that `name` breaks, if any.
pub fn check(kind: NameKind, name: &str) -> Option<Refusal> {
    let refuse = |reason: &str, label: &str, help: &str| {
        Some(Refusal {
            reason: reason.into(),
            label: label.into(),
            help: help.into(),
        })
    };
    match kind {
        NameKind::Model => {
            let label = "the generated module is named after the model";
            let help = "use letters, digits and `_`, starting with a letter, e.g. \"puma560\"";
            if !is_identifier(name) || (RUST_KEYWORDS.contains(&name) && name != "_") {
                refuse("is not an identifier", label, help)
            } else if name == "_" {
                refuse(
                    "is the wildcard `_`, which cannot name a module",
                    label,
                    help,
                )
            } else if CRATES.contains(&name) {
                refuse(
                    &format!("is the name of the crate `{name}`"),
                    label,
                    "a module of this name makes the crate's paths ambiguous where the model is used: rename the model, e.g. \"arm\"",
                )
            } else {
                None
            }
        }
        NameKind::Coordinate => {
            let label = "not usable as a coordinate name";
            let help = "name coordinates like q1, phi, s_lift";
            if !is_identifier(name) {
                refuse(
                    "is not an identifier (letters, digits and `_`, starting with a letter)",
                    label,
                    help,
                )
            } else if name == "_" {
                refuse(
                    "is the wildcard `_`, which binds nothing",
                    label,
                    "coordinates are variables of the generated functions: name them like q1, phi, s_lift",
                )
            } else if RUST_KEYWORDS.contains(&name) {
                refuse(
                    "is a Rust keyword",
                    label,
                    "coordinates are variables of the generated functions: name them like q1, phi, s_lift",
                )
            } else if is_builtin(name) {
                refuse(
                    "is reserved (`t` is time, `pi` and the function names are built in)",
                    label,
                    help,
                )
            } else if RATE_SUFFIXES.iter().any(|s| name.ends_with(s)) {
                refuse(
                    "ends in `_v` or `_a`, which name the rates and accelerations of coordinates",
                    label,
                    help,
                )
            } else if PRELUDE_VARIANTS.contains(&name) {
                refuse(
                    &format!("is Rust's `{name}`"),
                    "a variant of Option or Result in the generated code",
                    "coordinates are variables of the generated functions, where this name is a pattern of its own: name them like q1, phi, s_lift",
                )
            } else if GENERATED_ITEMS.contains(&name) {
                refuse(
                    &format!("is taken by the generated module's `{name}`"),
                    "an item of the generated module",
                    "coordinates are variables of the generated functions, where a constant or type of this name is in scope: name them like q1, phi, s_lift (names are case-sensitive: a lower-case form is free)",
                )
            } else {
                None
            }
        }
        NameKind::Parameter => (!is_identifier(name) || is_builtin(name)).then(|| Refusal {
            reason: "is not usable".into(),
            label: "not a free identifier".into(),
            help: "parameter names are identifiers other than t, pi and the function names".into(),
        }),
        NameKind::Body => (name == "base" || !is_identifier(name)).then(|| Refusal {
            reason: "is not usable".into(),
            label: if name == "base" {
                "`base` is the absolute frame"
            } else {
                "not an identifier"
            }
            .into(),
            help: "name bodies with identifiers other than `base`, e.g. \"link1\"".into(),
        }),
        NameKind::Point => (!is_identifier(name)).then(|| Refusal {
            reason: "is not an identifier".into(),
            label: "not an identifier".into(),
            help: "name points like K, tip, E".into(),
        }),
        NameKind::Drive => (!is_identifier(name)).then(|| Refusal {
            reason: "is not an identifier".into(),
            label: "not an identifier".into(),
            help: "name drives like M1, F_lift".into(),
        }),
        NameKind::Configuration => {
            if !is_identifier(name) {
                refuse(
                    "is not an identifier",
                    "not an identifier",
                    "configurations name generated functions (ik_<name>): use letters, digits and `_`, starting with a letter, e.g. lun, upper, elbow_down",
                )
            } else if GENERATED_FUNCTIONS.contains(&format!("ik_{name}").as_str()) {
                refuse(
                    &format!("would name the function `ik_{name}`"),
                    "taken by a generated function",
                    &format!(
                        "`ik_{name}` computes every configuration at once: rename the configuration, e.g. lun, upper, elbow_down"
                    ),
                )
            } else {
                None
            }
        }
        NameKind::Motion => (!is_identifier(name)).then(|| Refusal {
            reason: "is not an identifier".into(),
            label: "not an identifier".into(),
            help: "name motions like spiral, weld_seam: they name generated functions".into(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coordinates_that_break_generated_code_are_refused() {
        for n in [
            "DOF", "NAME", "Model", "Motion", "None", "Some", "Ok", "Err", "_", "Self", "SOURCE",
            "fn", "t", "sin", "q1_v", "1q",
        ] {
            assert!(check(NameKind::Coordinate, n).is_some(), "{n}");
        }
        for n in ["q1", "dof", "none", "model", "s_q1", "points", "arr", "_q"] {
            assert_eq!(check(NameKind::Coordinate, n), None, "{n}");
        }
    }

    #[test]
    fn other_kinds() {
        assert!(check(NameKind::Model, "kidym").is_some());
        assert!(check(NameKind::Model, "_").is_some());
        assert!(check(NameKind::Model, "fn").is_some());
        assert_eq!(check(NameKind::Model, "DOF"), None);
        assert!(check(NameKind::Configuration, "all").is_some());
        assert_eq!(check(NameKind::Configuration, "lun"), None);
        assert!(check(NameKind::Parameter, "pi").is_some());
        assert_eq!(check(NameKind::Parameter, "DOF"), None);
        assert_eq!(check(NameKind::Motion, "DOF"), None);
    }
}
