//! The structure of a URDF file: its link tree and joints, as `vsa info` shows them, and the [`Chain`]
//! from a base link to a tip link.
//!
//! ```
//! use vsa_kinematics::UrdfModel;
//! let xml = r#"<robot name="r">
//!   <link name="base"/><link name="a"/><link name="b"/>
//!   <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
//!     <limit lower="-1" upper="1"/></joint>
//!   <joint name="j2" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/></joint>
//! </robot>"#;
//! let urdf = UrdfModel::from_urdf_str(xml)?;
//! assert_eq!(urdf.root()?, "base");
//! assert_eq!(urdf.leaves(), ["b"]);
//! assert_eq!(urdf.movable_joints().count(), 2);
//! let chain = urdf.chain(None, "b")?;
//! assert_eq!(chain.joint_names(), ["j1", "j2"]);
//! # Ok::<(), vsa_kinematics::KinematicsError>(())
//! ```

mod chain;
mod parse;

use std::collections::HashMap;
use std::path::Path;

use nalgebra::Vector3;

use crate::error::{KinematicsError, Result};
use crate::model::{Chain, JointLimits, Mimic, SpatialInertia};
use crate::se3::Pose;

/// A joint type as written in the URDF.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UrdfJointType {
    /// `revolute`: rotation about the axis, usually with limits.
    Revolute,
    /// `continuous`: rotation without limits.
    Continuous,
    /// `prismatic`: translation along the axis.
    Prismatic,
    /// `fixed`: no motion.
    Fixed,
    /// `floating`: six degrees of freedom (not supported in a chain).
    Floating,
    /// `planar`: three degrees of freedom (not supported in a chain).
    Planar,
}

impl UrdfJointType {
    fn from_urdf(s: &str) -> Option<Self> {
        Some(match s {
            "revolute" => Self::Revolute,
            "continuous" => Self::Continuous,
            "prismatic" => Self::Prismatic,
            "fixed" => Self::Fixed,
            "floating" => Self::Floating,
            "planar" => Self::Planar,
            _ => return None,
        })
    }

    /// The name used in URDF files (`"revolute"`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Revolute => "revolute",
            Self::Continuous => "continuous",
            Self::Prismatic => "prismatic",
            Self::Fixed => "fixed",
            Self::Floating => "floating",
            Self::Planar => "planar",
        }
    }

    /// Whether the joint has exactly one coordinate (revolute, continuous, prismatic).
    pub fn is_one_dof(self) -> bool {
        matches!(self, Self::Revolute | Self::Continuous | Self::Prismatic)
    }
}

/// One `<link>` of a URDF.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct UrdfLink {
    /// Link name.
    pub name: String,
    /// Mass properties in the link frame (`None` without an `<inertial>` element).
    pub inertial: Option<SpatialInertia>,
    /// Line of the `<link>` element in the file (1-based).
    pub line: u32,
}

/// One `<joint>` of a URDF.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct UrdfJoint {
    /// Joint name.
    pub name: String,
    /// Joint type as written.
    pub joint_type: UrdfJointType,
    /// Parent link name.
    pub parent: String,
    /// Child link name.
    pub child: String,
    /// Parent link frame to joint (child link) frame at zero joint value.
    pub origin: Pose,
    /// Joint axis in the joint frame as written (not normalised; default `[1, 0, 0]`).
    pub axis: Vector3<f64>,
    /// Limits: `lower`/`upper` are infinite when the URDF gives neither (continuous joints, revolute
    /// joints without `lower` and `upper`); see [`JointLimits::is_unbounded`].
    pub limits: JointLimits,
    /// The `<mimic>` relation, if any.
    pub mimic: Option<Mimic>,
    /// Line of the `<joint>` element in the file (1-based).
    pub line: u32,
}

/// The link tree and joints of a URDF file, checked to be a tree (every joint's links exist, no link has two
/// parent joints, no cycle). Build a [`Chain`] from it with [`UrdfModel::chain`].
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfModel {
    name: String,
    source_name: String,
    links: Vec<UrdfLink>,
    joints: Vec<UrdfJoint>,
    /// Link name to index in `links`.
    link_index: HashMap<String, usize>,
    /// Child link index to the index of its parent joint.
    parent_joint: HashMap<usize, usize>,
}

