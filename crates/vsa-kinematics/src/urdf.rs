//! Building a [`Chain`] from a URDF (parsed with `urdf-rs`).

use std::collections::{HashMap, HashSet};
use std::path::Path;

use nalgebra::{Matrix3, Vector3};

use crate::error::{KinematicsError, Result};
use crate::model::{Chain, ChainBuilder, JointKind, JointLimits, SpatialInertia};
use crate::se3::{pose_from_xyz_rpy, rotation_from_rpy};

impl Chain {
    /// Loads the chain from `base` (default: the URDF's root link) to `tip` from a URDF file.
    ///
    /// Joints off the base-tip path (gripper fingers, other branches) are ignored; links attached to a body of
    /// the path by fixed joints count towards that body's mass. Fixed joints on the path are folded into the
    /// next movable joint's origin; those after the last movable joint form [`Chain::tip_offset`].
    pub fn from_urdf_file(path: impl AsRef<Path>, base: Option<&str>, tip: &str) -> Result<Chain> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| KinematicsError::Urdf {
            source_name: name.clone(),
            message: e.to_string(),
        })?;
        Self::from_urdf_named(&text, &name, base, tip)
    }

    /// Like [`Chain::from_urdf_file`], from URDF text in memory.
    pub fn from_urdf_str(xml: &str, base: Option<&str>, tip: &str) -> Result<Chain> {
        Self::from_urdf_named(xml, "<string>", base, tip)
    }

    fn from_urdf_named(
        xml: &str,
        source_name: &str,
        base: Option<&str>,
        tip: &str,
    ) -> Result<Chain> {
        let robot = urdf_rs::read_from_string(xml).map_err(|e| KinematicsError::Urdf {
            source_name: source_name.to_string(),
            message: e.to_string(),
        })?;
        Self::from_urdf(&robot, base, tip)
    }

    /// Builds the chain from a parsed `urdf_rs::Robot` (see [`Chain::from_urdf_file`]).
    pub fn from_urdf(robot: &urdf_rs::Robot, base: Option<&str>, tip: &str) -> Result<Chain> {
        let links: HashMap<&str, &urdf_rs::Link> =
            robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
        let available = || {
            let mut names: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
            let more = names.len() > 30;
            names.truncate(30);
            let mut s = names.join(", ");
            if more {
                s.push_str(", ...");
            }
            s
        };
        let mut parent_joint: HashMap<&str, usize> = HashMap::new();
        for (i, j) in robot.joints.iter().enumerate() {
            for (role, l) in [("parent", &j.parent.link), ("child", &j.child.link)] {
                if !links.contains_key(l.as_str()) {
                    return Err(KinematicsError::MalformedTree {
                        reason: format!(
                            "joint '{}' names {} link '{}', which is not defined",
                            j.name, role, l
                        ),
                    });
                }
            }
            if let Some(prev) = parent_joint.insert(j.child.link.as_str(), i) {
                return Err(KinematicsError::MalformedTree {
                    reason: format!(
                        "link '{}' is the child of two joints ('{}' and '{}')",
                        j.child.link, robot.joints[prev].name, j.name
                    ),
                });
            }
        }
        if !links.contains_key(tip) {
            return Err(KinematicsError::UnknownLink {
                role: "tip",
                link: tip.to_string(),
                available: available(),
            });
        }
        let base: String = match base {
            Some(b) => {
                if !links.contains_key(b) {
                    return Err(KinematicsError::UnknownLink {
                        role: "base",
                        link: b.to_string(),
                        available: available(),
                    });
                }
                b.to_string()
            }
            None => {
                let roots: Vec<&str> = robot
                    .links
                    .iter()
                    .map(|l| l.name.as_str())
                    .filter(|l| !parent_joint.contains_key(l))
                    .collect();
                match roots.as_slice() {
                    [r] => r.to_string(),
                    [] => {
                        return Err(KinematicsError::MalformedTree {
                            reason: "no root link (the joints form a cycle)".into(),
                        });
                    }
                    many => {
                        return Err(KinematicsError::MalformedTree {
                            reason: format!(
                                "several root links ({}): name the base link explicitly",
                                many.join(", ")
                            ),
                        });
                    }
                }
            }
        };

        // Walk from the tip up to the base.
        let mut path: Vec<usize> = Vec::new();
        let mut cur: &str = tip;
        while cur != base {
            let Some(&j) = parent_joint.get(cur) else {
                return Err(KinematicsError::NoPath {
                    base: base.clone(),
                    tip: tip.to_string(),
                });
            };
            path.push(j);
            if path.len() > robot.joints.len() {
                return Err(KinematicsError::MalformedTree {
                    reason: format!("cycle through link '{cur}'"),
                });
            }
            cur = robot.joints[j].parent.link.as_str();
        }
        path.reverse();
        let on_path: HashSet<&str> = path
            .iter()
            .map(|&j| robot.joints[j].child.link.as_str())
            .chain(std::iter::once(base.as_str()))
            .collect();

        let mut b = ChainBuilder::new(robot.name.clone()).links(base.clone(), tip);
        for &ji in &path {
            let j = &robot.joints[ji];
            let origin = pose_from_xyz_rpy(j.origin.xyz.0, j.origin.rpy.0);
            let axis = Vector3::from(j.axis.xyz.0);
            if j.mimic.is_some() && j.joint_type != urdf_rs::JointType::Fixed {
                return Err(KinematicsError::UnsupportedJoint {
                    joint: j.name.clone(),
                    kind: "mimic".into(),
                });
            }
            let limits = |lim: &urdf_rs::JointLimit| JointLimits {
                lower: lim.lower,
                upper: lim.upper,
                velocity: if lim.velocity > 0.0 {
                    lim.velocity
                } else {
                    f64::INFINITY
                },
                effort: if lim.effort > 0.0 {
                    lim.effort
                } else {
                    f64::INFINITY
                },
            };
            b = match j.joint_type {
                urdf_rs::JointType::Fixed => b.fixed(origin),
                urdf_rs::JointType::Continuous => b.continuous(j.name.clone(), origin, axis),
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic => {
                    let kind = if j.joint_type == urdf_rs::JointType::Revolute {
                        JointKind::Revolute
                    } else {
                        JointKind::Prismatic
                    };
                    if j.limit.lower == 0.0 && j.limit.upper == 0.0 {
                        return Err(KinematicsError::InvalidJoint {
                            joint: j.name.clone(),
                            reason: "limit lower = upper = 0 (missing <limit lower upper>?); a joint without range should be type fixed, an unlimited rotation type continuous".into(),
                        });
                    }
                    b.joint(j.name.clone(), kind, origin, axis, limits(&j.limit))
                }
                ref other => {
                    return Err(KinematicsError::UnsupportedJoint {
                        joint: j.name.clone(),
                        kind: format!("{other:?}").to_lowercase(),
                    });
                }
            };
            let child = j.child.link.as_str();
            let body = fixed_subtree_inertia(robot, &links, child, &on_path, 0);
            if body.mass > 0.0 {
                b = b.inertia(body);
            }
        }
        b.build()
    }
}

