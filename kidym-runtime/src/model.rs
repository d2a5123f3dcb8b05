//! The interface every compiled model offers to the runtime.

/// A compiled model, as the runtime sees it: object-safe and on `f64`.
///
/// `kidym::model!` generates a unit struct `Model` implementing this trait in every model
/// module, and the CLI's interpreter implements it for a model read at run time, so the same
/// runtime code drives both. Slices have length [`Model::dof`] (coordinates, rates,
/// accelerations, drive values in the order of the coordinates they act on); shorter slices
/// make the methods panic, longer ones are read only up to `dof`.
pub trait Model {
    /// The model's name (`[model] name`).
    fn name(&self) -> &str;
    /// The number of coordinates (degrees of freedom).
    fn dof(&self) -> usize;
    /// The name of coordinate `i` (`i < dof`).
    fn coordinate_name(&self, i: usize) -> &str;
    /// The name of the drive of coordinate `i` (`i < dof`).
    fn drive_name(&self, i: usize) -> &str;
    /// Inverse dynamics: the drive values (N·m or N) that realise `qdd` at the state
    /// `(t, q, qd)`, with every element of the model (gravity, springs, dampers, friction,
    /// rotors, given forces).
    fn inverse_dynamics(&self, t: f64, q: &[f64], qd: &[f64], qdd: &[f64], drives: &mut [f64]);
    /// Kinetic energy of the bodies and rotors, J.
    fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64;
    /// Potential energy of gravity and springs, J.
    fn potential_energy(&self, q: &[f64]) -> f64;
    /// Power dissipated by dampers and friction (non-negative), W.
    fn dissipated_power(&self, q: &[f64], qd: &[f64]) -> f64;
    /// Power of the given forces and moments (`force` elements) on the bodies, W.
    fn external_power(&self, t: f64, q: &[f64], qd: &[f64]) -> f64;
}
