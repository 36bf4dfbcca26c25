//! The best joint stiffness at a fixed posture: eq. (12) of the paper, done right.
//!
//! Problem: `min_k ||K_C(k) - K_CD||_G` subject to `k_min <= k <= k_max` (rigid joints excluded), with
//! `K_C(k) = (J diag(1/k) J^T)^-1` (eq. 4).
//!
//! - `n = m`: `K_C = sum_i k_i w_i w_i^T` (`w_i` the columns of `J^-T`) is linear in `k`, the problem is a
//!   convex bounded linear least squares, solved exactly by an active-set method ([`MethodUsed::ExactLinear`]).
//! - `n > m`: `K_C` is not linear in `k` but `C_C = sum_i c_i J_i J_i^T` is linear in the compliances
//!   `c = 1/k`. The compliance-space fit (bounded, exact in compliance space) is a fast approximation and the
//!   starting point; the true objective is minimised in stiffness space by a projected Levenberg-Marquardt
//!   method on `u = ln k` with an active set and the analytic derivative
//!   `dK_C/dk_i = K_C J_i J_i^T K_C / k_i^2` ([`MethodUsed::Local`]). The objective is not convex, so the
//!   default ([`MethodUsed::Global`]) runs several starts (compliance fit, exact solves on m-joint subsets
//!   with the others stiff, seeded log-uniform random starts) and keeps the best.
//!
//! All buffers live in a [`StiffnessSolver`], one small workspace per concern: the prepared problem
//! (`problem.rs`), one evaluation of `K_C` and its derivatives (`eval.rs`), the local solve (`local.rs`), the
//! linear fits (`fit.rs`) and the global mode's records (`global.rs`). After the first call with a given
//! (m, n) no mode allocates, for every task dimension 1 <= m <= 6 (except to build an error).

mod baselines;
mod eval;
mod fit;
mod global;
mod local;
mod problem;
mod solver;
mod tracking;

use nalgebra::DMatrix;

pub use baselines::{diagonal_baseline, unconstrained_linear};
pub use solver::{StiffnessSolver, WarmStart};
pub use tracking::TrackingSolver;

use crate::measures::ErrorVector;

/// Which algorithm [`StiffnessSolver::solve`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolveMethod {
    /// `ExactLinear` for n = m, `Global` for n > m.
    #[default]
    Auto,
    /// The exact bounded linear least squares (n = m only).
    ExactLinear,
    /// The bounded compliance-space fit only (a fast approximation).
    ComplianceFit,
    /// One stiffness-space solve started from the compliance fit.
    Local,
    /// Several stiffness-space solves from different starts; the best is kept.
    Global,
}

/// The algorithm that produced a solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MethodUsed {
    /// Exact bounded linear least squares (n = m).
    ExactLinear,
    /// Bounded fit in compliance space (approximate for n > m).
    ComplianceFit,
    /// One projected Levenberg-Marquardt solve in stiffness space.
    Local,
    /// Best of several stiffness-space solves.
    Global,
    /// A warm-started stiffness-space solve.
    Warm,
}

/// Why the solver stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// A direct method finished (exact linear, compliance fit).
    Exact,
    /// The projected gradient (KKT residual) fell below the tolerance.
    Converged,
    /// No further decrease of the objective was possible at machine precision.
    Stalled,
    /// The iteration cap was reached.
    MaxIterations,
}

/// The state of one joint at the solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundState {
    /// Strictly inside its bounds.
    Free,
    /// At `k_min`.
    Lower,
    /// At `k_max`.
    Upper,
    /// Declared rigid (no spring).
    Rigid,
}

/// The Hessian model of the stiffness-space (Levenberg-Marquardt) steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HessianModel {
    /// The full Hessian (Gauss-Newton plus the second-order term) when it is positive definite on the free
    /// joints, else the Gauss-Newton matrix for that step: quadratic convergence near a minimum even with a
    /// non-zero residual.
    #[default]
    Full,
    /// Always the Gauss-Newton matrix `J_r^T J_r` (linear convergence when the residual is not zero).
    GaussNewton,
}

/// Options of [`StiffnessSolver::solve`], with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    /// Algorithm (default [`SolveMethod::Auto`]).
    pub method: SolveMethod,
    /// Number of starts of the global mode; 0 (the default) means automatic, `8 + 2 (n - m)` (10 for a 7-DoF
    /// arm, 16 for 10 DoF): the compliance fit, up to 3 exact subset solves, the rest log-uniform random.
    pub starts: usize,
    /// Seed of the random starts (default 0). The result is a deterministic function of the inputs and seed.
    pub seed: u64,
    /// Iteration cap of the final (polishing) stiffness-space solve (default 200).
    pub max_iterations: usize,
    /// Iterations every global start gets before the most promising half is continued (default 15).
    pub probe_iterations: usize,
    /// Iteration cap of each continued global start before the best is polished (default 30).
    pub start_iterations: usize,
    /// Stop when the projected gradient in log-stiffness, relative to `max(||K_CD||_G^2, objective^2)`, is
    /// below this
    /// (default 1e-10).
    pub kkt_tolerance: f64,
    /// Compute the error vector of eq. (11) for the solution (default true; two 3 x 3 eigen-decompositions,
    /// about 3 us; hot loops that only need the objective turn it off).
    pub error_vector: bool,
    /// The Hessian model of the stiffness-space steps (default [`HessianModel::Full`]).
    pub hessian: HessianModel,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            method: SolveMethod::Auto,
            starts: 0,
            seed: 0,
            max_iterations: 200,
            probe_iterations: 15,
            start_iterations: 30,
            kkt_tolerance: 1e-10,
            error_vector: true,
            hessian: HessianModel::Full,
        }
    }
}

/// A best joint stiffness and how it was obtained.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessSolution {
    /// Joint stiffnesses (N/m or Nm/rad); rigid joints report `+inf`.
    pub k: Vec<f64>,
    /// The weighted Frobenius error `||K_C(k) - K_CD||_G`.
    pub objective: f64,
    /// The obtained Cartesian stiffness `K_C(k)` (m x m).
    pub cartesian: DMatrix<f64>,
    /// Which bound each joint sits on.
    pub bounds: Vec<BoundState>,
    /// The algorithm used.
    pub method: MethodUsed,
    /// Iterations (summed over starts).
    pub iterations: usize,
    /// Evaluations of `K_C(k)` (summed over starts).
    pub evaluations: usize,
    /// Number of starts (1 unless global).
    pub starts: usize,
    /// Why the (final) solve stopped.
    pub stop: StopReason,
    /// Projected gradient in log-stiffness relative to `max(||K_CD||_G^2, objective^2)` at the solution.
    pub kkt_residual: f64,
    /// The error vector of eq. (11) of the obtained against the desired stiffness (m = 6 only).
    pub errors: Option<ErrorVector>,
}

impl StiffnessSolution {
    /// The same as [`StiffnessSolution::default`].
    #[deprecated(note = "use `StiffnessSolution::default()`")]
    pub fn empty() -> Self {
        Self::default()
    }
}

impl Default for StiffnessSolution {
    /// A placeholder (no joints, infinite objective) to be filled by [`StiffnessSolver::solve_into`].
    fn default() -> Self {
        StiffnessSolution {
            k: Vec::new(),
            objective: f64::INFINITY,
            cartesian: DMatrix::zeros(0, 0),
            bounds: Vec::new(),
            method: MethodUsed::Local,
            iterations: 0,
            evaluations: 0,
            starts: 0,
            stop: StopReason::MaxIterations,
            kkt_residual: f64::INFINITY,
            errors: None,
        }
    }
}
