//! The task file (TOML): desired stiffness, weights, joint stiffness bounds and an optional pose. Documented
//! in docs/TASKS.md. Every table refuses unknown keys, so a typo is an error that names the key instead of a
//! silent default.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::error::{IoError, Result, TomlFault, TomlPlace};
use crate::names::TaskFrame;
use crate::task_space::TaskSpaceSpec;

/// The whole task file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskFile {
    /// Desired tool pose (needed by `optimize`, ignored by `stiffness`).
    pub pose: Option<PoseSpec>,
    /// Desired stiffness.
    pub stiffness: StiffnessSpec,
    /// Weights of the Frobenius norm.
    #[serde(default)]
    pub weights: WeightsSpec,
    /// Joint stiffness bounds.
    #[serde(default)]
    pub joints: JointsSpec,
    /// The file (or `task_toml`) the task came from, for messages.
    #[serde(skip)]
    pub source: String,
}

/// `[pose]`: the desired tool pose in the base frame.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseSpec {
    /// Position (m).
    #[serde(deserialize_with = "crate::exact::three")]
    pub position: [f64; 3],
    /// URDF roll-pitch-yaw (degrees), `R = Rz(yaw) Ry(pitch) Rx(roll)`.
    #[serde(default, deserialize_with = "crate::exact::three_opt")]
    pub rotation_rpy_deg: Option<[f64; 3]>,
    /// Unit quaternion w, x, y, z.
    #[serde(default, deserialize_with = "crate::exact::four_opt")]
    pub quaternion_wxyz: Option<[f64; 4]>,
}

/// `[stiffness]`: the desired Cartesian stiffness.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StiffnessSpec {
    /// `tool` (default) or `world`.
    #[serde(default)]
    pub frame: TaskFrame,
    /// A preset name (`spatial`; `planar-xy`, `planar-yz-roll`, ...) or a list of twist directions
    /// (`["vy", "vz", "wx"]`). When absent: `spatial` if the chain controls all six directions, otherwise
    /// the task space the chain spans, with the desired stiffness and weights restricted to it (see
    /// [`crate::Task::task_space_note`]).
    #[serde(default)]
    pub task_space: Option<TaskSpaceSpec>,
    /// Principal axes as URDF roll-pitch-yaw in degrees (columns of the rotation are the axes).
    #[serde(default, deserialize_with = "crate::exact::three_opt")]
    pub axes_rpy_deg: Option<[f64; 3]>,
    /// Translational eigenvalues (N/m), one per translational direction of the task space.
    pub translational: Option<Vec<f64>>,
    /// Rotational eigenvalues (Nm/rad), one per rotational direction of the task space.
    pub rotational: Option<Vec<f64>>,
    /// The full matrix (m x m, rows in the order vx vy vz wx wy wz of the selected directions).
    pub matrix: Option<Vec<Vec<f64>>>,
}

/// The weight presets of `[weights] preset`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WeightPreset {
    /// The 6 x 6 weights of eq. (17) of the paper (spatial tasks only).
    Paper,
    /// All weights 1 (the plain Frobenius norm).
    Uniform,
}

/// `[weights]`.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct WeightsSpec {
    /// `paper` (the default for m = 6) or `uniform` (the default otherwise).
    pub preset: Option<WeightPreset>,
    /// A full m x m weight matrix.
    pub matrix: Option<Vec<Vec<f64>>>,
}

/// `[joints]`: joint stiffness bounds (N/m or Nm/rad).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointsSpec {
    /// Lower stiffness bound for every joint (default 1).
    #[serde(default = "default_k_min")]
    pub k_min: f64,
    /// Upper stiffness bound for every joint (default 1e5).
    #[serde(default = "default_k_max")]
    pub k_max: f64,
    /// Joints without a spring (names).
    #[serde(default)]
    pub rigid: Vec<String>,
    /// Per-joint bounds `name = [k_min, k_max]`.
    #[serde(default, deserialize_with = "crate::exact::two_by_name")]
    pub bounds: BTreeMap<String, [f64; 2]>,
}