/// Mass properties, in `link`'s frame, of `link` and everything attached to it by fixed joints that is not on
/// the chain's path.
fn fixed_subtree_inertia(
    robot: &urdf_rs::Robot,
    links: &HashMap<&str, &urdf_rs::Link>,
    link: &str,
    on_path: &HashSet<&str>,
    depth: usize,
) -> SpatialInertia {
    let mut total = links
        .get(link)
        .map(|l| link_inertia(l))
        .unwrap_or_else(SpatialInertia::zero);
    if depth > robot.joints.len() {
        return total;
    }
    for j in robot.joints.iter().filter(|j| j.parent.link == link) {
        if j.joint_type == urdf_rs::JointType::Fixed && !on_path.contains(j.child.link.as_str()) {
            let origin = pose_from_xyz_rpy(j.origin.xyz.0, j.origin.rpy.0);
            let sub = fixed_subtree_inertia(robot, links, &j.child.link, on_path, depth + 1);
            total = total.combined(&sub.transformed(&origin));
        }
    }
    total
}

fn link_inertia(l: &urdf_rs::Link) -> SpatialInertia {
    let i = &l.inertial.inertia;
    let local = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    let r = rotation_from_rpy(l.inertial.origin.rpy.0);
    let rm = r.matrix();
    SpatialInertia {
        mass: l.inertial.mass.value,
        com: Vector3::from(l.inertial.origin.xyz.0),
        inertia: rm * local * rm.transpose(),
    }
}
