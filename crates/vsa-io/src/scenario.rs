//! A scenario file of the reproduction suite (`fixtures/scenarios/*.toml`): a task file with the robot, its
//! tip, a name and the search settings. The task part is parsed by the same code as every task file.

use serde::Deserialize;

use crate::task::{JointsSpec, PoseSpec, StiffnessSpec, TaskFile, WeightsSpec};

/// `[search]` of a scenario.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchSpec {
    /// Representatives of the full run.
    pub representatives: usize,
    /// Representatives of the quick run.
    pub quick_representatives: usize,
    /// Seed of the manifold sampling.
    pub seed: u64,
}

/// A whole scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Name in reports.
    pub name: String,
    /// URDF path relative to the repository root.
    pub robot: String,
    /// Tip link.
    pub tip: String,
    /// `[search]`.
    pub search: SearchSpec,
    /// `[pose]` (required in a scenario).
    pub pose: PoseSpec,
    /// `[stiffness]`.
    pub stiffness: StiffnessSpec,
    /// `[weights]`.
    #[serde(default)]
    pub weights: WeightsSpec,
    /// `[joints]`.
    #[serde(default)]
    pub joints: JointsSpec,
    /// The file, for messages.
    #[serde(skip)]
    pub source: String,
}

crate::task::toml_file!(ScenarioFile, "scenario file");

impl ScenarioFile {
    /// The task part, to resolve with [`TaskFile::resolve`] and [`TaskFile::pose`].
    pub fn task(&self) -> TaskFile {
        TaskFile {
            pose: Some(self.pose.clone()),
            stiffness: self.stiffness.clone(),
            weights: self.weights.clone(),
            joints: self.joints.clone(),
            source: self.source.clone(),
        }
    }
}
