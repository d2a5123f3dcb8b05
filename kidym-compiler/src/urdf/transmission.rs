//! `<transmission>` (ROS's transmission_interface): which actuator drives a joint, through
//! what reduction.
//!
//! kidym's one motor element is the `rotor` (a motor inertia through a gear, on a drive).
//! A SimpleTransmission whose actuator gives its rotor inertia (Drake's
//! `<drake:rotor_inertia value>`, with `<drake:gear_ratio value>` for the ratio, as Drake
//! reads them) becomes a rotor; without an inertia a ratio alone changes nothing kidym
//! computes, so the transmission is written as a comment naming the rotor to add. Other
//! transmission types (differential, four-bar: several joints per actuator) have no
//! counterpart and are written as comments too. `docs/urdf.md` gives the mapping.

use super::error::Problems;
use super::mapping::num;
use super::parse::{Reader, Span, Urdf, child, start_tag};
use super::tree::Tree;
use crate::model::Diagnostic;
use roxmltree::Node;
use std::collections::HashMap;
use std::fmt::Write as _;

/// The namespace of Drake's URDF extensions (`xmlns:drake="http://drake.mit.edu"`).
const DRAKE: &str = "http://drake.mit.edu";

/// A `<transmission>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Transmission {
    /// Its name (empty if it has none).
    pub name: String,
    /// Span of its start tag.
    pub span: Span,
    /// Its type (the `<type>` element or, in the older format, the `type` attribute).
    pub kind: String,
    /// The `<joint name>`s it drives, with the spans of the names.
    pub joints: Vec<(String, Span)>,
    /// The first `<actuator name>` (empty if none).
    pub actuator: String,
    /// `<mechanicalReduction>` (default 1): actuator motion per joint motion.
    pub reduction: f64,
    /// Drake's `drake:rotor_inertia` (kg·m², or kg on a prismatic joint) and its span.
    pub rotor_inertia: Option<(f64, Span)>,
    /// Drake's `drake:gear_ratio` (Drake reads it instead of `mechanicalReduction`).
    pub gear_ratio: Option<f64>,
}

impl Transmission {
    /// A SimpleTransmission (one joint, one actuator), whichever package names it.
    pub fn is_simple(&self) -> bool {
        self.kind.rsplit('/').next() == Some("SimpleTransmission")
    }

    /// The gear ratio of its rotor: Drake's `gear_ratio` if given, else the reduction.
    pub fn ratio(&self) -> f64 {
        self.gear_ratio.unwrap_or(self.reduction)
    }
}

/// Text of the URDF on one line, for a comment (XML text may hold line breaks).
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The child element `tag` in Drake's namespace.
fn drake<'a, 'i>(n: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    n.children().find(|c| {
        c.is_element() && c.tag_name().name() == tag && c.tag_name().namespace() == Some(DRAKE)
    })
}

