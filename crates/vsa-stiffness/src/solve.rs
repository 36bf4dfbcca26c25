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
//! All buffers live in a [`StiffnessSolver`]; after the first call with a given (m, n) the warm re-solve
//! [`StiffnessSolver::solve_warm_into`] allocates nothing.

use nalgebra::{DMatrix, Matrix3, Matrix6, Vector6};

use crate::boxls::{self, BoxLsProblem, BoxLsWorkspace};
use crate::dense::cholesky::cholesky_solve;
use crate::dense::householder::RowMajor;
use crate::dense::inverse6::spd_inverse6;
use crate::dense::{add_outer_lower, dot, mirror_lower, splitmix};
use crate::error::{Result, StiffnessError, check_finite, shape};
use crate::measures::ErrorVector;
use crate::types::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};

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
    /// Use the full Hessian (Gauss-Newton plus the second-order term) when it is positive definite on the
    /// free joints, else Gauss-Newton (default true). With false, pure Gauss-Newton.
    pub newton: bool,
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
            newton: true,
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
    /// A placeholder (no joints, infinite objective) to be filled by [`StiffnessSolver::solve_into`].
    pub fn empty() -> Self {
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

/// `diag(J^T K_CD J)`: the joint stiffness that existing LWR drivers command (eq. 2 projected to the
/// diagonal). A baseline, not an optimum; entries may be zero or tiny.
pub fn diagonal_baseline(j: &DMatrix<f64>, target: &CartesianStiffness) -> Result<Vec<f64>> {
    let kj = crate::maps::joint_stiffness(j, target)?;
    Ok((0..j.ncols()).map(|i| kj[(i, i)]).collect())
}

/// The unconstrained `A^-1 b` of eq. (12) for n = m: the weighted linear least squares solution without
/// bounds, solved by faer's QR of the weighted design matrix. Its entries can be negative or huge (no
/// spring): compare with the bounded optimum.
pub fn unconstrained_linear(
    j: &DMatrix<f64>,
    target: &CartesianStiffness,
    weights: &WeightMatrix,
) -> Result<Vec<f64>> {
    use faer::prelude::SolveLstsq;
    let (m, n) = j.shape();
    if m != n {
        return Err(StiffnessError::DimensionMismatch {
            what: "Jacobian for the linear solve (square: n = m)",
            expected: shape(m, m),
            got: shape(m, n),
        });
    }
    check_inputs(j, target, weights)?;
    let w = inverse_transpose(j)?;
    let pairs = pairs(m);
    let sw = sqrt_weights(&pairs, weights);
    let a = faer::Mat::from_fn(pairs.len(), n, |r, i| {
        let (x, y) = pairs[r];
        sw[r] * w[(x, i)] * w[(y, i)]
    });
    let b = faer::Mat::from_fn(pairs.len(), 1, |r, _| {
        let (x, y) = pairs[r];
        sw[r] * target.matrix()[(x, y)]
    });
    let sol = a.qr().solve_lstsq(&b);
    Ok((0..n).map(|i| sol[(i, 0)]).collect())
}

fn inverse_transpose(j: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let m = j.nrows();
    // Full-pivoting LU is rank revealing: a tiny last pivot relative to the first flags a singular J. The SVD
    // is computed only to report the singular values in the error. The 6 x 6 case runs on the stack.
    let inv_t = if m == 6 {
        let cols: [Vector6<f64>; 6] = std::array::from_fn(|c| Vector6::from_fn(|r, _| j[(r, c)]));
        let mut w = [Vector6::zeros(); 6];
        crate::dense::inverse6::inverse_transpose_cols(&cols, 6, &mut w)
            .then(|| DMatrix::from_fn(6, 6, |r, c| w[c][r]))
    } else {
        let lu = j.clone().full_piv_lu();
        let u = lu.u();
        let (mut pmax, mut pmin) = (0.0f64, f64::INFINITY);
        for i in 0..m {
            pmax = pmax.max(u[(i, i)].abs());
            pmin = pmin.min(u[(i, i)].abs());
        }
        let singular = pmin.is_nan() || pmin <= 1e-12 * pmax;
        if singular {
            None
        } else {
            lu.try_inverse().map(|inv| inv.transpose())
        }
    };
    match inv_t {
        Some(w) => Ok(w),
        None => {
            let sv = j.clone().svd(false, false).singular_values;
            let smax = sv.max();
            let mut s: Vec<f64> = sv.iter().copied().collect();
            s.sort_by(|a, b| b.total_cmp(a));
            Err(StiffnessError::RankDeficient {
                rank: sv.iter().filter(|&&x| x > 1e-12 * smax).count(),
                m,
                singular_values: s,
            })
        }
    }
}

/// `J^-T` of the square `m x m` Jacobian whose columns are `cols[..m]` (entries beyond m zero), column by
/// column into `out`. The 6 x 6 case runs on the stack (no allocation); the singularity test and the error are
/// those of [`inverse_transpose`].
fn inverse_transpose_cols(cols: &[Vector6<f64>], m: usize, out: &mut [Vector6<f64>]) -> Result<()> {
    if m == 6 && crate::dense::inverse6::inverse_transpose_cols(cols, 6, out) {
        return Ok(());
    }
    let j = DMatrix::from_fn(m, m, |r, c| cols[c][r]);
    let w = inverse_transpose(&j)?;
    for (i, o) in out.iter_mut().enumerate().take(m) {
        *o = Vector6::from_fn(|r, _| if r < m { w[(r, i)] } else { 0.0 });
    }
    Ok(())
}

/// Upper-triangle index pairs (row <= col) of an m x m symmetric matrix.
fn pairs(m: usize) -> Vec<(usize, usize)> {
    let mut v = Vec::with_capacity(m * (m + 1) / 2);
    for a in 0..m {
        for b in a..m {
            v.push((a, b));
        }
    }
    v
}

/// `sqrt` of the weight of each upper-triangle entry: `g_aa` on the diagonal, `g_ab + g_ba` off it (both
/// symmetric entries of the error count).
fn sqrt_weights(pairs: &[(usize, usize)], weights: &WeightMatrix) -> Vec<f64> {
    let g = weights.matrix();
    pairs
        .iter()
        .map(|&(a, b)| {
            if a == b {
                g[(a, a)].sqrt()
            } else {
                (g[(a, b)] + g[(b, a)]).sqrt()
            }
        })
        .collect()
}

fn check_inputs(
    j: &DMatrix<f64>,
    target: &CartesianStiffness,
    weights: &WeightMatrix,
) -> Result<()> {
    let (m, n) = j.shape();
    if m == 0 || m > 6 || n == 0 {
        return Err(StiffnessError::DimensionMismatch {
            what: "Jacobian (m x n, 1 <= m <= 6)",
            expected: "m x n".into(),
            got: shape(m, n),
        });
    }
    check_finite("Jacobian", j.as_slice())?;
    if target.dim() != m {
        return Err(StiffnessError::DimensionMismatch {
            what: "desired stiffness (m x m, m = rows of J)",
            expected: shape(m, m),
            got: shape(target.dim(), target.dim()),
        });
    }
    if weights.dim() != m {
        return Err(StiffnessError::DimensionMismatch {
            what: "weight matrix G (m x m, m = rows of J)",
            expected: shape(m, m),
            got: shape(weights.dim(), weights.dim()),
        });
    }
    Ok(())
}

/// Initial Levenberg-Marquardt damping (relative to the Gauss-Newton diagonal) of a solve from a start far from
/// the optimum: more damping means fewer rejected steps (measured: n = 7 local solve 24 -> 19 us from 1e-3).
const LAMBDA_COLD: f64 = 1e-1;
/// Initial damping of a warm re-solve near the previous optimum, and of the global mode's starts (with 1e-1
/// there the default global solve matched the best of 24 starts on 148/150 instead of 150/150 7-DoF tasks).
const LAMBDA_WARM: f64 = 1e-3;

/// Distance in log-stiffness (relative stiffness 1e-10) below which a step lands exactly on a bound.
const SNAP: f64 = 1e-10;

/// Position (among `len` compliant joints) of the dropped window of the global mode's `c`-th subset candidate:
/// the first `budget` candidates spread over the chain (`s * len / budget`), then every other position in
/// order.
fn window_start(c: usize, len: usize, budget: usize) -> usize {
    if c < budget {
        return (c * len) / budget;
    }
    let spread = |p: usize| (0..budget).any(|s| (s * len) / budget == p);
    (0..len)
        .filter(|&p| !spread(p))
        .nth(c - budget)
        .unwrap_or(0)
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
    m: usize,
    n: usize,
    pairs: Vec<(usize, usize)>,
    sw: Vec<f64>,
    /// Weighted target entries `sw_p * T_p`.
    tw: Vec<f64>,
    /// Squared weighted norm of the target.
    tnorm2: f64,
    cols: Vec<Vector6<f64>>,
    /// The desired stiffness, zero-padded to 6 x 6.
    tmat: Matrix6<f64>,
    /// Random-start baseline of the global mode (log of diag(J^T K_CD J) in the bounds).
    base: Vec<f64>,
    /// Global mode: objective, convergence and end point (n entries each) of every start, and their order.
    probe_f: Vec<f64>,
    probe_converged: Vec<bool>,
    probe_u: Vec<f64>,
    probe_order: Vec<usize>,
    /// Basis of the current linear fit (`J^-T` or `K_CD J`, column by column).
    basis: Vec<Vector6<f64>>,
    rigid: Vec<bool>,
    /// Log bounds.
    lo: Vec<f64>,
    hi: Vec<f64>,
    kmin: Vec<f64>,
    kmax: Vec<f64>,
    // Iteration state.
    u: Vec<f64>,
    ut: Vec<f64>,
    best: Vec<f64>,
    start: Vec<f64>,
    c: Vec<f64>,
    v: Vec<Vector6<f64>>,
    r: Vec<f64>,
    jr: Vec<f64>,
    g: Vec<f64>,
    h: Vec<f64>,
    hred: Vec<f64>,
    /// Second-order part of the Hessian (n x n).
    h2: Vec<f64>,
    rv: Vec<Vector6<f64>>,
    lfac: Vec<f64>,
    gred: Vec<f64>,
    d: Vec<f64>,
    free: Vec<bool>,
    idx: Vec<usize>,
    kmat: Matrix6<f64>,
    // Linear fits.
    design: Vec<f64>,
    rhs: Vec<f64>,
    xlo: Vec<f64>,
    xhi: Vec<f64>,
    xfix: Vec<bool>,
    boxls: BoxLsWorkspace,
    evaluations: usize,
    /// Whether `finish` computes the error vector.
    want_errors: bool,
    /// Whether local solves try the full Newton step.
    use_newton: bool,
    /// Whether `h` and `h2` belong to the current point and free set.
    hessian_valid: bool,
    /// Desired K_T and K_R blocks (m = 6).
    target_blocks: Option<(Matrix3<f64>, Matrix3<f64>)>,
    /// Reference stiffness: the largest entry of diag(J^T K_CD J) (at least the largest k_min).
    kref: f64,
}

impl Default for StiffnessSolver {
    fn default() -> Self {
        Self::new()
    }
}

/// Outcome of one local solve.
struct LocalRun {
    f: f64,
    iterations: usize,
    stop: StopReason,
}

impl StiffnessSolver {
    /// An empty solver; buffers are sized on the first call (and re-sized only when (m, n) changes).
    pub fn new() -> Self {
        StiffnessSolver {
            m: 0,
            n: 0,
            pairs: Vec::new(),
            sw: Vec::new(),
            tw: Vec::new(),
            tnorm2: 0.0,
            cols: Vec::new(),
            basis: Vec::new(),
            base: Vec::new(),
            probe_f: Vec::new(),
            probe_converged: Vec::new(),
            probe_u: Vec::new(),
            probe_order: Vec::new(),
            tmat: Matrix6::zeros(),
            rigid: Vec::new(),
            lo: Vec::new(),
            hi: Vec::new(),
            kmin: Vec::new(),
            kmax: Vec::new(),
            u: Vec::new(),
            ut: Vec::new(),
            best: Vec::new(),
            start: Vec::new(),
            c: Vec::new(),
            v: Vec::new(),
            r: Vec::new(),
            jr: Vec::new(),
            g: Vec::new(),
            h: Vec::new(),
            hred: Vec::new(),
            h2: Vec::new(),
            rv: Vec::new(),
            lfac: Vec::new(),
            gred: Vec::new(),
            d: Vec::new(),
            free: Vec::new(),
            idx: Vec::new(),
            kmat: Matrix6::identity(),
            design: Vec::new(),
            rhs: Vec::new(),
            xlo: Vec::new(),
            xhi: Vec::new(),
            xfix: Vec::new(),
            boxls: BoxLsWorkspace::new(0, 0),
            evaluations: 0,
            kref: 1.0,
            target_blocks: None,
            want_errors: true,
            use_newton: true,
            hessian_valid: false,
        }
    }

    fn resize(&mut self, m: usize, n: usize) {
        if self.m == m && self.n == n {
            return;
        }
        self.m = m;
        self.n = n;
        self.pairs = pairs(m);
        let p = self.pairs.len();
        self.sw = vec![0.0; p];
        self.tw = vec![0.0; p];
        self.cols = vec![Vector6::zeros(); n];
        self.basis = vec![Vector6::zeros(); n];
        self.rigid = vec![false; n];
        for v in [
            &mut self.lo,
            &mut self.hi,
            &mut self.kmin,
            &mut self.kmax,
            &mut self.u,
            &mut self.ut,
            &mut self.best,
            &mut self.start,
            &mut self.c,
            &mut self.g,
            &mut self.gred,
            &mut self.d,
            &mut self.xlo,
            &mut self.xhi,
            &mut self.base,
        ] {
            *v = vec![0.0; n];
        }
        self.v = vec![Vector6::zeros(); n];
        self.r = vec![0.0; p];
        self.jr = vec![0.0; p * n];
        self.h = vec![0.0; n * n];
        self.hred = vec![0.0; n * n];
        self.h2 = vec![0.0; n * n];
        self.rv = vec![Vector6::zeros(); n];
        self.lfac = vec![0.0; n * n];
        self.free = vec![false; n];
        self.xfix = vec![false; n];
        self.idx = vec![0; n];
        self.design = vec![0.0; p * n];
        self.rhs = vec![0.0; p];
        self.boxls = BoxLsWorkspace::new(p, n);
    }

    fn prepare(
        &mut self,
        j: &DMatrix<f64>,
        target: &CartesianStiffness,
        weights: &WeightMatrix,
        bounds: &JointStiffnessBounds,
    ) -> Result<()> {
        check_inputs(j, target, weights)?;
        let (m, n) = j.shape();
        if bounds.len() != n {
            return Err(StiffnessError::DimensionMismatch {
                what: "joint stiffness bounds (one per Jacobian column)",
                expected: n.to_string(),
                got: bounds.len().to_string(),
            });
        }
        self.resize(m, n);
        let g = weights.matrix();
        let t = target.matrix();
        self.tnorm2 = 0.0;
        for (p, &(a, b)) in self.pairs.iter().enumerate() {
            self.sw[p] = if a == b {
                g[(a, a)].sqrt()
            } else {
                (g[(a, b)] + g[(b, a)]).sqrt()
            };
            self.tw[p] = self.sw[p] * t[(a, b)];
            self.tnorm2 += self.tw[p] * self.tw[p];
        }
        for i in 0..n {
            let mut col = Vector6::zeros();
            for r in 0..m {
                col[r] = j[(r, i)];
            }
            self.cols[i] = col;
            self.rigid[i] = bounds.rigid()[i];
            self.kmin[i] = bounds.k_min()[i];
            self.kmax[i] = bounds.k_max()[i];
            self.lo[i] = self.kmin[i].ln();
            self.hi[i] = self.kmax[i].ln();
        }
        self.target_blocks = target.blocks().map(|b| (b.k_t, b.k_r));
        self.tmat = Matrix6::from_fn(|a, b| if a < m && b < m { t[(a, b)] } else { 0.0 });
        self.kref = self.kmin.iter().cloned().fold(0.0, f64::max);
        for col in &self.cols {
            // J_i^T K_CD J_i.
            self.kref = self.kref.max(col.dot(&(self.tmat * col)));
        }
        let compliant = self.rigid.iter().filter(|r| !**r).count();
        if compliant < m {
            return Err(StiffnessError::RankDeficient {
                rank: compliant,
                m,
                singular_values: j
                    .clone()
                    .svd(false, false)
                    .singular_values
                    .iter()
                    .copied()
                    .collect(),
            });
        }
        Ok(())
    }

    /// Builds `C = J diag(c) J^T` (padded with the identity beyond m) and inverts it into `kmat`.
    fn eval_k(&mut self, u: &[f64]) -> bool {
        self.evaluations += 1;
        let m = self.m;
        let mut cmat = Matrix6::<f64>::zeros();
        for i in m..6 {
            cmat[(i, i)] = 1.0;
        }
        for i in 0..self.n {
            let ci = if self.rigid[i] { 0.0 } else { (-u[i]).exp() };
            self.c[i] = ci;
            if ci == 0.0 {
                continue;
            }
            add_outer_lower(&mut cmat, ci, &self.cols[i], m);
        }
        mirror_lower(&mut cmat, m);
        match spd_inverse6(&cmat) {
            Ok(k) => {
                self.kmat = k;
                true
            }
            Err(_) => false,
        }
    }

    /// `K = sum_i k_i w_i w_i^T` with `w_i` the columns of `J^-T` in `self.basis` (n = m, no rigid joint).
    fn eval_k_exact(&mut self, u: &[f64]) {
        self.evaluations += 1;
        let m = self.m;
        let mut kmat = Matrix6::<f64>::zeros();
        for i in 0..self.n {
            let ki = u[i].exp();
            self.c[i] = 1.0 / ki;
            add_outer_lower(&mut kmat, ki, &self.basis[i], m);
        }
        mirror_lower(&mut kmat, m);
        self.kmat = kmat;
    }

    /// Weighted residuals `r_p = sw_p K_p - tw_p`; returns `f = |r|^2`.
    fn residuals(&mut self) -> f64 {
        let mut f = 0.0;
        for (p, &(a, b)) in self.pairs.iter().enumerate() {
            let r = self.sw[p] * self.kmat[(a, b)] - self.tw[p];
            self.r[p] = r;
            f += r * r;
        }
        f
    }

    /// First derivatives at the current point: `v_i = K J_i`, `R v_i` and the gradient
    /// `g_i = d f / d u_i = c_i v_i^T R v_i` (R the weighted residual matrix) for every joint. The second
    /// derivatives follow in [`StiffnessSolver::hessian`], only for the joints the step moves.
    fn derivatives(&mut self) {
        let rm = self.residual_matrix();
        for i in 0..self.n {
            let v = self.kmat * self.cols[i];
            let rv = rm * v;
            self.v[i] = v;
            self.rv[i] = rv;
            self.g[i] = self.c[i] * v.dot(&rv);
        }
        self.hessian_valid = false;
    }

    /// Gauss-Newton matrix `H = Jr^T Jr` and the second-order part `h2` on the free joints `self.idx[..k]`
    /// (entries `h[i * n + j]` for free i, j; the others are not touched). The residual Jacobian with respect
    /// to `u = ln k` is `sw_p c_i v_a v_b` (`v = K J_i`), stored per free joint so that the products are
    /// contiguous dot products.
    fn hessian(&mut self, k: usize) {
        let (n, p) = (self.n, self.pairs.len());
        for a in 0..k {
            let i = self.idx[a];
            let v = self.v[i];
            let ci = self.c[i];
            let col = &mut self.jr[a * p..(a + 1) * p];
            for ((out, &(x, y)), &sw) in col.iter_mut().zip(&self.pairs).zip(&self.sw) {
                *out = sw * ci * v[x] * v[y];
            }
        }
        // Second-order part of the Hessian, M_ij = <R, d2K/du_i du_j> with R the weighted residual matrix:
        // d2K/du_i du_j = -delta_ij c_i v_i v_i^T + c_i c_j s_ij (v_i v_j^T + v_j v_i^T), s_ij = J_i^T K J_j,
        // so M_ij = 2 c_i c_j s_ij (v_i^T R v_j) - delta_ij c_i (v_i^T R v_i).
        for a in 0..k {
            let i = self.idx[a];
            let ji = &self.jr[a * p..(a + 1) * p];
            for b in 0..=a {
                let j = self.idx[b];
                let s = dot(ji, &self.jr[b * p..(b + 1) * p]);
                self.h[i * n + j] = s;
                self.h[j * n + i] = s;
                if self.use_newton {
                    let sij = self.cols[i].dot(&self.v[j]);
                    let pij = self.v[i].dot(&self.rv[j]);
                    let mut mij = 2.0 * self.c[i] * self.c[j] * sij * pij;
                    if i == j {
                        mij -= self.c[i] * pij;
                    }
                    self.h2[i * n + j] = mij;
                    self.h2[j * n + i] = mij;
                }
            }
        }
        self.hessian_valid = true;
    }

    /// The weighted residual as a symmetric matrix `R` with `sum_ab R_ab X_ab = sum_p sw_p r_p X_p` for
    /// symmetric `X` (`R_aa = sw r`, `R_ab = R_ba = sw r / 2`).
    fn residual_matrix(&self) -> Matrix6<f64> {
        let mut rm = Matrix6::<f64>::zeros();
        for (q, &(a, b)) in self.pairs.iter().enumerate() {
            let x = self.sw[q] * self.r[q];
            if a == b {
                rm[(a, a)] = x;
            } else {
                rm[(a, b)] = 0.5 * x;
                rm[(b, a)] = 0.5 * x;
            }
        }
        rm
    }

    /// Projected-gradient violation of joint i (log space).
    fn violation(&self, i: usize, u: &[f64]) -> f64 {
        if self.rigid[i] {
            return 0.0;
        }
        let g = self.g[i];
        if u[i] <= self.lo[i] {
            (-g).max(0.0)
        } else if u[i] >= self.hi[i] {
            g.max(0.0)
        } else {
            g.abs()
        }
    }

    /// The projected gradient in log-stiffness relative to `max(||K_CD||_G^2, f)`: the gradient is a sum of
    /// terms of the size of the objective, so when `f` exceeds `||K_CD||^2` (targets far from reachable) it is
    /// the objective that sets its scale and its round-off.
    fn kkt(&self, u: &[f64], f: f64) -> f64 {
        let mut v: f64 = 0.0;
        for i in 0..self.n {
            v = v.max(self.violation(i, u));
        }
        v / self.tnorm2.max(f).max(f64::MIN_POSITIVE)
    }

    /// Multiplies all stiffnesses by the best global scale `s = <K, T>_G / <K, K>_G` (exact, since
    /// `K_C(s k) = s K_C(k)`), then clamps into the bounds.
    fn scale_start(&mut self, u: &mut [f64]) -> bool {
        if !self.eval_k(u) {
            return false;
        }
        let (mut kt, mut kk) = (0.0, 0.0);
        for (p, &(a, b)) in self.pairs.iter().enumerate() {
            let kw = self.sw[p] * self.kmat[(a, b)];
            kt += kw * self.tw[p];
            kk += kw * kw;
        }
        if kt > 0.0 && kk > 0.0 {
            let ls = (kt / kk).ln();
            for i in 0..self.n {
                if !self.rigid[i] {
                    u[i] = (u[i] + ls).clamp(self.lo[i], self.hi[i]);
                }
            }
        }
        true
    }

    /// Projected Levenberg-Marquardt in `u = ln k` with an active set, from the start in `self.u`.
    fn local(&mut self, max_iterations: usize, kkt_tol: f64, lambda0: f64) -> Result<LocalRun> {
        let n = self.n;
        let mut u = std::mem::take(&mut self.u);
        let mut ut = std::mem::take(&mut self.ut);
        for i in 0..n {
            u[i] = u[i].clamp(self.lo[i], self.hi[i]);
        }
        if !self.eval_k(&u) {
            self.u = u;
            self.ut = ut;
            return Err(self.rank_error());
        }
        let mut f = self.residuals();
        self.derivatives();
        let mut lambda = lambda0;
        let mut iterations = 0;
        let mut stop = StopReason::MaxIterations;
        while iterations < max_iterations {
            if self.kkt(&u, f) <= kkt_tol {
                stop = StopReason::Converged;
                break;
            }
            iterations += 1;
            // Active set: joints on a bound whose gradient pushes outwards are held.
            let mut k = 0;
            for i in 0..n {
                let held = self.rigid[i]
                    || (u[i] <= self.lo[i] && self.g[i] > 0.0)
                    || (u[i] >= self.hi[i] && self.g[i] < 0.0);
                self.free[i] = !held;
                if !held {
                    self.idx[k] = i;
                    k += 1;
                }
            }
            if k == 0 {
                stop = StopReason::Converged;
                break;
            }
            // The free set depends only on u and g, which a rejected step leaves as they were.
            if !self.hessian_valid {
                self.hessian(k);
            }
            // Newton step with the full Hessian when it is positive definite on the free set (near a minimum:
            // quadratic convergence even with a non-zero residual), otherwise the Gauss-Newton step.
            let mut ok = false;
            for newton in [self.use_newton, false] {
                if ok || (newton && !self.use_newton) {
                    continue;
                }
                for a in 0..k {
                    let i = self.idx[a];
                    self.gred[a] = -self.g[i];
                    for b in 0..k {
                        let j = self.idx[b];
                        let gn = self.h[i * n + j];
                        let mut hij = if newton { gn + self.h2[i * n + j] } else { gn };
                        if a == b {
                            hij += lambda * (gn + 1e-12 * self.tnorm2.max(f64::MIN_POSITIVE));
                        }
                        self.hred[a * k + b] = hij;
                    }
                }
                ok = cholesky_solve(
                    RowMajor::new(&self.hred[..k * k], k, k),
                    &self.gred,
                    &mut self.lfac[..k * k],
                    &mut self.d,
                )
                .is_ok();
            }
            if !ok {
                lambda *= 10.0;
                if lambda > 1e12 {
                    stop = StopReason::Stalled;
                    break;
                }
                continue;
            }
            ut.copy_from_slice(&u);
            let mut moved = 0.0f64;
            for a in 0..k {
                let i = self.idx[a];
                let step = self.d[a].clamp(-3.0, 3.0);
                let mut v = (u[i] + step).clamp(self.lo[i], self.hi[i]);
                // Snap onto a bound the step (nearly) reaches: many optima sit exactly on a bound, and a joint
                // left a hair above it would count as free with a non-zero gradient.
                if v - self.lo[i] < SNAP {
                    v = self.lo[i];
                } else if self.hi[i] - v < SNAP {
                    v = self.hi[i];
                }
                ut[i] = v;
                moved = moved.max((ut[i] - u[i]).abs());
            }
            if moved < 1e-15 {
                stop = StopReason::Stalled;
                break;
            }
            let ok = self.eval_k(&ut);
            let ft = if ok { self.residuals() } else { f64::INFINITY };
            if ft < f {
                let decrease = f - ft;
                std::mem::swap(&mut u, &mut ut);
                f = ft;
                self.derivatives();
                lambda = (lambda * 0.3).max(1e-9);
                if decrease <= 1e-15 * f.max(self.tnorm2 * 1e-30)
                    && self.kkt(&u, f) <= kkt_tol.sqrt()
                {
                    stop = StopReason::Stalled;
                    break;
                }
            } else {
                // Rejected: g and H still belong to the accepted point; K, c and r are refreshed by the next
                // accepted evaluation (and by `finish`), so nothing needs restoring.
                lambda *= 4.0;
                if lambda > 1e12 {
                    stop = StopReason::Stalled;
                    break;
                }
            }
        }
        self.u = u;
        self.ut = ut;
        Ok(LocalRun {
            f,
            iterations,
            stop,
        })
    }

    fn rank_error(&self) -> StiffnessError {
        let j = DMatrix::from_fn(self.m, self.n, |r, c| self.cols[c][r]);
        let sv: Vec<f64> = j
            .svd(false, false)
            .singular_values
            .iter()
            .copied()
            .collect();
        let smax = sv.iter().cloned().fold(0.0, f64::max);
        StiffnessError::RankDeficient {
            rank: sv.iter().filter(|&&s| s > 1e-12 * smax).count(),
            m: self.m,
            singular_values: sv,
        }
    }

    /// The weighted design matrix of a linear fit in the current basis, `design[q, i] = sw_q w_i[a] w_i[b]` for
    /// the upper-triangle entry q = (a, b), and its right-hand side `sw_q T_q`.
    fn fill_design(&mut self) {
        let n = self.n;
        for (q, &(a, b)) in self.pairs.iter().enumerate() {
            self.rhs[q] = self.tw[q];
            let sw = self.sw[q];
            for (d, w) in self.design[q * n..(q + 1) * n].iter_mut().zip(&self.basis) {
                *d = sw * w[a] * w[b];
            }
        }
    }

    /// `self.basis = K_CD J`, column by column.
    fn compliance_basis(&mut self) {
        for (b, col) in self.basis.iter_mut().zip(&self.cols) {
            *b = self.tmat * col;
        }
    }

    /// Bounded linear fit, the result into `self.u` as log-stiffness; returns the active-set iterations.
    ///
    /// - `compliance = true`: the compliance-space fit. `C(c) = sum c_i J_i J_i^T` is linear in `c`; to first
    ///   order `K(c) - K_CD = -K_CD (C(c) - C_CD) K_CD`, so we fit
    ///   `K_CD C(c) K_CD = sum c_i (K_CD J_i)(K_CD J_i)^T` to `K_CD` in the same weighted norm
    ///   (bounds `1/k_max <= c <= 1/k_min`); the basis `K_CD J` is computed here. (A plain fit of `C(c)` to `K_CD^-1`
    ///   weights the compliant directions far too much.)
    /// - `compliance = false` (n = m): `K = sum k_i w_i w_i^T` exactly; `self.basis` must hold `J^-T`.
    fn linear_fit(&mut self, compliance: bool) -> usize {
        if compliance {
            self.compliance_basis();
        }
        self.xfix.copy_from_slice(&self.rigid);
        self.pinned_fit(compliance)
    }

    /// [`StiffnessSolver::linear_fit`] in the current basis with the joints marked in `self.xfix` pinned
    /// (rigid joints must be among them); a pinned compliant joint ends at `ln k_min` in `self.u`.
    fn pinned_fit(&mut self, compliance: bool) -> usize {
        let (n, p) = (self.n, self.pairs.len());
        self.fill_design();
        let mut x = std::mem::take(&mut self.start);
        for i in 0..n {
            if compliance {
                // An infinite k_max is taken as 1e6 x the reference stiffness in this starting fit.
                self.xlo[i] = 1.0 / self.kmax[i].min(1e6 * self.kref);
                self.xhi[i] = 1.0 / self.kmin[i];
                x[i] = if self.rigid[i] {
                    0.0
                } else {
                    (self.xlo[i] * self.xhi[i]).sqrt().max(self.xlo[i])
                };
                if self.rigid[i] {
                    self.xlo[i] = 0.0;
                }
            } else {
                self.xlo[i] = self.kmin[i];
                self.xhi[i] = self.kmax[i];
                x[i] = self.kmin[i];
            }
        }
        let problem = BoxLsProblem {
            a: RowMajor::new(&self.design, p, n),
            t: &self.rhs,
            lo: &self.xlo,
            hi: &self.xhi,
            fixed: &self.xfix,
        };
        let its = boxls::solve(&mut self.boxls, &problem, &mut x);
        for i in 0..n {
            self.u[i] = if self.rigid[i] {
                f64::INFINITY
            } else if compliance {
                (1.0 / x[i].max(1e-300)).ln()
            } else {
                x[i].max(self.kmin[i]).ln()
            };
            self.u[i] = self.u[i].clamp(self.lo[i], self.hi[i]);
        }
        self.start = x;
        its
    }

    fn finish(
        &mut self,
        method: MethodUsed,
        iterations: usize,
        starts: usize,
        stop: StopReason,
        out: &mut StiffnessSolution,
    ) -> Result<()> {
        let u = std::mem::take(&mut self.u);
        let ok = if method == MethodUsed::ExactLinear {
            // n = m: K = J^-T diag(k) J^-1 directly from the basis of the fit (no 6 x 6 inverse).
            self.eval_k_exact(&u);
            true
        } else {
            self.eval_k(&u)
        };
        self.u = u;
        if !ok {
            return Err(self.rank_error());
        }
        let f = self.residuals();
        self.derivatives();
        let (m, n) = (self.m, self.n);
        out.k.clear();
        out.bounds.clear();
        for i in 0..n {
            if self.rigid[i] {
                out.k.push(f64::INFINITY);
                out.bounds.push(BoundState::Rigid);
            } else {
                let k = self.u[i].exp();
                out.k.push(k);
                out.bounds.push(if self.u[i] <= self.lo[i] {
                    BoundState::Lower
                } else if self.u[i] >= self.hi[i] {
                    BoundState::Upper
                } else {
                    BoundState::Free
                });
            }
        }
        // Snap stiffnesses on a bound to the exact bound value (exp(ln k) may differ in the last bit).
        for i in 0..n {
            match out.bounds[i] {
                BoundState::Lower => out.k[i] = self.kmin[i],
                BoundState::Upper => out.k[i] = self.kmax[i],
                _ => {}
            }
        }
        if out.cartesian.shape() != (m, m) {
            out.cartesian = DMatrix::zeros(m, m);
        }
        for a in 0..m {
            for b in 0..m {
                out.cartesian[(a, b)] = self.kmat[(a, b)];
            }
        }
        out.objective = f.max(0.0).sqrt();
        out.method = method;
        out.iterations = iterations;
        out.evaluations = self.evaluations;
        out.starts = starts;
        out.stop = stop;
        let u = std::mem::take(&mut self.u);
        out.kkt_residual = self.kkt(&u, f);
        self.u = u;
        out.errors = self
            .target_blocks
            .filter(|_| self.want_errors)
            .map(|(d_t, d_r)| {
                let blk = |r: usize, c: usize| Matrix3::from_fn(|i, j| self.kmat[(r + i, c + j)]);
                crate::measures::from_blocks(
                    &d_t,
                    &d_r,
                    &blk(0, 0),
                    &blk(3, 3),
                    &blk(0, 3),
                    &blk(3, 0),
                )
            });
        Ok(())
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
        let mut out = StiffnessSolution::empty();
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
        self.want_errors = options.error_vector;
        self.use_newton = options.newton;
        self.evaluations = 0;
        let (m, n) = (self.m, self.n);
        let method = match options.method {
            SolveMethod::Auto if n == m => SolveMethod::ExactLinear,
            SolveMethod::Auto => SolveMethod::Global,
            other => other,
        };
        let tol = options.kkt_tolerance;
        match method {
            SolveMethod::ExactLinear => {
                if n != m {
                    return Err(StiffnessError::DimensionMismatch {
                        what: "Jacobian for the exact linear solve (square: n = m)",
                        expected: shape(m, m),
                        got: shape(m, n),
                    });
                }
                if self.rigid.iter().any(|r| *r) {
                    return Err(self.rank_error());
                }
                inverse_transpose_cols(&self.cols, m, &mut self.basis)?;
                let its = self.linear_fit(false);
                self.finish(MethodUsed::ExactLinear, its, 1, StopReason::Exact, out)
            }
            SolveMethod::ComplianceFit => {
                let its = self.linear_fit(true);
                self.finish(MethodUsed::ComplianceFit, its, 1, StopReason::Exact, out)
            }
            SolveMethod::Local => {
                let its0 = self.linear_fit(true);
                let mut u = std::mem::take(&mut self.u);
                let ok = self.scale_start(&mut u);
                self.u = u;
                if !ok {
                    return Err(self.rank_error());
                }
                let run = self.local(options.max_iterations, tol, LAMBDA_COLD)?;
                self.finish(MethodUsed::Local, its0 + run.iterations, 1, run.stop, out)
            }
            SolveMethod::Global | SolveMethod::Auto => self.global(options, out),
        }
    }

    fn global(&mut self, options: &SolveOptions, out: &mut StiffnessSolution) -> Result<()> {
        let (m, n) = (self.m, self.n);
        let starts = if options.starts == 0 {
            8 + 2 * (n - m)
        } else {
            options.starts
        };
        let mut rng = options.seed ^ 0x5EED_0F57_1FF0_0000;
        let mut best_f = f64::INFINITY;
        let mut total_its = 0;
        let mut used = 0;
        // Baseline scale for random starts: diag(J^T K_CD J), clamped into the bounds.
        for i in 0..n {
            let d = self.cols[i].dot(&(self.tmat * self.cols[i]));
            self.base[i] = d.max(self.kmin[i]).min(self.kmax[i]).max(self.kmin[i]).ln();
        }
        // Exact subset solves: m compliant joints, the others (nearly) rigid. Candidates drop a window of
        // (compliant - m) consecutive joints at every position, the first ones spread over the chain;
        // singular subsets are skipped.
        let compliant = self.rigid.iter().filter(|r| !**r).count();
        let subset_budget = if n > m { ((starts - 1) / 3).min(3) } else { 0 };
        let candidates = if subset_budget > 0 && compliant > m {
            compliant
        } else {
            0
        };
        self.probe_f.clear();
        self.probe_converged.clear();
        self.probe_u.clear();
        let mut next_candidate = 0;
        let mut subsets_used = 0;
        for s in 0..starts {
            used += 1;
            let mut started = false;
            if s == 0 {
                let its = self.linear_fit(true);
                total_its += its;
                started = true;
            }
            while !started && subsets_used < subset_budget && next_candidate < candidates {
                let startpos = window_start(next_candidate, compliant, subset_budget);
                next_candidate += 1;
                if !self.subset_fit(startpos, compliant) {
                    continue;
                }
                subsets_used += 1;
                started = true;
            }
            if !started {
                for i in 0..n {
                    let r = splitmix(&mut rng) * 2.0 - 1.0;
                    self.u[i] = (self.base[i] + r * 30f64.ln() * 1.5).clamp(self.lo[i], self.hi[i]);
                }
            }
            let mut u = std::mem::take(&mut self.u);
            let ok = self.scale_start(&mut u);
            self.u = u;
            if !ok {
                continue;
            }
            // Phase 1: a few iterations from every start.
            let run = self.local(options.probe_iterations, options.kkt_tolerance, LAMBDA_WARM)?;
            total_its += run.iterations;
            self.probe_f.push(run.f);
            self.probe_converged.push(run.stop == StopReason::Converged);
            self.probe_u.extend_from_slice(&self.u);
        }
        // Phase 2 (successive halving): continue the most promising half (at least 2) to the iteration cap
        // of a start; the best of those is polished to full convergence. (Ties keep the start order.)
        let probes = self.probe_f.len();
        self.probe_order.clear();
        self.probe_order.extend(0..probes);
        let pf = &self.probe_f;
        self.probe_order
            .sort_unstable_by(|&a, &b| pf[a].total_cmp(&pf[b]).then(a.cmp(&b)));
        let keep = probes.div_ceil(2).max(2).min(probes);
        for rank in 0..keep {
            let at = self.probe_order[rank];
            self.u.copy_from_slice(&self.probe_u[at * n..(at + 1) * n]);
            let f = if self.probe_converged[at] {
                self.probe_f[at]
            } else {
                let run =
                    self.local(options.start_iterations, options.kkt_tolerance, LAMBDA_WARM)?;
                total_its += run.iterations;
                run.f
            };
            if f < best_f {
                best_f = f;
                self.best.copy_from_slice(&self.u);
            }
        }
        if !best_f.is_finite() {
            return Err(self.rank_error());
        }
        self.u.copy_from_slice(&self.best);
        let run = self.local(options.max_iterations, options.kkt_tolerance, LAMBDA_WARM)?;
        total_its += run.iterations;
        self.finish(MethodUsed::Global, total_its, used, run.stop, out)
    }

    /// Start of the global mode from an exact fit on m compliant joints: the compliant joints from position
    /// `startpos` on (a window of `compliant - m`, cyclic, in the order of the compliant joints) are dropped,
    /// the remaining m are fitted exactly (bounded linear least squares with `J_sub^-T`), and the dropped ones
    /// start three decades stiffer than the stiffest fitted joint (within their bounds). Returns false if
    /// `J_sub` is singular. Allocates nothing.
    fn subset_fit(&mut self, startpos: usize, compliant: usize) -> bool {
        let (m, n) = (self.m, self.n);
        let extra = compliant - m;
        // Mark the subset in `xfix` (false = in the subset) and gather its columns.
        let mut sub = [0usize; 6];
        let mut cols = [Vector6::zeros(); 6];
        let mut k = 0;
        let mut rank = 0;
        for i in 0..n {
            let mut keep = !self.rigid[i];
            if keep {
                let offset = (rank + compliant - startpos) % compliant;
                keep = offset >= extra;
                rank += 1;
            }
            self.xfix[i] = !keep;
            if keep {
                sub[k] = i;
                cols[k] = self.cols[i];
                k += 1;
            }
        }
        debug_assert_eq!(k, m);
        let mut w = [Vector6::zeros(); 6];
        // m = 6 on the stack; a singular subset is only skipped, so no error (and its SVD) is built.
        let ok = if m == 6 {
            crate::dense::inverse6::inverse_transpose_cols(&cols, 6, &mut w)
        } else {
            inverse_transpose_cols(&cols[..m], m, &mut w[..m]).is_ok()
        };
        if !ok {
            return false;
        }
        for b in self.basis.iter_mut() {
            *b = Vector6::zeros();
        }
        for a in 0..m {
            self.basis[sub[a]] = w[a];
        }
        self.pinned_fit(false);
        let kmax_sub = sub[..m]
            .iter()
            .map(|&i| self.u[i])
            .fold(f64::NEG_INFINITY, f64::max);
        for i in 0..n {
            if self.xfix[i] {
                self.u[i] = (kmax_sub + 3.0 * 10f64.ln()).min(self.hi[i]);
            }
        }
        true
    }

    /// Warm-started stiffness-space solve from `k0` (e.g. the solution at a nearby posture): no global search,
    /// no allocation once the solver and `out` have been used with this (m, n).
    #[allow(clippy::too_many_arguments)]
    pub fn solve_warm_into(
        &mut self,
        j: &DMatrix<f64>,
        target: &CartesianStiffness,
        weights: &WeightMatrix,
        bounds: &JointStiffnessBounds,
        k0: &[f64],
        options: &SolveOptions,
        out: &mut StiffnessSolution,
    ) -> Result<()> {
        self.prepare(j, target, weights, bounds)?;
        if k0.len() != self.n {
            return Err(StiffnessError::DimensionMismatch {
                what: "warm-start stiffness k0",
                expected: self.n.to_string(),
                got: k0.len().to_string(),
            });
        }
        self.evaluations = 0;
        self.want_errors = options.error_vector;
        self.use_newton = options.newton;
        for (i, &k) in k0.iter().enumerate() {
            if self.rigid[i] {
                self.u[i] = f64::INFINITY;
                continue;
            }
            if k.is_nan() || k <= 0.0 {
                return Err(StiffnessError::InvalidJointStiffness { joint: i, value: k });
            }
            self.u[i] = k.ln().clamp(self.lo[i], self.hi[i]);
        }
        let run = self.local(options.max_iterations, options.kkt_tolerance, LAMBDA_WARM)?;
        self.finish(MethodUsed::Warm, run.iterations, 1, run.stop, out)
    }
}

/// A bounded stiffness solve that follows a slowly changing problem (a moving posture or target): the first
/// solve, and the first after [`TrackingSolver::reset`], uses `options` as given (by default the global
/// multi-start for n > m); later solves warm-start from the previous optimum
/// ([`StiffnessSolver::solve_warm_into`]). What a posture search or a Cartesian control loop calls at every
/// step; allocates nothing after the first solve.
#[derive(Debug)]
pub struct TrackingSolver {
    solver: StiffnessSolver,
    solution: StiffnessSolution,
    warm: bool,
    /// Options of every solve (the cold one uses `options.method`).
    pub options: SolveOptions,
}

impl TrackingSolver {
    /// A tracking solver with these options.
    pub fn new(options: SolveOptions) -> Self {
        TrackingSolver {
            solver: StiffnessSolver::new(),
            solution: StiffnessSolution::empty(),
            warm: false,
            options,
        }
    }

    /// Solves for `j` and `target`: cold the first time, warm afterwards. On an error of a warm solve the
    /// previous warm start is kept.
    pub fn solve(
        &mut self,
        j: &DMatrix<f64>,
        target: &CartesianStiffness,
        weights: &WeightMatrix,
        bounds: &JointStiffnessBounds,
    ) -> Result<&StiffnessSolution> {
        if self.warm {
            let k0 = std::mem::take(&mut self.solution.k);
            let r = self.solver.solve_warm_into(
                j,
                target,
                weights,
                bounds,
                &k0,
                &self.options,
                &mut self.solution,
            );
            if r.is_err() {
                self.solution.k = k0;
            }
            r?;
        } else {
            self.solver.solve_into(
                j,
                target,
                weights,
                bounds,
                &self.options,
                &mut self.solution,
            )?;
            self.warm = true;
        }
        Ok(&self.solution)
    }

    /// A fresh solve with other options that leaves the tracked state alone (e.g. a global solve with the
    /// error vector for reporting).
    pub fn solve_fresh(
        &mut self,
        j: &DMatrix<f64>,
        target: &CartesianStiffness,
        weights: &WeightMatrix,
        bounds: &JointStiffnessBounds,
        options: &SolveOptions,
    ) -> Result<StiffnessSolution> {
        self.solver.solve(j, target, weights, bounds, options)
    }

    /// Forgets the warm start: the next solve is cold.
    pub fn reset(&mut self) {
        self.warm = false;
    }

    /// Makes `k` the warm start of the next solve (without solving).
    pub fn set_warm_start(&mut self, k: &[f64]) {
        self.solution.k.clear();
        self.solution.k.extend_from_slice(k);
        self.warm = true;
    }

    /// The last solution.
    pub fn solution(&self) -> &StiffnessSolution {
        &self.solution
    }
}
