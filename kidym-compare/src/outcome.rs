//! What a comparison produces: per configuration its measures or why it is infeasible, the
//! selection, and (on request) the sampled laws.

use crate::Criterion;
use crate::report::Sig;
use core::fmt;
use kidym_runtime::ik::{Boundary, IkError};
use kidym_runtime::quadrature::sample_time;

/// The result of [`compare`](crate::compare): every configuration followed, side by side.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// The model's name.
    pub model: String,
    /// The motion's name ([`Options::label`](crate::Options::label)), if given.
    pub motion: Option<String>,
    /// The motion's duration `T`, s.
    pub duration: f64,
    /// The number of samples `N` (odd): `t_k = k T / (N − 1)`.
    pub samples: usize,
    /// The model's coordinates, in order.
    pub coordinates: Vec<String>,
    /// The model's drives, in the order of the coordinates they act on.
    pub drives: Vec<String>,
    /// Every configuration of the model, by number (for [`Crossing::branch`]).
    pub configuration_names: Vec<String>,
    /// The criterion asked for.
    pub criterion: Criterion,
    /// The criterion the selection used: [`Comparison::criterion`], unless that could not be
    /// evaluated (electrical energy without motor constants) — see [`Comparison::notes`].
    pub criterion_used: Criterion,
    /// Remarks on the comparison as a whole (a criterion that fell back, ...).
    pub notes: Vec<String>,
    /// The configurations followed, in the order of [`Options::configurations`](crate::Options::configurations).
    pub configurations: Vec<Configuration>,
    /// The configuration the criterion selects among the feasible ones.
    pub selection: Selection,
}

/// The configuration a criterion selects among the feasible ones.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Selection {
    /// This one (a position in [`Comparison::configurations`]).
    Chosen(usize),
    /// Several are equal within the tie tolerance (positions in
    /// [`Comparison::configurations`], in order).
    Tie(Vec<usize>),
    /// No configuration can carry the motion out.
    NoneFeasible,
}

impl Comparison {
    /// The time step `h = T / (N − 1)`, s.
    pub fn step(&self) -> f64 {
        self.duration / (self.samples - 1) as f64
    }

    /// The time of sample `k`, `k T / (N − 1)`, s (exactly `T` at the last sample).
    pub fn time(&self, k: usize) -> f64 {
        sample_time(k, self.samples, self.duration)
    }

    /// The selected configuration, if exactly one is.
    pub fn selected(&self) -> Option<&Configuration> {
        match self.selection {
            Selection::Chosen(i) => self.configurations.get(i),
            _ => None,
        }
    }

    /// The configuration named `name`, among those followed.
    pub fn configuration(&self, name: &str) -> Option<&Configuration> {
        self.configurations.iter().find(|c| c.name == name)
    }
}

/// One configuration along the motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Configuration {
    /// Its number in the model (`ArmModel::configuration_name`).
    pub index: usize,
    /// Its name.
    pub name: String,
    /// Why it cannot carry the motion out, if it cannot.
    pub infeasible: Option<Infeasibility>,
    /// Its measures, if feasible (`None` exactly when [`Configuration::infeasible`] is set:
    /// an infeasible configuration reports no numbers).
    pub measures: Option<Measures>,
    /// Where its joint path continued in the other wrist branch (the wrist singularity,
    /// `q5 = 0`, crossed), in order of time.
    pub crossings: Vec<Crossing>,
    /// Its sampled laws, if [`Options::keep_samples`](crate::Options::keep_samples): every
    /// sample, or for an infeasible configuration those before the one where it failed.
    pub samples: Option<Samples>,
}

impl Configuration {
    /// Whether it carries the whole motion out.
    pub fn feasible(&self) -> bool {
        self.infeasible.is_none()
    }
}

/// The measures of a feasible configuration (SI units: J, N·m, rad/s). Definitions: see the
/// [module documentation](super).
#[derive(Clone, Debug, PartialEq)]
pub struct Measures {
    /// Work of each drive `∫ M_i q̇_i dt`, J.
    pub work: Vec<f64>,
    /// The total work `Σ_i ∫ M_i q̇_i dt`, J.
    pub total_work: f64,
    /// Energy drawn without regeneration `∫ Σ_i max(M_i q̇_i, 0) dt`, J.
    pub energy_drawn: f64,
    /// Absolute energy `∫ Σ_i |M_i q̇_i| dt`, J.
    pub energy_absolute: f64,
    /// Electrical energy drawn from the supply `∫ Σ_i max(M_i q̇_i + R_i i_i², 0) dt`, J,
    /// where every drive has motor constants.
    pub electrical: Option<f64>,
    /// Largest `|M_i|` of each drive over the motion, N·m.
    pub peak_drive: Vec<f64>,
    /// Largest `|q̇_i|` of each coordinate over the motion, rad/s.
    pub peak_rate: Vec<f64>,
    /// Kinetic energy at the start, J.
    pub kinetic_start: f64,
    /// Kinetic energy at the end, J.
    pub kinetic_end: f64,
    /// Potential energy at the start, J.
    pub potential_start: f64,
    /// Potential energy at the end, J.
    pub potential_end: f64,
    /// Energy dissipated by dampers and friction `∫ P_diss dt`, J.
    pub dissipated: f64,
    /// Work of the given forces `∫ P_ext dt`, J.
    pub external: f64,
}

