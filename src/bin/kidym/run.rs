//! `kidym run`: every configuration of a model side by side along one of its motions.

use crate::{Failure, load};
use kidym::compare::sweep::{Placed, Placement};
use kidym::compare::{
    Comparison, Convergence, Criterion, Options, Selection, VerifyError, compare, report,
};
use kidym::compiler::eval::Interpreted;
use kidym::runtime::ArmModel as _;
use kidym::runtime::motion::ToolMotion;
use std::io::IsTerminal as _;
use std::path::Path;

/// What `kidym run` was asked.
pub struct Run<'a> {
    /// The model file.
    pub model: &'a Path,
    /// The motion's name.
    pub motion: &'a str,
    /// Samples over the motion.
    pub samples: usize,
    /// The selection criterion's name.
    pub criterion: &'a str,
    /// Print JSON instead of the table.
    pub json: bool,
    /// Write one CSV per configuration here.
    pub csv: Option<&'a Path>,
    /// Only these configurations (names).
    pub configurations: Option<&'a [String]>,
    /// Simulate the selected configuration under its drive values (`--verify`).
    pub verify: bool,
    /// Where the robot's base stands (`--base x=…,y=…,z=…,yaw=…`), if given.
    pub base: Option<&'a str>,
    /// Write the HTML report here.
    pub html: Option<&'a Path>,
    /// Write the SVG figures into this directory.
    pub figures: Option<&'a Path>,
}

/// The most samples `kidym run` takes: far finer than any drive can follow. The cost is
/// linear in the samples; measured (release build, the welder's spiral, all eight
/// configurations, one core of a 2-core Intel Xeon VM): 1 000 001 samples take 17.8 s of
/// CPU time and 7 MB, so ten million take about 3 minutes (docs/run.md).
pub const MAX_SAMPLES: usize = 10_000_001;
/// With `--csv` every sample of every configuration is kept in memory (24 numbers): at
/// most a million (measured: 1.54 GB peak resident memory for eight configurations, 55 s
/// of CPU time, 5.5 GB of CSV files).
pub const MAX_CSV_SAMPLES: usize = 1_000_001;

fn check_samples(r: &Run<'_>) -> Result<(), Failure> {
    let (max, what) = if r.csv.is_some() {
        (
            MAX_CSV_SAMPLES,
            "with --csv (which keeps every sample in memory)",
        )
    } else if r.verify || r.html.is_some() || r.figures.is_some() {
        (
            MAX_CSV_SAMPLES,
            "with --verify, --html or --figures (which keep every sample in memory)",
        )
    } else {
        (MAX_SAMPLES, "")
    };
    if r.samples > max {
        return Err(Failure(format!(
            "error: --samples {} is more than kidym run takes{}{what}\n  = help: give --samples {max} or fewer",
            r.samples,
            if what.is_empty() { "" } else { " " }
        )));
    }
    Ok(())
}

/// The error for a `--criterion` that names none (`total_work`: did you mean `total-work`?).
pub fn unknown_criterion(name: &str) -> Failure {
    let known: Vec<&str> = kidym_compare::Criterion::ALL
        .iter()
        .map(|c| c.name())
        .collect();
    Failure(crate::unknown::message(
        "unknown criterion",
        name,
        "criteria",
        &known,
    ))
}

