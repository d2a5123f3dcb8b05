//! The `kidym` command-line tool: runs any model file through the compiler and the
//! interpreter, without recompiling.

mod check;
mod csv_lines;
mod html;
mod ik;
mod import;
mod outputs;
mod run;
mod states;
mod sweep;
mod table;
mod unknown;
mod verify;

use clap::{Parser, Subcommand};
use kidym::compiler::{self, Compiled};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// kidym — symbolic model compiler for robot manipulators.
#[derive(Parser)]
#[command(name = "kidym", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a model and print a summary with the operation counts of its functions.
    Check {
        /// The model file (.toml).
        model: PathBuf,
    },
    /// Print the Rust code `kidym::model!` generates for a model, formatted.
    Expand {
        /// The model file (.toml).
        model: PathBuf,
    },
    /// Forward kinematics: the pose of a body for each state of a CSV file.
    Fk {
        /// The model file (.toml).
        model: PathBuf,
        /// CSV with one column per coordinate (extra columns are ignored).
        #[arg(long)]
        states: PathBuf,
        /// The body (default: the last body of the model).
        #[arg(long)]
        body: Option<String>,
    },
    /// Inverse kinematics: every configuration's coordinates for each pose of a CSV file.
    Ik {
        /// The model file (.toml), with an [ik] section.
        model: PathBuf,
        /// CSV with the tool pose (x,y,z,qw,qx,qy,qz) or the three tool points of
        /// [ik] points (K_x,K_y,K_z,E_x,...); rows are a sequence along a motion.
        #[arg(long)]
        poses: PathBuf,
        /// Solve every row on its own, from the zero hint. By default the rows are a
        /// sequence along a motion: each configuration's answer is the hint of its next row
        /// (continuity of the turns and of the free wrist angle), so unrelated poses drift
        /// by whole turns.
        #[arg(long)]
        independent: bool,
    },
    /// Carry a motion out in every configuration side by side: joint laws, drive values,
    /// their work and energies, feasibility, and the configuration to choose.
    Run {
        /// The model file (.toml), with [ik] and [[motion]].
        model: PathBuf,
        /// The motion (`[[motion]] name`).
        #[arg(long)]
        motion: String,
        /// Samples over the motion (odd; Simpson's rule).
        #[arg(long, default_value_t = 1001)]
        samples: usize,
        /// The selection criterion: total-work (the paper's), energy-drawn,
        /// energy-absolute, electrical, peak-drive, peak-rate.
        #[arg(long, default_value = "total-work")]
        criterion: String,
        /// Print one JSON document instead of the table.
        #[arg(long)]
        json: bool,
        /// Write one CSV per configuration (t, q, q̇, q̈, drives, power, cumulative work).
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Only these configurations (comma-separated names).
        #[arg(long, value_delimiter = ',')]
        configurations: Option<Vec<String>>,
        /// Simulate the selected configuration under its drive values (forward dynamics,
        /// RK4 at the sampling step and at half of it) and report how far the tool leaves
        /// the motion.
        #[arg(long)]
        verify: bool,
        /// Place the robot's base in the world the motion is given in:
        /// `x=V,y=V,z=V,yaw=V` (m, rad; an axis left out is 0).
        #[arg(long)]
        base: Option<String>,
        /// Write one self-contained HTML report here: the arms in 3D side by side on one
        /// timeline, the laws against t, the energy bars, the table.
        #[arg(long)]
        html: Option<PathBuf>,
        /// Write SVG figures into this directory: the start and end poses side by side,
        /// the work per drive, and each configuration's laws.
        #[arg(long)]
        figures: Option<PathBuf>,
    },
    /// Where should the robot stand? Carry a motion out in every configuration at every
    /// base placement of a grid (the motion fixed in the world), in parallel; print the
    /// best placement and configuration and the feasible region.
    Sweep {
        /// The model file (.toml), with [ik] and [[motion]].
        model: PathBuf,
        /// The motion (`[[motion]] name`).
        #[arg(long)]
        motion: String,
        /// The grid of base placements: `x=A:B:N,y=A:B:N,z=A:B:N,yaw=A:B:N` (N values from
        /// A to B; m, rad) or `name=V`; an axis left out is 0.
        #[arg(long)]
        base: String,
        /// Samples over the motion at each placement (odd; Simpson's rule).
        #[arg(long, default_value_t = 1001)]
        samples: usize,
        /// The selection criterion (as for `kidym run`).
        #[arg(long, default_value = "total-work")]
        criterion: String,
        /// Write one CSV row per placement here, as the placements finish.
        #[arg(long)]
        csv: Option<PathBuf>,
    },
    /// Write an HTML page of the model alone: a slider per coordinate, every body's frame,
    /// the named points, and with --pose every IK configuration of that tool pose.
    View {
        /// The model file (.toml).
        model: PathBuf,
        /// The page to write (default: <model name>-view.html here).
        #[arg(long)]
        html: Option<PathBuf>,
        /// A tool pose x,y,z,qw,qx,qy,qz (m; unit quaternion) whose configurations to show.
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        pose: Option<Vec<f64>>,
    },
    /// Dynamics for each state of a CSV file: by default inverse dynamics (the drive
    /// values); with --output the mass matrix, gravity or bias vector, or forward dynamics.
    Dynamics {
        /// The model file (.toml).
        model: PathBuf,
        /// CSV with the columns the output needs: <q> (every output), <q>_v (inverse, bias,
        /// forward), <q>_a (inverse), <drive> (forward: the drive values), and `t` if the
        /// model's given forces depend on time (inverse, forward).
        #[arg(long)]
        states: PathBuf,
        /// What to print per state.
        #[arg(long, value_enum, default_value = "inverse")]
        output: states::Output,
    },
    /// Translate a URDF robot description into a model file (docs/urdf.md).
    Import {
        /// The URDF file (.urdf).
        urdf: PathBuf,
        /// Write the model here instead of to standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// The link whose pose `forward_kinematics` returns (default: the child link of the
        /// URDF's last joint).
        #[arg(long)]
        tool: Option<String>,
    },
}