impl Measures {
    /// Whether every number is finite (they are, unless the model's values are so large
    /// that the sums overflow).
    pub fn all_finite(&self) -> bool {
        let scalars = [
            self.total_work,
            self.energy_drawn,
            self.energy_absolute,
            self.electrical.unwrap_or(0.0),
            self.kinetic_start,
            self.kinetic_end,
            self.potential_start,
            self.potential_end,
            self.dissipated,
            self.external,
            self.balance_residual(),
        ];
        scalars
            .iter()
            .chain(&self.work)
            .chain(&self.peak_drive)
            .chain(&self.peak_rate)
            .all(|x| x.is_finite())
    }

    /// `total_work + external − (ΔT + ΔΠ + dissipated)`, J: zero by the work–energy
    /// theorem, up to the quadrature error.
    pub fn balance_residual(&self) -> f64 {
        self.total_work + self.external
            - ((self.kinetic_end - self.kinetic_start)
                + (self.potential_end - self.potential_start)
                + self.dissipated)
    }

    /// The drive with the largest peak `|M_i|`, and that peak.
    pub fn largest_peak_drive(&self) -> (usize, f64) {
        largest(&self.peak_drive)
    }

    /// The coordinate with the largest peak `|q̇_i|`, and that peak.
    pub fn largest_peak_rate(&self) -> (usize, f64) {
        largest(&self.peak_rate)
    }
}

fn largest(v: &[f64]) -> (usize, f64) {
    v.iter()
        .copied()
        .enumerate()
        .fold((0, 0.0), |b, (i, x)| if x > b.1 { (i, x) } else { b })
}

/// Where a joint path continued in another IK branch.
#[derive(Clone, Debug, PartialEq)]
pub struct Crossing {
    /// The time of the first sample in the new branch, s.
    pub time: f64,
    /// The branch (configuration number) the path continues in.
    pub branch: usize,
    /// The singularity crossed: `Wrist` into the wrist twin, `Shoulder` where the wrist
    /// point crossed axis 1 of an arm without shoulder offset, into the shoulder twin.
    pub singularity: Boundary,
}

/// Why a configuration cannot carry the motion out, and from when.
#[derive(Clone, Debug, PartialEq)]
pub struct Infeasibility {
    /// The time of the first sample that fails, s.
    pub time: f64,
    /// What fails there.
    pub reason: Reason,
}

impl fmt::Display for Infeasibility {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "at t = {} s: {}", Sig(self.time), self.reason)
    }
}