/// Runs the comparison; `Err` also when no configuration is feasible (after printing).
pub fn run(r: &Run<'_>) -> Result<String, Failure> {
    check_samples(r)?;
    let c = load(r.model)?;
    let model_name = c.model.name.clone();
    let motions: Vec<String> = c.model.motions.iter().map(|m| m.name.clone()).collect();
    if c.model.ik.is_none() {
        return Err(Failure(format!(
            "error: model `{model_name}` has no [ik] section\n  = help: `kidym run` carries a motion out in every IK configuration: add [ik] and [[motion]]"
        )));
    }
    let interp = Interpreted::new(c);
    let Some(motion) = interp.motion(r.motion) else {
        if motions.is_empty() {
            return Err(Failure(format!(
                "error: model `{model_name}` has no motion `{}`\n  = help: the model has no [[motion]]; add one (docs/model-format.md)",
                kidym::compiler::model::suggest::shown(r.motion)
            )));
        }
        let known: Vec<&str> = motions.iter().map(String::as_str).collect();
        return Err(Failure(crate::unknown::message(
            &format!("model `{model_name}` has no motion"),
            r.motion,
            "motions",
            &known,
        )));
    };
    let criterion: Criterion = r
        .criterion
        .parse()
        .map_err(|_| unknown_criterion(r.criterion))?;
    let configurations = match r.configurations {
        None => None,
        Some(names) => {
            let all: Vec<String> = (0..interp.configuration_count())
                .map(|i| interp.configuration_name(i).to_string())
                .collect();
            let mut idx = Vec::new();
            for n in names {
                if n.is_empty() {
                    return Err(Failure(
                        "error: --configurations has an empty name (a comma too many?)\n  = help: give the names separated by single commas, e.g. --configurations upper,lower".into(),
                    ));
                }
                match all.iter().position(|a| a == n) {
                    Some(i) if idx.contains(&i) => {
                        return Err(Failure(format!(
                            "error: the configuration `{n}` is named twice in --configurations\n  = help: name each configuration once"
                        )));
                    }
                    Some(i) => idx.push(i),
                    None => {
                        let known: Vec<&str> = all.iter().map(String::as_str).collect();
                        return Err(Failure(crate::unknown::message(
                            &format!("model `{model_name}` has no configuration"),
                            n,
                            "configurations",
                            &known,
                        )));
                    }
                }
            }
            Some(idx)
        }
    };
    if let Some(dir) = r.csv {
        // before the computation, which may take minutes: a directory that cannot be
        // written fails now, not after
        let names: Vec<String> = match &configurations {
            Some(idx) => idx
                .iter()
                .map(|&i| interp.configuration_name(i).to_string())
                .collect(),
            None => (0..interp.configuration_count())
                .map(|i| interp.configuration_name(i).to_string())
                .collect(),
        };
        csv_dir_writable(dir, &names)?;
    }
    let terminal = std::io::stderr().is_terminal();
    let options = Options {
        samples: r.samples,
        criterion,
        configurations,
        keep_samples: r.csv.is_some() || r.verify || r.html.is_some() || r.figures.is_some(),
        label: Some(r.motion.to_string()),
        progress: terminal.then_some(progress as fn(usize, usize)),
        ..Options::default()
    };
    if options.samples() != r.samples {
        eprintln!(
            "note: composite Simpson's rule needs an odd number of samples, at least 3: using {} instead of {}",
            options.samples(),
            r.samples
        );
    }
    let placement = match r.base {
        None => None,
        Some(text) => Some(placement(text)?),
    };
    let (result, verified) = match placement {
        None => go(&interp, &motion, &options, r.verify),
        Some(p) => go(&interp, &Placed::new(&motion, p), &options, r.verify),
    };
    if terminal {
        eprint!("\r{:50}\r", "");
    }
    if let Some(dir) = r.csv {
        report::write_csv(&result, dir).map_err(|e| {
            Failure(format!(
                "error: cannot write the CSV files into `{}`: {e}\n  = note: no file in it was changed",
                dir.display()
            ))
        })?;
    }
    if let Some(path) = r.html {
        crate::html::write_run(&result, &interp, path)?;
    }
    if let Some(dir) = r.figures {
        crate::html::write_figures(&result, &interp, dir)?;
    }
    let mut text = if r.json {
        report::json(&result)
    } else {
        report::table(&result)
    };
    match verified {
        Some(Ok(v)) if r.json => text = crate::verify::json(&text, &v),
        Some(Ok(v)) => text += &crate::verify::text(&v),
        // nothing selected to simulate (no feasible configuration, or a tie): said, not fatal
        Some(Err(e)) if result.selection != Selection::NoneFeasible => {
            eprintln!("note: --verify: {e}")
        }
        _ => {}
    }
    if result.selection == Selection::NoneFeasible {
        crate::write_stdout(&text)?;
        return Err(Failure(format!(
            "error: no configuration can carry out motion `{}`: every one is infeasible (reasons above)",
            r.motion
        )));
    }
    Ok(text)
}

/// The comparison, and with `verify` the simulation of the selected configuration.
fn go<P: ToolMotion>(
    interp: &Interpreted,
    motion: &P,
    options: &Options,
    verify: bool,
) -> (Comparison, Option<Result<Convergence, VerifyError>>) {
    if verify {
        let sim = crate::verify::Sim(interp);
        let (result, v) = kidym::compare::verify_converging(interp, &sim, motion, options, None);
        (result, Some(v))
    } else {
        (compare(interp, motion, options), None)
    }
}

/// `--base`: one placement (every axis a single value).
fn placement(text: &str) -> Result<Placement, Failure> {
    let g = crate::sweep::grid(text)?;
    if g.len() != 1 {
        return Err(Failure(format!(
            "error: --base `{text}` gives {} placements; kidym run takes one\n  = help: give each axis one value, `x=V,y=V,z=V,yaw=V`, or use kidym sweep",
            g.len()
        )));
    }
    Ok(g.placement(0))
}

/// Checks that `--csv DIR` can take the files `<name>.csv`: creates the directory, writes
/// and removes a probe file in it, and refuses a target that is a directory.
fn csv_dir_writable(dir: &Path, names: &[String]) -> Result<(), Failure> {
    let d = dir.display();
    if dir.exists() && !dir.is_dir() {
        return Err(Failure(format!(
            "error: --csv `{d}` is a file, not a directory\n  = help: give a directory for the CSV files (it is created if missing)"
        )));
    }
    std::fs::create_dir_all(dir).map_err(|e| {
        Failure(format!(
            "error: --csv: cannot create the directory `{d}`: {e}"
        ))
    })?;
    let probe = dir.join(format!(".kidym-probe.{}.tmp", std::process::id()));
    std::fs::write(&probe, b"")
        .map_err(|e| Failure(format!("error: --csv: cannot write into `{d}`: {e}\n  = help: give a directory you can write to")))?;
    let _ = std::fs::remove_file(&probe);
    for n in names {
        let target = dir.join(format!("{n}.csv"));
        if target.is_dir() {
            return Err(Failure(format!(
                "error: --csv: `{}` is a directory, so the CSV of configuration `{n}` cannot be written\n  = help: remove or rename it, or give another --csv directory",
                target.display()
            )));
        }
    }
    Ok(())
}

/// Progress on standard error (a terminal): the share of samples done.
fn progress(done: usize, all: usize) {
    eprint!(
        "\rkidym run: {:3} % of {all} samples",
        100 * done / all.max(1)
    );
}
