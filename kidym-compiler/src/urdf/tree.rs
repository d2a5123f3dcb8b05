//! The link tree of a URDF: unique names, known links, one parent each, one root, no
//! cycles; mimic joints resolved to the movable joint they follow.

use super::error::Problems;
use super::parse::{JointType, Urdf};
use crate::model::Diagnostic;
use std::collections::HashMap;

/// The structure of a checked URDF.
#[derive(Clone, Debug, PartialEq)]
pub struct Tree {
    /// The root link (the one no joint has as child).
    pub root: usize,
    /// Per link: the joint whose child it is (`None` for the root).
    pub parent_joint: Vec<Option<usize>>,
    /// Per joint: its parent and child links.
    pub links: Vec<(usize, usize)>,
    /// Per joint: for a mimic joint, the movable non-mimic joint it follows, with the
    /// follower's amount `multiplier · q_leader + offset` (chains of mimics composed).
    pub follows: Vec<Option<(usize, f64, f64)>>,
}

/// Checks the structure; `None` when a problem makes the tree meaningless.
pub fn tree(urdf: &Urdf, problems: &mut Problems) -> Option<Tree> {
    let before = problems.len();
    let mut link_of: HashMap<&str, usize> = HashMap::new();
    for (i, l) in urdf.links.iter().enumerate() {
        if let Some(&first) = link_of.get(l.name.as_str()) {
            problems.push(
                Diagnostic::new(format!("two links are named `{}`", l.name), l.span.clone())
                    .label("second link of this name")
                    .help(format!(
                        "link names are unique; the first `{}` is link number {} in the file",
                        l.name,
                        first + 1
                    )),
            );
        } else {
            link_of.insert(&l.name, i);
        }
    }
    let mut joint_of: HashMap<&str, usize> = HashMap::new();
    for (i, j) in urdf.joints.iter().enumerate() {
        if joint_of.contains_key(j.name.as_str()) {
            problems.push(
                Diagnostic::new(format!("two joints are named `{}`", j.name), j.span.clone())
                    .label("second joint of this name")
                    .help("joint names are unique: each names a coordinate of the model"),
            );
        } else {
            joint_of.insert(&j.name, i);
        }
        if matches!(j.kind, JointType::Floating | JointType::Planar) {
            let t = if j.kind == JointType::Floating {
                "floating"
            } else {
                "planar"
            };
            problems.push(
                Diagnostic::new(format!("joint `{}` is {t}: kidym models joints of one degree of freedom", j.name), j.kind_span.clone())
                    .label(format!("{t} joint"))
                    .help("write it as a chain of 1-DOF joints (prismatic and revolute joints through massless links), or fix the base with type=\"fixed\"; see docs/urdf.md"),
            );
        }
    }
    let known = |name: &str| link_of.get(name).copied();
    let mut links = Vec::new();
    let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
    for (i, j) in urdf.joints.iter().enumerate() {
        let mut end = |(name, span): &(String, std::ops::Range<usize>), role: &str| {
            let l = known(name);
            if l.is_none() {
                let names: Vec<&str> = urdf.links.iter().map(|l| l.name.as_str()).collect();
                let hint = crate::model::suggest::closest(name, names.iter().copied())
                    .map_or(String::new(), |s| format!("; did you mean `{s}`?"));
                problems.push(
                    Diagnostic::new(
                        format!("joint `{}` names an unknown {role} link `{name}`", j.name),
                        span.clone(),
                    )
                    .label("no link of this name")
                    .help(format!("the {role} is one of the <link> names{hint}")),
                );
            }
            l
        };
        let (p, c) = (end(&j.parent, "parent"), end(&j.child, "child"));
        if let Some(c) = c {
            if let Some(first) = parent_joint[c] {
                problems.push(
                    Diagnostic::new(format!("link `{}` has two parents", j.child.0), j.child.1.clone())
                        .label("second joint with this child")
                        .help(format!("a link is the child of one joint only; joint `{}` already has it as child (URDF describes trees, not loops)", urdf.joints[first].name)),
                );
            } else {
                parent_joint[c] = Some(i);
            }
            if p == Some(c) {
                problems.push(
                    Diagnostic::new(
                        format!("joint `{}` connects link `{}` to itself", j.name, j.child.0),
                        j.child.1.clone(),
                    )
                    .label("child = parent")
                    .help("the child link of a joint is another link than its parent"),
                );
            }
        }
        links.push((p.unwrap_or(0), c.unwrap_or(0)));
    }
    if problems.len() > before {
        return None;
    }
    // Every link must reach the root by parents; a link that does not is on a cycle.
    let roots: Vec<usize> = (0..urdf.links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    for l in 0..urdf.links.len() {
        let mut seen = 0;
        let mut k = l;
        while let Some(j) = parent_joint[k] {
            k = links[j].0;
            seen += 1;
            if seen > urdf.links.len() {
                let jn = &urdf.joints[parent_joint[l].unwrap_or(j)];
                problems.push(
                    Diagnostic::new(format!("the joints form a cycle through link `{}`", urdf.links[l].name), jn.parent.1.clone())
                        .label("this parent leads back to the link")
                        .help("URDF describes a tree: follow each link's parents, they must end at one root link"),
                );
                return None;
            }
        }
    }
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            problems.push(
                Diagnostic::new("the robot has no links", urdf.name_span.clone())
                    .label("empty robot")
                    .help("a URDF has at least one <link>"),
            );
            return None;
        }
        [r, rest @ ..] => {
            for &o in rest {
                problems.push(
                    Diagnostic::new(format!("link `{}` is not connected to the root link `{}`", urdf.links[o].name, urdf.links[*r].name), urdf.links[o].span.clone())
                        .label("no joint has this link as child")
                        .help("a URDF has one root link; attach this link by a joint (type=\"fixed\" if it does not move)"),
                );
            }
            return None;
        }
    };
    let follows = mimics(urdf, &joint_of, problems)?;
    Some(Tree {
        root,
        parent_joint,
        links,
        follows,
    })
}

