//! The crate's one error type.

use thiserror::Error;

/// Everything that can go wrong in `vsa-kinematics`.
///
/// Every variant names what was wrong (file, link, joint, field, value) so that a user can fix their input
/// without reading our source. No function of this crate panics on bad input or returns NaN silently.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// The URDF file could not be read.
    #[error("cannot read URDF {source_name}: {message}")]
    Urdf {
        /// File name, or `<string>` when parsed from memory.
        source_name: String,
        /// What the operating system reported.
        message: String,
    },
    /// The input is not a URDF at all (not XML, no `<robot>`, no links: a xacro file, a mesh).
    #[error("cannot read URDF {source_name}: {reason}")]
    NotUrdf {
        /// File name, or `<string>` when parsed from memory.
        source_name: String,
        /// What the input looks like instead, with advice.
        reason: String,
    },
    /// An element of the URDF that is read (link, inertial, joint, origin, axis, limit, mimic) is
    /// malformed.
    #[error("URDF {source_name}, line {line}, {element}: {reason}")]
    UrdfElement {
        /// File name, or `<string>` when parsed from memory.
        source_name: String,
        /// Line of the element (1-based).
        line: u32,
        /// The element, e.g. `<limit> of joint 'j1'`.
        element: String,
        /// What is wrong, with the offending value.
        reason: String,
    },
    /// A link name was not found in the URDF.
    #[error("unknown {role} link '{link}' in URDF ({available})")]
    UnknownLink {
        /// `"base"` or `"tip"`.
        role: &'static str,
        /// The name that was asked for.
        link: String,
        /// `links: a, b, ...` (all of them) or, for a large model, the closest names by edit distance.
        available: String,
    },
    /// The base link is not an ancestor of the tip link.
    #[error(
        "no kinematic path from base link '{base}' to tip link '{tip}' (the base must be an ancestor of the tip)"
    )]
    NoPath {
        /// Base link name.
        base: String,
        /// Tip link name.
        tip: String,
    },
    /// The URDF tree is not well formed (cycle, several roots, a link with two parents).
    #[error("malformed kinematic tree: {reason}")]
    MalformedTree {
        /// What is wrong.
        reason: String,
    },
    /// A joint type on the path that a serial chain of 1-DoF joints cannot represent.
    #[error(
        "joint '{joint}' has unsupported type '{kind}': only revolute, continuous, prismatic and fixed joints are supported (a {kind} joint has more than one degree of freedom; model it as a series of 1-DoF joints)"
    )]
    UnsupportedJoint {
        /// Joint name.
        joint: String,
        /// The joint type as written in the URDF.
        kind: String,
    },
    /// A joint whose definition is invalid.
    #[error("invalid joint '{joint}': {reason}")]
    InvalidJoint {
        /// Joint name.
        joint: String,
        /// What is wrong, with the offending value.
        reason: String,
    },
    /// The chain has no movable joint.
    #[error("chain from '{base}' to '{tip}' has no movable joint")]
    EmptyChain {
        /// Base link name.
        base: String,
        /// Tip link name.
        tip: String,
    },
    /// A vector or matrix argument had the wrong size.
    #[error("wrong length of {what}: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Which argument.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// A non-finite number (NaN or infinity) in an input.
    #[error("non-finite value in {what}[{index}]: {value}")]
    NonFinite {
        /// Which argument.
        what: &'static str,
        /// Index of the first offending entry.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// An option or parameter out of its valid range.
    #[error("invalid value for {name}: {value} ({reason})")]
    InvalidParameter {
        /// Name of the option or parameter.
        name: &'static str,
        /// The given value.
        value: f64,
        /// The valid range or the reason.
        reason: &'static str,
    },
    /// A name (task space, twist direction) that is not one of the known ones.
    #[error("unknown {what} '{name}' (expected {expected})")]
    UnknownName {
        /// What kind of name.
        what: &'static str,
        /// The name given.
        name: String,
        /// The names that are known.
        expected: String,
    },
    /// Inverse kinematics or projection onto a pose did not converge.
    #[error(
        "inverse kinematics did not converge after {iterations} iterations ({reason}): residual position error {position_error:.3e} m, rotation error {rotation_error:.3e} rad"
    )]
    IkFailed {
        /// Remaining position error norm (m) at the best iterate.
        position_error: f64,
        /// Remaining rotation error angle (rad) at the best iterate.
        rotation_error: f64,
        /// Iterations used.
        iterations: usize,
        /// Why the solver stopped.
        reason: IkFailure,
    },
    /// The joint-space mass matrix is not positive definite (a joint that moves no mass).
    #[error("mass matrix not positive definite at joint '{joint}' (does it move any mass?)")]
    MassMatrixNotPositiveDefinite {
        /// The joint whose pivot failed.
        joint: String,
    },
    /// The singular value decomposition did not converge.
    #[error("singular value decomposition did not converge")]
    SvdFailed,
}

/// Why [`crate::solve_ik`] stopped without reaching its tolerances (carried by [`KinematicsError::IkFailed`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum IkFailure {
    /// `IkOptions::max_iterations` steps were taken.
    IterationLimit,
    /// The damping grew beyond 1e12: a singular posture or an unreachable target.
    DampingSaturated,
    /// The step became negligible (below 1e-15) without improving: a local minimum or the joint limits.
    NoProgress,
}

impl std::fmt::Display for IkFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            IkFailure::IterationLimit => "iteration limit reached",
            IkFailure::DampingSaturated => "damping saturated (singular or unreachable target)",
            IkFailure::NoProgress => "no further progress (local minimum or joint limits)",
        })
    }
}

/// Shorthand for `Result<T, KinematicsError>`.
pub type Result<T> = std::result::Result<T, KinematicsError>;

/// Checks that `v` has `expected` entries, all finite.
pub(crate) fn check_vector(what: &'static str, v: &[f64], expected: usize) -> Result<()> {
    if v.len() != expected {
        return Err(KinematicsError::DimensionMismatch {
            what,
            expected,
            got: v.len(),
        });
    }
    check_finite(what, v)
}

/// Checks that every entry of `v` is finite.
pub(crate) fn check_finite(what: &'static str, v: &[f64]) -> Result<()> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(KinematicsError::NonFinite {
            what,
            index,
            value: v[index],
        }),
        None => Ok(()),
    }
}