impl Default for JointsSpec {
    fn default() -> Self {
        JointsSpec {
            k_min: default_k_min(),
            k_max: default_k_max(),
            rigid: Vec::new(),
            bounds: BTreeMap::new(),
        }
    }
}

fn default_k_min() -> f64 {
    1.0
}

fn default_k_max() -> f64 {
    1e5
}

/// Parses TOML `text` into `T`; a syntax or schema error is [`IoError::Parse`] naming `source`, with the
/// line, column, key and value of the fault. Shared by task and waypoints files.
pub(crate) fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, source: &str) -> Result<T> {
    toml::from_str(text).map_err(|e: toml::de::Error| toml_error(text, &e, source))
}

/// The parser's error as [`IoError::Parse`]: what is wrong on one line, and where, when the parser gives a
/// place: line and column (from 1), and the key and value of that line when it reads `key = value`.
fn toml_error(text: &str, e: &toml::de::Error, source: &str) -> IoError {
    let what = e.message().trim().replace('\n', " ");
    let Some(span) = e.span() else {
        return IoError::Parse {
            file: source.to_string(),
            message: what.clone(),
            fault: Box::new(TomlFault { what, place: None }),
        };
    };
    let at = span.start.min(text.len());
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    let line_text = text[line_start..].lines().next().unwrap_or("").trim();
    let entry = line_text
        .split_once('=')
        .filter(|_| !line_text.starts_with('['))
        .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()));
    let message = if line_text.is_empty() {
        format!("line {line}, column {column}: {what}")
    } else {
        format!("line {line}, column {column}: {what} (in `{line_text}`)")
    };
    let place = TomlPlace {
        line,
        column,
        entry,
    };
    IoError::Parse {
        file: source.to_string(),
        message,
        fault: Box::new(TomlFault {
            what,
            place: Some(place),
        }),
    }
}

/// The text of the file at `path` and its name for messages.
pub(crate) fn read_text(path: &Path) -> Result<(String, String)> {
    let file = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(text) => Ok((text, file)),
        Err(source) => Err(IoError::Read { file, source }),
    }
}

/// A TOML file of the crate (task, waypoints), named by its source in every later message.
pub(crate) trait TomlFile: serde::de::DeserializeOwned {
    /// Sets the name of the file for messages.
    fn set_source(&mut self, source: &str);
}

/// Parses the TOML text of a file named `source`.
pub(crate) fn parse_file<T: TomlFile>(text: &str, source: &str) -> Result<T> {
    let mut t: T = parse_toml(text, source)?;
    t.set_source(source);
    Ok(t)
}

/// Reads and parses the file at `path`.
pub(crate) fn load_file<T: TomlFile>(path: &Path) -> Result<T> {
    let (text, file) = read_text(path)?;
    parse_file(&text, &file)
}

/// `parse` and `load` of a [`TomlFile`] type: `$what` names the file in their docs.
macro_rules! toml_file {
    ($type:ty, $what:literal) => {
        impl $crate::task::TomlFile for $type {
            fn set_source(&mut self, source: &str) {
                self.source = source.to_string();
            }
        }

        impl $type {
            #[doc = concat!("Parses the TOML text of a ", $what, "; `source` names the file in every later message.")]
            pub fn parse(text: &str, source: &str) -> $crate::error::Result<Self> {
                $crate::task::parse_file(text, source)
            }

            #[doc = concat!("Reads and parses a ", $what, ".")]
            pub fn load(path: &std::path::Path) -> $crate::error::Result<Self> {
                $crate::task::load_file(path)
            }
        }
    };
}
pub(crate) use toml_file;

toml_file!(TaskFile, "task file");

impl TaskFile {
    pub(crate) fn invalid(
        &self,
        key: &str,
        value: impl std::fmt::Debug,
        reason: impl Into<String>,
    ) -> IoError {
        IoError::Invalid {
            file: self.source.clone(),
            key: key.to_string(),
            value: format!("{value:?}"),
            reason: reason.into(),
        }
    }

    pub(crate) fn missing(&self, key: &str, reason: impl Into<String>) -> IoError {
        IoError::Missing {
            file: self.source.clone(),
            key: key.to_string(),
            reason: reason.into(),
        }
    }
}
