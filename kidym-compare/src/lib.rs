//! Every configuration of an arm side by side along a tool motion: joint laws, driving
//! moments, their work and further energy measures, feasibility, and the configuration a
//! criterion selects — the paper's "replicate" and its steps 6–8 — and its reports.
//!
//! This is the std half of kidym's runtime. It drives any model through the traits of the
//! `no_std` core, [`kidym_runtime`] ([`ArmModel`](kidym_runtime::ArmModel) for the inverse
//! kinematics and dynamics, [`ToolMotion`](kidym_runtime::motion::ToolMotion) for the
//! motion), so a generated model and the interpreter of the `kidym` CLI compare alike; it
//! allocates (one [`Comparison`] per run, the samples on request) and writes files, which
//! the core does not. The `kidym` crate re-exports it as `kidym::compare`.
//!
//! [`compare`] makes one pass over time. At each sample it evaluates the tool pose on jets,
//! solves the inverse kinematics of every configuration at once (exact joint rates and
//! accelerations, no differencing), runs the inverse dynamics of each configuration being
//! followed and accumulates the integrals by composite Simpson
//! ([`kidym_runtime::quadrature`], order 4). A configuration that cannot carry the motion
//! out is marked infeasible with the time and the reason, and the others go on. [`report`]
//! turns the result into a table, a JSON document and CSV files.
//!
//! # The measures
//! For a configuration with drive values `M_i(t)` and joint rates `q̇_i(t)`, the drive
//! powers are `p_i = M_i q̇_i` (W) and, over `[0, T]`:
//! - work of drive i, `A_i = ∫ p_i dt` (the paper's formula 16), and the total `A = Σ A_i`;
//! - energy drawn without regeneration, `∫ Σ_i max(p_i, 0) dt`: each drive pays for the
//!   power it delivers and gets nothing back for the power it absorbs;
//! - absolute energy, `∫ Σ_i |p_i| dt`;
//! - electrical energy drawn (where every drive has a [`Motor`](kidym_runtime::Motor)): the motor
//!   current `i_i = M_i / (G_i k_i)` (joint torque over gear ratio and torque constant), the
//!   copper loss `R_i i_i²`, the electrical power `p_i + R_i i_i²`, and the energy drawn from
//!   the supply `∫ Σ_i max(p_i + R_i i_i², 0) dt` — each drive's amplifier draws on its own,
//!   regenerated power is not returned to the supply or to the other drives;
//! - peak `|M_i|` (N·m) and peak `|q̇_i|` (rad/s) per drive;
//! - kinetic energy `T` and potential energy `Π` at the start and the end, the energy
//!   dissipated `∫ P_diss dt` and the external work `∫ P_ext dt` of given forces.
//!
//! The work–energy theorem ties them together: `A + ∫P_ext = (T_end − T_start) +
//! (Π_end − Π_start) + ∫P_diss`, to the quadrature's accuracy
//! (`Measures::balance_residual`). For a frictionless rest-to-rest motion the total work is
//! thus `Π_end − Π_start`, whatever the path: the paper's criterion then measures the change
//! of potential energy; the energy drawn depends on the whole motion.
//!
//! Integrands with kinks — the `max` and `|·|` measures where a power changes sign, the work
//! and dissipation of Coulomb friction where a rate does — make Simpson's rule converge more
//! slowly (order 2 from each kink). The work of a smooth motion without Coulomb friction, and
//! the balance residual always (the kinks cancel in the power balance, whose integrand is
//! `dT/dt + dΠ/dt`), keep order 4.
//!
//! # Example
//! ```
//! use kidym_compare::{Criterion, Options};
//! let options = Options { samples: 2001, criterion: Criterion::EnergyDrawn, ..Options::default() };
//! assert_eq!(options.samples(), 2001);
//! assert_eq!("energy-drawn".parse::<Criterion>(), Ok(Criterion::EnergyDrawn));
//! ```
//! (`compare` itself needs a model: see the tests of the `kidym` package.)

#![warn(missing_docs)]

mod outcome;
mod pass;
pub mod report;
mod resolution;
mod select;
mod singular;
pub mod sweep;
mod track;
pub mod verify;

pub use outcome::{
    Comparison, Configuration, Crossing, Infeasibility, Measures, Reason, Samples, Selection,
};
pub use pass::compare;
pub use resolution::BALANCE_TOLERANCE;
pub use select::select;
pub use track::{JUMP_TOLERANCE, KINK_TOLERANCE};
pub use verify::{Convergence, Simulate, Verification, VerifyError, verify, verify_converging};

use core::fmt;

/// What "least energy" means when one configuration is selected.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Criterion {
    /// The least `|total work|` of the drives — the paper's criterion (the default).
    #[default]
    TotalWork,
    /// The least energy drawn without regeneration, `∫ Σ max(M_i q̇_i, 0) dt`.
    EnergyDrawn,
    /// The least absolute energy, `∫ Σ |M_i q̇_i| dt`.
    EnergyAbsolute,
    /// The least electrical energy drawn from the supply, with copper losses. Needs motor
    /// constants on every drive; without them the comparison selects by
    /// [`Criterion::EnergyDrawn`] and says so.
    Electrical,
    /// The smallest largest `|M_i|` over the motion and the drives.
    PeakDrive,
    /// The smallest largest `|q̇_i|` over the motion and the coordinates.
    PeakRate,
}

