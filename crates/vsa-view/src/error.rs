//! The crate's one error type.

use thiserror::Error;

/// Everything that can go wrong while building a scene or a page.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ViewError {
    /// A kinematics failure (wrong number of joint values, ...).
    #[error(transparent)]
    Kinematics(#[from] vsa_kinematics::KinematicsError),
    /// A stiffness failure (singular posture, ...).
    #[error(transparent)]
    Stiffness(#[from] vsa_stiffness::StiffnessError),
    /// A posture-search failure (self-motion sweep, ...).
    #[error(transparent)]
    Nullspace(#[from] vsa_nullspace::NullspaceError),
    /// An input that does not fit the chain or the task.
    #[error("{what}: {reason}")]
    InvalidInput {
        /// What was wrong.
        what: &'static str,
        /// Why, with the values.
        reason: String,
    },
    /// A scene that cannot be written or read as JSON.
    #[error("scene JSON: {0}")]
    Json(String),
    /// The vendored three.js files do not have the expected shape (see `vendor/three/README.md`).
    #[error("vendored {file}: {reason}")]
    Vendor {
        /// The file.
        file: &'static str,
        /// What was not found.
        reason: &'static str,
    },
}

/// `Result` with [`ViewError`].
pub type Result<T> = std::result::Result<T, ViewError>;
