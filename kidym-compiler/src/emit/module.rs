//! The generated module of a model.

use super::function::{Context, float, function};
use crate::compile::Compiled;
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// The whole `pub mod <name> { ... }` of a compiled model.
///
/// `model_path` is the absolute path of the model file (the module `include_str!`s it so
/// that cargo rebuilds when it changes; `None` leaves that out, as `kidym expand` does);
/// `runtime` the path of the runtime crate, e.g. `::kidym::runtime`.
pub fn module(c: &Compiled, model_path: Option<&str>, runtime: &TokenStream) -> TokenStream {
    let m = &c.model;
    let name = format_ident!("{}", m.name);
    let dof = Literal::usize_unsuffixed(m.dof());
    let nb = Literal::usize_unsuffixed(m.bodies.len());
    let np = Literal::usize_unsuffixed(m.points.len());
    let coordinate_names: Vec<String> = m.coordinates.iter().map(|c| c.name.clone()).collect();
    let model_name = &m.name;
    let coordinates = &coordinate_names;
    let drives: Vec<&str> = m.drives.iter().map(|d| d.name.as_str()).collect();
    let bodies: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).collect();
    let points: Vec<&str> = m.points.iter().map(|p| p.name.as_str()).collect();
    let gravity = m.gravity.map(float);
    let some = |v: Option<f64>| match v {
        Some(v) => {
            let v = float(v);
            quote!(Some(#v))
        }
        None => quote!(None),
    };
    let k = &c.constants;
    let ranges = k.ranges.iter().map(|r| match *r {
        Some((lo, hi)) => {
            let (lo, hi) = (float(lo), float(hi));
            quote!(Some((#lo, #hi)))
        }
        None => quote!(None),
    });
    let rates = k.max_rates.iter().map(|&r| some(r));
    let bounds = k.drive_bounds.iter().map(|&b| some(b));
    let tool = Literal::usize_unsuffixed(k.tool);
    let include = model_path.map(|p| {
        quote! {
            /// The model file this module was generated from.
            pub const SOURCE: &str = include_str!(#p);
        }
    });
    let motion_items = (!m.motions.is_empty()).then(|| {
        let names: Vec<&str> = m.motions.iter().map(|x| x.name.as_str()).collect();
        let durations = m.motions.iter().map(|x| float(x.duration));
        let n = Literal::usize_unsuffixed(names.len());
        let last = names.len() - 1;
        let arms = names.iter().enumerate().map(|(i, name)| {
            let f = format_ident!("motion_{}", name);
            if i == last {
                quote!(_ => #f(t))
            } else {
                let i = Literal::usize_unsuffixed(i);
                quote!(#i => #f(t))
            }
        });
        quote! {
            /// The motions of the model file, in order.
            pub const MOTIONS: [&str; #n] = [#(#names),*];
            /// Their durations, s.
            pub const DURATIONS: [f64; #n] = [#(#durations),*];

            /// One of the model's motions, for the runtime (`kidym::runtime::motion::ToolMotion`).
            #[derive(Clone, Copy, Debug, PartialEq, Eq)]
            pub struct Motion(usize);

            /// The motion named `name`.
            pub fn motion(name: &str) -> Option<Motion> {
                MOTIONS.iter().position(|m| *m == name).map(Motion)
            }

            impl #runtime::motion::ToolMotion for Motion {
                fn duration(&self) -> f64 {
                    DURATIONS[self.0]
                }
                fn pose<S: #runtime::Scalar>(&self, t: S) -> Result<#runtime::Pose<S>, #runtime::ik::IkError> {
                    match self.0 {
                        #(#arms,)*
                    }
                }
            }
        }
    });
    let cx = Context {
        runtime,
        constants: k,
    };
    let functions = c.functions.iter().map(|f| function(f, &cx));
    let ik_items = k.ik.as_ref().map(|ik| {
        let names = &ik.configurations;
        let n = Literal::usize_unsuffixed(names.len());
        let tol = float(ik.point_tolerance);
        let iters = Literal::usize_unsuffixed(ik.max_iterations);
        let reach = float(ik.reach_tolerance);
        let twins = ik.wrist_twins.iter().map(|t| match *t {
            Some(i) => {
                let i = Literal::usize_unsuffixed(i);
                quote!(Some(#i))
            }
            None => quote!(None),
        });
        let motors = k.motors.iter().map(|motor| match motor {
            Some(motor) => {
                let (g, kt, r) = (float(motor.ratio), float(motor.torque_constant), float(motor.resistance));
                quote!(Some(#runtime::Motor { ratio: #g, torque_constant: #kt, resistance: #r }))
            }
            None => quote!(None),
        });
        quote! {
            /// The configurations of the inverse kinematics, in order.
            pub const CONFIGURATIONS: [&str; #n] = [#(#names),*];
            /// Largest disagreement (m) of three given tool points with the rigid tool.
            pub const POINT_TOLERANCE: f64 = #tol;
            /// Newton iterations at most, where solutions are refined.
            pub const MAX_ITERATIONS: usize = #iters;
            /// Reach margin of the closed-form solution (m); above it a pose is out of reach.
            pub const IK_REACH_TOLERANCE: f64 = #reach;
            /// For each configuration, the one with the other wrist branch.
            pub const WRIST_TWINS: [Option<usize>; #n] = [#(#twins),*];
            /// Each drive's motor constants, where the model gives them.
            pub const MOTORS: [Option<#runtime::Motor>; #dof] = [#(#motors),*];

            impl #runtime::ArmModel for Model {
                fn configuration_count(&self) -> usize {
                    CONFIGURATIONS.len()
                }
                fn configuration_name(&self, i: usize) -> &str {
                    CONFIGURATIONS[i]
                }
                fn wrist_twin(&self, i: usize) -> Option<usize> {
                    WRIST_TWINS[i]
                }
                fn ik_all(&self, pose: &#runtime::Pose<#runtime::Jet>, hints: &[[f64; 6]], out: &mut [Result<[#runtime::Jet; 6], #runtime::ik::IkError>]) {
                    let h: [[f64; 6]; #n] = core::array::from_fn(|i| hints[i]);
                    out[..#n].copy_from_slice(&ik_all(pose, &h));
                }
                fn range(&self, i: usize) -> Option<(f64, f64)> {
                    RANGES[i]
                }
                fn max_rate(&self, i: usize) -> Option<f64> {
                    MAX_RATES[i]
                }
                fn drive_bound(&self, i: usize) -> Option<f64> {
                    DRIVE_BOUNDS[i]
                }
                fn motor(&self, i: usize) -> Option<#runtime::Motor> {
                    MOTORS[i]
                }
            }
        }
    });
    let doc = format!(
        " Model `{model_name}`, generated by kidym from its model file: {dof} coordinates, {nb} bodies, {} elements.",
        m.drives.len()
            + m.springs.len()
            + m.dampers.len()
            + m.frictions.len()
            + m.rotors.len()
            + m.forces.len()
    );
    quote! {
        #[doc = #doc]
        #[allow(unused_variables, non_snake_case, clippy::all, clippy::pedantic, clippy::nursery)]
        pub mod #name {
            use #runtime::Scalar as _;
            #include
            /// The model's name.
            pub const NAME: &str = #model_name;
            /// Degrees of freedom.
            pub const DOF: usize = #dof;
            /// The coordinates, in order.
            pub const COORDINATES: [&str; #dof] = [#(#coordinates),*];
            /// The drives, in the order of the coordinates they act on.
            pub const DRIVES: [&str; #dof] = [#(#drives),*];
            /// The bodies, parents before children.
            pub const BODIES: [&str; #nb] = [#(#bodies),*];
            /// The named points.
            pub const POINTS: [&str; #np] = [#(#points),*];
            /// The index in `BODIES` of the tool body, whose pose `forward_kinematics` returns.
            pub const TOOL: usize = #tool;
            /// Gravitational acceleration in the absolute frame, m/s².
            pub const GRAVITY: [f64; 3] = [#(#gravity),*];
            /// Range of each coordinate (`[limits]`).
            pub const RANGES: [Option<(f64, f64)>; #dof] = [#(#ranges),*];
            /// Largest |rate| of each coordinate (`[limits]`).
            pub const MAX_RATES: [Option<f64>; #dof] = [#(#rates),*];
            /// Largest |value| of each drive (`[limits]`).
            pub const DRIVE_BOUNDS: [Option<f64>; #dof] = [#(#bounds),*];

            #ik_items

            #motion_items

            #(#functions)*

            /// The model as a `kidym_runtime::Model`, for the runtime.
            #[derive(Clone, Copy, Debug, Default)]
            pub struct Model;

            impl #runtime::Model for Model {
                fn name(&self) -> &str {
                    NAME
                }
                fn dof(&self) -> usize {
                    DOF
                }
                fn coordinate_name(&self, i: usize) -> &str {
                    COORDINATES[i]
                }
                fn drive_name(&self, i: usize) -> &str {
                    DRIVES[i]
                }
                fn inverse_dynamics(&self, t: f64, q: &[f64], qd: &[f64], qdd: &[f64], drives: &mut [f64]) {
                    let out = inverse_dynamics(t, &arr(q), &arr(qd), &arr(qdd));
                    drives[..DOF].copy_from_slice(&out);
                }
                fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
                    kinetic_energy(&arr(q), &arr(qd))
                }
                fn potential_energy(&self, q: &[f64]) -> f64 {
                    potential_energy(&arr(q))
                }
                fn dissipated_power(&self, q: &[f64], qd: &[f64]) -> f64 {
                    dissipated_power(&arr(q), &arr(qd))
                }
                fn external_power(&self, t: f64, q: &[f64], qd: &[f64]) -> f64 {
                    external_power(t, &arr(q), &arr(qd))
                }
            }

            /// The first `DOF` values of a slice (panics if it is shorter, like indexing).
            fn arr(s: &[f64]) -> [f64; DOF] {
                core::array::from_fn(|i| s[i])
            }
        }
    }
}