impl UrdfModel {
    /// Reads a URDF file. Errors name the file and, for a malformed element, its line.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| KinematicsError::Urdf {
            source_name: name.clone(),
            message: e.to_string(),
        })?;
        let text = String::from_utf8(bytes).map_err(|_| KinematicsError::NotUrdf {
            source_name: name.clone(),
            reason: "not XML: the file is not UTF-8 text (a mesh or another binary file?)".into(),
        })?;
        parse::parse(&text, &name)
    }

    /// Reads URDF text from memory (named `<string>` in messages).
    pub fn from_urdf_str(xml: &str) -> Result<Self> {
        parse::parse(xml, "<string>")
    }

    fn new(
        name: String,
        source_name: String,
        links: Vec<UrdfLink>,
        joints: Vec<UrdfJoint>,
    ) -> Result<Self> {
        let malformed = |reason: String| KinematicsError::MalformedTree {
            reason: format!("{source_name}: {reason}"),
        };
        let mut link_index = HashMap::new();
        for (i, l) in links.iter().enumerate() {
            if let Some(prev) = link_index.insert(l.name.clone(), i) {
                return Err(malformed(format!(
                    "link '{}' is defined twice (lines {} and {})",
                    l.name, links[prev].line, l.line
                )));
            }
        }
        let mut joint_index = HashMap::new();
        for (i, j) in joints.iter().enumerate() {
            if let Some(prev) = joint_index.insert(j.name.as_str(), i) {
                return Err(malformed(format!(
                    "joint '{}' is defined twice (lines {} and {}); joint names must be unique",
                    j.name, joints[prev].line, j.line
                )));
            }
        }
        let mut parent_joint = HashMap::new();
        for (i, j) in joints.iter().enumerate() {
            for (role, l) in [("parent", &j.parent), ("child", &j.child)] {
                if !link_index.contains_key(l) {
                    return Err(malformed(format!(
                        "joint '{}' (line {}) names {role} link '{l}', which is not defined",
                        j.name, j.line
                    )));
                }
            }
            if let Some(prev) = parent_joint.insert(link_index[&j.child], i) {
                return Err(malformed(format!(
                    "link '{}' is the child of two joints ('{}' and '{}')",
                    j.child, joints[prev].name, j.name
                )));
            }
        }
        Ok(UrdfModel {
            name,
            source_name,
            links,
            joints,
            link_index,
            parent_joint,
        })
    }

    /// The robot name (`<robot name>`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The file name given when reading (or `<string>`).
    pub fn source_name(&self) -> &str {
        &self.source_name
    }

    /// Every link, in file order.
    pub fn links(&self) -> &[UrdfLink] {
        &self.links
    }

    /// Every joint, in file order.
    pub fn joints(&self) -> &[UrdfJoint] {
        &self.joints
    }

    /// The link called `name`.
    pub fn link(&self, name: &str) -> Option<&UrdfLink> {
        self.link_index.get(name).map(|&i| &self.links[i])
    }

    /// The joint called `name`.
    pub fn joint(&self, name: &str) -> Option<&UrdfJoint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// The joint whose child is `link` (`None` for a root link or an unknown name).
    pub fn parent_joint(&self, link: &str) -> Option<&UrdfJoint> {
        let i = self.link_index.get(link)?;
        self.parent_joint.get(i).map(|&j| &self.joints[j])
    }

    /// The joints whose parent is `link`, in file order.
    pub fn child_joints<'a>(&'a self, link: &'a str) -> impl Iterator<Item = &'a UrdfJoint> + 'a {
        self.joints.iter().filter(move |j| j.parent == link)
    }

    /// Links without a parent joint, in file order (a well-formed robot has exactly one).
    pub fn roots(&self) -> Vec<&str> {
        (0..self.links.len())
            .filter(|i| !self.parent_joint.contains_key(i))
            .map(|i| self.links[i].name.as_str())
            .collect()
    }

    /// The unique root link; an error if there are several (name the base then) or none.
    pub fn root(&self) -> Result<&str> {
        match self.roots().as_slice() {
            [r] => Ok(r),
            [] => Err(KinematicsError::MalformedTree {
                reason: format!(
                    "{}: no root link (the joints form a cycle)",
                    self.source_name
                ),
            }),
            many => Err(KinematicsError::MalformedTree {
                reason: format!(
                    "{}: several root links ({}): name the base link explicitly",
                    self.source_name,
                    many.join(", ")
                ),
            }),
        }
    }

    /// Links without child joints, in file order: the candidate tips of a chain.
    pub fn leaves(&self) -> Vec<&str> {
        self.links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|l| self.child_joints(l).next().is_none())
            .collect()
    }

    /// The joints with one coordinate (revolute, continuous, prismatic), in file order.
    pub fn movable_joints(&self) -> impl Iterator<Item = &UrdfJoint> + '_ {
        self.joints.iter().filter(|j| j.joint_type.is_one_dof())
    }

    /// The joints (fixed ones included) on the path from `base` (default: the root) to `tip`, base first.
    /// Errors name an unknown link (with the closest names), a base that is not an ancestor of the tip, or
    /// a cycle.
    pub fn path(&self, base: Option<&str>, tip: &str) -> Result<Vec<&UrdfJoint>> {
        let tip_index = self.known("tip", tip)?;
        let base = match base {
            Some(b) => {
                self.known("base", b)?;
                b
            }
            None => self.root()?,
        };
        let mut path = Vec::new();
        let mut cur = tip_index;
        while self.links[cur].name != base {
            let Some(&j) = self.parent_joint.get(&cur) else {
                return Err(KinematicsError::NoPath {
                    base: base.to_string(),
                    tip: tip.to_string(),
                });
            };
            path.push(&self.joints[j]);
            if path.len() > self.joints.len() {
                return Err(KinematicsError::MalformedTree {
                    reason: format!(
                        "{}: cycle through link '{}'",
                        self.source_name, self.links[cur].name
                    ),
                });
            }
            cur = self.link_index[&self.joints[j].parent];
        }
        path.reverse();
        Ok(path)
    }

    /// The chain from `base` (default: the root link) to `tip`; see [`Chain::from_urdf_file`].
    pub fn chain(&self, base: Option<&str>, tip: &str) -> Result<Chain> {
        chain::build(self, base, tip)
    }

    fn known(&self, role: &'static str, link: &str) -> Result<usize> {
        self.link_index
            .get(link)
            .copied()
            .ok_or_else(|| KinematicsError::UnknownLink {
                role,
                link: link.to_string(),
                available: chain::link_list(self, link),
            })
    }
}
