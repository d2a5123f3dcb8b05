//! The HTML pages of the CLI: the geometry of a model file for the comparison's report
//! (`kidym run --html`), and `kidym view`.

use crate::{Failure, load};
use kidym::compare::report::html::{Scene, ViewBody, ViewPoint, ViewStep, Viewed, view};
use kidym::compiler::Compiled;
use kidym::compiler::eval::Interpreted;
use kidym::compiler::model::{JointKind, StepKind};
use kidym::runtime::Pose;
use std::path::Path;

/// The bodies, frames and points of a compiled model, as the pages draw them.
pub fn viewed(c: &Compiled) -> Viewed {
    let m = &c.model;
    let mut notes = Vec::new();
    if m.points.is_empty() {
        notes.push("the model has no named points ([points]): none are drawn".to_string());
    }
    let tool = m.ik.as_ref().map(|ik| ik.tool.index());
    if tool.is_none() {
        notes.push("the model has no [ik] section, so no tool and no configurations: the arm is drawn with its frames only".to_string());
    }
    Viewed {
        model: m.name.clone(),
        coordinates: m.coordinates.iter().map(|q| q.name.clone()).collect(),
        prismatic: m
            .coordinates
            .iter()
            .map(|q| q.kind == JointKind::Prismatic)
            .collect(),
        ranges: m.coordinates.iter().map(|q| q.range).collect(),
        bodies: m
            .bodies
            .iter()
            .map(|b| ViewBody {
                name: b.name.clone(),
                parent: b.parent.map(|p| p.index()),
                steps: b
                    .frame
                    .iter()
                    .map(|s| ViewStep {
                        rotate: s.motion == StepKind::Rotate,
                        axis: s.axis,
                        coordinate: s.value.coordinate.map(|q| q.index()),
                        scale: s.value.scale,
                        offset: s.value.offset,
                    })
                    .collect(),
            })
            .collect(),
        points: m
            .points
            .iter()
            .map(|p| ViewPoint {
                name: p.name.clone(),
                body: p.body.index(),
                at: p.at,
            })
            .collect(),
        tool,
        pose: None,
        configurations: Vec::new(),
        notes,
    }
}

/// Joint values → the bodies' poses and the points' positions, by the interpreter's
/// `body_poses` and `points`.
pub fn place(interp: &Interpreted, q: &[f64]) -> (Vec<Pose<f64>>, Vec<[f64; 3]>) {
    let poses = interp.call("body_poses", &[q]).unwrap_or_default();
    let points = interp.call("points", &[q]).unwrap_or_default();
    (
        poses
            .chunks_exact(7)
            .map(|p| Pose {
                position: [p[0], p[1], p[2]],
                orientation: [p[3], p[4], p[5], p[6]],
            })
            .collect(),
        points.chunks_exact(3).map(|x| [x[0], x[1], x[2]]).collect(),
    )
}

/// Writes the comparison's report: `kidym run --html PATH`.
pub fn write_run(
    result: &kidym::compare::Comparison,
    interp: &Interpreted,
    path: &Path,
) -> Result<(), Failure> {
    let placement = |q: &[f64]| place(interp, q);
    let scene = Scene {
        skeleton: viewed(interp.compiled()).skeleton(),
        place: &placement,
    };
    let text = kidym::compare::report::html::html(result, interp, &scene)
        .map_err(|e| Failure(format!("error: cannot make the HTML report: {e}")))?;
    write(path, &text)
}

/// Writes the SVG figures: `kidym run --figures DIR`.
pub fn write_figures(
    result: &kidym::compare::Comparison,
    interp: &Interpreted,
    dir: &Path,
) -> Result<(), Failure> {
    let placement = |q: &[f64]| place(interp, q);
    let scene = Scene {
        skeleton: viewed(interp.compiled()).skeleton(),
        place: &placement,
    };
    kidym::compare::report::figures::write_figures(result, &scene, dir)
        .map(|_| ())
        .map_err(|e| {
            Failure(format!(
                "error: cannot write the figures into `{}`: {e}\n  = help: give --figures a directory you may write to",
                dir.display()
            ))
        })
}

/// Writes `text` to `path`, or says why it cannot.
pub fn write(path: &Path, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text).map_err(|e| {
        Failure(format!(
            "error: cannot write the HTML report to `{}`: {e}\n  = help: give --html a path in a directory that exists and that you may write to",
            path.display()
        ))
    })
}

/// `kidym view MODEL [--html PATH] [--pose x,y,z,qw,qx,qy,qz]`: writes the model page and
/// says where.
pub fn view_command(
    model: &Path,
    html: Option<&Path>,
    pose: Option<&[f64]>,
) -> Result<String, Failure> {
    let c = load(model)?;
    let mut v = viewed(&c);
    if let Some(p) = pose {
        let p: [f64; 7] = p.try_into().map_err(|_| {
            Failure(format!(
                "error: --pose takes 7 numbers (x,y,z,qw,qx,qy,qz), not {}\n  = help: e.g. --pose 0.6,0.15,0.25,0,1,0,0",
                p.len()
            ))
        })?;
        if p.iter().any(|x| !x.is_finite()) {
            return Err(Failure(
                "error: --pose has a number that is not finite\n  = help: give seven finite numbers x,y,z,qw,qx,qy,qz".to_string(),
            ));
        }
        if c.model.ik.is_none() {
            return Err(Failure(format!(
                "error: model `{}` has no [ik] section, so --pose has no configurations to show\n  = help: leave out --pose, or add [ik] to the model",
                c.model.name
            )));
        }
        let n = (p[3] * p[3] + p[4] * p[4] + p[5] * p[5] + p[6] * p[6]).sqrt();
        if n <= 1e-9 || !n.is_finite() {
            return Err(Failure(
                "error: the orientation of --pose (qw,qx,qy,qz) is zero or too large to normalise\n  = help: give a unit quaternion, e.g. 1,0,0,0".to_string(),
            ));
        }
        // `kidym ik` refuses such a pose; the page shows the rotation meant, and says so
        if (n - 1.0).abs() > kidym::runtime::ik::QUATERNION_TOLERANCE {
            eprintln!(
                "note: the orientation of --pose has norm {n}, not 1: shown normalised (qw,qx,qy,qz divided by {n})"
            );
        }
        let pose = Pose {
            position: [p[0], p[1], p[2]],
            orientation: [p[3] / n, p[4] / n, p[5] / n, p[6] / n],
        };
        let interp = Interpreted::new(c);
        let names = interp.configurations().to_vec();
        let hints = vec![[0.0; 6]; names.len()];
        let solved = interp.ik_all(&pose, &hints).unwrap_or_default();
        v.configurations = names
            .into_iter()
            .zip(solved)
            .map(|(name, s)| (name, s.map(|q| q.to_vec()).map_err(|e| e.to_string())))
            .collect();
        v.pose = Some(p);
    }
    let out = match html {
        Some(p) => p.to_path_buf(),
        None => format!("{}-view.html", v.model).into(),
    };
    write(&out, &view(&v))?;
    Ok(format!("wrote {}\n", out.display()))
}
