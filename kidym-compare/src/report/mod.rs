//! Reports of a [`Comparison`]: a text table in the layout of the paper's Table 1, one JSON
//! document, and CSV files of the sampled laws.

use crate::{Comparison, Configuration, Measures, Selection};
use core::fmt::{self, Write as _};
use kidym_runtime::quadrature::cumulative_simpson;
use std::io;
use std::path::Path;

/// A number with 6 significant digits, trailing zeros dropped, in exponent form below 1e-4
/// and from 1e6 on (as C's `%g`): compact and as precise as the paper's table.
///
/// ```
/// use kidym_compare::report::Sig;
/// assert_eq!(Sig(0.6881824).to_string(), "0.688182");
/// assert_eq!(Sig(-23.03891).to_string(), "-23.0389");
/// assert_eq!(Sig(10.191).to_string(), "10.191");
/// assert_eq!(Sig(0.004058351).to_string(), "0.00405835");
/// assert_eq!(Sig(1.5e-7).to_string(), "1.5e-7");
/// assert_eq!(Sig(-0.0).to_string(), "0");
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Sig(pub f64);

impl fmt::Display for Sig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0 + 0.0;
        if x == 0.0 || !x.is_finite() {
            return write!(f, "{x}");
        }
        let e = format!("{x:.5e}");
        let (mantissa, exp) = e.split_once('e').unwrap_or((&e, "0"));
        let exp: i32 = exp.parse().unwrap_or(0);
        if (-4..6).contains(&exp) {
            let fixed = format!("{:.*}", (5 - exp) as usize, x);
            f.write_str(trim_zeros(&fixed))
        } else {
            write!(f, "{}e{exp}", trim_zeros(mantissa))
        }
    }
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// The display width of `s`: characters, not counting combining marks (the dot of `q̇`).
fn width(s: &str) -> usize {
    s.chars()
        .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
        .count()
}

/// A row of the table: a label and one cell per configuration.
type Row = (String, Vec<String>);

fn row(label: &str, c: &Comparison, cell: impl Fn(&Measures) -> String) -> Row {
    let cells = c
        .configurations
        .iter()
        .map(|k| k.measures.as_ref().map_or_else(|| "—".to_string(), &cell))
        .collect();
    (label.to_string(), cells)
}

