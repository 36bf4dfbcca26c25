//! The Table I scenarios of `fixtures/scenarios/*.toml`: robot, pose, desired stiffness, joint bounds and the
//! search settings, loaded into a [`Scenario`].

use std::path::Path;

use anyhow::{Context as _, Result, anyhow};
use serde::Deserialize;
use vsa_io::{JointsSpec, PoseSpec, SpatialCommand, StiffnessSpec, TaskFile, WeightsSpec};
use vsa_kinematics::Chain;
use vsa_nullspace::StiffnessTask;

use crate::experiment::Mode;

/// `[search]` of a scenario file.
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

/// A whole scenario file: a task file (the same `[pose]`, `[stiffness]`, `[weights]` and `[joints]` tables,
/// read by vsa-io's types) with the robot, its tip, a name and the search settings.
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

impl ScenarioFile {
    /// Reads and parses a scenario file; an error names the file (and the parser's line and key).
    pub fn load(path: &Path) -> Result<Self> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {file}"))?;
        Self::parse(&text, &file)
    }

    /// Parses the text of a scenario file; `source` names it in every later message.
    pub fn parse(text: &str, source: &str) -> Result<Self> {
        let mut s: ScenarioFile = toml::from_str(text)
            .map_err(|e| anyhow!("{source}: {}", e.to_string().trim().replace('\n', " ")))?;
        s.source = source.to_string();
        Ok(s)
    }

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

/// A loaded scenario.
pub struct Scenario {
    /// Its display name.
    pub name: String,
    /// The file it came from, relative to the workspace root.
    pub file: String,
    /// The robot's URDF, relative to the workspace root.
    pub robot: String,
    /// The tip link of the chain (the base is the URDF's root).
    pub tip: String,
    /// The robot.
    pub chain: Chain,
    /// Pose, desired stiffness, weights and joint bounds.
    pub task: StiffnessTask,
    /// Representatives of the posture search in this mode.
    pub representatives: usize,
    /// Seed of the search.
    pub seed: u64,
}

impl Scenario {
    /// ||K_CD||_G, the scale of the relative B.
    pub fn scale(&self) -> Result<f64> {
        scale(&self.task)
    }
}

/// ||K_CD||_G of a task, the scale of the relative B.
pub fn scale(task: &StiffnessTask) -> Result<f64> {
    Ok(task.weights.norm(task.stiffness.matrix())?)
}

/// Loads `fixtures/scenarios/<file>.toml` ([`ScenarioFile`]); its task part is resolved by the code every
/// command uses.
pub fn load(root: &Path, file: &str, mode: Mode) -> Result<Scenario> {
    let path = root.join("fixtures/scenarios").join(format!("{file}.toml"));
    let s = ScenarioFile::load(&path)?;
    let chain = Chain::from_urdf_file(root.join(&s.robot), None, &s.tip)?;
    let task = s
        .task()
        .resolve(&chain)?
        .spatial(SpatialCommand::Scenario)?;
    Ok(Scenario {
        name: s.name.clone(),
        file: format!("fixtures/scenarios/{file}.toml"),
        robot: s.robot.clone(),
        tip: s.tip.clone(),
        task,
        chain,
        representatives: mode.pick(s.search.representatives, s.search.quick_representatives),
        seed: s.search.seed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
    }

    #[test]
    fn scenarios_parse_with_the_task_file_schema() {
        for name in ["lwr4_7dof", "lwr4_on_base_10dof"] {
            let path = root().join(format!("fixtures/scenarios/{name}.toml"));
            let s = ScenarioFile::load(&path).unwrap();
            let t = s.task();
            assert!(t.pose().is_ok() && t.desired().is_ok(), "{name}");
            assert!(s.search.representatives >= s.search.quick_representatives);
        }
    }

    #[test]
    fn an_unknown_key_is_an_error_naming_the_file_and_the_key() {
        let path = root().join("fixtures/scenarios/lwr4_7dof.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        let text = text.replacen("[search]", "[search]\nrepresentativs = 3", 1);
        let e = ScenarioFile::parse(&text, "bad.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("bad.toml: ") && e.contains("representativs"),
            "{e}"
        );
        assert!(!e.contains('\n'), "{e}");
    }
}
