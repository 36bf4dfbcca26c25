//! # vsa-stiffness
//!
//! Stiffness algebra for robots with passively compliant, uncoupled joints (Albu-Schäffer et al., "Soft
//! Robotics: What Cartesian Stiffness Can We Obtain With Passively Compliant, Uncoupled Joints?", IROS 2004).
//! It works on task Jacobians only and never sees a URDF.
//!
//! A tour:
//! - validated types: [`CartesianStiffness`] (symmetric positive definite, blocks of eq. 8, the desired
//!   stiffness of eq. 9 via [`CartesianStiffness::from_principal_axes`], frame rotation), [`principal_axes`],
//!   [`JointStiffnessBounds`], [`WeightMatrix`] with the paper's eq. (17) preset and the weighted Frobenius
//!   norm;
//! - the maps: eq. (2) [`joint_stiffness`], eq. (1) [`joint_stiffness_displaced`], the conservative
//!   congruence under load [`joint_stiffness_under_load`], eq. (3) [`cartesian_compliance`], eq. (4)
//!   [`cartesian_stiffness`] (rank loss is an error carrying the singular values) and eq. (5)
//!   [`cartesian_stiffness_pseudoinverse`] with the `A = K_J` metric and the Moore-Penrose variant;
//! - the error vector of eq. (11): [`error_vector`], [`axis_error`], [`relative_eigenvalue_error`];
//! - the best bounded joint stiffness (eq. 12 done right), [`StiffnessSolver`]: the exact bounded least
//!   squares for n = m, the compliance-space fit, the bounded stiffness-space optimum (local, multi-start
//!   global, warm re-solve; [`SolveOptions`], [`HessianModel`]) and [`TrackingSolver`] for a moving problem;
//!   the baselines [`diagonal_baseline`] and [`unconstrained_linear`]. Every mode allocates nothing once the
//!   solver has seen the problem's (m, n), for every task dimension 1 <= m <= 6;
//! - the 2-DoF finger of section III.A ([`finger_jacobian`], [`finger_stiffness`], [`planar_principal`]) and
//!   the count of realisable stiffness degrees of freedom of section III.B.2 ([`stiffness_dof_count`],
//!   [`local_stiffness_rank`]).
//!
//! The `examples/best_stiffness.rs` example solves eq. (12) for the LWR4 fixture
//! (`cargo run -p vsa-stiffness --example best_stiffness`).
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
    BoundState, HessianModel, MethodUsed, SolveMethod, SolveOptions, StiffnessSolution,
    StiffnessSolver, StopReason, TrackingSolver, WarmStart, diagonal_baseline,
    unconstrained_linear,
};
pub use types::{
    CartesianStiffness, JointStiffnessBounds, PrincipalAxes, SYMMETRY_TOLERANCE, StiffnessBlocks,
    WeightMatrix, principal_axes,
};
