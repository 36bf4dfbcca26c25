//! What goes in (a tool point) and what comes out (a point's outcome) of an atlas.

use nalgebra::{Rotation3, Translation3};
use vsa_kinematics::Pose;
use vsa_stiffness::ErrorVector;

use crate::error::{AtlasError, Result};

/// A tool position (m, base frame) with an optional orientation; without one, the orientation of the task's
/// pose is used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolPoint {
    /// Tool position (m, base frame).
    pub position: [f64; 3],
    /// Tool orientation (its columns are the tool axes in base coordinates); `None`: the task's.
    pub rotation: Option<Rotation3<f64>>,
}

impl From<[f64; 3]> for ToolPoint {
    /// A position with the task's orientation.
    fn from(position: [f64; 3]) -> Self {
        ToolPoint {
            position,
            rotation: None,
        }
    }
}

impl ToolPoint {
    /// The tool pose of this point, with `default` as the orientation when the point has none.
    pub fn pose(&self, default: &Rotation3<f64>) -> Pose {
        let [x, y, z] = self.position;
        Pose::from_parts(
            Translation3::new(x, y, z),
            self.rotation.unwrap_or(*default),
        )
    }

    /// Errors if a coordinate or a rotation entry is not finite (`index` names the point).
    pub(crate) fn check(&self, index: usize) -> Result<()> {
        for (field, value) in ["x", "y", "z"].into_iter().zip(self.position) {
            if !value.is_finite() {
                return Err(AtlasError::NonFinite {
                    what: "tool point",
                    index,
                    field,
                    value,
                });
            }
        }
        if let Some(bad) = self
            .rotation
            .and_then(|r| r.matrix().iter().copied().find(|v| !v.is_finite()))
        {
            return Err(AtlasError::NonFinite {
                what: "tool point",
                index,
                field: "rotation",
                value: bad,
            });
        }
        Ok(())
    }
}

/// Where the best posture of a point came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Origin {
    /// The point's own search (its representatives of the self-motion manifold).
    Representatives,
    /// A local search warm-started from the converged posture of another point of the same block
    /// (continuation), `offset` points away in the input (negative: an earlier point). Relative, so that it
    /// is the same whichever part of the input was computed.
    Neighbour {
        /// The neighbour's index minus the point's index.
        offset: isize,
    },
}

/// The best posture and stiffness found for a reachable point.
#[derive(Debug, Clone, PartialEq)]
pub struct PointSolution {
    /// The posture (on the pose within the joint limits, rad or m).
    pub q: Vec<f64>,
    /// The joint stiffness there.
    pub k: Vec<f64>,
    /// `B = ||K_C - K_CD||_G`.
    pub objective: f64,
    /// `B / ||K_CD||_G`: the objective relative to the desired stiffness (0 is exact).
    pub relative_objective: f64,
    /// The five errors of eq. (11) (`None` when they cannot be formed, e.g. a stiffness that is singular in
    /// some direction).
    pub errors: Option<ErrorVector>,
    /// Position residual of the posture against the pose (m).
    pub position_error: f64,
    /// Rotation residual of the posture against the pose (rad).
    pub rotation_error: f64,
    /// Distinct local minima among the searches of this point that converged (its own and the continuation
    /// ones): groups of `B` values more than [`vsa_nullspace::Confidence::TOLERANCE`] (relative) apart.
    /// 1 means every converged search agreed.
    pub minima: usize,
    /// `(max B - min B) / ||K_CD||_G` over those converged searches: 0 when they agree, large where the
    /// answer depends on the start.
    pub spread: f64,
    /// Searches of this point that converged.
    pub converged_searches: usize,
    /// Where the best posture came from.
    pub origin: Origin,
}

/// Why a point has no solution: no configuration within the joint limits reaches its pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unreached {
    /// IK attempts made.
    pub tries: usize,
    /// Position residual of the last attempt (m).
    pub position_error: f64,
    /// Rotation residual of the last attempt (rad).
    pub rotation_error: f64,
}

/// The outcome of one point.
#[derive(Debug, Clone, PartialEq)]
pub enum PointOutcome {
    /// The pose is reachable: the best posture and stiffness found.
    Reachable(PointSolution),
    /// No IK attempt reached the pose within the joint limits.
    Unreachable(Unreached),
}

impl PointOutcome {
    /// The solution of a reachable point.
    pub fn solution(&self) -> Option<&PointSolution> {
        match self {
            PointOutcome::Reachable(s) => Some(s),
            PointOutcome::Unreachable(_) => None,
        }
    }

    /// `B / ||K_CD||_G` of a reachable point.
    pub fn relative_objective(&self) -> Option<f64> {
        self.solution().map(|s| s.relative_objective)
    }

    /// The IK residual (position m, rotation rad): of the best posture when reachable, of the last attempt
    /// otherwise.
    pub fn residual(&self) -> (f64, f64) {
        match self {
            PointOutcome::Reachable(s) => (s.position_error, s.rotation_error),
            PointOutcome::Unreachable(u) => (u.position_error, u.rotation_error),
        }
    }
}
