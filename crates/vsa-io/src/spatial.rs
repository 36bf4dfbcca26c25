//! From a resolved [`Task`] to the posture search's task ([`StiffnessTask`]): the one place that checks that
//! a command working on the whole tool pose has a spatial (6 x 6) task, and that builds the search's task.

use vsa_kinematics::Pose;
use vsa_nullspace::StiffnessTask;

use crate::error::{IoError, Result};
use crate::resolve::{Task, missing_pose};

/// The commands that need a spatial (6 x 6) task, as [`IoError::NotSpatial`] names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum SpatialCommand {
    /// The posture search (`optimize`).
    Optimize,
    /// The 3-D view (`view`).
    View,
    /// The stiffness atlas (`atlas`).
    Atlas,
    /// Mount placement (`place`).
    Place,
    /// A reproduction scenario.
    Scenario,
}

impl std::fmt::Display for SpatialCommand {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SpatialCommand::Optimize => "optimize",
            SpatialCommand::View => "view",
            SpatialCommand::Atlas => "the atlas",
            SpatialCommand::Place => "placement",
            SpatialCommand::Scenario => "a scenario",
        })
    }
}

impl Task {
    /// Checks that the task is spatial (6 x 6), as `command` needs: else [`IoError::NotSpatial`].
    pub fn check_spatial(&self, command: SpatialCommand) -> Result<()> {
        match self.space.dim() {
            6 => Ok(()),
            dim => Err(IoError::NotSpatial {
                file: self.source.clone(),
                command,
                dim,
            }),
        }
    }

    /// The search's task at the file's `[pose]`, after [`Task::check_spatial`] (an error naming `[pose]` if
    /// the file has none).
    pub fn spatial(&self, command: SpatialCommand) -> Result<StiffnessTask> {
        self.check_spatial(command)?;
        let pose = self.pose.ok_or_else(|| missing_pose(&self.source))?;
        self.spatial_at(pose, command)
    }

    /// The search's task at `pose` instead of the file's (the tool pose of a given posture), after
    /// [`Task::check_spatial`].
    pub fn spatial_at(&self, pose: Pose, command: SpatialCommand) -> Result<StiffnessTask> {
        self.check_spatial(command)?;
        Ok(StiffnessTask {
            pose,
            stiffness: self.desired.clone(),
            frame: self.frame.stiffness_frame(),
            weights: self.weights.clone(),
            bounds: self.bounds.clone(),
        })
    }
}
