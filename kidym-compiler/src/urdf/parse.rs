//! URDF XML → plain structures with byte spans, every value checked where it is read.
//!
//! roxmltree gives each element and attribute its byte range in the file, which is what
//! located errors need (urdf-rs, built on serde, drops positions). Elements kidym has no use
//! for (`<visual>`, `<collision>`, `<gazebo>`, …) are skipped; `<transmission>` is read by
//! [`super::transmission`].

use super::error::{Problems, not_xml};
use super::transmission::Transmission;
use crate::model::Diagnostic;
use roxmltree::{Document, Node};
use std::ops::Range;

/// A byte range in the URDF file.
pub type Span = Range<usize>;

/// A robot as the URDF describes it, in document order.
#[derive(Clone, Debug, PartialEq)]
pub struct Urdf {
    /// `<robot name>`.
    pub name: String,
    /// Span of the `<robot>` start tag's name attribute (or the tag).
    pub name_span: Span,
    /// `<link>` elements.
    pub links: Vec<Link>,
    /// `<joint>` elements.
    pub joints: Vec<Joint>,
    /// `<transmission>` elements.
    pub transmissions: Vec<Transmission>,
}

/// A `<link>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// Its name.
    pub name: String,
    /// Span of the name's value.
    pub span: Span,
    /// Its `<inertial>`, if any.
    pub inertial: Option<Inertial>,
}

/// A link's `<inertial>`: mass, centre and central inertia in the inertial frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Inertial {
    /// The inertial frame in the link frame.
    pub origin: Origin,
    /// kg.
    pub mass: f64,
    /// `[ixx, ixy, ixz, iyy, iyz, izz]`, the tensor's entries, kg·m².
    pub inertia: [f64; 6],
    /// Span of the `<inertia>` element.
    pub inertia_span: Span,
}

/// `<origin xyz rpy>`: a shift, then fixed-axis roll, pitch, yaw (`Rz(y) Ry(p) Rx(r)`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Origin {
    /// Shift, m.
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw, rad.
    pub rpy: [f64; 3],
    /// Where each of roll, pitch, yaw is written in the file (byte offsets, start and
    /// end), if it is: messages about the model's frames point there.
    pub rpy_at: [Option<(usize, usize)>; 3],
}

/// Joint types of URDF.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    /// A rotation within `<limit lower upper>`.
    Revolute,
    /// A rotation without limits.
    Continuous,
    /// A shift within `<limit lower upper>`.
    Prismatic,
    /// No motion.
    Fixed,
    /// Six degrees of freedom (refused).
    Floating,
    /// Two shifts and a rotation (refused).
    Planar,
}

/// `<limit>`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Limit {
    /// `lower`, `upper` (default 0 each).
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// `effort`, N·m or N.
    pub effort: Option<f64>,
    /// `velocity`, rad/s or m/s.
    pub velocity: Option<f64>,
}

/// `<mimic joint multiplier offset>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Mimic {
    /// The leader's name.
    pub joint: String,
    /// Span of the leader's name.
    pub span: Span,
    /// Default 1.
    pub multiplier: f64,
    /// Default 0.
    pub offset: f64,
}

/// A `<joint>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Its name.
    pub name: String,
    /// Span of the name's value.
    pub span: Span,
    /// Its type.
    pub kind: JointType,
    /// Span of the type's value.
    pub kind_span: Span,
    /// `<parent link>` and its span.
    pub parent: (String, Span),
    /// `<child link>` and its span.
    pub child: (String, Span),
    /// The joint frame in the parent link's frame.
    pub origin: Origin,
    /// `<axis xyz>`, default (1, 0, 0), normalised.
    pub axis: [f64; 3],
    /// `<limit>`.
    pub limit: Option<Limit>,
    /// `<dynamics damping friction>`.
    pub damping: f64,
    /// Coulomb friction.
    pub friction: f64,
    /// `<mimic>`.
    pub mimic: Option<Mimic>,
}