fn movable(k: JointType) -> bool {
    matches!(
        k,
        JointType::Revolute | JointType::Continuous | JointType::Prismatic
    )
}

fn mimics(
    urdf: &Urdf,
    joint_of: &HashMap<&str, usize>,
    problems: &mut Problems,
) -> Option<Vec<Option<(usize, f64, f64)>>> {
    let before = problems.len();
    let mut out = vec![None; urdf.joints.len()];
    for (i, j) in urdf.joints.iter().enumerate() {
        let Some(m) = &j.mimic else { continue };
        if !movable(j.kind) {
            problems.push(
                Diagnostic::new(format!("joint `{}` is {} but has a <mimic>", j.name, kind_name(j.kind)), m.span.clone())
                    .label("mimic on a joint that does not move")
                    .help("only revolute, continuous and prismatic joints can follow another joint; remove the <mimic>"),
            );
            continue;
        }
        // follow the chain of leaders to a joint with a coordinate of its own
        let (mut k, mut mult, mut off) = (i, 1.0, 0.0);
        let mut steps = 0;
        while let Some(mk) = &urdf.joints[k].mimic {
            let Some(&leader) = joint_of.get(mk.joint.as_str()) else {
                problems.push(
                    Diagnostic::new(
                        format!(
                            "joint `{}` mimics an unknown joint `{}`",
                            urdf.joints[k].name, mk.joint
                        ),
                        mk.span.clone(),
                    )
                    .label("no joint of this name")
                    .help("<mimic joint=\"...\"> names another movable joint of the robot"),
                );
                break;
            };
            if !movable(urdf.joints[leader].kind) {
                problems.push(
                    Diagnostic::new(
                        format!(
                            "joint `{}` mimics `{}`, which is {}",
                            urdf.joints[k].name,
                            mk.joint,
                            kind_name(urdf.joints[leader].kind)
                        ),
                        mk.span.clone(),
                    )
                    .label("the leader does not move")
                    .help("a mimic joint follows a revolute, continuous or prismatic joint"),
                );
                break;
            }
            // q_k = m·q_leader + o, and what is known: q_i = mult·q_k + off
            off += mult * mk.offset;
            mult *= mk.multiplier;
            k = leader;
            steps += 1;
            if steps > urdf.joints.len() {
                problems.push(
                    Diagnostic::new(
                        format!("the mimic joints form a cycle through `{}`", j.name),
                        m.span.clone(),
                    )
                    .label("this leader leads back to the joint")
                    .help("mimic joints follow a joint with its own coordinate; break the cycle"),
                );
                break;
            }
        }
        if urdf.joints[k].mimic.is_none() {
            if !(mult.is_finite() && off.is_finite()) {
                // multipliers of 1e308 along a chain: the model would say `inf*q`
                problems.push(
                    Diagnostic::new(
                        format!(
                            "joint `{}` follows its leader with a multiplier or offset beyond f64 (the chain of mimics multiplies to {mult}, offset {off})",
                            j.name
                        ),
                        m.span.clone(),
                    )
                    .label("overflows")
                    .help("give multipliers and offsets of physical size"),
                );
                continue;
            }
            if mult == 0.0 {
                problems.push(
                    Diagnostic::new(format!("joint `{}` mimics with multiplier 0", j.name), m.span.clone())
                        .label("does not move")
                        .help("a multiplier of 0 makes the joint fixed: use type=\"fixed\" with the offset in its <origin>"),
                );
            }
            out[i] = Some((k, mult, off));
        }
    }
    (problems.len() == before).then_some(out)
}

/// How the docs name a joint type.
pub fn kind_name(k: JointType) -> &'static str {
    match k {
        JointType::Revolute => "revolute",
        JointType::Continuous => "continuous",
        JointType::Prismatic => "prismatic",
        JointType::Fixed => "fixed",
        JointType::Floating => "floating",
        JointType::Planar => "planar",
    }
}
