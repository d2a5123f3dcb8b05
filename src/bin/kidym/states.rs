//! `kidym fk` and `kidym dynamics`: evaluate a model on states read from CSV.

use crate::table::{Sink, Table};
use crate::{Failure, load};
use kidym::compiler::eval::Interpreted;
use kidym::compiler::{ArgGroup, Compiled};
use std::path::Path;

/// A cell or header name as a message shows it: control characters (a NUL byte) escaped,
/// so that what is wrong is visible, and cut after 64 characters (a cell may hold most of
/// a megabyte: `1000…0` of 500 000 digits, which parses as infinity).
pub fn shown_cell(cell: &str) -> String {
    let escaped = |s: &str| -> String {
        s.chars()
            .map(|c| {
                if c.is_control() || invisible(c) {
                    c.escape_default().to_string()
                } else {
                    c.to_string()
                }
            })
            .collect()
    };
    match cell.char_indices().nth(64) {
        None => escaped(cell),
        Some((i, _)) => format!(
            "{}… ({} characters)",
            escaped(&cell[..i]),
            cell.chars().count()
        ),
    }
}

/// Characters that show as nothing (a byte-order mark at the start of a row, zero-width
/// spaces, direction marks): `﻿0` looks like `0`, `\u{feff}0` does not.
fn invisible(c: char) -> bool {
    matches!(c, '\u{ad}' | '\u{200b}'..='\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2060}'..='\u{2064}' | '\u{feff}')
}

/// The hint for columns missing only by case (`Q1` for `q1`), if any.
fn case_hint(missing: &[&str], header: &[String]) -> Option<String> {
    let pairs: Vec<String> = missing
        .iter()
        .filter_map(|m| {
            let h = header.iter().find(|h| h.eq_ignore_ascii_case(m))?;
            Some(format!("`{}` is not `{m}`", shown_cell(h)))
        })
        .collect();
    (!pairs.is_empty()).then(|| {
        format!(
            "\n  = help: column names are case-sensitive: {}",
            pairs.join(", ")
        )
    })
}

/// How to mend a CSV file that is not UTF-8.
pub const UTF8_HELP: &str = "CSV files are read as UTF-8: save the file as UTF-8 (for a Latin-1 file: `iconv -f latin1 -t utf-8 in.csv > out.csv`; for UTF-16, `-f utf-16`)";

const STATES_HELP: &str = "give one column per coordinate named after it, and <name>_v, <name>_a for rates and accelerations";

/// The rows of a CSV table, read one at a time: the values of the requested columns.
pub struct Rows {
    table: Table,
    index: Vec<usize>,
    columns: Vec<String>,
    record: csv::StringRecord,
    /// The physical line the last row read starts on.
    line: u64,
}

impl Rows {
    /// The next row, `None` at the end of the table. Messages name the physical line (as
    /// an editor shows it: blank lines and multi-line fields count) and show control
    /// characters escaped.
    pub fn next_row(&mut self) -> Option<Result<Vec<f64>, Failure>> {
        let read = self.table.next_record(&mut self.record);
        let last = self.table.last_line();
        let file = &self.table.file;
        match read {
            Ok(false) => return None,
            Ok(true) => {}
            Err(e) => {
                let what = match e.kind() {
                    csv::ErrorKind::UnequalLengths {
                        expected_len, len, ..
                    } => {
                        // a quote never closed swallows the rest of the file into one field
                        let open_quote = self
                            .record
                            .iter()
                            .position(|f| f.contains('\n'))
                            .map(|k| format!("\n  = note: field {} runs over several lines, up to this one: is a closing `\"` missing?", k + 1))
                            .unwrap_or_default();
                        format!(
                            "the row has {len} field{} but the header has {expected_len}{open_quote}",
                            if *len == 1 { "" } else { "s" }
                        )
                    }
                    csv::ErrorKind::Utf8 { err, .. } => {
                        let column = self
                            .table
                            .header
                            .get(err.field())
                            .map(|h| format!(", column `{}`", shown_cell(h)))
                            .unwrap_or_default();
                        return Some(Err(Failure(format!(
                            "error: `{file}` line {last}{column} (field {}): the cell is not valid UTF-8 text\n  = help: {UTF8_HELP}",
                            err.field() + 1
                        ))));
                    }
                    _ => e.to_string(),
                };
                return Some(Err(Failure(format!("error: `{file}` line {last}: {what}"))));
            }
        }
        let cell_line = crate::csv_lines::cell_lines(&self.record, last);
        self.table.forget_passed();
        self.line = cell_line.first().copied().unwrap_or(last);
        let mut row = Vec::with_capacity(self.index.len());
        for (&i, name) in self.index.iter().zip(&self.columns) {
            // trimmed here, not by the reader, so that the newlines inside quoted fields
            // count for the line numbers
            let cell = self.record.get(i).unwrap_or("").trim();
            match cell.parse::<f64>() {
                Ok(v) if v.is_finite() => row.push(v),
                _ => {
                    return Some(Err(Failure(format!(
                        "error: `{file}` line {}, column `{name}`: `{}` is not a finite number",
                        cell_line.get(i).copied().unwrap_or(last),
                        shown_cell(cell)
                    ))));
                }
            }
        }
        Some(Ok(row))
    }

