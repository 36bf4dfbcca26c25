//! Reading URDF text into a [`UrdfModel`] with `roxmltree`.
//!
//! Only what kinematics and dynamics need is read: `<link>` names and `<inertial>` data, and `<joint>`
//! type, parent, child, origin, axis, limits and mimic relation. Everything else (visual, collision,
//! material, texture, gazebo, transmission, ...) is ignored whatever it contains, as Pinocchio's parser
//! ignores it. A malformed element that we do read is reported with its line.

use nalgebra::{Matrix3, Vector3};
use roxmltree::{Document, Node, ParsingOptions};

use super::{UrdfJoint, UrdfJointType, UrdfLink, UrdfModel};
use crate::error::{KinematicsError, Result};
use crate::model::{JointLimits, Mimic, SpatialInertia};
use crate::se3::{pose_from_xyz_rpy, rotation_from_rpy};

/// What an element is, for error messages: the element name, its line and the source.
struct Here<'a> {
    source: &'a str,
    doc: &'a Document<'a>,
}

impl Here<'_> {
    fn line(&self, node: Node<'_, '_>) -> u32 {
        self.doc.text_pos_at(node.range().start).row
    }

    fn err(&self, node: Node<'_, '_>, owner: &str, reason: String) -> KinematicsError {
        let tag = node.tag_name().name();
        KinematicsError::UrdfElement {
            source_name: self.source.to_string(),
            line: self.line(node),
            element: if owner.is_empty() {
                format!("<{tag}>")
            } else {
                format!("<{tag}> of {owner}")
            },
            reason,
        }
    }

    /// A required attribute.
    fn attr<'n>(&self, node: Node<'n, '_>, owner: &str, name: &str) -> Result<&'n str> {
        node.attribute(name)
            .ok_or_else(|| self.err(node, owner, format!("missing attribute `{name}`")))
    }

    /// An optional number attribute.
    fn number(&self, node: Node<'_, '_>, owner: &str, name: &str) -> Result<Option<f64>> {
        match node.attribute(name) {
            None => Ok(None),
            Some(text) => text.trim().parse::<f64>().map(Some).map_err(|_| {
                self.err(
                    node,
                    owner,
                    format!("attribute `{name}` = '{text}' is not a number"),
                )
            }),
        }
    }

    /// An optional attribute of three numbers separated by spaces.
    fn triple(&self, node: Node<'_, '_>, owner: &str, name: &str) -> Result<Option<[f64; 3]>> {
        let Some(text) = node.attribute(name) else {
            return Ok(None);
        };
        let bad = || {
            self.err(
                node,
                owner,
                format!("attribute `{name}` = '{text}' is not three numbers"),
            )
        };
        let mut out = [0.0; 3];
        let mut parts = text.split_whitespace();
        for x in &mut out {
            *x = parts
                .next()
                .and_then(|p| p.parse::<f64>().ok())
                .ok_or_else(bad)?;
        }
        if parts.next().is_some() {
            return Err(bad());
        }
        Ok(Some(out))
    }

    /// The `xyz` and `rpy` of an optional `<origin>` child of `parent` (zero when absent).
    fn origin(&self, parent: Node<'_, '_>, owner: &str) -> Result<([f64; 3], [f64; 3])> {
        match child(parent, "origin") {
            None => Ok(([0.0; 3], [0.0; 3])),
            Some(o) => Ok((
                self.triple(o, owner, "xyz")?.unwrap_or([0.0; 3]),
                self.triple(o, owner, "rpy")?.unwrap_or([0.0; 3]),
            )),
        }
    }
}

fn child<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children()
        .find(|c| c.is_element() && c.tag_name().name() == name)
}

/// Parses URDF text; `source` names the file (or `<string>`) in messages.
pub(super) fn parse(xml: &str, source: &str) -> Result<UrdfModel> {
    let not_urdf = |reason: String| KinematicsError::NotUrdf {
        source_name: source.to_string(),
        reason,
    };
    let looks_like_xacro = xml.contains("xacro");
    let options = ParsingOptions {
        allow_dtd: true,
        ..ParsingOptions::default()
    };
    let doc = Document::parse_with_options(xml, options).map_err(|e| {
        if looks_like_xacro {
            not_urdf(format!(
                "not plain XML ({e}): is this a xacro file? run `xacro` on it first"
            ))
        } else {
            not_urdf(format!("not XML ({e})"))
        }
    })?;
    let robot = doc.root_element();
    if robot.tag_name().name() != "robot" {
        return Err(not_urdf(format!(
            "the root element is <{}>, not <robot>",
            robot.tag_name().name()
        )));
    }
    let here = Here { source, doc: &doc };
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for node in robot.children().filter(|n| n.is_element()) {
        match node.tag_name().name() {
            "link" => links.push(parse_link(&here, node)?),
            "joint" => joints.push(parse_joint(&here, node)?),
            _ => {}
        }
    }
    if links.is_empty() {
        return Err(not_urdf(if looks_like_xacro {
            "no links found: is this a xacro file? run `xacro` on it first".into()
        } else {
            "no links found: <robot> has no <link> element".into()
        }));
    }
    UrdfModel::new(
        robot.attribute("name").unwrap_or_default().to_string(),
        source.to_string(),
        links,
        joints,
    )
}