/// Parses a URDF text; every problem found is collected.
pub fn parse(source: &str, problems: &mut Problems) -> Option<Urdf> {
    let doc = match Document::parse(source) {
        Ok(d) => d,
        Err(e) => {
            problems.push(not_xml(source, &e));
            return None;
        }
    };
    let robot = doc.root_element();
    let tag = robot.range().start..robot.range().start + 1 + robot.tag_name().name().len();
    if robot.tag_name().name() != "robot" {
        problems.push(
            Diagnostic::new(
                format!(
                    "the root element is <{}>, not <robot>",
                    robot.tag_name().name()
                ),
                tag,
            )
            .label("expected <robot name=\"...\">")
            .help(
                "a URDF's root element is <robot name=\"...\"> holding <link> and <joint> elements",
            ),
        );
        return None;
    }
    let mut r = Reader { problems };
    let (name, name_span) = match robot.attribute_node("name") {
        Some(a) if !a.value().trim().is_empty() => (a.value().to_string(), a.range_value()),
        Some(a) => {
            r.problems.push(
                Diagnostic::new("the robot's name is empty", a.range())
                    .label("empty name")
                    .help("give the robot a name, e.g. <robot name=\"ur3\">; it becomes the model's name"),
            );
            (String::new(), a.range())
        }
        None => {
            r.problems.push(
                Diagnostic::new("the <robot> element has no name", tag.clone())
                    .label("no `name` attribute")
                    .help("give the robot a name, e.g. <robot name=\"ur3\">; it becomes the model's name"),
            );
            (String::new(), tag)
        }
    };
    let mut links = Vec::new();
    let mut joints = Vec::new();
    let mut transmissions = Vec::new();
    for child in robot.children().filter(Node::is_element) {
        match child.tag_name().name() {
            "link" => links.extend(r.link(child)),
            "joint" => joints.extend(r.joint(child)),
            "transmission" => transmissions.extend(r.transmission(child)),
            _ => {}
        }
    }
    Some(Urdf {
        name,
        name_span,
        links,
        joints,
        transmissions,
    })
}

/// Reads elements, collecting every problem.
pub(super) struct Reader<'p> {
    pub(super) problems: &'p mut Problems,
}

/// The whitespace-separated parts of an attribute's value, each with its span (the value
/// is the file's text unless it holds entity references; then each part's span is the
/// whole value).
fn parts<'a>(a: roxmltree::Attribute<'a, 'a>) -> Vec<(&'a str, Span)> {
    let value = a.value();
    let start = a.range_value().start;
    let exact = a.range_value().len() == value.len();
    value
        .split_whitespace()
        .map(|p| {
            let off = p.as_ptr() as usize - value.as_ptr() as usize;
            let span = if exact {
                start + off..start + off + p.len()
            } else {
                a.range_value()
            };
            (p, span)
        })
        .collect()
}

/// The span of an element's start tag's name (`<joint`).
pub(super) fn start_tag(n: Node) -> Span {
    let s = n.range().start;
    s..s + 1 + n.tag_name().name().len()
}

/// The first child element named `tag`.
pub(super) fn child<'a, 'i>(n: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    n.children()
        .find(|c| c.is_element() && c.tag_name().name() == tag)
}

