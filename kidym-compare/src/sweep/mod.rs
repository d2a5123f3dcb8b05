//! Where should the robot stand? The comparison one level up: the tool motion fixed in the
//! world, the robot's base moved over a grid of placements, every configuration compared
//! at every placement — the cells in parallel on all cores (rayon).
//!
//! Each cell is exactly [`compare`] of the motion seen from the base
//! ([`Placed`]), so a cell's results are those of a single comparison at that placement,
//! bit for bit, whichever thread ran it. [`sweep`] hands every cell to a callback as soon
//! as it is done (to write it, [`CellCsv`]; to show progress) and stops taking new cells
//! when asked to (a flag set by Ctrl-C): the cells done are kept. [`Sweep::best`] is the
//! placement and configuration with the least criterion value, [`Sweep::region`] the
//! extent of the placements where some configuration is feasible.

mod csv;
mod grid;
mod placed;
mod text;

pub use csv::CellCsv;
pub use grid::{Axis, Grid, GridError, MAX_CELLS};
pub use placed::{Placed, Placement};
pub use text::table;

use crate::{Comparison, Options, Selection, compare};
use core::sync::atomic::{AtomicBool, Ordering};
use kidym_runtime::ArmModel;
use kidym_runtime::motion::ToolMotion;
use rayon::prelude::*;

/// One placement's comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// Its number in the grid ([`Grid::placement`]).
    pub index: usize,
    /// Where the base stands.
    pub placement: Placement,
    /// Every configuration compared there.
    pub comparison: Comparison,
}

impl Cell {
    /// The configuration selected here (position in `comparison.configurations`; the first
    /// of a tie) and its criterion value; `None` where none is feasible.
    pub fn best(&self) -> Option<(usize, f64)> {
        let c = &self.comparison;
        let i = match &c.selection {
            Selection::Chosen(i) => *i,
            Selection::Tie(t) => *t.first()?,
            Selection::NoneFeasible => return None,
        };
        let m = c.configurations.get(i)?.measures.as_ref()?;
        Some((i, c.criterion_used.value(m)?))
    }

    /// How many configurations are feasible here.
    pub fn feasible(&self) -> usize {
        self.comparison
            .configurations
            .iter()
            .filter(|c| c.feasible())
            .count()
    }
}

/// The extent of the feasible placements: per axis the least and largest value of a
/// placement where some configuration is feasible.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Region {
    /// How many placements have a feasible configuration.
    pub cells: usize,
    /// x range, m.
    pub x: (f64, f64),
    /// y range, m.
    pub y: (f64, f64),
    /// z range, m.
    pub z: (f64, f64),
    /// yaw range, rad.
    pub yaw: (f64, f64),
}

/// A sweep's result.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The grid.
    pub grid: Grid,
    /// The cells done, in grid order (all of them unless [`Sweep::interrupted`]).
    pub cells: Vec<Cell>,
    /// Whether the sweep was stopped before every cell was done.
    pub interrupted: bool,
}

impl Sweep {
    /// The cell and configuration with the least criterion value (the first in grid order
    /// among equals); `None` if no placement has a feasible configuration.
    pub fn best(&self) -> Option<(&Cell, usize, f64)> {
        let mut best: Option<(&Cell, usize, f64)> = None;
        for cell in &self.cells {
            if let Some((i, v)) = cell.best()
                && v.is_finite()
                && best.is_none_or(|b| v < b.2)
            {
                best = Some((cell, i, v));
            }
        }
        best
    }

    /// The extent of the feasible placements; `None` if there are none.
    pub fn region(&self) -> Option<Region> {
        let mut r: Option<Region> = None;
        let widen = |a: (f64, f64), v: f64| (a.0.min(v), a.1.max(v));
        for cell in self.cells.iter().filter(|c| c.feasible() > 0) {
            let p = cell.placement;
            r = Some(match r {
                None => Region {
                    cells: 1,
                    x: (p.x, p.x),
                    y: (p.y, p.y),
                    z: (p.z, p.z),
                    yaw: (p.yaw, p.yaw),
                },
                Some(r) => Region {
                    cells: r.cells + 1,
                    x: widen(r.x, p.x),
                    y: widen(r.y, p.y),
                    z: widen(r.z, p.z),
                    yaw: widen(r.yaw, p.yaw),
                },
            });
        }
        r
    }
}

/// Runs `cell` at every placement of `grid`, in parallel on rayon's current thread pool,
/// each worker with its own state from `init` (a model that is not `Sync`, such as the
/// interpreter, is made once per worker). `done` is called with every cell as soon as it
/// is done (from the worker's thread). Once `stop` is set no new cell starts; the cells
/// done are returned, in grid order.
pub fn sweep<R, I, F, D>(grid: &Grid, init: I, cell: F, done: D, stop: &AtomicBool) -> Sweep
where
    I: Fn() -> R + Sync + Send,
    F: Fn(&mut R, &Placement) -> Comparison + Sync + Send,
    D: Fn(&Cell) + Sync + Send,
{
    let cells: Vec<Option<Cell>> = (0..grid.len())
        .into_par_iter()
        .map_init(init, |state, index| {
            if stop.load(Ordering::Relaxed) {
                return None;
            }
            let placement = grid.placement(index);
            let comparison = cell(state, &placement);
            let c = Cell {
                index,
                placement,
                comparison,
            };
            done(&c);
            Some(c)
        })
        .collect();
    let interrupted = cells.iter().any(Option::is_none);
    Sweep {
        grid: *grid,
        cells: cells.into_iter().flatten().collect(),
        interrupted,
    }
}

/// [`sweep`] for a model that can be shared between threads (a generated one): every
/// cell is `compare(model, &Placed::new(motion, placement), options)`.
pub fn sweep_model<M, P, D>(
    model: &M,
    motion: &P,
    grid: &Grid,
    options: &Options,
    done: D,
    stop: &AtomicBool,
) -> Sweep
where
    M: ArmModel + Sync,
    P: ToolMotion + Sync,
    D: Fn(&Cell) + Sync + Send,
{
    let mut options = options.clone();
    options.progress = None;
    sweep(
        grid,
        || (),
        |(), p| compare(model, &Placed::new(motion, *p), &options),
        done,
        stop,
    )
}
