//! # vsa-stiffness
//!
//! Stiffness algebra for robots with passively compliant, uncoupled joints (Albu-Schäffer et al., "Soft
//! Robotics: What Cartesian Stiffness Can We Obtain With Passively Compliant, Uncoupled Joints?", IROS 2004).
//! It works on task Jacobians only and never sees a URDF.
//!
//! Implemented so far:
//! - validated types: [`CartesianStiffness`] (symmetric positive definite, blocks of eq. 8, the desired
//!   stiffness of eq. 9 via [`CartesianStiffness::from_principal_axes`], frame rotation), [`principal_axes`],
//!   [`JointStiffnessBounds`], [`WeightMatrix`] with the paper's eq. (17) preset and the weighted Frobenius
//!   norm;
//! - the maps: eq. (2) [`joint_stiffness`], eq. (1) [`joint_stiffness_displaced`], the conservative
//!   congruence under load [`joint_stiffness_under_load`], eq. (3) [`cartesian_compliance`], eq. (4)
//!   [`cartesian_stiffness`] (rank loss is an error carrying the singular values) and eq. (5)
//!   [`cartesian_stiffness_pseudoinverse`] with the `A = K_J` metric and the Moore-Penrose variant.
//!
//! Planned (issue 3): the error vector of eq. (11), the best bounded joint stiffness (eq. 12 done right: exact
//! least squares for n = m, compliance-space fit, bounded stiffness-space optimum with multi-start) and the
//! 2-DoF finger analysis.
//!
//! ```
//! use nalgebra::DMatrix;
//! use vsa_stiffness::{cartesian_stiffness, joint_stiffness};
//! // A planar 2-link finger (unit links) at q = (0, pi/2): J for the x-y task.
//! let j = DMatrix::from_row_slice(2, 2, &[-1.0, -1.0, 1.0, 0.0]);
//! let k_c = cartesian_stiffness(&j, &[100.0, 50.0])?;
//! // For n = m, eq. (2) inverts eq. (4).
//! let k_j = joint_stiffness(&j, &k_c)?;
//! assert!((k_j[(0, 0)] - 100.0).abs() < 1e-9 && (k_j[(1, 1)] - 50.0).abs() < 1e-9 && k_j[(0, 1)].abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod boxls;
mod dense;
mod dof;
mod error;
mod finger;
mod maps;
mod measures;
mod solve;
mod types;

pub use dof::{LocalRank, StiffnessDofCount, local_stiffness_rank, stiffness_dof_count};
pub use error::{Result, StiffnessError};
pub use finger::{FingerStiffness, finger_jacobian, finger_stiffness, planar_principal};
pub use maps::{
    PseudoinverseMetric, cartesian_compliance, cartesian_stiffness,
    cartesian_stiffness_pseudoinverse, jacobian_transpose_derivative_times, joint_stiffness,
    joint_stiffness_displaced, joint_stiffness_under_load,
};
pub use measures::{
    AXIS_SEPARATION, AxisDefinition, AxisError, ErrorVector, axis_error, error_vector,
    relative_eigenvalue_error,
};
pub use solve::{
    BoundState, MethodUsed, SolveMethod, SolveOptions, StiffnessSolution, StiffnessSolver,
    StopReason, TrackingSolver, diagonal_baseline, unconstrained_linear,
};
pub use types::{
    CartesianStiffness, JointStiffnessBounds, PrincipalAxes, SYMMETRY_TOLERANCE, StiffnessBlocks,
    WeightMatrix, principal_axes,
};
