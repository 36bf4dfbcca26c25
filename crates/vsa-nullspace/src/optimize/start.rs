//! A start posture of the user's own ([`OptimizeOptions::q0`]): projected onto the pose and searched from
//! like the representatives, or dropped when the projection does not reach the pose (a posture far from the
//! self-motion manifold), so that the search still runs from its own samples.

use vsa_kinematics::{Chain, KinematicsError};

use super::OptimizeOptions;
use crate::error::{NullspaceError, Result};
use crate::task::StiffnessTask;

/// What became of [`OptimizeOptions::q0`] in [`super::optimize`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StartPosture {
    /// No `q0` was given.
    NotGiven,
    /// `q0`, projected onto the pose, is the first sample (and so the first representative).
    Used,
    /// The projection from `q0` did not reach the pose: the search ran from its own samples only.
    NotReached {
        /// Position error (m) where the projection stopped.
        position_error: f64,
        /// Rotation error (rad) where the projection stopped.
        rotation_error: f64,
    },
}

/// `q0` projected onto the pose, if given (checked against the chain and the limits), as the first
/// sample; none if the projection does not reach the pose.
pub(super) fn start_sample(
    chain: &Chain,
    task: &StiffnessTask,
    options: &OptimizeOptions,
) -> Result<Vec<Vec<f64>>> {
    Ok(project(chain, task, options)?.0.into_iter().collect())
}

/// `q0` on the pose (`None` without `q0` or when the projection does not reach the pose) and what became
/// of it. A `q0` of the wrong length or outside the limits is an error.
fn project(
    chain: &Chain,
    task: &StiffnessTask,
    options: &OptimizeOptions,
) -> Result<(Option<Vec<f64>>, StartPosture)> {
    let Some(q0) = &options.q0 else {
        return Ok((None, StartPosture::NotGiven));
    };
    if q0.len() != chain.dof() {
        return Err(NullspaceError::Kinematics(
            KinematicsError::DimensionMismatch {
                what: "q0",
                expected: chain.dof(),
                got: q0.len(),
            },
        ));
    }
    let mut data = chain.new_data();
    let projection = options.method.projection();
    match crate::search::start_on_pose(chain, &mut data, &task.pose, q0, projection) {
        Ok(q) => Ok((Some(q), StartPosture::Used)),
        Err(NullspaceError::Kinematics(KinematicsError::IkFailed {
            position_error,
            rotation_error,
            ..
        })) => Ok((
            None,
            StartPosture::NotReached {
                position_error,
                rotation_error,
            },
        )),
        Err(e) => Err(e),
    }
}

impl StartPosture {
    /// What [`super::optimize`] does with `options.q0` (the projection is run once more to say so: one
    /// IK, against the thousands of the search).
    pub(super) fn of(
        chain: &Chain,
        task: &StiffnessTask,
        options: &OptimizeOptions,
    ) -> Result<Self> {
        Ok(project(chain, task, options)?.1)
    }

    /// The warning to show a user who gave `q0` as `what` (`--q0`) when it was dropped, else `None`.
    pub fn warning(&self, what: &str) -> Option<String> {
        match self {
            StartPosture::NotGiven | StartPosture::Used => None,
            StartPosture::NotReached {
                position_error,
                rotation_error,
            } => Some(format!(
                "{what}: the projection onto the pose from it stopped {position_error:.3e} m / \
                 {rotation_error:.3e} rad away, so it is not among the starts; the search ran from its \
                 own samples of the self-motion manifold"
            )),
        }
    }
}
