//! The crate's one error type.

use nalgebra::{DMatrix, Vector6};
use thiserror::Error;

/// Everything that can go wrong in `vsa-stiffness`. Every variant names what was wrong and carries the
/// offending values; no function of this crate panics on bad input or returns NaN silently.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum StiffnessError {
    /// A matrix or vector had the wrong size.
    #[error("wrong size of {what}: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Which argument.
        what: &'static str,
        /// Expected size.
        expected: String,
        /// Given size.
        got: String,
    },
    /// A NaN or infinity in an input.
    #[error("non-finite value in {what} at index {index}: {value}")]
    NonFinite {
        /// Which argument.
        what: &'static str,
        /// Column-major index of the first offending entry.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A stiffness matrix that should be symmetric is not.
    #[error(
        "{what} is not symmetric: |K - K^T| = {asymmetry:.3e} at ({row}, {col}) exceeds {tolerance:.3e}"
    )]
    NotSymmetric {
        /// Which matrix.
        what: &'static str,
        /// Largest absolute difference `|K[r, c] - K[c, r]|`.
        asymmetry: f64,
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
        /// The tolerance used (relative to the largest entry).
        tolerance: f64,
    },
    /// A stiffness matrix that should be positive definite is not.
    #[error("{what} is not positive definite (smallest eigenvalue {min_eigenvalue:.6e})")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// The Jacobian lost rank: the Cartesian stiffness is unbounded in some direction (eq. 4 needs full row
    /// rank).
    #[error("Jacobian is rank deficient (rank {rank} < {m}); singular values {singular_values:?}")]
    RankDeficient {
        /// Numerical rank.
        rank: usize,
        /// Task dimension.
        m: usize,
        /// All singular values, descending.
        singular_values: Vec<f64>,
    },
    /// Fewer joints are compliant than the task has dimensions (the others are declared rigid): the Cartesian
    /// stiffness is unbounded in some direction for every joint stiffness, whatever the rank of the Jacobian.
    #[error("{}", too_few_compliant(*compliant, *joints, *m))]
    TooFewCompliantJoints {
        /// Number of compliant (not rigid) joints.
        compliant: usize,
        /// Number of joints (compliant and rigid).
        joints: usize,
        /// Task dimension.
        m: usize,
    },
    /// Joint stiffness bounds that describe no spring.
    #[error(
        "invalid stiffness bounds for joint {joint}: k_min = {k_min}, k_max = {k_max} ({reason})"
    )]
    InvalidBounds {
        /// Joint index.
        joint: usize,
        /// Lower bound.
        k_min: f64,
        /// Upper bound.
        k_max: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// A joint stiffness that is not a spring (zero, negative or non-finite).
    #[error("joint stiffness k[{joint}] = {value} is not positive and finite")]
    InvalidJointStiffness {
        /// Joint index.
        joint: usize,
        /// The value.
        value: f64,
    },
    /// A weight matrix entry that is not positive and finite.
    #[error("weight G[{row}, {col}] = {value} must be positive and finite")]
    InvalidWeight {
        /// Row.
        row: usize,
        /// Column.
        col: usize,
        /// Value.
        value: f64,
    },
}

/// Shorthand for `Result<T, StiffnessError>`.
pub type Result<T> = std::result::Result<T, StiffnessError>;

pub(crate) fn check_finite(what: &'static str, v: &[f64]) -> Result<()> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(StiffnessError::NonFinite {
            what,
            index,
            value: v[index],
        }),
        None => Ok(()),
    }
}

pub(crate) fn shape(r: usize, c: usize) -> String {
    format!("{r}x{c}")
}

/// A Jacobian whose smallest singular value is at most this fraction of its largest is singular for the
/// stiffness maps (the same tolerance as the rank test of `vsa analyze`).
pub(crate) const NEAR_SINGULAR: f64 = 1e-9;

/// The singular values (descending) of the m x n Jacobian with columns `cols` (zero-padded to 6 entries).
/// Allocates (an SVD): only for reporting and for the rare near-singular path.
fn singular_values<'a>(cols: impl Iterator<Item = &'a Vector6<f64>>, m: usize) -> Vec<f64> {
    let cols: Vec<&Vector6<f64>> = cols.collect();
    let j = DMatrix::from_fn(m, cols.len(), |r, c| cols[c][r]);
    j.svd(false, false)
        .singular_values
        .iter()
        .copied()
        .collect()
}

/// Whether the m x n Jacobian with columns `cols` has fewer than m singular values above [`NEAR_SINGULAR`]
/// of the largest.
pub(crate) fn near_singular<'a>(cols: impl Iterator<Item = &'a Vector6<f64>>, m: usize) -> bool {
    let sv = singular_values(cols, m);
    let smax = sv.iter().cloned().fold(0.0, f64::max);
    sv.iter().filter(|&&s| s > NEAR_SINGULAR * smax).count() < m
}

/// The [`StiffnessError::RankDeficient`] of the m x n Jacobian with columns `cols` (zero-padded to 6 entries):
/// its singular values (descending) and the numerical rank (those above [`NEAR_SINGULAR`] of the largest).
/// Allocates (an SVD): only for reporting.
pub(crate) fn rank_deficient(cols: &[Vector6<f64>], m: usize) -> StiffnessError {
    let singular_values = singular_values(cols.iter(), m);
    let smax = singular_values.iter().cloned().fold(0.0, f64::max);
    StiffnessError::RankDeficient {
        rank: singular_values
            .iter()
            .filter(|&&s| s > NEAR_SINGULAR * smax)
            .count(),
        m,
        singular_values,
    }
}

/// The message of [`StiffnessError::TooFewCompliantJoints`]: a chain with too few joints needs a smaller task
/// space; one with joints declared rigid can also declare fewer.
fn too_few_compliant(compliant: usize, joints: usize, m: usize) -> String {
    if compliant == joints {
        format!(
            "the chain has {joints} joint(s) for a task of dimension {m}: at least {m} joints must have a \
             spring; use a task space of at most {joints} directions"
        )
    } else {
        format!(
            "only {compliant} of the {joints} joints are compliant ({} declared rigid) for a task of \
             dimension {m}: at least {m} joints must have a spring; declare fewer joints rigid or use a \
             smaller task space",
            joints - compliant
        )
    }
}