    /// The physical line the last row read starts on.
    pub fn line(&self) -> u64 {
        self.line
    }

    /// The name of the input in messages.
    pub fn file(&self) -> &str {
        &self.table.file
    }
}

/// The named columns (any order, extra columns ignored) of a CSV table with a header;
/// `help` says what the columns should be if some are missing.
pub fn read_columns(table: Table, columns: &[String], help: &str) -> Result<Rows, Failure> {
    let file = &table.file;
    let header = &table.header;
    let mut index = Vec::new();
    let mut missing = Vec::new();
    for c in columns {
        let mut at = header
            .iter()
            .enumerate()
            .filter(|(_, h)| *h == c)
            .map(|(i, _)| i);
        match (at.next(), at.next()) {
            (Some(i), None) => index.push(i),
            (Some(i), Some(j)) => {
                // Which of the two is meant cannot be guessed; taking either drops the other.
                return Err(Failure(format!(
                    "error: `{file}`: the column `{c}` appears twice in the header (columns {} and {})\n  = help: keep one column of each name",
                    i + 1,
                    j + 1
                )));
            }
            (None, _) => missing.push(c.as_str()),
        }
    }
    if header.iter().all(|h| h.is_empty()) {
        // no line at all (blank lines aside), or a first line of empty names (`,,,`)
        let what = if header.is_empty() {
            format!("`{file}` is empty")
        } else {
            format!("`{file}` line 1: the header names no column")
        };
        return Err(Failure(format!(
            "error: {what}: the first line must be a header naming the columns ({})\n  = help: {help}",
            shown_header(columns)
        )));
    }
    if !missing.is_empty() {
        let case = case_hint(&missing, header).unwrap_or_default();
        return Err(Failure(format!(
            "error: `{file}` lacks the column{} {}\n  = note: its header is: {}{case}\n  = help: {help}",
            if missing.len() == 1 { "" } else { "s" },
            missing
                .iter()
                .map(|m| format!("`{m}`"))
                .collect::<Vec<_>>()
                .join(", "),
            shown_header(header)
        )));
    }
    Ok(Rows {
        table,
        index,
        columns: columns.to_vec(),
        record: csv::StringRecord::new(),
        line: 1,
    })
}

/// A header for a message: at most 32 columns, each cut after 64 characters (a header line
/// may be a megabyte long).
fn shown_header(header: &[String]) -> String {
    let mut s: Vec<String> = header.iter().take(32).map(|h| shown_cell(h)).collect();
    if header.len() > 32 {
        s.push(format!("… ({} columns)", header.len()));
    }
    s.join(",")
}

fn read_states(path: &Path, columns: &[String], help: &str) -> Result<Rows, Failure> {
    read_columns(Table::open(path, "states file")?, columns, help)
}

fn names(c: &Compiled, suffix: &str) -> Vec<String> {
    c.model
        .coordinates
        .iter()
        .map(|q| format!("{}{suffix}", q.name))
        .collect()
}

/// Shortest text that reads back as the same f64.
pub fn number(v: f64) -> String {
    format!("{:?}", v + 0.0) // `+ 0.0` prints −0 as 0
}

/// Rejects non-finite results (a state beyond f64 or outside the model's domain), naming
/// the file, the line and the output columns that are not finite.
fn finite(values: &[f64], columns: &[impl AsRef<str>], rows: &Rows) -> Result<(), Failure> {
    let bad: Vec<String> = values
        .iter()
        .zip(columns)
        .filter(|(v, _)| !v.is_finite())
        .map(|(v, c)| format!("`{}` = {v}", c.as_ref()))
        .collect();
    if bad.is_empty() {
        return Ok(());
    }
    let shown = if bad.len() > 8 {
        format!(
            "{}, … ({} of {})",
            bad[..8].join(", "),
            bad.len(),
            values.len()
        )
    } else {
        bad.join(", ")
    };
    Err(Failure(format!(
        "error: `{}` line {}: the state gives a result that is not finite: {shown}\n  = note: its numbers overflow f64 on the way (a rate of 1e200 squared), or the state lies outside the model's domain (forward dynamics where a joint moves no mass)\n  = help: give values of physical size on this line",
        rows.table.file,
        rows.line()
    )))
}

/// The columns `kidym fk` writes.
const POSE_COLUMNS: [&str; 7] = ["x", "y", "z", "qw", "qx", "qy", "qz"];

