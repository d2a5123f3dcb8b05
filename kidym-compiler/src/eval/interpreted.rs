//! A compiled model run by the interpreter, behind the runtime's `Model` trait.

use crate::compile::{Compiled, Function};
use std::cell::RefCell;

/// A compiled model evaluated by the interpreter.
///
/// ```
/// use kidym_runtime::Model as _;
/// let text = "[model]\nname = \"p\"\ncoordinates = [\"x\"]\n[[body]]\nname = \"cart\"\nframe = \"tx(x)\"\nmass = 2\n[[element]]\nkind = \"drive\"\nname = \"F\"\ncoordinate = \"x\"\n";
/// let m = kidym_compiler::eval::Interpreted::new(kidym_compiler::compile("p.toml", text).unwrap());
/// let mut f = [0.0];
/// m.inverse_dynamics(0.0, &[0.3], &[0.0], &[1.5], &mut f);
/// assert_eq!(f[0], 3.0);
/// ```
pub struct Interpreted {
    compiled: Compiled,
    scratch: RefCell<(Vec<f64>, Vec<f64>)>,
}

impl Interpreted {
    /// Wraps a compiled model.
    pub fn new(compiled: Compiled) -> Self {
        Interpreted {
            compiled,
            scratch: RefCell::new((Vec::new(), Vec::new())),
        }
    }

    /// The compiled model.
    pub fn compiled(&self) -> &Compiled {
        &self.compiled
    }

    /// Runs function `name` on the given argument groups (in the function's order),
    /// returning its outputs. `None` if there is no such function.
    pub fn call(&self, name: &str, args: &[&[f64]]) -> Option<Vec<f64>> {
        let f = self.compiled.function(name)?;
        let mut out = vec![0.0; f.program.outputs.len()];
        self.run(f, args, &mut out);
        Some(out)
    }

    fn run(&self, f: &Function, args: &[&[f64]], out: &mut [f64]) {
        let dof = self.compiled.model.dof();
        let mut scratch = self.scratch.borrow_mut();
        let (inputs, slots) = &mut *scratch;
        inputs.clear();
        for (group, a) in f.args.iter().zip(args) {
            match group {
                crate::ArgGroup::Time => inputs.push(a[0]),
                _ => inputs.extend_from_slice(&a[..dof]),
            }
        }
        super::run(&f.program, inputs, slots, out);
    }

    fn scalar(&self, name: &str, args: &[&[f64]]) -> f64 {
        let f = self
            .compiled
            .function(name)
            .expect("every compiled model has its energy functions");
        let mut out = [0.0];
        self.run(f, args, &mut out);
        out[0]
    }
}

impl kidym_runtime::Model for Interpreted {
    fn name(&self) -> &str {
        &self.compiled.model.name
    }
    fn dof(&self) -> usize {
        self.compiled.model.dof()
    }
    fn coordinate_name(&self, i: usize) -> &str {
        &self.compiled.model.coordinates[i].name
    }
    fn drive_name(&self, i: usize) -> &str {
        &self.compiled.model.drives[i].name
    }
    fn inverse_dynamics(&self, t: f64, q: &[f64], qd: &[f64], qdd: &[f64], drives: &mut [f64]) {
        let f = self
            .compiled
            .function("inverse_dynamics")
            .expect("every compiled model has inverse dynamics");
        let dof = self.dof();
        self.run(f, &[&[t], q, qd, qdd], &mut drives[..dof]);
    }
    fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        self.scalar("kinetic_energy", &[q, qd])
    }
    fn potential_energy(&self, q: &[f64]) -> f64 {
        self.scalar("potential_energy", &[q])
    }
    fn dissipated_power(&self, q: &[f64], qd: &[f64]) -> f64 {
        self.scalar("dissipated_power", &[q, qd])
    }
    fn external_power(&self, t: f64, q: &[f64], qd: &[f64]) -> f64 {
        self.scalar("external_power", &[&[t], q, qd])
    }
}