fn parse_link(here: &Here<'_>, node: Node<'_, '_>) -> Result<UrdfLink> {
    let name = here.attr(node, "", "name")?.to_string();
    let owner = format!("link '{name}'");
    let inertial = match child(node, "inertial") {
        None => None,
        Some(i) => Some(parse_inertial(here, i, &owner)?),
    };
    Ok(UrdfLink {
        name,
        inertial,
        line: here.line(node),
    })
}

/// Mass properties in the link frame (the `<inertial>` origin applied).
fn parse_inertial(here: &Here<'_>, node: Node<'_, '_>, owner: &str) -> Result<SpatialInertia> {
    let (xyz, rpy) = here.origin(node, owner)?;
    let mass = match child(node, "mass") {
        Some(m) => here.number(m, owner, "value")?.unwrap_or(0.0),
        None => 0.0,
    };
    let mut i = [0.0; 6];
    if let Some(t) = child(node, "inertia") {
        for (v, name) in i.iter_mut().zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]) {
            *v = here.number(t, owner, name)?.unwrap_or(0.0);
        }
    }
    let [ixx, ixy, ixz, iyy, iyz, izz] = i;
    let local = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    let r = rotation_from_rpy(rpy);
    let rm = r.matrix();
    Ok(SpatialInertia {
        mass,
        com: Vector3::from(xyz),
        inertia: rm * local * rm.transpose(),
    })
}

fn parse_joint(here: &Here<'_>, node: Node<'_, '_>) -> Result<UrdfJoint> {
    let name = here.attr(node, "", "name")?.to_string();
    let owner = format!("joint '{name}'");
    let kind = here.attr(node, &owner, "type")?;
    let joint_type = UrdfJointType::from_urdf(kind).ok_or_else(|| {
        here.err(
            node,
            "",
            format!(
                "joint '{name}' has unknown type '{kind}' (URDF types: revolute, continuous, prismatic, fixed, floating, planar)"
            ),
        )
    })?;
    let link_of = |tag: &str| -> Result<String> {
        let n = child(node, tag)
            .ok_or_else(|| here.err(node, "", format!("joint '{name}' has no <{tag}>")))?;
        Ok(here.attr(n, &owner, "link")?.to_string())
    };
    let (parent, child_link) = (link_of("parent")?, link_of("child")?);
    let (xyz, rpy) = here.origin(node, &owner)?;
    let axis = match child(node, "axis") {
        Some(a) => here.triple(a, &owner, "xyz")?.unwrap_or([1.0, 0.0, 0.0]),
        None => [1.0, 0.0, 0.0],
    };
    let limits = parse_limits(here, node, &owner, joint_type)?;
    let mimic = match child(node, "mimic") {
        Some(m) if joint_type != UrdfJointType::Fixed => Some(Mimic {
            joint: here.attr(m, &owner, "joint")?.to_string(),
            multiplier: here.number(m, &owner, "multiplier")?.unwrap_or(1.0),
            offset: here.number(m, &owner, "offset")?.unwrap_or(0.0),
        }),
        _ => None,
    };
    Ok(UrdfJoint {
        name,
        joint_type,
        parent,
        child: child_link,
        origin: pose_from_xyz_rpy(xyz, rpy),
        axis: Vector3::from(axis),
        limits,
        mimic,
        line: here.line(node),
    })
}

/// The position limits. A revolute joint whose `lower` and `upper` are both absent, or both 0 (the URDF
/// default, and what CAD exporters write when no limit was set), is unbounded: Pinocchio reads such files
/// and does not bound the joint for kinematics. One of them absent takes the URDF default 0. Velocity and
/// effort limits that are absent or not positive are infinite.
fn parse_limits(
    here: &Here<'_>,
    joint: Node<'_, '_>,
    owner: &str,
    joint_type: UrdfJointType,
) -> Result<JointLimits> {
    let Some(l) = child(joint, "limit") else {
        return Ok(JointLimits::unlimited());
    };
    let positive = |v: Option<f64>| v.filter(|x| *x > 0.0).unwrap_or(f64::INFINITY);
    let velocity = positive(here.number(l, owner, "velocity")?);
    let effort = positive(here.number(l, owner, "effort")?);
    let (lower, upper) = match (
        here.number(l, owner, "lower")?,
        here.number(l, owner, "upper")?,
    ) {
        (None, None) => (f64::NEG_INFINITY, f64::INFINITY),
        (lo, up) => (lo.unwrap_or(0.0), up.unwrap_or(0.0)),
    };
    let (lower, upper) = match joint_type {
        UrdfJointType::Revolute if lower == 0.0 && upper == 0.0 => {
            (f64::NEG_INFINITY, f64::INFINITY)
        }
        UrdfJointType::Prismatic if lower == 0.0 && upper == 0.0 => {
            return Err(here.err(
                l,
                owner,
                "limit lower = upper = 0: a prismatic joint needs a range (a joint that cannot move should be type fixed)".into(),
            ));
        }
        _ => (lower, upper),
    };
    Ok(JointLimits {
        lower,
        upper,
        velocity,
        effort,
    })
}
