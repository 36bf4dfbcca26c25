//! Building a [`Chain`] from a [`UrdfModel`], and the link list of the unknown-link error.

use std::collections::HashSet;
use std::path::Path;

use super::{UrdfJointType, UrdfModel};
use crate::builder::ChainBuilder;
use crate::error::{KinematicsError, Result};
use crate::model::{Chain, JointKind, SpatialInertia};

/// Up to this many links, the unknown-link error lists them all; beyond, the closest names.
const LIST_ALL_UP_TO: usize = 40;
/// How many of the closest names the unknown-link error lists for a large model.
const CLOSEST: usize = 8;

impl Chain {
    /// Loads the chain from `base` (default: the URDF's root link) to `tip` from a URDF file.
    ///
    /// Joints off the base-tip path (gripper fingers, other branches) are ignored; links attached to a body of
    /// the path by fixed joints count towards that body's mass. Fixed joints on the path are folded into the
    /// next movable joint's origin; those after the last movable joint form [`Chain::tip_offset`]. A mimic
    /// joint on the path is its own coordinate, with the relation kept in [`crate::Joint::mimic`]; a revolute
    /// joint without `lower` and `upper` is unbounded. Visual, collision and material data are not read.
    /// [`UrdfModel`] gives the whole tree.
    pub fn from_urdf_file(path: impl AsRef<Path>, base: Option<&str>, tip: &str) -> Result<Chain> {
        UrdfModel::from_urdf_file(path)?.chain(base, tip)
    }

    /// Like [`Chain::from_urdf_file`], from URDF text in memory.
    pub fn from_urdf_str(xml: &str, base: Option<&str>, tip: &str) -> Result<Chain> {
        UrdfModel::from_urdf_str(xml)?.chain(base, tip)
    }
}

/// The chain of [`UrdfModel::chain`].
pub(super) fn build(urdf: &UrdfModel, base: Option<&str>, tip: &str) -> Result<Chain> {
    let path = urdf.path(base, tip)?;
    let base = match base {
        Some(b) => b,
        None => urdf.root()?,
    };
    let on_path: HashSet<&str> = path
        .iter()
        .map(|j| j.child.as_str())
        .chain(std::iter::once(base))
        .collect();
    let mut b = ChainBuilder::new(urdf.name()).links(base, tip);
    for j in &path {
        let (origin, axis) = (j.origin, j.axis);
        b = match j.joint_type {
            UrdfJointType::Fixed => b.fixed(origin),
            UrdfJointType::Continuous => b.continuous(j.name.clone(), origin, axis),
            UrdfJointType::Revolute => {
                b.joint(j.name.clone(), JointKind::Revolute, origin, axis, j.limits)
            }
            UrdfJointType::Prismatic => {
                b.joint(j.name.clone(), JointKind::Prismatic, origin, axis, j.limits)
            }
            other => {
                return Err(KinematicsError::UnsupportedJoint {
                    joint: j.name.clone(),
                    kind: other.as_str().into(),
                });
            }
        };
        if let Some(m) = &j.mimic {
            b = b.mimic(m.clone());
        }
        let body = fixed_subtree_inertia(urdf, &j.child, &on_path, 0);
        if body.mass > 0.0 {
            b = b.inertia(body);
        }
    }
    b.build()
}

/// Mass properties, in `link`'s frame, of `link` and everything attached to it by fixed joints that is not on
/// the chain's path.
fn fixed_subtree_inertia(
    urdf: &UrdfModel,
    link: &str,
    on_path: &HashSet<&str>,
    depth: usize,
) -> SpatialInertia {
    let mut total = urdf
        .link(link)
        .and_then(|l| l.inertial)
        .unwrap_or_else(SpatialInertia::zero);
    if depth > urdf.joints().len() {
        return total;
    }
    for j in urdf.child_joints(link) {
        if j.joint_type == UrdfJointType::Fixed && !on_path.contains(j.child.as_str()) {
            let sub = fixed_subtree_inertia(urdf, &j.child, on_path, depth + 1);
            total = total.combined(&sub.transformed(&j.origin));
        }
    }
    total
}

/// The links to show when `wanted` is not one of them: all of them for a small model, the closest names
/// for a large one ([`closest_names`]).
pub(super) fn link_list(urdf: &UrdfModel, wanted: &str) -> String {
    let names: Vec<&str> = urdf.links().iter().map(|l| l.name.as_str()).collect();
    if names.len() <= LIST_ALL_UP_TO {
        return format!("links: {}", names.join(", "));
    }
    let closest = closest_names(&names, wanted, CLOSEST);
    format!(
        "closest of its {} links: {}",
        names.len(),
        closest.join(", ")
    )
}

/// The `count` names closest to `wanted`: first those that contain it (ignoring case: `hand` finds
/// `right_hand_link`), then by edit distance, ties by name.
fn closest_names<'a>(names: &[&'a str], wanted: &str, count: usize) -> Vec<&'a str> {
    let lower = wanted.to_lowercase();
    let mut scored: Vec<(bool, usize, &str)> = names
        .iter()
        .map(|n| {
            let contains = !lower.is_empty() && n.to_lowercase().contains(&lower);
            (!contains, edit_distance(wanted, n), *n)
        })
        .collect();
    scored.sort();
    scored.iter().take(count).map(|&(_, _, n)| n).collect()
}

/// Levenshtein distance over characters (hand-written: a dozen lines, not worth a dependency).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (k, cb) in b.iter().enumerate() {
            let next = (diag + usize::from(ca != *cb))
                .min(row[k] + 1)
                .min(row[k + 1] + 1);
            diag = row[k + 1];
            row[k + 1] = next;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::{closest_names, edit_distance};

    #[test]
    fn names_that_contain_the_wanted_one_come_first() {
        let names = [
            "hat",
            "band",
            "torso",
            "right_hand_link",
            "Left_Hand",
            "pelvis",
        ];
        assert_eq!(
            closest_names(&names, "hand", 3),
            ["Left_Hand", "right_hand_link", "band"]
        );
        assert_eq!(closest_names(&names, "tors", 1), ["torso"]);
        assert_eq!(closest_names(&names, "", 2), ["hat", "band"]);
    }

    #[test]
    fn edit_distance_counts_insertions_deletions_substitutions() {
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("hand", "hand"), 0);
        assert_eq!(edit_distance("hnd", "hand"), 1);
    }
}
