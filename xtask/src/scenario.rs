//! The Table I scenarios of `fixtures/scenarios/*.toml`: robot, pose, desired stiffness, joint bounds and the
//! search settings, loaded into a [`Scenario`].

use std::path::Path;

use anyhow::Result;
use vsa_io::{ScenarioFile, SpatialCommand};
use vsa_kinematics::Chain;
use vsa_nullspace::StiffnessTask;

use crate::experiment::Mode;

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

/// Loads `fixtures/scenarios/<file>.toml` with the task-file parser every command uses
/// ([`vsa_io::ScenarioFile`]).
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