/// The comparison as text: the work of each drive and the total (rows) per configuration
/// (columns), J, as in the paper's Table 1; then the other energy measures, the kinetic and
/// potential energy at the start and the end, the energy dissipated, the external work and
/// the work–energy balance residual; then each configuration's feasibility (the reason and
/// the time if infeasible, wrist-singularity crossings as notes); then the criterion and the
/// selection. Infeasible configurations show "—" instead of numbers.
pub fn table(c: &Comparison) -> String {
    let mut s = String::new();
    let motion = c
        .motion
        .as_deref()
        .map_or(String::new(), |m| format!(", motion {m}"));
    let _ = writeln!(
        s,
        "Model {}{motion}: T = {} s, {} samples (composite Simpson, h = {} s)\n",
        c.model,
        Sig(c.duration),
        c.samples,
        Sig(c.step())
    );
    let mut rows: Vec<Option<Row>> = Vec::new();
    for (i, d) in c.drives.iter().enumerate() {
        rows.push(Some(row(d, c, |m| Sig(m.work[i]).to_string())));
    }
    rows.push(Some(row("total", c, |m| Sig(m.total_work).to_string())));
    rows.push(None);
    let num = |x: f64| Sig(x).to_string();
    rows.push(Some(row("energy drawn, J", c, |m| num(m.energy_drawn))));
    rows.push(Some(row("absolute energy, J", c, |m| {
        num(m.energy_absolute)
    })));
    if c.configurations
        .iter()
        .any(|k| k.measures.as_ref().is_some_and(|m| m.electrical.is_some()))
    {
        rows.push(Some(row("electrical energy drawn, J", c, |m| {
            m.electrical.map_or("—".to_string(), num)
        })));
    }
    rows.push(Some(row("peak |M|, N·m", c, |m| {
        let (i, v) = m.largest_peak_drive();
        format!("{} ({})", Sig(v), c.drives[i])
    })));
    rows.push(Some(row("peak |q̇|, rad/s", c, |m| {
        let (i, v) = m.largest_peak_rate();
        format!("{} ({})", Sig(v), c.coordinates[i])
    })));
    rows.push(Some(row("T at start, J", c, |m| num(m.kinetic_start))));
    rows.push(Some(row("T at end, J", c, |m| num(m.kinetic_end))));
    rows.push(Some(row("Π at start, J", c, |m| num(m.potential_start))));
    rows.push(Some(row("Π at end, J", c, |m| num(m.potential_end))));
    rows.push(Some(row("dissipated, J", c, |m| num(m.dissipated))));
    rows.push(Some(row("external work, J", c, |m| num(m.external))));
    rows.push(Some(row("balance residual, J", c, |m| {
        num(m.balance_residual())
    })));
    let header: Row = (
        "work, J".to_string(),
        c.configurations.iter().map(|k| k.name.clone()).collect(),
    );
    let all = || core::iter::once(&header).chain(rows.iter().flatten());
    let first = all().map(|r| width(&r.0)).max().unwrap_or(0);
    let widths: Vec<usize> = (0..c.configurations.len())
        .map(|j| all().map(|r| width(&r.1[j])).max().unwrap_or(0))
        .collect();
    for r in core::iter::once(Some(&header)).chain(rows.iter().map(Option::as_ref)) {
        let Some((label, cells)) = r else {
            s.push('\n');
            continue;
        };
        s.push_str(label);
        s.extend(core::iter::repeat_n(' ', first - width(label)));
        for (cell, w) in cells.iter().zip(&widths) {
            s.extend(core::iter::repeat_n(' ', 2 + w - width(cell)));
            s.push_str(cell);
        }
        s.push('\n');
    }
    s.push_str("\nFeasibility\n");
    let name_w = c
        .configurations
        .iter()
        .map(|k| width(&k.name))
        .max()
        .unwrap_or(0);
    for k in &c.configurations {
        let _ = write!(s, "  {}{}  ", k.name, " ".repeat(name_w - width(&k.name)));
        match &k.infeasible {
            Some(why) => {
                let _ = write!(s, "infeasible {why}");
            }
            None => s.push_str("feasible"),
        }
        for x in &k.crossings {
            let _ = write!(
                s,
                "; continues in {}'s branch at t = {} s (wrist singularity crossed)",
                c.configuration_names[x.branch],
                Sig(x.time)
            );
        }
        s.push('\n');
    }
    let _ = writeln!(s, "\nCriterion: {}", c.criterion_used.description());
    let value = |i: usize| {
        c.configurations[i]
            .measures
            .as_ref()
            .and_then(|m| c.criterion_used.value(m))
            .map_or(String::new(), |v| {
                format!(" ({} {})", Sig(v), c.criterion_used.unit())
            })
    };
    match &c.selection {
        Selection::Chosen(i) => {
            let _ = writeln!(s, "Selected: {}{}", c.configurations[*i].name, value(*i));
        }
        Selection::Tie(v) => {
            let names: Vec<&str> = v
                .iter()
                .map(|&i| c.configurations[i].name.as_str())
                .collect();
            let _ = writeln!(
                s,
                "Selected: none — a tie between {}{}",
                names.join(", "),
                v.first().map_or(String::new(), |&i| value(i))
            );
        }
        Selection::NoneFeasible => {
            s.push_str("Selected: none — no configuration can carry the motion out\n")
        }
    }
    for n in &c.notes {
        let _ = writeln!(s, "Note: {n}");
    }
    s
}

