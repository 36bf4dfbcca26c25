//! The Table I scenarios of `fixtures/scenarios/*.toml`: robot, pose, desired stiffness, joint bounds and the
//! search settings, loaded into a [`Scenario`].

use std::path::Path;

use anyhow::{Context as _, Result, anyhow};
use nalgebra::Rotation3;
use serde::Deserialize;
use vsa_kinematics::{Chain, Pose};
use vsa_nullspace::{StiffnessFrame, StiffnessTask};
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};

use crate::experiment::Mode;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: String,
    robot: String,
    tip: String,
    pose: PoseSpec,
    stiffness: StiffSpec,
    joints: JointSpec,
    search: SearchSpec,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseSpec {
    position: [f64; 3],
    rotation_rpy_deg: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StiffSpec {
    frame: String,
    axes_rpy_deg: [f64; 3],
    translational: [f64; 3],
    rotational: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JointSpec {
    k_min: f64,
    k_max: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SearchSpec {
    representatives: usize,
    quick_representatives: usize,
    seed: u64,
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

fn rpy(r: [f64; 3]) -> Rotation3<f64> {
    Rotation3::from_euler_angles(r[0].to_radians(), r[1].to_radians(), r[2].to_radians())
}

/// Loads `fixtures/scenarios/<file>.toml`.
pub fn load(root: &Path, file: &str, mode: Mode) -> Result<Scenario> {
    let path = root.join("fixtures/scenarios").join(format!("{file}.toml"));
    let text =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let s: ScenarioFile =
        toml::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
    let chain = Chain::from_urdf_file(root.join(&s.robot), None, &s.tip)?;
    let pose = Pose::from_parts(
        nalgebra::Translation3::from(nalgebra::Vector3::from(s.pose.position)),
        rpy(s.pose.rotation_rpy_deg),
    );
    let stiffness = CartesianStiffness::from_principal_axes(
        &rpy(s.stiffness.axes_rpy_deg),
        s.stiffness.translational,
        s.stiffness.rotational,
    )?;
    let frame = match s.stiffness.frame.as_str() {
        "tool" => StiffnessFrame::Tool,
        "world" => StiffnessFrame::World,
        other => return Err(anyhow!("{}: unknown frame '{other}'", path.display())),
    };
    let bounds = JointStiffnessBounds::uniform(chain.dof(), s.joints.k_min, s.joints.k_max)?;
    Ok(Scenario {
        name: s.name,
        file: format!("fixtures/scenarios/{file}.toml"),
        robot: s.robot.clone(),
        tip: s.tip.clone(),
        task: StiffnessTask {
            pose,
            stiffness,
            frame,
            weights: WeightMatrix::paper_eq17(),
            bounds,
        },
        chain,
        representatives: mode.pick(s.search.representatives, s.search.quick_representatives),
        seed: s.search.seed,
    })
}
