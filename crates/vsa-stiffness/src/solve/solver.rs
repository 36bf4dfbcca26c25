//! [`StiffnessSolver`]: the workspaces of one (m, n), the dispatch to the algorithms and the filling of the
//! solution.

use nalgebra::{DMatrix, Matrix3};

use super::eval::Evaluation;
use super::fit::{FitSpace, LinearFits};
use super::global::GlobalWorkspace;
use super::local::{LAMBDA_COLD, LAMBDA_WARM, LmWorkspace, LocalSettings};
use super::problem::Problem;
use super::{BoundState, MethodUsed, SolveMethod, SolveOptions, StiffnessSolution, StopReason};
use crate::error::{Result, StiffnessError, shape};
use crate::measures::ErrorVector;
use crate::types::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};

/// Where [`StiffnessSolver::solve_warm_into`] starts and how it iterates.
#[derive(Debug, Clone, Copy)]
pub struct WarmStart<'a> {
    /// The joint stiffness to start from (n values, > 0; ignored for rigid joints).
    pub k0: &'a [f64],
    /// Iteration limits, tolerance, Hessian model and whether to compute the error vector (the method and
    /// the global-search fields are not used).
    pub options: &'a SolveOptions,
}

/// Reusable solver state for one (m, n). See the module documentation for the algorithms.
///
/// ```
/// use nalgebra::DMatrix;
/// use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, SolveOptions, StiffnessSolver, WeightMatrix, cartesian_stiffness};
/// // A redundant planar task: 2 x 3 Jacobian; a target realisable by k* = (50, 80, 20).
/// let j = DMatrix::from_row_slice(2, 3, &[1.0, 0.4, -0.3, 0.2, 1.0, 0.8]);
/// let target = cartesian_stiffness(&j, &[50.0, 80.0, 20.0])?;
/// let bounds = JointStiffnessBounds::uniform(3, 1.0, 1000.0)?;
/// let mut solver = StiffnessSolver::new();
/// let sol = solver.solve(&j, &target, &WeightMatrix::uniform(2), &bounds, &SolveOptions::default())?;
/// assert!(sol.objective < 1e-6 * target.matrix().norm());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct StiffnessSolver {
    /// The prepared problem of the current solve.
    pub(super) problem: Problem,
    /// `K_C`, residuals and derivatives at the last evaluated point.
    pub(super) eval: Evaluation,
    /// The current point in log-stiffness `u = ln k` (n; `+inf` for rigid joints).
    pub(super) u: Vec<f64>,
    /// The local Levenberg-Marquardt workspace.
    pub(super) lm: LmWorkspace,
    /// The linear-fit workspace.
    pub(super) fits: LinearFits,
    /// The global mode's records.
    pub(super) global: GlobalWorkspace,
}

/// How a solution was obtained (the counts a [`StiffnessSolution`] reports besides the evaluations).
#[derive(Debug, Clone, Copy)]
pub(super) struct Report {
    /// The algorithm.
    pub(super) method: MethodUsed,
    /// Iterations, summed over starts.
    pub(super) iterations: usize,
    /// Number of starts.
    pub(super) starts: usize,
    /// Why the final solve stopped.
    pub(super) stop: StopReason,
}

impl Default for StiffnessSolver {
    fn default() -> Self {
        Self::new()
    }
}

impl StiffnessSolver {
    /// An empty solver; buffers are sized on the first call (and re-sized only when (m, n) changes).
    pub fn new() -> Self {
        StiffnessSolver {
            problem: Problem::new(),
            eval: Evaluation::new(),
            u: Vec::new(),
            lm: LmWorkspace::new(),
            fits: LinearFits::new(),
            global: GlobalWorkspace::default(),
        }
    }