impl Reader<'_> {
    /// One `<transmission>`, in either format: ROS's (`<type>`, `<joint name>`, `<actuator
    /// name>` holding `<mechanicalReduction>`) or the older one (a `type` attribute and
    /// `<mechanicalReduction>` in the transmission).
    pub(super) fn transmission(&mut self, n: Node) -> Option<Transmission> {
        let kind = match child(n, "type") {
            Some(t) => t.text().unwrap_or(""),
            None => n.attribute("type").unwrap_or(""),
        };
        let mut joints = Vec::new();
        let mut ok = true;
        for j in n
            .children()
            .filter(|c| c.is_element() && c.tag_name().name() == "joint")
        {
            match self.required(j, "name", "<joint name=\"...\">") {
                Some(j) => joints.push(j),
                None => ok = false,
            }
        }
        let actuator = child(n, "actuator");
        let reduction = actuator
            .and_then(|a| child(a, "mechanicalReduction"))
            .or_else(|| child(n, "mechanicalReduction"));
        let reduction = match reduction {
            None => Some(1.0),
            Some(r) => self.reduction(r),
        };
        let rotor_inertia = match actuator.and_then(|a| drake(a, "rotor_inertia")) {
            None => Some(None),
            Some(e) => self.number(e, "value", None).and_then(|x| {
                let span = e.attribute_node("value").map_or(start_tag(e), |a| a.range_value());
                if x < 0.0 {
                    self.problems.push(
                        Diagnostic::new(format!("a negative rotor inertia: {x}"), span)
                            .label("negative")
                            .help("drake:rotor_inertia is the motor's inertia about its axis, zero or positive (kg·m², kg on a prismatic joint)"),
                    );
                    return None;
                }
                Some(Some((x, span)))
            }),
        };
        let gear_ratio = match actuator.and_then(|a| drake(a, "gear_ratio")) {
            None => Some(None),
            Some(e) => self.number(e, "value", None).and_then(|x| {
                if x == 0.0 {
                    let span = e
                        .attribute_node("value")
                        .map_or(start_tag(e), |a| a.range_value());
                    self.problems.push(zero_ratio(span, "drake:gear_ratio"));
                    return None;
                }
                Some(Some(x))
            }),
        };
        if !ok {
            return None;
        }
        Some(Transmission {
            name: n.attribute("name").unwrap_or("").to_string(),
            span: start_tag(n),
            kind: one_line(kind),
            joints,
            actuator: actuator
                .and_then(|a| a.attribute("name"))
                .unwrap_or("")
                .to_string(),
            reduction: reduction?,
            rotor_inertia: rotor_inertia?,
            gear_ratio: gear_ratio?,
        })
    }

    /// `<mechanicalReduction>`'s text: a finite number other than zero.
    fn reduction(&mut self, n: Node) -> Option<f64> {
        let node = n.first_child().filter(Node::is_text);
        let raw = node.and_then(|t| t.text()).unwrap_or("");
        let text = raw.trim();
        // the number's own bytes when the text is the file's (no entity references)
        let span = match node {
            Some(t) if t.range().len() == raw.len() && !text.is_empty() => {
                let start = t.range().start + (raw.len() - raw.trim_start().len());
                start..start + text.len()
            }
            _ => start_tag(n),
        };
        let help = "<mechanicalReduction> is the actuator's motion per joint motion, a finite number other than zero, e.g. <mechanicalReduction>50</mechanicalReduction>";
        let bad = |msg: String, label: &str| {
            Diagnostic::new(msg, span.clone())
                .label(label.to_string())
                .help(help)
        };
        match text.parse::<f64>() {
            Ok(0.0) => {
                self.problems
                    .push(zero_ratio(span.clone(), "<mechanicalReduction>"));
                None
            }
            Ok(x) if x.is_finite() => Some(x),
            Ok(_) => {
                self.problems.push(bad(
                    format!("the mechanical reduction is not finite: `{text}`"),
                    "not a finite number",
                ));
                None
            }
            Err(_) if text.is_empty() => {
                self.problems
                    .push(bad("the mechanical reduction is empty".into(), "no number"));
                None
            }
            Err(_) => {
                self.problems.push(bad(
                    format!(
                        "the mechanical reduction is not a number: `{}`",
                        one_line(text)
                    ),
                    "not a number",
                ));
                None
            }
        }
    }
}

fn zero_ratio(span: Span, what: &str) -> Diagnostic {
    Diagnostic::new(format!("{what} is zero"), span)
        .label("zero")
        .help("a transmission's ratio is the actuator's motion per joint motion: a finite number other than zero, negative when the actuator turns the other way")
}

/// What the transmissions add to the model file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mapped {
    /// Comments: transmissions written as text only.
    pub comments: String,
    /// The rotors, each its drive's name and its `[[element]]` table (with a comment).
    pub rotors: Vec<(String, String)>,
}

