//! A checked URDF → the text of a model file (`docs/urdf.md` lists the mapping).

use super::error::Problems;
use super::names::Namer;
use super::parse::{JointType, Origin, Urdf};
use super::tree::{Tree, kind_name};
use crate::model::Diagnostic;
use crate::model::names::NameKind;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::ops::Range;

/// What `kidym import` may be told besides the file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Options {
    /// The link whose frame `forward_kinematics` returns (it is written as the last body);
    /// default: the child link of the last joint in the file.
    pub tool: Option<String>,
}

/// The model text of a URDF, and its names.
#[derive(Clone, Debug, PartialEq)]
pub struct Mapped {
    /// The model file.
    pub text: String,
    /// The model's coordinates, in order, with the URDF joints they come from.
    pub coordinates: Vec<(String, String)>,
    /// The bodies, with the URDF links they come from, in file order.
    pub bodies: Vec<(String, String)>,
    /// The `[[body]]` tables of `text`.
    pub body_tables: String,
    /// Where the frames' steps in [`Mapped::body_tables`] come from in the URDF: each
    /// step's byte range there, and the span of what it was made from (an `rpy` number, or
    /// the joint's name for the rest), for messages about them.
    pub sources: Vec<(Range<usize>, Range<usize>)>,
    /// The `[limits]` entries: key and the inline table's contents (`range = [-1, 1]`).
    pub limits: Vec<(String, String)>,
    /// The `[[element]]` tables of `text` other than the rotors, and the transmissions'
    /// comments.
    pub element_tables: String,
    /// The rotors of `text` (from `<transmission>`s with a rotor inertia): each its drive's
    /// name and its table.
    pub rotors: Vec<(String, String)>,
}

/// The number `x` as the shortest text that reads back as `x`.
pub fn num(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let s = format!("{x:?}");
    s.strip_suffix(".0").map_or(s.clone(), str::to_string)
}

/// An angle, with ±π and ±π/2 written exactly when `x` is within four ulps of them.
pub fn angle(x: f64) -> String {
    use std::f64::consts::{FRAC_PI_2, PI};
    for (v, s) in [
        (PI, "pi"),
        (-PI, "-pi"),
        (FRAC_PI_2, "pi/2"),
        (-FRAC_PI_2, "-pi/2"),
    ] {
        if (x - v).abs() <= 4.0 * f64::EPSILON * v.abs() {
            return s.into();
        }
    }
    num(x)
}

/// `R = Rz(yaw) Ry(pitch) Rx(roll)`, URDF's fixed-axis roll, pitch, yaw.
pub fn rpy_matrix([r, p, y]: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr) = r.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sy, cy) = y.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// The elementary transforms of an `<origin>`: shifts along the parent's axes, then
/// `rz(yaw) ry(pitch) rx(roll)`; zeros left out. Each with where its number is written,
/// if known.
fn origin_steps(o: &Origin, out: &mut Vec<(String, Option<(usize, usize)>)>) {
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        if o.xyz[k] != 0.0 {
            out.push((format!("t{axis}({})", num(o.xyz[k])), None));
        }
    }
    for (k, axis) in [(2, "z"), (1, "y"), (0, "x")] {
        if o.rpy[k] != 0.0 {
            out.push((format!("r{axis}({})", angle(o.rpy[k])), o.rpy_at[k]));
        }
    }
}

/// `k·q + c` as an expression.
fn affine(k: f64, q: &str, c: f64) -> String {
    let mut s = if k == 1.0 {
        q.to_string()
    } else if k == -1.0 {
        format!("-{q}")
    } else {
        format!("{}*{q}", num(k))
    };
    if c > 0.0 {
        let _ = write!(s, " + {}", num(c));
    } else if c < 0.0 {
        let _ = write!(s, " - {}", num(-c));
    }
    s
}

/// The joint's own transform: on a principal axis `rz(q)`/`tz(q)` (`-q` on a negative one),
/// otherwise `ra`/`ta`; the amount is `k·q + c`.
fn joint_step(prismatic: bool, axis: [f64; 3], q: &str, k: f64, c: f64) -> String {
    let (r, g) = if prismatic { ("t", "ta") } else { ("r", "ra") };
    for (i, name) in ["x", "y", "z"].iter().enumerate() {
        let others_zero = (0..3).all(|j| j == i || axis[j] == 0.0);
        if others_zero && axis[i].abs() == 1.0 {
            let s = axis[i];
            return format!("{r}{name}({})", affine(s * k, q, s * c));
        }
    }
    let a = axis.map(num);
    format!("{g}({}, {}, {}, {})", a[0], a[1], a[2], affine(k, q, c))
}

