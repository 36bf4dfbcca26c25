//! `[stiffness] task_space`: which of the six twist directions `vx vy vz wx wy wz` a task uses, by preset
//! name or as an explicit list.

use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use vsa_kinematics::TaskSpace;

/// The six twist directions, translation first (the rows of a 6 x n Jacobian).
pub const DIRECTIONS: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];

/// The named task spaces: name, rows, what they are for.
pub const PRESETS: [(&str, &[usize], &str); 9] = [
    ("spatial", &[0, 1, 2, 3, 4, 5], "all six directions"),
    ("translation", &[0, 1, 2], "position only (vx vy vz)"),
    ("rotation", &[3, 4, 5], "orientation only (wx wy wz)"),
    ("planar-xy", &[0, 1], "translation in the x-y plane"),
    ("planar-yz", &[1, 2], "translation in the y-z plane"),
    ("planar-xz", &[0, 2], "translation in the x-z plane"),
    (
        "planar-xy-yaw",
        &[0, 1, 5],
        "x-y plane and rotation about z",
    ),
    (
        "planar-yz-roll",
        &[1, 2, 3],
        "y-z plane and rotation about x",
    ),
    (
        "planar-xz-pitch",
        &[0, 2, 4],
        "x-z plane and rotation about y",
    ),
];

/// A task space as written in a task file or on the command line: a preset name or a list of directions.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TaskSpaceSpec {
    /// A name of [`PRESETS`].
    Preset(String),
    /// Direction names of [`DIRECTIONS`], in that order.
    Directions(Vec<String>),
}

impl Default for TaskSpaceSpec {
    fn default() -> Self {
        TaskSpaceSpec::Preset("spatial".into())
    }
}

/// The names of the presets, comma-separated (for messages and `--help`).
pub fn preset_names() -> String {
    PRESETS.map(|p| p.0).join(", ")
}

impl TaskSpaceSpec {
    /// Parses a command-line value: a preset name, or directions separated by commas (`vy,vz,wx`).
    pub fn from_arg(s: &str) -> Self {
        if s.contains(',') || DIRECTIONS.contains(&s.trim()) {
            TaskSpaceSpec::Directions(s.split(',').map(|t| t.trim().to_string()).collect())
        } else {
            TaskSpaceSpec::Preset(s.trim().to_string())
        }
    }

    /// The selected rows, or a message saying what is wrong with the value.
    pub fn rows(&self) -> Result<Vec<usize>, String> {
        match self {
            TaskSpaceSpec::Preset(name) => PRESETS
                .iter()
                // "full" is the kinematics library's name of the spatial task space (its messages use it).
                .find(|p| p.0 == name || (name == "full" && p.0 == "spatial"))
                .map(|p| p.1.to_vec())
                .ok_or_else(|| {
                    format!(
                        "unknown task space '{name}': presets are {}, or a list of directions such as [\"vy\", \"vz\", \"wx\"]",
                        preset_names()
                    )
                }),
            TaskSpaceSpec::Directions(list) => {
                let mut rows = Vec::with_capacity(list.len());
                for d in list {
                    let r = DIRECTIONS.iter().position(|x| x == d).ok_or_else(|| {
                        format!("unknown direction '{d}': directions are vx, vy, vz, wx, wy, wz")
                    })?;
                    if rows.last().is_some_and(|&last| r <= last) {
                        return Err(format!(
                            "directions must be distinct and in the order vx vy vz wx wy wz ('{d}' is out of place)"
                        ));
                    }
                    rows.push(r);
                }
                if rows.is_empty() {
                    return Err("a task space needs at least one direction".into());
                }
                Ok(rows)
            }
        }
    }

    /// The kinematics task space.
    pub fn task_space(&self) -> Result<TaskSpace, String> {
        let rows = self.rows()?;
        TaskSpace::from_rows(&rows).map_err(|e| e.to_string())
    }
}

/// The direction names of a task space (`["vx", "vy"]`).
pub fn direction_names(space: &TaskSpace) -> Vec<String> {
    space
        .rows()
        .iter()
        .map(|&r| DIRECTIONS[r].to_string())
        .collect()
}

/// The task space as a task file writes it: `"planar-yz"` for a preset, `["vy", "vz", "wx"]` otherwise.
pub fn toml_value(space: &TaskSpace) -> String {
    match preset_name(space) {
        Some(name) => format!("\"{name}\""),
        None => format!(
            "[{}]",
            direction_names(space)
                .iter()
                .map(|d| format!("\"{d}\""))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// When the Jacobian (6 x n) is rank deficient in the rows of `space`: the sentence saying which task space
/// fits instead and how to ask for it (`None` at full rank or when no advice can be computed).
pub fn rank_hint(jacobian: &nalgebra::Matrix6xX<f64>, space: &TaskSpace) -> Option<String> {
    let tol = vsa_kinematics::RankTolerance::Relative(crate::RANK_TOLERANCE);
    let advice = vsa_kinematics::rank_advice(jacobian, space, tol).ok()??;
    Some(format!(
        "{advice}: set [stiffness] task_space = {} in the task file (`vsa analyze --task-space {}` shows \
         that task space at this posture)",
        toml_value(&advice.fit.space),
        direction_names(&advice.fit.space).join(",")
    ))
}

/// The preset name of a task space, if it has one.
pub fn preset_name(space: &TaskSpace) -> Option<&'static str> {
    PRESETS.iter().find(|p| p.1 == space.rows()).map(|p| p.0)
}

impl<'de> Deserialize<'de> for TaskSpaceSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = TaskSpaceSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a preset name such as \"planar-yz\" or a list of directions such as [\"vy\", \"vz\", \"wx\"]")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(TaskSpaceSpec::Preset(v.to_string()))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut out = Vec::new();
                while let Some(s) = seq.next_element::<String>()? {
                    out.push(s);
                }
                Ok(TaskSpaceSpec::Directions(out))
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_and_lists_select_rows() {
        assert_eq!(TaskSpaceSpec::from_arg("planar-yz").rows(), Ok(vec![1, 2]));
        assert_eq!(
            TaskSpaceSpec::from_arg("vy,vz,wx").rows(),
            Ok(vec![1, 2, 3])
        );
        assert_eq!(TaskSpaceSpec::from_arg("wz").rows(), Ok(vec![5]));
        assert!(TaskSpaceSpec::from_arg("vz,vy").rows().is_err());
        assert!(
            TaskSpaceSpec::from_arg("planar-ab")
                .rows()
                .unwrap_err()
                .contains("planar-yz")
        );
        for p in PRESETS {
            let s = TaskSpaceSpec::Preset(p.0.into()).task_space().unwrap();
            assert_eq!(preset_name(&s), Some(p.0));
        }
    }
}