impl Criterion {
    /// Every criterion, in the order of the documentation.
    pub const ALL: [Criterion; 6] = [
        Criterion::TotalWork,
        Criterion::EnergyDrawn,
        Criterion::EnergyAbsolute,
        Criterion::Electrical,
        Criterion::PeakDrive,
        Criterion::PeakRate,
    ];

    /// The criterion's name on the command line and in JSON: `total-work`, `energy-drawn`,
    /// `energy-absolute`, `electrical`, `peak-drive`, `peak-rate`.
    pub fn name(self) -> &'static str {
        match self {
            Criterion::TotalWork => "total-work",
            Criterion::EnergyDrawn => "energy-drawn",
            Criterion::EnergyAbsolute => "energy-absolute",
            Criterion::Electrical => "electrical",
            Criterion::PeakDrive => "peak-drive",
            Criterion::PeakRate => "peak-rate",
        }
    }

    /// What the criterion minimises, in words (with its unit).
    pub fn description(self) -> &'static str {
        match self {
            Criterion::TotalWork => "least |total work| of the drives, J (the paper's)",
            Criterion::EnergyDrawn => "least energy drawn without regeneration, J",
            Criterion::EnergyAbsolute => "least absolute energy, J",
            Criterion::Electrical => "least electrical energy drawn, with copper losses, J",
            Criterion::PeakDrive => "least peak |drive value|, N·m",
            Criterion::PeakRate => "least peak |joint rate|, rad/s",
        }
    }

    /// The unit of the criterion's value.
    pub fn unit(self) -> &'static str {
        match self {
            Criterion::PeakDrive => "N·m",
            Criterion::PeakRate => "rad/s",
            _ => "J",
        }
    }
}

impl fmt::Display for Criterion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown criterion name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownCriterion;

impl fmt::Display for UnknownCriterion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("unknown criterion; the criteria are ")?;
        for (k, c) in Criterion::ALL.iter().enumerate() {
            if k > 0 {
                f.write_str(", ")?;
            }
            f.write_str(c.name())?;
        }
        Ok(())
    }
}

impl core::str::FromStr for Criterion {
    type Err = UnknownCriterion;
    /// Parses [`Criterion::name`] (case-insensitive, `_` for `-` accepted).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Criterion::ALL
            .into_iter()
            .find(|c| {
                c.name().len() == s.len()
                    && c.name()
                        .bytes()
                        .zip(s.bytes())
                        .all(|(a, b)| a == b.to_ascii_lowercase() || (a == b'-' && b == b'_'))
            })
            .ok_or(UnknownCriterion)
    }
}

/// How to compare.
#[derive(Clone, Debug)]
pub struct Options {
    /// The number of samples over `[0, T]`, ends included: `t_k = k T / (N − 1)`. Composite
    /// Simpson needs an even number of intervals, so an even number is rounded up to the next
    /// odd one, and fewer than 3 become 3 ([`Options::samples`] gives the number used).
    /// Default 1001.
    pub samples: usize,
    /// The selection criterion. Default: the paper's, [`Criterion::TotalWork`].
    pub criterion: Criterion,
    /// The configurations to follow (numbers as in `ArmModel::configuration_name`, in the
    /// order to report them); `None`: all.
    pub configurations: Option<Vec<usize>>,
    /// Whether to keep the sampled joint laws and drive values of every configuration (an
    /// infeasible one up to the sample before it failed), for export: [`report::write_csv`].
    /// They take `4 × 6 × samples` numbers per configuration. Default `false`.
    pub keep_samples: bool,
    /// Two configurations tie when their criterion values differ by at most this, relative
    /// to the motion's scale for the criterion: the largest absolute energy of the
    /// configurations for the energy criteria, the largest peak for the peaks (see
    /// [`select`]). Default `1e-9`.
    pub tie_tolerance: f64,
    /// The largest work–energy balance residual, relative to a configuration's absolute
    /// energy, that it accepts as the quadrature's error; beyond it the configuration is
    /// infeasible, as the samples do not resolve its motion ([`Reason::Unresolved`]).
    /// Default [`BALANCE_TOLERANCE`] (1e-6); `f64::INFINITY` turns the check off.
    pub balance_tolerance: f64,
    /// The motion's name, for the reports (`None`: unnamed).
    pub label: Option<String>,
    /// Called with (samples done, samples in all) every hundredth of the way, for a
    /// progress display (`None`: no calls).
    pub progress: Option<fn(usize, usize)>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            samples: 1001,
            criterion: Criterion::TotalWork,
            configurations: None,
            keep_samples: false,
            tie_tolerance: 1e-9,
            balance_tolerance: BALANCE_TOLERANCE,
            label: None,
            progress: None,
        }
    }
}

impl Options {
    /// The number of samples used: [`Options::samples`] made odd and at least 3.
    pub fn samples(&self) -> usize {
        kidym_runtime::quadrature::odd_samples(self.samples)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn criterion_names_round_trip() {
        for c in Criterion::ALL {
            assert_eq!(c.name().parse::<Criterion>(), Ok(c));
        }
        assert_eq!("Total_Work".parse::<Criterion>(), Ok(Criterion::TotalWork));
        assert_eq!("work".parse::<Criterion>(), Err(UnknownCriterion));
        assert!(
            UnknownCriterion
                .to_string()
                .ends_with("electrical, peak-drive, peak-rate")
        );
    }
}
