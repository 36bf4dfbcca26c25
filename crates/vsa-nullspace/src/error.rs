//! The crate's one error type.

use thiserror::Error;

/// Everything that can go wrong in `vsa-nullspace`.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum NullspaceError {
    /// A kinematics failure (IK did not converge, wrong lengths, ...), with its own message.
    #[error(transparent)]
    Kinematics(#[from] vsa_kinematics::KinematicsError),
    /// A stiffness failure (singular posture, invalid bounds, ...).
    #[error(transparent)]
    Stiffness(#[from] vsa_stiffness::StiffnessError),
    /// A configuration outside the joint limits where one inside is required.
    #[error(
        "configuration violates the limit of joint '{joint}': {value} not in [{lower}, {upper}]"
    )]
    OutsideLimits {
        /// Joint name.
        joint: String,
        /// Its value.
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// An option out of range.
    #[error("invalid option {name} = {value}: {reason}")]
    InvalidOption {
        /// Option name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The valid range.
        reason: &'static str,
    },
    /// No sample of the self-motion manifold could be found.
    #[error(
        "no configuration reaches the pose within the joint limits ({tries} IK attempts; last residual {position_error:.3e} m, {rotation_error:.3e} rad)"
    )]
    Unreachable {
        /// IK attempts.
        tries: usize,
        /// Residual position error of the last attempt.
        position_error: f64,
        /// Residual rotation error of the last attempt.
        rotation_error: f64,
    },
}

/// Shorthand for `Result<T, NullspaceError>`.
pub type Result<T> = std::result::Result<T, NullspaceError>;

impl NullspaceError {
    /// Whether this is the stiffness solver's refusal of a singular posture (a trial point of a search that
    /// lands there is rejected rather than ending the search).
    pub(crate) fn is_singular_posture(&self) -> bool {
        matches!(
            self,
            NullspaceError::Stiffness(vsa_stiffness::StiffnessError::RankDeficient { .. })
        )
    }
}