/// What makes a configuration infeasible.
#[derive(Clone, Debug, PartialEq)]
pub enum Reason {
    /// The motion gave no pose (three point laws that do not describe the rigid tool, ...):
    /// every configuration fails alike.
    Motion(IkError),
    /// The configuration has no joint values for the pose: out of reach (where and by how
    /// much) or on a singularity with unbounded rates.
    Ik(IkError),
    /// A coordinate left its range.
    Range {
        /// The coordinate's name.
        coordinate: String,
        /// Its value, rad.
        value: f64,
        /// The range, rad.
        range: (f64, f64),
    },
    /// A coordinate's rate exceeded its limit.
    Rate {
        /// The coordinate's name.
        coordinate: String,
        /// The rate, rad/s.
        rate: f64,
        /// The limit of `|q̇|`, rad/s.
        limit: f64,
    },
    /// A drive exceeded its bound.
    Drive {
        /// The drive's name.
        drive: String,
        /// The drive value, N·m.
        value: f64,
        /// The bound of `|M|`, N·m.
        bound: f64,
    },
    /// The joint path jumped between two samples by more than its rates explain (by more
    /// than [`JUMP_TOLERANCE`](crate::JUMP_TOLERANCE)): a near-singular swing the samples
    /// do not resolve.
    Jump {
        /// The coordinate's name.
        coordinate: String,
        /// The unexplained step, rad.
        by: f64,
    },
    /// A joint's rate changed between two samples by more than its accelerations explain
    /// (by more than [`KINK_TOLERANCE`](crate::KINK_TOLERANCE) and than `h max |q̈|`): a kink
    /// in the joint law, which takes an impulsive drive moment — a corner in the tool law,
    /// or a singular boundary touched between samples.
    Kink {
        /// The coordinate's name.
        coordinate: String,
        /// The change of its rate between the samples, rad/s.
        change: f64,
        /// The part its accelerations do not explain, rad/s.
        by: f64,
    },
    /// The samples do not resolve the motion: the work–energy balance, which only the
    /// quadrature's error keeps from zero, misses by more than
    /// [`BALANCE_TOLERANCE`](crate::BALANCE_TOLERANCE) of the absolute energy — a joint
    /// swings (next to a singularity) faster than the samples follow its power. Found once
    /// the motion is over; the time is that of the sample where a drive's power is least
    /// resolved (its largest fourth difference).
    Unresolved {
        /// The coordinate whose drive's power is least resolved there.
        coordinate: String,
        /// The balance residual, J.
        residual: f64,
        /// The absolute energy, J: the scale the residual is measured against.
        energy: f64,
        /// A number of samples that should resolve it (Simpson's order 4 from this run's
        /// residual, with a margin of 2 in the residual).
        samples: usize,
        /// The tolerance, [`Options::balance_tolerance`](crate::Options::balance_tolerance).
        tolerance: f64,
    },
    /// The model produced a number that is not finite.
    NotFinite {
        /// Which quantity.
        quantity: String,
    },
    /// The motion's duration is not a positive finite number.
    Duration(f64),
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Reason::Motion(e) => write!(f, "the motion gives no tool pose: {e}"),
            Reason::Ik(e) => write!(f, "{e}"),
            Reason::Range {
                coordinate,
                value,
                range: (lo, hi),
            } => {
                let by = if *value < *lo { lo - value } else { value - hi };
                write!(
                    f,
                    "{coordinate} = {} rad leaves its range [{}, {}] rad by {} rad",
                    Sig(*value),
                    Sig(*lo),
                    Sig(*hi),
                    Sig(by)
                )
            }
            Reason::Rate {
                coordinate,
                rate,
                limit,
            } => write!(
                f,
                "the rate of {coordinate}, {} rad/s, exceeds its limit {} rad/s",
                Sig(*rate),
                Sig(*limit)
            ),
            Reason::Drive {
                drive,
                value,
                bound,
            } => write!(
                f,
                "{drive} = {} N·m exceeds its bound {} N·m",
                Sig(*value),
                Sig(*bound)
            ),
            Reason::Jump { coordinate, by } => write!(
                f,
                "{coordinate} jumps by {} rad between samples, more than its rates explain (a near-singular swing; more samples may resolve it)",
                Sig(*by)
            ),
            Reason::Kink {
                coordinate,
                change,
                by,
            } => write!(
                f,
                "the rate of {coordinate} changes by {} rad/s between samples, {} rad/s more than its accelerations explain (a kink: a corner in the tool law, or a singular boundary touched between samples; more samples tell which)",
                Sig(*change),
                Sig(*by)
            ),
            Reason::Unresolved {
                coordinate,
                residual,
                energy,
                samples,
                tolerance,
            } => write!(
                f,
                "the samples do not resolve the motion (a swing faster than the samples, worst at {coordinate}): the work–energy balance misses by {} J of the {} J through the drives ({}, over the {} the quadrature allows); --samples {samples} should resolve it",
                Sig(*residual),
                Sig(*energy),
                Sig(residual.abs() / energy),
                Sig(*tolerance)
            ),
            Reason::NotFinite { quantity } => {
                write!(f, "the model gives a non-finite {quantity}")
            }
            Reason::Duration(d) => write!(
                f,
                "the motion's duration is {d} s; it must be positive and finite"
            ),
        }
    }
}

/// The sampled laws of one configuration: `N` rows of `dof` numbers each, row-major
/// (sample `k`, coordinate `i` at `k·dof + i`).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Samples {
    /// The number of numbers per row (the model's degrees of freedom).
    pub dof: usize,
    /// Joint values `q`, rad.
    pub q: Vec<f64>,
    /// Joint rates `q̇`, rad/s.
    pub qd: Vec<f64>,
    /// Joint accelerations `q̈`, rad/s².
    pub qdd: Vec<f64>,
    /// Drive values `M`, N·m.
    pub drive: Vec<f64>,
}

impl Samples {
    /// The number of samples.
    pub fn len(&self) -> usize {
        self.q.len().checked_div(self.dof).unwrap_or(0)
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }

    /// Row `k` of `v` (one of the fields).
    pub fn row<'a>(&self, v: &'a [f64], k: usize) -> &'a [f64] {
        &v[k * self.dof..(k + 1) * self.dof]
    }

    /// The power of drive `i` at sample `k`, `M_i q̇_i`, W (as the comparison computed it).
    pub fn power(&self, k: usize, i: usize) -> f64 {
        self.drive[k * self.dof + i] * self.qd[k * self.dof + i]
    }
}
