//! `kidym ik`: inverse kinematics of every configuration for poses read from CSV.

use crate::states::{number, read_columns};
use crate::table::{Sink, Table};
use crate::{Failure, load};
use kidym::compiler::eval::Interpreted;
use kidym::runtime::Pose;
use std::fmt::Write as _;
use std::path::Path;

const POSE: [&str; 7] = ["x", "y", "z", "qw", "qx", "qy", "qz"];

/// Writes `pose,config,<coordinates...>,status` for each pose and configuration. Rows are
/// a sequence: each configuration's previous solution is the hint of the next (continuity
/// of the free wrist angle and of the angles' turns) — unless `independent`, where every
/// row starts from the zero hint. Streamed: each row is written as it is solved.
pub fn ik(model: &Path, poses: &Path, independent: bool) -> Result<String, Failure> {
    let c = load(model)?;
    let Some(spec) = c.model.ik.as_ref() else {
        return Err(Failure(format!(
            "error: model `{}` has no [ik] section\n  = help: add [ik] with solver = \"spherical-wrist\" to derive inverse kinematics",
            c.model.name
        )));
    };
    let point_names: Option<Vec<String>> = spec
        .points
        .map(|p| p.iter().map(|&i| c.model.points[i].name.clone()).collect());
    // opened once: a pipe or FIFO can be read only once
    let table = Table::open(poses, "")?;
    let have = table.header.clone();
    let pose_cols: Vec<String> = POSE.iter().map(|s| s.to_string()).collect();
    let point_cols: Option<Vec<String>> = point_names.as_ref().map(|n| {
        n.iter()
            .flat_map(|p| ["x", "y", "z"].map(|a| format!("{p}_{a}")))
            .collect()
    });
    // points where the pose is incomplete and some point column is given (so that a missing
    // point column is named, not the whole pose)
    let by_points = !pose_cols.iter().all(|c| have.contains(c))
        && point_cols
            .as_ref()
            .is_some_and(|p| p.iter().any(|c| have.contains(c)));
    let help = match &point_cols {
        Some(p) => format!(
            "give the tool pose as columns x,y,z,qw,qx,qy,qz, or the tool points as {}",
            p.join(",")
        ),
        None => "give the tool pose as columns x,y,z,qw,qx,qy,qz".to_string(),
    };
    let columns = if by_points {
        point_cols.clone().unwrap_or_default()
    } else {
        pose_cols
    };
    let mut rows = read_columns(table, &columns, &help)?;
    let coords: Vec<&str> = c
        .model
        .coordinates
        .iter()
        .map(|q| q.name.as_str())
        .collect();
    let interp = Interpreted::new(c.clone());
    let names = interp.configurations().to_vec();
    let mut hints = vec![[0.0; 6]; names.len()];
    let mut out = Sink::stdout();
    let _ = writeln!(out, "pose,config,{},status", coords.join(","));
    let mut count = 0;
    loop {
        // the rows so far go out before the next pose is waited for
        out.flush();
        if out.stopped()? {
            break;
        }
        let Some(row) = rows.next_row() else { break };
        let row = row?;
        let r = count;
        count += 1;
        let pose = if by_points {
            let pts = [
                [row[0], row[1], row[2]],
                [row[3], row[4], row[5]],
                [row[6], row[7], row[8]],
            ];
            match interp.tool_pose_from_points(&pts) {
                Some(Ok(p)) => p,
                Some(Err(e)) => {
                    bad_input(&rows, &columns, r, &e);
                    for n in &names {
                        let _ = writeln!(
                            out,
                            "{r},{n},{}{}",
                            ",".repeat(coords.len()),
                            csv_text(&e.to_string())
                        );
                    }
                    continue;
                }
                None => return Err(Failure("error: the model has no three-point input".into())),
            }
        } else {
            let pose = Pose {
                position: [row[0], row[1], row[2]],
                orientation: [row[3], row[4], row[5], row[6]],
            };
            if let Err(e) = kidym::runtime::ik::check_pose(&pose) {
                bad_input(&rows, &columns[3..], r, &e);
            }
            pose
        };
        for (k, n) in names.iter().enumerate() {
            let Some(result) = interp.ik_report(k, &pose, &hints[k]) else {
                return Err(Failure(format!(
                    "error: internal: no IK function for configuration `{n}`"
                )));
            };
            match result {
                Ok((q, report)) => {
                    if !independent {
                        hints[k] = q;
                    }
                    let vals: Vec<String> = q.iter().map(|&v| number(v)).collect();
                    let mut status = match report {
                        None => "ok".to_string(),
                        Some(r) => format!(
                            "ok (Newton: {} iterations, residual {:.1e})",
                            r.iterations, r.residual
                        ),
                    };
                    // a solution no whole turn brings into its [limits] range: say so
                    let outside = c.model.coordinates.iter().zip(&q).find_map(|(cd, &v)| {
                        let (lo, hi) = cd.range?;
                        (v < lo || v > hi).then(|| {
                            format!(
                                "; but {} = {} rad is outside its range {} to {} rad",
                                cd.name,
                                number(v),
                                number(lo),
                                number(hi)
                            )
                        })
                    });
                    status += outside.as_deref().unwrap_or("");
                    let _ = writeln!(out, "{r},{n},{},{}", vals.join(","), csv_text(&status));
                }
                Err(e) => {
                    let _ = writeln!(
                        out,
                        "{r},{n},{}{}",
                        ",".repeat(coords.len()),
                        csv_text(&e.to_string())
                    );
                }
            }
        }
    }
    out.finish()
}

/// A pose no configuration can be solved for because of the input itself (a quaternion
/// that is not unit, collinear or non-rigid tool points): its rows say why, and standard
/// error says where, since the `pose` column counts rows, not the file's lines.
fn bad_input(
    rows: &crate::states::Rows,
    columns: &[String],
    pose: usize,
    e: &impl std::fmt::Display,
) {
    let cols: Vec<String> = columns.iter().map(|c| format!("`{c}`")).collect();
    eprintln!(
        "warning: `{}` line {}, columns {}: {e} (pose {pose}: no configuration is solved)",
        rows.file(),
        rows.line(),
        cols.join(",")
    );
}

/// A CSV field: quoted if it holds a comma or a quote.
fn csv_text(s: &str) -> String {
    if s.contains(',') || s.contains('"') {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}
