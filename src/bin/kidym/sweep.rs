//! `kidym sweep`: the motion fixed in the world, the robot's base moved over a grid, every
//! configuration compared at every placement on all cores.

use crate::{Failure, load};
use indicatif::{ProgressBar, ProgressStyle};
use kidym::compare::sweep::{self, CellCsv, Grid, Placed};
use kidym::compare::{Criterion, Options, compare};
use kidym::compiler::eval::Interpreted;
use std::io::IsTerminal as _;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

/// What `kidym sweep` was asked.
pub struct Sweep<'a> {
    /// The model file.
    pub model: &'a Path,
    /// The motion's name.
    pub motion: &'a str,
    /// The grid, `x=A:B:N,y=…,z=…,yaw=…`.
    pub base: &'a str,
    /// Samples over the motion at each placement.
    pub samples: usize,
    /// The selection criterion's name.
    pub criterion: &'a str,
    /// Write one CSV row per cell here, as the cells finish.
    pub csv: Option<&'a Path>,
}

/// Set by Ctrl-C: no new cell starts.
static STOP: AtomicBool = AtomicBool::new(false);

/// The most samples per placement (each cell is a whole comparison).
const MAX_SAMPLES: usize = 100_001;

/// Parses `--base` for `kidym sweep` (a grid) and `kidym run` (one placement).
pub fn grid(text: &str) -> Result<Grid, Failure> {
    Grid::parse(text).map_err(|e| {
        Failure(format!(
            "error: --base {e}\n  = help: give the axes as `x=A:B:N,y=A:B:N,z=A:B:N,yaw=A:B:N` (N values from A to B, m and rad) or `name=V`; an axis left out is 0"
        ))
    })
}

/// Runs the sweep; `Err` also when interrupted or nothing is feasible (after the summary).
pub fn sweep(s: &Sweep<'_>) -> Result<String, Failure> {
    let grid = grid(s.base)?;
    if s.samples > MAX_SAMPLES {
        return Err(Failure(format!(
            "error: --samples {} is more than kidym sweep takes per placement\n  = help: give --samples {MAX_SAMPLES} or fewer",
            s.samples
        )));
    }
    let criterion: Criterion = s
        .criterion
        .parse()
        .map_err(|_| crate::run::unknown_criterion(s.criterion))?;
    let compiled = load(s.model)?;
    let name = compiled.model.name.clone();
    if compiled.model.ik.is_none() {
        return Err(Failure(format!(
            "error: model `{name}` has no [ik] section\n  = help: `kidym sweep` carries a motion out in every IK configuration: add [ik] and [[motion]]"
        )));
    }
    if !compiled.model.motions.iter().any(|m| m.name == s.motion) {
        let motions: Vec<&str> = compiled
            .model
            .motions
            .iter()
            .map(|m| m.name.as_str())
            .collect();
        return Err(Failure(crate::unknown::message(
            &format!("model `{name}` has no motion"),
            s.motion,
            "motions",
            &motions,
        )));
    }
    let options = Options {
        samples: s.samples,
        criterion,
        label: Some(s.motion.to_string()),
        ..Options::default()
    };
    let configurations = Interpreted::new(compiled.clone()).configurations().to_vec();
    let writer = match s.csv {
        None => None,
        Some(path) => {
            let file = std::fs::File::create(path)
                .map_err(|e| Failure(format!("error: cannot create `{}`: {e}", path.display())))?;
            let w = CellCsv::new(
                std::io::BufWriter::new(file),
                &configurations,
                criterion.name(),
            )
            .map_err(|e| Failure(format!("error: cannot write `{}`: {e}", path.display())))?;
            Some(w)
        }
    };
    let failed: Mutex<Option<String>> = Mutex::new(None);
    let bar = if std::io::stderr().is_terminal() {
        let b = ProgressBar::new(grid.len() as u64);
        if let Ok(style) =
            ProgressStyle::with_template("kidym sweep {bar:40} {pos}/{len} cells, {eta} left")
        {
            b.set_style(style);
        }
        b
    } else {
        ProgressBar::hidden()
    };
    // a second handler cannot be installed (only one sweep per process): no Ctrl-C then
    let _ = ctrlc::set_handler(|| STOP.store(true, Ordering::Relaxed));
    let done = |cell: &sweep::Cell| {
        if let Some(w) = &writer
            && let Err(e) = w.write(cell)
        {
            let mut f = failed.lock().unwrap_or_else(|e| e.into_inner());
            f.get_or_insert_with(|| e.to_string());
            STOP.store(true, Ordering::Relaxed);
        }
        bar.inc(1);
    };
    let motion = s.motion;
    let result = sweep::sweep(
        &grid,
        || Interpreted::new(compiled.clone()),
        |interp, placement| {
            let m = interp
                .motion(motion)
                .expect("the motion was checked to exist");
            compare(interp, &Placed::new(&m, *placement), &options)
        },
        done,
        &STOP,
    );
    bar.finish_and_clear();
    if let Some(e) = failed.into_inner().unwrap_or_else(|e| e.into_inner()) {
        let path = s.csv.map(|p| p.display().to_string()).unwrap_or_default();
        return Err(Failure(format!("error: cannot write `{path}`: {e}")));
    }
    let text = sweep::table(&result);
    if result.interrupted {
        crate::write_stdout(&text)?;
        return Err(Failure(format!(
            "kidym sweep: interrupted after {} of {} cells{}",
            result.cells.len(),
            grid.len(),
            s.csv.map_or(String::new(), |p| format!(
                "; `{}` has every one of them",
                p.display()
            ))
        )));
    }
    if result.best().is_none() {
        crate::write_stdout(&text)?;
        return Err(Failure(format!(
            "error: motion `{}` is infeasible at every placement",
            s.motion
        )));
    }
    Ok(text)
}
