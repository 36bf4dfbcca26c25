//! The `info` document: what a URDF holds (`vsa info --json`): its link tree, every movable joint with its
//! type, axis, limits and mimic relation, the candidate tips, and with a tip the chain's joints.

use serde::Serialize;
use vsa_kinematics::{UrdfJoint, UrdfModel};

use crate::error::Result;

/// One movable joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointInfo {
    /// Joint name.
    pub name: String,
    /// URDF type (`revolute`, `continuous`, `prismatic`).
    #[serde(rename = "type")]
    pub joint_type: &'static str,
    /// Parent link.
    pub parent: String,
    /// Child link.
    pub child: String,
    /// Axis in the joint frame.
    pub axis: [f64; 3],
    /// Lower limit (rad or m; `null`: unbounded).
    pub lower: Option<f64>,
    /// Upper limit (rad or m; `null`: unbounded).
    pub upper: Option<f64>,
    /// The mimic relation `q = multiplier q_joint + offset`, if any.
    pub mimic: Option<MimicInfo>,
    /// Line of the `<joint>` element in the file.
    pub line: u32,
}

/// A mimic relation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MimicInfo {
    /// The mimicked joint.
    pub joint: String,
    /// Factor on its value.
    pub multiplier: f64,
    /// Offset (rad or m).
    pub offset: f64,
}

/// One link of the tree, in depth-first order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkInfo {
    /// Link name.
    pub name: String,
    /// Depth below the root (0: the root).
    pub depth: usize,
    /// The joint that connects it to its parent (`null` for the root).
    pub joint: Option<String>,
}

/// The chain from the base to a tip.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChainInfo {
    /// Base link.
    pub base: String,
    /// Tip link.
    pub tip: String,
    /// Movable joints from the base to the tip (the chain's joint order).
    pub joints: Vec<String>,
    /// Degrees of freedom.
    pub dof: usize,
}

/// What a URDF holds (`vsa info --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InfoDocument {
    /// The robot's name.
    pub robot: String,
    /// The link tree, depth first from the root.
    pub links: Vec<LinkInfo>,
    /// Every movable joint, in file order.
    pub joints: Vec<JointInfo>,
    /// Links without children: the candidate tips.
    pub tips: Vec<String>,
    /// The chain, when a tip is given.
    pub chain: Option<ChainInfo>,
}

fn joint_info(j: &UrdfJoint) -> JointInfo {
    let finite = |v: f64| v.is_finite().then_some(v);
    let unbounded = j.limits.is_unbounded();
    JointInfo {
        name: j.name.clone(),
        joint_type: j.joint_type.as_str(),
        parent: j.parent.clone(),
        child: j.child.clone(),
        axis: [j.axis.x, j.axis.y, j.axis.z],
        lower: if unbounded {
            None
        } else {
            finite(j.limits.lower)
        },
        upper: if unbounded {
            None
        } else {
            finite(j.limits.upper)
        },
        mimic: j.mimic.as_ref().map(|m| MimicInfo {
            joint: m.joint.clone(),
            multiplier: m.multiplier,
            offset: m.offset,
        }),
        line: j.line,
    }
}

fn tree(model: &UrdfModel, link: &str, depth: usize, out: &mut Vec<LinkInfo>) {
    out.push(LinkInfo {
        name: link.to_string(),
        depth,
        joint: model.parent_joint(link).map(|j| j.name.clone()),
    });
    for j in model.child_joints(link) {
        tree(model, &j.child, depth + 1, out);
    }
}

impl InfoDocument {
    /// The document of `model`, with the chain from `base` (default: the root) to `tip` if given.
    pub fn new(model: &UrdfModel, base: Option<&str>, tip: Option<&str>) -> Result<Self> {
        let root = model.root()?.to_string();
        let mut links = Vec::new();
        tree(model, &root, 0, &mut links);
        let chain = match tip {
            Some(tip) => {
                let path = model.path(base, tip)?;
                let joints: Vec<String> = path
                    .iter()
                    .filter(|j| j.joint_type.is_one_dof())
                    .map(|j| j.name.clone())
                    .collect();
                Some(ChainInfo {
                    base: base.unwrap_or(&root).to_string(),
                    tip: tip.to_string(),
                    dof: joints.len(),
                    joints,
                })
            }
            None => None,
        };
        Ok(InfoDocument {
            robot: model.name().to_string(),
            links,
            joints: model.movable_joints().map(joint_info).collect(),
            tips: model.leaves().iter().map(|s| s.to_string()).collect(),
            chain,
        })
    }
}