/// The transmissions of a checked URDF; `coord_of` names each joint's coordinate and
/// `drive_of` each coordinate's drive.
pub fn map(
    urdf: &Urdf,
    tree: &Tree,
    coord_of: &[Option<String>],
    drive_of: &HashMap<String, String>,
    problems: &mut Problems,
) -> Mapped {
    let joint_of: HashMap<&str, usize> = urdf
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.as_str(), i))
        .collect();
    let mut out = Mapped::default();
    let mut driven: HashMap<usize, &str> = HashMap::new();
    let mut rotor_of: HashMap<String, &str> = HashMap::new();
    for t in &urdf.transmissions {
        let name = one_line(&t.name);
        let kind = if t.kind.is_empty() {
            "no type"
        } else {
            &t.kind
        };
        let head = format!("\n# <transmission \"{name}\"> ({kind})");
        let mut known = Vec::new();
        for (j, span) in &t.joints {
            match joint_of.get(j.as_str()) {
                Some(&k) => known.push((k, span)),
                None => {
                    let names = urdf.joints.iter().map(|j| j.name.as_str());
                    let hint = crate::model::suggest::closest(j, names)
                        .map_or(String::new(), |s| format!("; did you mean `{s}`?"));
                    problems.push(
                        Diagnostic::new(format!("transmission `{name}` names an unknown joint `{j}`"), span.clone())
                            .label("no joint of this name")
                            .help(format!("a transmission's <joint name> is one of the robot's <joint> names{hint}")),
                    );
                }
            }
        }
        if known.len() < t.joints.len() {
            continue;
        }
        let joints: Vec<String> = t
            .joints
            .iter()
            .map(|(j, _)| format!("\"{}\"", one_line(j)))
            .collect();
        if !t.is_simple() {
            let _ = writeln!(
                out.comments,
                "{head}:\n# joints {}; not mapped: kidym has no coupled transmissions (docs/urdf.md).",
                joints.join(", ")
            );
            continue;
        }
        let (k, span) = match known.as_slice() {
            [one] => *one,
            [] => {
                problems.push(
                    Diagnostic::new(
                        format!("transmission `{name}` drives no joint"),
                        t.span.clone(),
                    )
                    .label("no <joint name=\"...\">")
                    .help("a SimpleTransmission names the joint it drives: <joint name=\"...\"/>"),
                );
                continue;
            }
            [_, (_, second), ..] => {
                problems.push(
                    Diagnostic::new(format!("transmission `{name}` is a SimpleTransmission with {} joints", known.len()), (*second).clone())
                        .label("second joint")
                        .help("a SimpleTransmission couples one actuator to one joint: write one transmission per joint"),
                );
                continue;
            }
        };
        let joint = &urdf.joints[k];
        if let Some(first) = driven.insert(k, &t.name) {
            problems.push(
                Diagnostic::new(
                    format!("joint `{}` has two transmissions", joint.name),
                    span.clone(),
                )
                .label("second transmission of this joint")
                .help(format!(
                    "transmission `{}` already drives it; a joint has one",
                    one_line(first)
                )),
            );
            continue;
        }
        let actuator = one_line(&t.actuator);
        let by = if actuator.is_empty() {
            "an actuator".to_string()
        } else {
            format!("actuator \"{actuator}\"")
        };
        let what = format!("{head}:\n# {by} drives joint {}", joints[0]);
        // the coordinate whose drive carries the joint's load, and the joint's motion per
        // coordinate motion (a mimic's multiplier)
        let (coordinate, m) = match (&coord_of[k], tree.follows[k]) {
            (Some(c), _) => (c, 1.0),
            (None, Some((leader, m, _))) => match &coord_of[leader] {
                Some(c) => (c, m),
                None => continue,
            },
            (None, None) => {
                let _ = writeln!(
                    out.comments,
                    "{what}, which is {}; not mapped.",
                    super::tree::kind_name(joint.kind)
                );
                continue;
            }
        };
        let drive = drive_of.get(coordinate).cloned().unwrap_or_default();
        let ratio = t.ratio();
        let via = if m == 1.0 {
            String::new()
        } else {
            format!(", a mimic moving {} per unit of `{coordinate}`,", num(m))
        };
        match t.rotor_inertia {
            None => {
                let _ = writeln!(
                    out.comments,
                    "{what}{via} through a reduction of {}.\n# No motor inertia is given; with one, add a rotor:\n# [[element]] kind = \"rotor\", drive = \"{drive}\", ratio = {}, inertia = <Jm>",
                    num(t.reduction),
                    num(ratio * m)
                );
            }
            Some((jm, ref at)) => {
                if let Some(first) = rotor_of.insert(drive.clone(), &t.name) {
                    problems.push(
                        Diagnostic::new(format!("coordinate `{coordinate}` gets a second motor inertia"), at.clone())
                            .label("second rotor on this coordinate")
                            .help(format!("transmission `{}` already gives drive `{drive}` a rotor, and a drive has one rotor in kidym; give the rotor inertia on one joint only", one_line(first))),
                    );
                    continue;
                }
                let source = match t.gear_ratio {
                    Some(_) => "drake:gear_ratio",
                    None => "<mechanicalReduction>",
                };
                if !(ratio * m).is_finite() {
                    // a mimic multiplier of 1e308 times a ratio of 100: `ratio = inf`
                    problems.push(
                        Diagnostic::new(format!("the rotor's ratio overflows f64: {source} {} times the mimic multiplier {}", num(ratio), num(m)), at.clone())
                            .label("this rotor")
                            .help("give the mimic multiplier and the transmission's ratio of physical size"),
                    );
                    continue;
                }
                let mut table = String::new();
                let _ = writeln!(
                    table,
                    "{what}{via} through {source} {}{}; its drake:rotor_inertia:",
                    num(ratio),
                    if m == 1.0 {
                        String::new()
                    } else {
                        format!(" (times {})", num(m))
                    }
                );
                let _ = writeln!(
                    table,
                    "[[element]]\nkind = \"rotor\"\ndrive = \"{drive}\"\nratio = {}\ninertia = {}",
                    num(ratio * m),
                    num(jm)
                );
                out.rotors.push((drive, table));
            }
        }
    }
    out
}