    /// Checks the inputs, sizes the workspaces for their (m, n) and prepares the problem.
    fn prepare(
        &mut self,
        j: &DMatrix<f64>,
        target: &CartesianStiffness,
        weights: &WeightMatrix,
        bounds: &JointStiffnessBounds,
    ) -> Result<()> {
        Problem::check(j, target, weights, bounds)?;
        let (m, n) = j.shape();
        if (self.problem.m, self.problem.n) != (m, n) {
            let entries = m * (m + 1) / 2;
            self.eval.resize(n, entries);
            self.u = vec![0.0; n];
            self.lm = LmWorkspace::sized(n, entries);
            self.fits = LinearFits::sized(n, entries);
            self.global = GlobalWorkspace::sized(n);
        }
        self.eval.evaluations = 0;
        self.problem.prepare(j, target, weights, bounds)
    }

    /// The best joint stiffness for the task Jacobian `j` (m x n, in the frame of `target`), the desired
    /// stiffness `target`, weights `weights` and bounds `bounds`.
    pub fn solve(
        &mut self,
        j: &DMatrix<f64>,
        target: &CartesianStiffness,
        weights: &WeightMatrix,
        bounds: &JointStiffnessBounds,
        options: &SolveOptions,
    ) -> Result<StiffnessSolution> {
        let mut out = StiffnessSolution::default();
        self.solve_into(j, target, weights, bounds, options, &mut out)?;
        Ok(out)
    }

    /// Like [`StiffnessSolver::solve`], writing into `out` (reusing its buffers).
    pub fn solve_into(
        &mut self,
        j: &DMatrix<f64>,
        target: &CartesianStiffness,
        weights: &WeightMatrix,
        bounds: &JointStiffnessBounds,
        options: &SolveOptions,
        out: &mut StiffnessSolution,
    ) -> Result<()> {
        self.prepare(j, target, weights, bounds)?;
        let (m, n) = (self.problem.m, self.problem.n);
        let report = |method, iterations, stop| Report {
            method,
            iterations,
            starts: 1,
            stop,
        };
        let errors = options.error_vector;
        match options.method {
            SolveMethod::ExactLinear => self.exact(options, out),
            SolveMethod::Auto if n == m => self.exact(options, out),
            SolveMethod::ComplianceFit => {
                let its = self
                    .fits
                    .fit(&self.problem, FitSpace::Compliance, &mut self.u);
                let r = report(MethodUsed::ComplianceFit, its, StopReason::Exact);
                self.finish(&r, errors, out)
            }
            SolveMethod::Local => {
                let its0 = self
                    .fits
                    .fit(&self.problem, FitSpace::Compliance, &mut self.u);
                if !self.eval.scale_start(&self.problem, &mut self.u) {
                    return Err(self.problem.rank_error());
                }
                let settings = LocalSettings {
                    max_iterations: options.max_iterations,
                    kkt_tolerance: options.kkt_tolerance,
                    lambda0: LAMBDA_COLD,
                    hessian: options.hessian,
                };
                let run = self
                    .lm
                    .run(&self.problem, &mut self.eval, &mut self.u, &settings)?;
                let r = report(MethodUsed::Local, its0 + run.iterations, run.stop);
                self.finish(&r, errors, out)
            }
            SolveMethod::Global | SolveMethod::Auto => self.global(options, out),
        }
    }

    /// The exact bounded linear least squares for n = m.
    fn exact(&mut self, options: &SolveOptions, out: &mut StiffnessSolution) -> Result<()> {
        let (m, n) = (self.problem.m, self.problem.n);
        if n != m {
            return Err(StiffnessError::DimensionMismatch {
                what: "Jacobian for the exact linear solve (square: n = m)",
                expected: shape(m, m),
                got: shape(m, n),
            });
        }
        self.fits.exact_basis(&self.problem)?;
        let its = self
            .fits
            .fit(&self.problem, FitSpace::Stiffness, &mut self.u);
        let report = Report {
            method: MethodUsed::ExactLinear,
            iterations: its,
            starts: 1,
            stop: StopReason::Exact,
        };
        self.finish(&report, options.error_vector, out)
    }