/// A JSON string literal.
fn json_str(out: &mut String, s: &str) {
    out.push('"');
    for ch in s.chars() {
        match ch {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

/// A JSON number in the shortest form that reads back to the same `f64` (`null` if not
/// finite, which the comparison never reports).
fn json_num(out: &mut String, x: f64) {
    if x.is_finite() {
        let _ = write!(out, "{:?}", x);
    } else {
        out.push_str("null");
    }
}

fn json_names(out: &mut String, names: impl IntoIterator<Item = impl AsRef<str>>) {
    out.push('[');
    for (k, n) in names.into_iter().enumerate() {
        if k > 0 {
            out.push_str(", ");
        }
        json_str(out, n.as_ref());
    }
    out.push(']');
}

fn json_object(out: &mut String, keys: &[String], values: Option<&[f64]>) {
    let Some(values) = values else {
        out.push_str("null");
        return;
    };
    out.push('{');
    for (k, (key, v)) in keys.iter().zip(values).enumerate() {
        if k > 0 {
            out.push_str(", ");
        }
        json_str(out, key);
        out.push_str(": ");
        json_num(out, *v);
    }
    out.push('}');
}

/// The comparison as one JSON document (full `f64` precision, shortest round-trip form):
/// `model`, `motion` (name or null), `duration` (s), `samples`, `coordinates`, `drives`,
/// `criterion`, `criterion_used`, `selected` (a name or null), `tie` (names; empty unless a
/// tie), `notes`, and `configurations`, each with `name`, `feasible`, `reason` (null or
/// text), `infeasible_at` (s, or null), `work` (drive name → J), `total_work`,
/// `energy_drawn`, `energy_absolute`, `electrical` (null without motors), `peak_drive`
/// (drive name → N·m), `peak_rate` (coordinate name → rad/s), `kinetic_start`,
/// `kinetic_end`, `potential_start`, `potential_end`, `dissipated`, `external` (J; all
/// null for an infeasible configuration) and `crossings` (`time`, `into`: the branch).
pub fn json(c: &Comparison) -> String {
    let mut o = String::from("{\n  \"model\": ");
    json_str(&mut o, &c.model);
    o.push_str(",\n  \"motion\": ");
    match &c.motion {
        Some(m) => json_str(&mut o, m),
        None => o.push_str("null"),
    }
    o.push_str(",\n  \"duration\": ");
    json_num(&mut o, c.duration);
    let _ = write!(o, ",\n  \"samples\": {},\n  \"coordinates\": ", c.samples);
    json_names(&mut o, &c.coordinates);
    o.push_str(",\n  \"drives\": ");
    json_names(&mut o, &c.drives);
    let _ = write!(
        o,
        ",\n  \"criterion\": \"{}\",\n  \"criterion_used\": \"{}\",\n  \"selected\": ",
        c.criterion.name(),
        c.criterion_used.name()
    );
    match c.selected() {
        Some(k) => json_str(&mut o, &k.name),
        None => o.push_str("null"),
    }
    o.push_str(",\n  \"tie\": ");
    let tie: &[usize] = match &c.selection {
        Selection::Tie(v) => v,
        _ => &[],
    };
    json_names(&mut o, tie.iter().map(|&i| &c.configurations[i].name));
    o.push_str(",\n  \"notes\": ");
    json_names(&mut o, &c.notes);
    o.push_str(",\n  \"configurations\": [");
    for (k, conf) in c.configurations.iter().enumerate() {
        o.push_str(if k > 0 { ",\n    {" } else { "\n    {" });
        json_configuration(&mut o, c, conf);
        o.push_str("\n    }");
    }
    o.push_str("\n  ]\n}\n");
    o
}

fn json_configuration(o: &mut String, c: &Comparison, k: &Configuration) {
    o.push_str("\n      \"name\": ");
    json_str(o, &k.name);
    let _ = write!(
        o,
        ",\n      \"feasible\": {},\n      \"reason\": ",
        k.feasible()
    );
    match &k.infeasible {
        Some(why) => {
            json_str(o, &why.reason.to_string());
            o.push_str(",\n      \"infeasible_at\": ");
            json_num(o, why.time);
        }
        None => o.push_str("null,\n      \"infeasible_at\": null"),
    }
    let m = k.measures.as_ref();
    o.push_str(",\n      \"work\": ");
    json_object(o, &c.drives, m.map(|m| &m.work[..]));
    let scalars: [(&str, Option<f64>); 4] = [
        ("total_work", m.map(|m| m.total_work)),
        ("energy_drawn", m.map(|m| m.energy_drawn)),
        ("energy_absolute", m.map(|m| m.energy_absolute)),
        ("electrical", m.and_then(|m| m.electrical)),
    ];
    json_scalars(o, &scalars);
    o.push_str(",\n      \"peak_drive\": ");
    json_object(o, &c.drives, m.map(|m| &m.peak_drive[..]));
    o.push_str(",\n      \"peak_rate\": ");
    json_object(o, &c.coordinates, m.map(|m| &m.peak_rate[..]));
    let scalars: [(&str, Option<f64>); 6] = [
        ("kinetic_start", m.map(|m| m.kinetic_start)),
        ("kinetic_end", m.map(|m| m.kinetic_end)),
        ("potential_start", m.map(|m| m.potential_start)),
        ("potential_end", m.map(|m| m.potential_end)),
        ("dissipated", m.map(|m| m.dissipated)),
        ("external", m.map(|m| m.external)),
    ];
    json_scalars(o, &scalars);
    o.push_str(",\n      \"crossings\": [");
    for (j, x) in k.crossings.iter().enumerate() {
        o.push_str(if j > 0 { ", " } else { "" });
        o.push_str("{\"time\": ");
        json_num(o, x.time);
        o.push_str(", \"into\": ");
        json_str(o, &c.configuration_names[x.branch]);
        o.push('}');
    }
    o.push(']');
}

fn json_scalars(o: &mut String, fields: &[(&str, Option<f64>)]) {
    for (key, v) in fields {
        let _ = write!(o, ",\n      \"{key}\": ");
        match v {
            Some(v) => json_num(o, *v),
            None => o.push_str("null"),
        }
    }
}

/// A CSV number: shortest round-trip form, `-0` as `0`.
fn csv_num(out: &mut String, x: f64) {
    let _ = write!(out, "{:?}", x + 0.0);
}

/// The sampled laws of one configuration as CSV, if they were kept: a header, then one line
/// per sample with `t` (s); the coordinates `q1 …` (rad), their rates `q1_v …` (rad/s) and
/// accelerations `q1_a …` (rad/s²) (the column names `kidym dynamics --states` reads); the
/// drive values `M1 …` (N·m); the drive powers `M1_power …` (W); the cumulative work of each
/// drive `M1_work …` and in total `total_work` (J), by
/// [`cumulative_simpson`]: composite Simpson
/// at even sample indices, at odd ones the Simpson value before plus the three-point
/// (parabola) rule over the last interval — so the last line holds the comparison's work.
pub fn csv(c: &Comparison, k: &Configuration) -> Option<String> {
    let s = k.samples.as_ref()?;
    let n = s.len();
    let dof = s.dof;
    let mut cumulative = vec![vec![0.0; n]; dof];
    let mut power = vec![0.0; n];
    for (i, cum) in cumulative.iter_mut().enumerate() {
        for (j, p) in power.iter_mut().enumerate() {
            *p = s.power(j, i);
        }
        cumulative_simpson(&power, c.step(), cum);
    }
    let mut o = String::from("t");
    for suffix in ["", "_v", "_a"] {
        for q in &c.coordinates {
            let _ = write!(o, ",{q}{suffix}");
        }
    }
    for suffix in ["", "_power", "_work"] {
        for d in &c.drives {
            let _ = write!(o, ",{d}{suffix}");
        }
    }
    o.push_str(",total_work\n");
    for j in 0..n {
        csv_num(&mut o, c.time(j));
        for v in [&s.q, &s.qd, &s.qdd, &s.drive] {
            for x in s.row(v, j) {
                o.push(',');
                csv_num(&mut o, *x);
            }
        }
        for i in 0..dof {
            o.push(',');
            csv_num(&mut o, s.power(j, i));
        }
        for cum in &cumulative {
            o.push(',');
            csv_num(&mut o, cum[j]);
        }
        o.push(',');
        csv_num(&mut o, cumulative.iter().map(|cum| cum[j]).sum());
        o.push('\n');
    }
    Some(o)
}

/// Writes [`csv`] of every configuration whose samples were kept
/// ([`Options::keep_samples`](crate::Options::keep_samples); an infeasible one
/// up to the sample before it failed) to `dir/<name>.csv`, creating `dir` if needed.
/// Configurations without samples are skipped.
pub fn write_csv(c: &Comparison, dir: &Path) -> io::Result<()> {
    std::fs::create_dir_all(dir)?;
    for k in &c.configurations {
        if let Some(text) = csv(c, k) {
            std::fs::write(dir.join(format!("{}.csv", k.name)), text)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        for (x, s) in [
            (1.10566, "1.10566"),
            (-4.949071, "-4.94907"),
            (0.1665432, "0.166543"),
            (123456.7, "123457"),
            (999999.7, "1e6"),
            (0.0001234567, "0.000123457"),
            (0.00001234567, "1.23457e-5"),
            (2.0, "2"),
            (-1e300, "-1e300"),
        ] {
            assert_eq!(Sig(x).to_string(), s, "{x}");
        }
        assert_eq!(width("peak |q̇|, rad/s"), 15);
    }

    #[test]
    fn json_strings_are_escaped() {
        let mut o = String::new();
        json_str(&mut o, "a\"b\\c\n\u{1}é");
        assert_eq!(o, "\"a\\\"b\\\\c\\n\\u0001é\"");
        let mut o = String::new();
        json_num(&mut o, 1e-7);
        json_num(&mut o, 0.1);
        assert_eq!(o, "1e-70.1");
    }
}
