//! The task: a tool pose and a desired stiffness with its weights and joint bounds.

use vsa_kinematics::{Chain, Pose};
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};

use crate::error::{NullspaceError, Result};

/// The frame the desired stiffness is given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StiffnessFrame {
    /// Tool axes at the tool point.
    #[default]
    Tool,
    /// Base axes at the tool point.
    World,
}

/// What a posture search is asked: a tool pose and a desired stiffness with its weights and joint bounds.
#[derive(Debug, Clone)]
pub struct StiffnessTask {
    /// Desired tool pose (base frame).
    pub pose: Pose,
    /// Desired stiffness (6 x 6), in `frame`.
    pub stiffness: CartesianStiffness,
    /// Frame of `stiffness`.
    pub frame: StiffnessFrame,
    /// Weights of the Frobenius norm.
    pub weights: WeightMatrix,
    /// Joint stiffness bounds.
    pub bounds: JointStiffnessBounds,
}

impl StiffnessTask {
    /// Checks that the task fits `chain` (one stiffness bound per joint).
    pub fn check(&self, chain: &Chain) -> Result<()> {
        if self.bounds.len() != chain.dof() {
            return Err(NullspaceError::Stiffness(
                vsa_stiffness::StiffnessError::DimensionMismatch {
                    what: "joint stiffness bounds (one per joint)",
                    expected: chain.dof().to_string(),
                    got: self.bounds.len().to_string(),
                },
            ));
        }
        Ok(())
    }
}