    /// Warm-started stiffness-space solve from `warm.k0` (e.g. the solution at a nearby posture): no global
    /// search, no allocation once the solver and `out` have been used with this (m, n).
    pub fn solve_warm_into(
        &mut self,
        j: &DMatrix<f64>,
        target: &CartesianStiffness,
        weights: &WeightMatrix,
        bounds: &JointStiffnessBounds,
        warm: WarmStart<'_>,
        out: &mut StiffnessSolution,
    ) -> Result<()> {
        let WarmStart { k0, options } = warm;
        self.prepare(j, target, weights, bounds)?;
        let p = &self.problem;
        if k0.len() != p.n {
            return Err(StiffnessError::DimensionMismatch {
                what: "warm-start stiffness k0",
                expected: p.n.to_string(),
                got: k0.len().to_string(),
            });
        }
        for (i, &k) in k0.iter().enumerate() {
            if p.rigid[i] {
                self.u[i] = f64::INFINITY;
                continue;
            }
            if k.is_nan() || k <= 0.0 {
                return Err(StiffnessError::InvalidJointStiffness { joint: i, value: k });
            }
            self.u[i] = k.ln().clamp(p.lo[i], p.hi[i]);
        }
        let settings = LocalSettings {
            max_iterations: options.max_iterations,
            kkt_tolerance: options.kkt_tolerance,
            lambda0: LAMBDA_WARM,
            hessian: options.hessian,
        };
        let run = self
            .lm
            .run(&self.problem, &mut self.eval, &mut self.u, &settings)?;
        let report = Report {
            method: MethodUsed::Warm,
            iterations: run.iterations,
            starts: 1,
            stop: run.stop,
        };
        self.finish(&report, options.error_vector, out)
    }

    /// Evaluates the end point `u` once more and fills `out` (with the error vector if `errors`).
    pub(super) fn finish(
        &mut self,
        report: &Report,
        errors: bool,
        out: &mut StiffnessSolution,
    ) -> Result<()> {
        let p = &self.problem;
        if report.method == MethodUsed::ExactLinear {
            // n = m: K = J^-T diag(k) J^-1 directly from the basis of the fit (no 6 x 6 inverse).
            self.eval.eval_k_exact(p, &self.fits.basis, &self.u);
        } else if !self.eval.eval_k(p, &self.u) {
            return Err(p.rank_error());
        }
        let f = self.eval.residuals(p);
        self.eval.derivatives(p);
        self.fill_solution(f, out);
        out.method = report.method;
        out.iterations = report.iterations;
        out.evaluations = self.eval.evaluations;
        out.starts = report.starts;
        out.stop = report.stop;
        out.kkt_residual = self.eval.kkt(p, &self.u, f);
        out.errors = if errors { self.error_vector() } else { None };
        Ok(())
    }

    /// The joint stiffnesses and bound states at `u`, `K_C` and the objective `sqrt(f)` into `out`.
    fn fill_solution(&self, f: f64, out: &mut StiffnessSolution) {
        let (p, u) = (&self.problem, &self.u);
        out.k.clear();
        out.bounds.clear();
        for i in 0..p.n {
            let (k, state) = if p.rigid[i] {
                (f64::INFINITY, BoundState::Rigid)
            } else if u[i] <= p.lo[i] {
                // On a bound: the exact bound value (exp(ln k) may differ in the last bit).
                (p.kmin[i], BoundState::Lower)
            } else if u[i] >= p.hi[i] {
                (p.kmax[i], BoundState::Upper)
            } else {
                (u[i].exp(), BoundState::Free)
            };
            out.k.push(k);
            out.bounds.push(state);
        }
        let m = p.m;
        if out.cartesian.shape() != (m, m) {
            out.cartesian = DMatrix::zeros(m, m);
        }
        for a in 0..m {
            for b in 0..m {
                out.cartesian[(a, b)] = self.eval.kmat[(a, b)];
            }
        }
        out.objective = f.max(0.0).sqrt();
    }

    /// The error vector of eq. (11) of `K_C` against the target (m = 6 only).
    fn error_vector(&self) -> Option<ErrorVector> {
        let kmat = &self.eval.kmat;
        self.problem.target_blocks.map(|(d_t, d_r)| {
            let blk = |r: usize, c: usize| Matrix3::from_fn(|i, j| kmat[(r + i, c + j)]);
            crate::measures::from_blocks(&d_t, &d_r, &blk(0, 0), &blk(3, 3), &blk(0, 3), &blk(3, 0))
        })
    }
}