/// R J Rᵀ.
fn rotate_inertia(r: &[[f64; 3]; 3], j: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (k, o) in row.iter_mut().enumerate() {
            for a in 0..3 {
                for b in 0..3 {
                    *o += r[i][a] * j[a][b] * r[k][b];
                }
            }
        }
    }
    out
}

/// Writes the model; `source_name` names the URDF in the header.
pub fn write(
    urdf: &Urdf,
    tree: &Tree,
    source_name: &str,
    opts: &Options,
    problems: &mut Problems,
) -> Option<String> {
    map(urdf, tree, source_name, opts, problems).map(|m| m.text)
}

/// Like [`write()`], with the names.
pub fn map(
    urdf: &Urdf,
    tree: &Tree,
    source_name: &str,
    opts: &Options,
    problems: &mut Problems,
) -> Option<Mapped> {
    let mut namer = Namer::default();
    let model_name = namer.name(NameKind::Model, &urdf.name);
    // coordinates: movable, non-mimic joints in document order
    let mut coord_of: Vec<Option<String>> = vec![None; urdf.joints.len()];
    let mut coordinates = Vec::new();
    for (i, j) in urdf.joints.iter().enumerate() {
        let movable = matches!(
            j.kind,
            JointType::Revolute | JointType::Continuous | JointType::Prismatic
        );
        if movable && tree.follows[i].is_none() {
            let c = namer.name(NameKind::Coordinate, &j.name);
            coordinates.push((c.clone(), j.name.clone()));
            coord_of[i] = Some(c);
        }
    }
    if coordinates.is_empty() {
        problems.push(
            Diagnostic::new(
                format!("robot `{}` has no movable joint", urdf.name),
                urdf.name_span.clone(),
            )
            .label("no revolute, continuous or prismatic joint")
            .help("a model has at least one coordinate: give the robot a joint that moves"),
        );
        return None;
    }
    let body_names: Vec<String> = urdf
        .links
        .iter()
        .map(|l| namer.name(NameKind::Body, &l.name))
        .collect();
    // link order: the root, then each joint's child in document order, the tool last
    let mut order: Vec<usize> = vec![tree.root];
    order.extend(tree.links.iter().map(|&(_, c)| c));
    let tool = match &opts.tool {
        None => None,
        Some(t) => match urdf.links.iter().position(|l| &l.name == t) {
            None => {
                let names: Vec<&str> = urdf.links.iter().map(|l| l.name.as_str()).collect();
                let hint = crate::model::suggest::closest(t, names.iter().copied())
                    .map_or(String::new(), |s| format!("; did you mean `{s}`?"));
                problems.push(
                    Diagnostic::whole_file(format!(
                        "--tool `{t}`: the robot has no link of this name"
                    ))
                    .help(format!("name one of its <link>s{hint}")),
                );
                return None;
            }
            Some(l) if tree.links.iter().any(|&(p, _)| p == l) => {
                problems.push(
                    Diagnostic::whole_file(format!("--tool `{t}`: this link has child links, so it cannot be the model's last body"))
                        .help("the tool is the last body of the model (its `forward_kinematics`); name a link without children, or add a fixed child link as the tool"),
                );
                return None;
            }
            Some(l) => Some(l),
        },
    };
    if let Some(l) = tool {
        order.retain(|&k| k != l);
        order.push(l);
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Imported by `kidym import` from {source_name} (URDF robot \"{}\").",
        urdf.name
    );
    let _ = writeln!(
        out,
        "# One body per link, each joint's <origin> as shifts and `rz(yaw) ry(pitch) rx(roll)`, the"
    );
    let _ = writeln!(
        out,
        "# joint as a rotation or shift about its axis; inertias rotated into body axes. Original"
    );
    let _ = writeln!(
        out,
        "# names are kept in comments where the model's name differs. See docs/urdf.md."
    );
    let _ = writeln!(out);
    let _ = writeln!(out, "[model]");
    let _ = writeln!(
        out,
        "name = \"{model_name}\"{}",
        renamed(&model_name, &urdf.name, "robot")
    );
    let list: Vec<String> = coordinates
        .iter()
        .map(|(c, _)| format!("\"{c}\""))
        .collect();
    let _ = writeln!(out, "coordinates = [{}]", list.join(", "));
    let _ = writeln!(out, "gravity = [0, 0, -9.81]");
    let head = std::mem::take(&mut out);
    let mut sources = Vec::new();
    for &l in &order {
        let link = &urdf.links[l];
        let name = &body_names[l];
        let _ = writeln!(out);
        let _ = writeln!(out, "[[body]]");
        let _ = writeln!(
            out,
            "name = \"{name}\"{}",
            renamed(name, &link.name, "link")
        );
        let Some(j) = tree.parent_joint[l] else {
            let _ = writeln!(out, "frame = \"\"");
            let _ = writeln!(
                out,
                "# the root link: fixed to the absolute frame (`base`)."
            );
            if let Some(i) = &link.inertial
                && i.mass != 0.0
            {
                let _ = writeln!(
                    out,
                    "# Its <inertial> (mass {} kg) is ignored: the root never moves.",
                    num(i.mass)
                );
            }
            continue;
        };
        let joint = &urdf.joints[j];
        let parent = &body_names[tree.links[j].0];
        let _ = writeln!(out, "parent = \"{parent}\"");
        let mut steps = Vec::new();
        origin_steps(&joint.origin, &mut steps);
        let prismatic = joint.kind == JointType::Prismatic;
        match (&coord_of[j], tree.follows[j]) {
            (Some(c), _) => {
                let _ = writeln!(
                    out,
                    "# joint \"{}\" ({}), coordinate `{c}`",
                    joint.name,
                    kind_name(joint.kind)
                );
                steps.push((joint_step(prismatic, joint.axis, c, 1.0, 0.0), None));
            }
            (None, Some((leader, m, o))) => {
                let c = coord_of[leader].as_deref().unwrap_or("?");
                let _ = writeln!(
                    out,
                    "# joint \"{}\" ({}), a mimic of \"{}\": {} · {c} + {}",
                    joint.name,
                    kind_name(joint.kind),
                    urdf.joints[leader].name,
                    num(m),
                    num(o)
                );
                steps.push((joint_step(prismatic, joint.axis, c, m, o), None));
            }
            (None, None) => {
                let _ = writeln!(out, "# joint \"{}\" (fixed)", joint.name);
            }
        }
        out.push_str("frame = \"");
        for (n, (step, at)) in steps.iter().enumerate() {
            if n > 0 {
                out.push(' ');
            }
            let from = at.map_or(joint.span.clone(), |(a, b)| a..b);
            sources.push((out.len()..out.len() + step.len(), from));
            out.push_str(step);
        }
        out.push_str("\"\n");
        if tree.follows[j].is_some() {
            let _ = writeln!(out, "mimic = true");
        }
        if let Some(i) = &link.inertial {
            if i.mass != 0.0 {
                let _ = writeln!(out, "mass = {}", num(i.mass));
            }
            if i.origin.xyz != [0.0; 3] {
                let c = i.origin.xyz.map(num);
                let _ = writeln!(out, "center = [{}, {}, {}]", c[0], c[1], c[2]);
            }
            let [xx, xy, xz, yy, yz, zz] = i.inertia;
            let mut t = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
            if i.origin.rpy != [0.0; 3] {
                t = rotate_inertia(&rpy_matrix(i.origin.rpy), &t);
                let _ = writeln!(
                    out,
                    "# <inertia> rotated from the inertial frame (rpy {} {} {}) into the link's axes",
                    num(i.origin.rpy[0]),
                    num(i.origin.rpy[1]),
                    num(i.origin.rpy[2])
                );
            }
            if t.iter().flatten().any(|&x| x != 0.0) {
                let m = nalgebra::Matrix3::from_fn(|r, c| t[r][c]);
                let mut ev: Vec<f64> = m.symmetric_eigenvalues().iter().copied().collect();
                ev.sort_by(f64::total_cmp);
                let scale = ev.iter().map(|x| x.abs()).fold(0.0, f64::max);
                let tol = 1e-9 * scale;
                if ev[0] < -tol {
                    problems.push(
                        Diagnostic::new(format!("the inertia of link `{}` is not positive semi-definite", link.name), i.inertia_span.clone())
                            .label(format!("principal moments {:.6e}, {:.6e}, {:.6e}", ev[0], ev[1], ev[2]))
                            .help("principal moments of inertia are zero or positive: check the signs of ixy, ixz, iyz (URDF's are the tensor's entries, −∫xy dm)"),
                    );
                    continue;
                }
                let f = |x: f64| num(x);
                let _ = writeln!(
                    out,
                    "inertia = [{}, {}, {}, {}, {}, {}]",
                    f(t[0][0]),
                    f(t[1][1]),
                    f(t[2][2]),
                    f(t[0][1]),
                    f(t[1][2]),
                    f(t[0][2])
                );
                if ev[0] + ev[1] < ev[2] - tol {
                    let _ = writeln!(
                        out,
                        "# principal moments {:.6e} + {:.6e} < {:.6e}: no rigid body's (a CAD export's",
                        ev[0], ev[1], ev[2]
                    );
                    let _ = writeln!(
                        out,
                        "# rounding?), kept as given without the triangle-inequality check."
                    );
                    let _ = writeln!(out, "effective_inertia = true");
                }
            }
        }
    }
    let (limits, mut elements, drive_of) = limits_and_elements(urdf, tree, &coord_of, &mut namer);
    let transmissions = super::transmission::map(urdf, tree, &coord_of, &drive_of, problems);
    elements.push_str(&transmissions.comments);
    let mut text = head;
    text.push_str(&out);
    if !limits.is_empty() {
        let _ = writeln!(
            text,
            "\n# From <limit>: range = [lower, upper], rate = velocity, a drive's bound = effort."
        );
        let _ = writeln!(text, "[limits]");
        for (k, v) in &limits {
            let _ = writeln!(text, "{k} = {{ {v} }}");
        }
    }
    text.push_str(&elements);
    for (_, table) in &transmissions.rotors {
        text.push_str(table);
    }
    Some(Mapped {
        text,
        body_tables: out,
        sources,
        limits,
        element_tables: elements,
        rotors: transmissions.rotors,
        coordinates,
        bodies: order
            .iter()
            .map(|&l| (body_names[l].clone(), urdf.links[l].name.clone()))
            .collect(),
    })
}

/// ` # URDF <what> "original"` when the name was changed.
fn renamed(name: &str, original: &str, what: &str) -> String {
    if name == original {
        String::new()
    } else {
        format!("  # URDF {what} \"{original}\"")
    }
}

/// `[limits]` from `<limit>`, then the drives, dampers and friction; and each
/// coordinate's drive.
fn limits_and_elements(
    urdf: &Urdf,
    tree: &Tree,
    coord_of: &[Option<String>],
    namer: &mut Namer,
) -> (Vec<(String, String)>, String, HashMap<String, String>) {
    let mut out = String::new();
    let mut drives = Vec::new();
    for (j, c) in coord_of.iter().enumerate() {
        if let Some(c) = c {
            drives.push((
                j,
                c.clone(),
                namer.name(NameKind::Drive, &format!("tau_{c}")),
            ));
        }
    }
    let mut limits = Vec::new();
    for (j, c, d) in &drives {
        let joint = &urdf.joints[*j];
        let Some(l) = joint.limit else { continue };
        let mut keys = Vec::new();
        if joint.kind != JointType::Continuous && l.lower < l.upper {
            keys.push(format!("range = [{}, {}]", num(l.lower), num(l.upper)));
        }
        if let Some(v) = l.velocity {
            keys.push(format!("rate = {}", num(v)));
        }
        if !keys.is_empty() {
            limits.push((c.clone(), keys.join(", ")));
        }
        if let Some(e) = l.effort {
            limits.push((d.clone(), format!("bound = {}", num(e))));
        }
    }
    for (_, c, d) in &drives {
        let _ = writeln!(
            out,
            "\n[[element]]\nkind = \"drive\"\nname = \"{d}\"\ncoordinate = \"{c}\""
        );
    }
    // <dynamics>: on a mimic joint, its damping and friction act on the leader through the
    // multiplier m (the follower moves at m·q̇): m²·damping and |m|·friction.
    for (j, joint) in urdf.joints.iter().enumerate() {
        let (c, m) = match (&coord_of[j], tree.follows[j]) {
            (Some(c), _) => (c.clone(), 1.0),
            (None, Some((leader, m, _))) => match &coord_of[leader] {
                Some(c) => (c.clone(), m),
                None => continue,
            },
            _ => continue,
        };
        let from = if m == 1.0 {
            String::new()
        } else {
            format!(", through the mimic multiplier {}", num(m))
        };
        if joint.damping > 0.0 {
            let _ = writeln!(
                out,
                "\n# <dynamics damping> of joint \"{}\"{from}",
                joint.name
            );
            let _ = writeln!(
                out,
                "[[element]]\nkind = \"damper\"\ncoordinate = \"{c}\"\ncoefficient = {}",
                num(m * m * joint.damping)
            );
        }
        if joint.friction > 0.0 {
            let _ = writeln!(
                out,
                "\n# <dynamics friction> of joint \"{}\"{from}",
                joint.name
            );
            let _ = writeln!(
                out,
                "[[element]]\nkind = \"friction\"\ncoordinate = \"{c}\"\nvalue = {}",
                num(m.abs() * joint.friction)
            );
        }
    }
    let drive_of = drives.into_iter().map(|(_, c, d)| (c, d)).collect();
    (limits, out, drive_of)
}