/// `kidym fk`.
pub fn fk(model: &Path, states: &Path, body: Option<&str>) -> Result<String, Failure> {
    let c = load(model)?;
    let b = match body {
        None => c.tool(),
        Some(name) => c.model.body_index(name).ok_or_else(|| {
            let known: Vec<&str> = c.model.bodies.iter().map(|b| b.name.as_str()).collect();
            Failure(crate::unknown::message(
                &format!("model `{}` has no body", c.model.name),
                name,
                "bodies",
                &known,
            ))
        })?,
    };
    let mut rows = read_states(states, &names(&c, ""), STATES_HELP)?;
    let interp = Interpreted::new(c);
    let mut out = Sink::stdout();
    out.push_str(&(POSE_COLUMNS.join(",") + "\n"));
    while let Some(q) = rows.next_row() {
        let q = q?;
        let all = interp.call("body_poses", &[&q]).unwrap_or_default();
        let pose = &all[7 * b.index()..7 * b.index() + 7];
        finite(pose, &POSE_COLUMNS, &rows)?;
        out.push_str(
            &pose
                .iter()
                .map(|&v| number(v))
                .collect::<Vec<_>>()
                .join(","),
        );
        out.push('\n');
        if out.stopped()? {
            break;
        }
    }
    out.finish()
}

/// What `kidym dynamics` prints per state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Output {
    /// Inverse dynamics: the drive values, one column per drive (`inverse_dynamics`).
    Inverse,
    /// The mass matrix row by row, columns `M_<qi>_<qj>` (`mass_matrix`).
    MassMatrix,
    /// The gravity vector, one column per drive (`gravity_vector`).
    Gravity,
    /// The bias forces (Coriolis, centrifugal, gravity), one column per drive
    /// (`bias_forces`).
    Bias,
    /// Forward dynamics: the accelerations `<q>_a` from the drive values in the `<drive>`
    /// columns (`forward_dynamics`).
    Forward,
}

impl Output {
    fn function(self) -> &'static str {
        match self {
            Output::Inverse => "inverse_dynamics",
            Output::MassMatrix => "mass_matrix",
            Output::Gravity => "gravity_vector",
            Output::Bias => "bias_forces",
            Output::Forward => "forward_dynamics",
        }
    }
}

/// Whether a function's program reads its first input (`t`, when time comes first).
fn reads_time(f: &kidym::compiler::Function) -> bool {
    use kidym::compiler::sym::Arg;
    if f.args().first() != Some(&ArgGroup::Time) {
        return false;
    }
    let is_t = |a: &Arg| matches!(a, Arg::Input(0));
    f.program.instrs.iter().any(|i| is_t(&i.a) || is_t(&i.b)) || f.program.outputs.iter().any(is_t)
}

/// `kidym dynamics`.
pub fn dynamics(model: &Path, states: &Path, output: Output) -> Result<String, Failure> {
    let c = load(model)?;
    let dof = c.model.dof();
    let f = c
        .function(output.function())
        .ok_or_else(|| Failure(format!("error: no `{}`", output.function())))?;
    let uses_time = reads_time(f);
    let args = f.args();
    let drives: Vec<String> = c.model.drives.iter().map(|d| d.name.clone()).collect();
    // t last, so the columns a message lists keep the coordinates' order first
    let mut columns = Vec::new();
    for a in args {
        match a {
            ArgGroup::Coordinates => columns.extend(names(&c, "")),
            ArgGroup::Rates => columns.extend(names(&c, "_v")),
            ArgGroup::Accelerations => columns.extend(names(&c, "_a")),
            ArgGroup::Drives => columns.extend(drives.iter().cloned()),
            _ => {}
        }
    }
    if uses_time {
        columns.push("t".into());
    }
    let help = if args.contains(&ArgGroup::Drives) {
        "give one column per coordinate named after it, <name>_v for its rate, and one column per drive named after the drive for its value"
    } else {
        STATES_HELP
    };
    // a missing `t` was not explained by the help
    let help = if uses_time {
        format!("{help}; and `t`, the time in s, which the model's given forces depend on")
    } else {
        help.to_string()
    };
    let mut rows = read_states(states, &columns, &help)?;
    let header: Vec<String> = match output {
        Output::Inverse | Output::Gravity | Output::Bias => drives,
        Output::Forward => names(&c, "_a"),
        Output::MassMatrix => {
            let q = names(&c, "");
            (q.iter())
                .flat_map(|a| q.iter().map(move |b| format!("M_{a}_{b}")))
                .collect()
        }
    };
    let mut out = Sink::stdout();
    out.push_str(&(header.join(",") + "\n"));
    let name = output.function();
    let interp = Interpreted::new(c);
    while let Some(row) = rows.next_row() {
        let row = row?;
        let t = [if uses_time { row[row.len() - 1] } else { 0.0 }];
        let mut groups: Vec<&[f64]> = Vec::new();
        let mut at = 0;
        for a in args {
            if *a == ArgGroup::Time {
                groups.push(&t);
            } else {
                groups.push(&row[at..at + dof]);
                at += dof;
            }
        }
        let values = interp.call(name, &groups).unwrap_or_default();
        finite(&values, &header, &rows)?;
        out.push_str(
            &values
                .iter()
                .map(|&v| number(v))
                .collect::<Vec<_>>()
                .join(","),
        );
        out.push('\n');
        if out.stopped()? {
            break;
        }
    }
    out.finish()
}