/// A failure to report: the text and the exit code.
pub struct Failure(pub String);

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Check { model } => check::check(&model),
        Command::Expand { model } => expand(&model),
        Command::Fk {
            model,
            states,
            body,
        } => states::fk(&model, &states, body.as_deref()),
        Command::Dynamics {
            model,
            states,
            output,
        } => states::dynamics(&model, &states, output),
        Command::Ik {
            model,
            poses,
            independent,
        } => ik::ik(&model, &poses, independent),
        Command::Import { urdf, output, tool } => {
            outputs::not_the_input(output.as_deref(), "--output", &urdf)
                .and_then(|()| import::import(&urdf, output.as_deref(), tool.as_deref()))
        }
        Command::Run {
            model,
            motion,
            samples,
            criterion,
            json,
            csv,
            configurations,
            verify,
            base,
            html,
            figures,
        } => outputs::not_the_input(html.as_deref(), "--html", &model).and_then(|()| {
            run::run(&run::Run {
                model: &model,
                motion: &motion,
                samples,
                criterion: &criterion,
                json,
                csv: csv.as_deref(),
                configurations: configurations.as_deref(),
                verify,
                base: base.as_deref(),
                html: html.as_deref(),
                figures: figures.as_deref(),
            })
        }),
        Command::Sweep {
            model,
            motion,
            base,
            samples,
            criterion,
            csv,
        } => outputs::not_the_input(csv.as_deref(), "--csv", &model).and_then(|()| {
            sweep::sweep(&sweep::Sweep {
                model: &model,
                motion: &motion,
                base: &base,
                samples,
                criterion: &criterion,
                csv: csv.as_deref(),
            })
        }),
        Command::View { model, html, pose } => {
            outputs::not_the_input(html.as_deref(), "--html", &model)
                .and_then(|()| html::view_command(&model, html.as_deref(), pose.as_deref()))
        }
    };
    match result.and_then(|text| write_stdout(&text)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(text)) => {
            // standard error may be closed too: nothing more to do then
            let mut err = std::io::stderr().lock();
            let _ = err.write_all(text.as_bytes());
            if !text.ends_with('\n') {
                let _ = err.write_all(b"\n");
            }
            ExitCode::FAILURE
        }
    }
}

/// Writes the output. A reader that went away (`kidym … | head`) ends the run quietly, as
/// for other command-line tools; any other failure (a full disk) is an error.
pub fn write_stdout(text: &str) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(Failure(format!("error: cannot write the output: {e}")))
        }
        _ => Ok(()),
    }
}

/// Compiles a model file, or renders its problems.
/// Warnings (valid, but probably not meant) go to standard error.
pub fn load(path: &Path) -> Result<Compiled, Failure> {
    let c = compiler::compile_file(path).map_err(|d| Failure(d.render()))?;
    for (i, w) in c.warnings.iter().enumerate() {
        // one file's warnings after another's, apart as within one file
        if i > 0 {
            eprintln!();
        }
        eprint!("{}", w.render_warnings());
    }
    Ok(c)
}

fn expand(path: &Path) -> Result<String, Failure> {
    let c = load(path)?;
    let runtime = quote_runtime();
    let tokens = compiler::emit::module(&c, None, &runtime);
    compiler::emit::pretty(&tokens).map_err(Failure)
}

fn quote_runtime() -> compiler::emit::TokenStream {
    "::kidym::runtime".parse().unwrap_or_default()
}