impl Reader<'_> {
    fn name(&mut self, n: Node, what: &str) -> Option<(String, Span)> {
        match n.attribute_node("name") {
            Some(a) if !a.value().is_empty() => Some((a.value().to_string(), a.range_value())),
            _ => {
                self.problems.push(
                    Diagnostic::new(format!("a <{what}> without a name"), start_tag(n))
                        .label("no `name` attribute")
                        .help(format!("every <{what}> has a unique name=\"...\"")),
                );
                None
            }
        }
    }

    /// A required string attribute.
    pub(super) fn required(
        &mut self,
        n: Node,
        attr: &str,
        example: &str,
    ) -> Option<(String, Span)> {
        match n.attribute_node(attr) {
            Some(a) => Some((a.value().to_string(), a.range_value())),
            None => {
                self.problems.push(
                    Diagnostic::new(
                        format!("<{}> has no `{attr}` attribute", n.tag_name().name()),
                        start_tag(n),
                    )
                    .label(format!("`{attr}` missing"))
                    .help(format!("write e.g. {example}")),
                );
                None
            }
        }
    }

    /// `count` finite numbers separated by whitespace, from attribute `attr`, or `default`.
    fn numbers<const N: usize>(
        &mut self,
        n: Node,
        attr: &str,
        default: Option<[f64; N]>,
    ) -> Option<[f64; N]> {
        let Some(a) = n.attribute_node(attr) else {
            if default.is_none() {
                self.problems.push(
                    Diagnostic::new(
                        format!("<{}> has no `{attr}` attribute", n.tag_name().name()),
                        start_tag(n),
                    )
                    .label(format!("`{attr}` missing"))
                    .help(format!(
                        "write {attr}=\"...\" with {N} number{}",
                        if N == 1 { "" } else { "s" }
                    )),
                );
            }
            return default;
        };
        let parts = parts(a);
        let help = if N == 1 {
            format!("`{attr}` is a finite number, e.g. {attr}=\"0\"")
        } else {
            format!(
                "`{attr}` is {N} finite numbers separated by spaces, e.g. {attr}=\"{}\"",
                vec!["0"; N].join(" ")
            )
        };
        let bad = |msg: String, span: Span, label: &str| {
            Diagnostic::new(msg, span)
                .label(label.to_string())
                .help(help.clone())
        };
        if parts.len() != N {
            self.problems.push(bad(
                format!("`{attr}` has {} values, expected {N}", parts.len()),
                a.range_value(),
                "wrong number of values",
            ));
            return None;
        }
        let mut out = [0.0; N];
        for (o, (p, span)) in out.iter_mut().zip(parts) {
            match p.parse::<f64>() {
                Ok(x) if x.is_finite() => *o = x,
                Ok(_) => {
                    self.problems.push(bad(
                        format!("`{attr}` is not finite: `{p}`"),
                        span,
                        "not a finite number",
                    ));
                    return None;
                }
                Err(_) => {
                    self.problems.push(bad(
                        format!("`{attr}` is not a number: `{p}`"),
                        span,
                        "not a number",
                    ));
                    return None;
                }
            }
        }
        Some(out)
    }

    /// A finite number from attribute `attr`, or `default` when it is absent.
    pub(super) fn number(&mut self, n: Node, attr: &str, default: Option<f64>) -> Option<f64> {
        self.numbers::<1>(n, attr, default.map(|d| [d]))
            .map(|[x]| x)
    }

    fn origin(&mut self, parent: Node) -> Option<Origin> {
        let Some(o) = child(parent, "origin") else {
            return Some(Origin::default());
        };
        let xyz = self.numbers(o, "xyz", Some([0.0; 3]));
        let rpy = self.numbers(o, "rpy", Some([0.0; 3]));
        let mut rpy_at = [None; 3];
        if let Some(a) = o.attribute_node("rpy") {
            for (at, (_, span)) in rpy_at.iter_mut().zip(parts(a)) {
                *at = Some((span.start, span.end));
            }
        }
        Some(Origin {
            xyz: xyz?,
            rpy: rpy?,
            rpy_at,
        })
    }

    fn link(&mut self, n: Node) -> Option<Link> {
        let (name, span) = self.name(n, "link")?;
        let inertial = match child(n, "inertial") {
            None => None,
            Some(i) => Some(self.inertial(i)?),
        };
        Some(Link {
            name,
            span,
            inertial,
        })
    }

    fn inertial(&mut self, n: Node) -> Option<Inertial> {
        let origin = self.origin(n);
        let mass = match child(n, "mass") {
            Some(m) => {
                let v = self.number(m, "value", None);
                if let (Some(x), Some(a)) = (v, m.attribute_node("value"))
                    && x < 0.0
                {
                    self.problems.push(
                        Diagnostic::new(format!("a negative mass: {x} kg"), a.range_value())
                            .label("negative")
                            .help("a link's mass is zero or positive, in kg"),
                    );
                    return None;
                }
                v
            }
            None => Some(0.0),
        };
        let (inertia, inertia_span) = match child(n, "inertia") {
            Some(i) => {
                let mut v = [0.0; 6];
                let mut ok = true;
                for (k, attr) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
                    .iter()
                    .enumerate()
                {
                    match self.number(i, attr, Some(0.0)) {
                        Some(x) => v[k] = x,
                        None => ok = false,
                    }
                }
                (ok.then_some(v), i.range())
            }
            None => (Some([0.0; 6]), start_tag(n)),
        };
        Some(Inertial {
            origin: origin?,
            mass: mass?,
            inertia: inertia?,
            inertia_span,
        })
    }

    fn joint(&mut self, n: Node) -> Option<Joint> {
        let name = self.name(n, "joint");
        let kind = self.required(n, "type", "type=\"revolute\"").and_then(|(t, span)| {
            let k = match t.as_str() {
                "revolute" => JointType::Revolute,
                "continuous" => JointType::Continuous,
                "prismatic" => JointType::Prismatic,
                "fixed" => JointType::Fixed,
                "floating" => JointType::Floating,
                "planar" => JointType::Planar,
                _ => {
                    self.problems.push(
                        Diagnostic::new(format!("unknown joint type `{t}`"), span)
                            .label("not a URDF joint type")
                            .help("URDF's joint types are revolute, continuous, prismatic, fixed, floating and planar"),
                    );
                    return None;
                }
            };
            Some((k, span))
        });
        let link_of = |r: &mut Self, tag: &str| match child(n, tag) {
            Some(c) => r.required(c, "link", &format!("<{tag} link=\"...\"/>")),
            None => {
                r.problems.push(
                    Diagnostic::new(format!("a joint without <{tag}>"), start_tag(n))
                        .label(format!("no <{tag} link=\"...\"/>"))
                        .help(format!(
                            "every joint names its {tag} link: <{tag} link=\"...\"/>"
                        )),
                );
                None
            }
        };
        let parent = link_of(self, "parent");
        let child_link = link_of(self, "child");
        let origin = self.origin(n);
        // a fixed joint's axis means nothing (CAD exports write "0 0 0")
        let fixed = matches!(&kind, Some((JointType::Fixed, _)));
        let axis = match child(n, "axis") {
            None => Some([1.0, 0.0, 0.0]),
            Some(_) if fixed => Some([1.0, 0.0, 0.0]),
            Some(a) => self.numbers(a, "xyz", Some([1.0, 0.0, 0.0])).and_then(|v| {
                let mut len = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                if len.is_infinite() {
                    // squares beyond f64 (xyz="1e308 1e308 0"): the length scaled by the
                    // largest part (it gave the axis 0 0 0 in the model)
                    let m = v.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
                    len = m * v.iter().map(|x| (x / m) * (x / m)).sum::<f64>().sqrt();
                }
                if len > 1e-12 {
                    // URDF asks for a unit vector; an exact one is kept exact.
                    Some(if len == 1.0 { v } else { v.map(|x| x / len) })
                } else {
                    let span = a.attribute_node("xyz").map_or(start_tag(a), |x| x.range_value());
                    self.problems.push(
                        Diagnostic::new("the joint axis has zero length", span)
                            .label("zero vector")
                            .help("give the axis as a unit vector in the joint frame, e.g. xyz=\"0 0 1\""),
                    );
                    None
                }
            }),
        };
        let limit = match child(n, "limit") {
            None => Some(None),
            Some(l) => {
                let lower = self.number(l, "lower", Some(0.0));
                let upper = self.number(l, "upper", Some(0.0));
                // lower = upper (both 0 when left out) means no range; lower > upper is a
                // mistake that would otherwise drop the range unsaid
                if let (Some(lo), Some(hi)) = (lower, upper)
                    && lo > hi
                {
                    let span = l
                        .attribute_node("lower")
                        .map_or(start_tag(l), |x| x.range_value());
                    self.problems.push(
                        Diagnostic::new(format!("`lower` {lo} is above `upper` {hi}"), span)
                            .label("above upper")
                            .help("give lower < upper, or leave both out (or both equal) for a joint without a range"),
                    );
                }
                let effort = self.optional_positive(l, "effort");
                let velocity = self.optional_positive(l, "velocity");
                (|| {
                    Some(Some(Limit {
                        lower: lower?,
                        upper: upper?,
                        effort: effort?,
                        velocity: velocity?,
                    }))
                })()
            }
        };
        let (damping, friction) = match child(n, "dynamics") {
            None => (Some(0.0), Some(0.0)),
            Some(d) => (
                self.non_negative(d, "damping"),
                self.non_negative(d, "friction"),
            ),
        };
        let mimic = match child(n, "mimic") {
            None => Some(None),
            Some(m) => {
                let joint = self.required(
                    m,
                    "joint",
                    "<mimic joint=\"leader\" multiplier=\"1\" offset=\"0\"/>",
                );
                let multiplier = self.number(m, "multiplier", Some(1.0));
                let offset = self.number(m, "offset", Some(0.0));
                (|| {
                    let (joint, span) = joint?;
                    Some(Some(Mimic {
                        joint,
                        span,
                        multiplier: multiplier?,
                        offset: offset?,
                    }))
                })()
            }
        };
        let (name, span) = name?;
        let (kind, kind_span) = kind?;
        Some(Joint {
            name,
            span,
            kind,
            kind_span,
            parent: parent?,
            child: child_link?,
            origin: origin?,
            axis: axis?,
            limit: limit?,
            damping: damping?,
            friction: friction?,
            mimic: mimic?,
        })
    }

    /// An attribute that is zero or positive, default 0.
    fn non_negative(&mut self, n: Node, attr: &str) -> Option<f64> {
        let v = self.number(n, attr, Some(0.0))?;
        if v < 0.0 {
            let span = n
                .attribute_node(attr)
                .map_or(start_tag(n), |a| a.range_value());
            self.problems.push(
                Diagnostic::new(format!("a negative `{attr}`: {v}"), span)
                    .label("negative")
                    .help(format!("`{attr}` is zero or positive")),
            );
            return None;
        }
        Some(v)
    }

    /// `None` when absent or zero (URDF writes 0 for "not given"), an error when negative.
    fn optional_positive(&mut self, n: Node, attr: &str) -> Option<Option<f64>> {
        if n.attribute(attr).is_none() {
            return Some(None);
        }
        let v = self.non_negative(n, attr)?;
        Some((v > 0.0).then_some(v))
    }
}
