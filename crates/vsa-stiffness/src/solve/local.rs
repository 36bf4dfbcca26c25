//! The local stiffness-space solve: projected Levenberg-Marquardt on `u = ln k` with an active set, the Newton
//! step with the full Hessian when it is positive definite on the free joints, otherwise the Gauss-Newton step.

use super::eval::Evaluation;
use super::problem::Problem;
use super::{HessianModel, StopReason};
use crate::dense::cholesky::cholesky_solve;
use crate::dense::dot;
use crate::dense::householder::RowMajor;
use crate::error::Result;

/// Initial Levenberg-Marquardt damping (relative to the Gauss-Newton diagonal) of a solve from a start far from
/// the optimum: more damping means fewer rejected steps (measured: n = 7 local solve 24 -> 19 us from 1e-3).
pub(super) const LAMBDA_COLD: f64 = 1e-1;
/// Initial damping of a warm re-solve near the previous optimum, and of the global mode's starts (with 1e-1
/// there the default global solve matched the best of 24 starts on 148/150 instead of 150/150 7-DoF tasks).
pub(super) const LAMBDA_WARM: f64 = 1e-3;

/// Distance in log-stiffness (relative stiffness 1e-10) below which a step lands exactly on a bound.
const SNAP: f64 = 1e-10;

/// Limits and model of one local solve.
#[derive(Debug, Clone, Copy)]
pub(super) struct LocalSettings {
    /// Iteration cap.
    pub(super) max_iterations: usize,
    /// Stop when the relative projected gradient ([`Evaluation::kkt`]) is below this.
    pub(super) kkt_tolerance: f64,
    /// Initial damping ([`LAMBDA_COLD`] or [`LAMBDA_WARM`]).
    pub(super) lambda0: f64,
    /// Which Hessian the step uses.
    pub(super) hessian: HessianModel,
}

/// Outcome of one local solve.
#[derive(Debug, Clone, Copy)]
pub(super) struct LocalRun {
    /// Objective `|r|^2` at the end point.
    pub(super) f: f64,
    /// Iterations taken.
    pub(super) iterations: usize,
    /// Why it stopped.
    pub(super) stop: StopReason,
}

/// Buffers of the local solve for n joints and p = m(m+1)/2 residuals. Matrices are row-major.
#[derive(Debug, Clone)]
pub(super) struct LmWorkspace {
    /// The trial point of a step in log-stiffness (n).
    ut: Vec<f64>,
    /// The free joints of the current step, `idx[..k]` (n).
    idx: Vec<usize>,
    /// Residual Jacobian with respect to the free `u`, one contiguous column of p entries per free joint
    /// (p x n).
    jr: Vec<f64>,
    /// Gauss-Newton matrix `Jr^T Jr`, entries `h[i * n + j]` for free joints i, j (n x n).
    h: Vec<f64>,
    /// Second-order part of the Hessian, same layout as `h` (n x n; filled for [`HessianModel::Full`] only).
    h2: Vec<f64>,
    /// The damped system on the free joints, `k x k` in its first k * k entries (n x n).
    hred: Vec<f64>,
    /// Its Cholesky factor (n x n).
    lfac: Vec<f64>,
    /// Its right-hand side, the negative gradient on the free joints (n).
    gred: Vec<f64>,
    /// The step on the free joints (n).
    d: Vec<f64>,
}

impl LmWorkspace {
    /// An empty workspace (n = 0).
    pub(super) fn new() -> Self {
        Self::sized(0, 0)
    }

    /// Buffers for n joints and `entries` residuals.
    pub(super) fn sized(n: usize, entries: usize) -> Self {
        LmWorkspace {
            ut: vec![0.0; n],
            idx: vec![0; n],
            jr: vec![0.0; entries * n],
            h: vec![0.0; n * n],
            h2: vec![0.0; n * n],
            hred: vec![0.0; n * n],
            lfac: vec![0.0; n * n],
            gred: vec![0.0; n],
            d: vec![0.0; n],
        }
    }

    /// Runs the projected Levenberg-Marquardt method from `u` (n log-stiffnesses, clamped into the bounds
    /// first), leaving the end point in `u`. Fails only if `K_C` cannot be evaluated at the start.
    pub(super) fn run(
        &mut self,
        p: &Problem,
        e: &mut Evaluation,
        u: &mut Vec<f64>,
        s: &LocalSettings,
    ) -> Result<LocalRun> {
        for i in 0..p.n {
            u[i] = u[i].clamp(p.lo[i], p.hi[i]);
        }
        if !e.eval_k(p, u) {
            return Err(p.rank_error());
        }
        let mut f = e.residuals(p);
        e.derivatives(p);
        // Whether `h` and `h2` belong to the current point and free set: the free set depends only on u and g,
        // which a rejected step leaves as they were.
        let mut hessian_valid = false;
        let mut lambda = s.lambda0;
        let mut iterations = 0;
        let stop = loop {
            if iterations >= s.max_iterations {
                break StopReason::MaxIterations;
            }
            if e.kkt(p, u, f) <= s.kkt_tolerance {
                break StopReason::Converged;
            }
            iterations += 1;
            let k = self.select_free_set(p, e, u);
            if k == 0 {
                break StopReason::Converged;
            }
            if !hessian_valid {
                self.hessian(p, e, k, s.hessian);
                hessian_valid = true;
            }
            if !self.solve_step(p, e, k, lambda, s.hessian) {
                lambda *= 10.0;
                if lambda > 1e12 {
                    break StopReason::Stalled;
                }
                continue;
            }
            if self.trial_point(p, u, k) < 1e-15 {
                break StopReason::Stalled;
            }
            match self.try_step(p, e, u, f) {
                Some(ft) => {
                    let decrease = f - ft;
                    f = ft;
                    hessian_valid = false;
                    lambda = (lambda * 0.3).max(1e-9);
                    if decrease <= 1e-15 * f.max(p.tnorm2 * 1e-30)
                        && e.kkt(p, u, f) <= s.kkt_tolerance.sqrt()
                    {
                        break StopReason::Stalled;
                    }
                }
                None => {
                    // Rejected: g and H still belong to the accepted point; K, c and r are refreshed by the
                    // next accepted evaluation (and when the solution is filled), so nothing needs restoring.
                    lambda *= 4.0;
                    if lambda > 1e12 {
                        break StopReason::Stalled;
                    }
                }
            }
        };
        Ok(LocalRun {
            f,
            iterations,
            stop,
        })
    }

    /// Evaluates the trial point `ut`; if it decreases the objective below `f`, makes it the current point
    /// `u` (with its derivatives) and returns its objective.
    fn try_step(
        &mut self,
        p: &Problem,
        e: &mut Evaluation,
        u: &mut Vec<f64>,
        f: f64,
    ) -> Option<f64> {
        let ft = if e.eval_k(p, &self.ut) {
            e.residuals(p)
        } else {
            f64::INFINITY
        };
        if ft < f {
            std::mem::swap(u, &mut self.ut);
            e.derivatives(p);
            Some(ft)
        } else {
            None
        }
    }

    /// The active set: joints on a bound whose gradient pushes outwards (and rigid joints) are held; the free
    /// ones go into `idx[..k]`. Returns k.
    fn select_free_set(&mut self, p: &Problem, e: &Evaluation, u: &[f64]) -> usize {
        let mut k = 0;
        for i in 0..p.n {
            let held = p.rigid[i]
                || (u[i] <= p.lo[i] && e.g[i] > 0.0)
                || (u[i] >= p.hi[i] && e.g[i] < 0.0);
            if !held {
                self.idx[k] = i;
                k += 1;
            }
        }
        k
    }

    /// Gauss-Newton matrix `H = Jr^T Jr` and (for [`HessianModel::Full`]) the second-order part `h2` on the free
    /// joints `idx[..k]` (entries `h[i * n + j]` for free i, j; the others are not touched). The residual
    /// Jacobian with respect to `u = ln k` is `sw_p c_i v_a v_b` (`v = K J_i`), stored per free joint so that
    /// the products are contiguous dot products.
    fn hessian(&mut self, p: &Problem, e: &Evaluation, k: usize, model: HessianModel) {
        let (n, np) = (p.n, p.entries());
        for a in 0..k {
            let i = self.idx[a];
            let v = e.v[i];
            let ci = e.c[i];
            let col = &mut self.jr[a * np..(a + 1) * np];
            for ((out, &(x, y)), &sw) in col.iter_mut().zip(&p.pairs).zip(&p.sw) {
                *out = sw * ci * v[x] * v[y];
            }
        }
        // Second-order part of the Hessian, M_ij = <R, d2K/du_i du_j> with R the weighted residual matrix:
        // d2K/du_i du_j = -delta_ij c_i v_i v_i^T + c_i c_j s_ij (v_i v_j^T + v_j v_i^T), s_ij = J_i^T K J_j,
        // so M_ij = 2 c_i c_j s_ij (v_i^T R v_j) - delta_ij c_i (v_i^T R v_i).
        for a in 0..k {
            let i = self.idx[a];
            let ji = &self.jr[a * np..(a + 1) * np];
            for b in 0..=a {
                let j = self.idx[b];
                let s = dot(ji, &self.jr[b * np..(b + 1) * np]);
                self.h[i * n + j] = s;
                self.h[j * n + i] = s;
                if model == HessianModel::Full {
                    let sij = p.cols[i].dot(&e.v[j]);
                    let pij = e.v[i].dot(&e.rv[j]);
                    let mut mij = 2.0 * e.c[i] * e.c[j] * sij * pij;
                    if i == j {
                        mij -= e.c[i] * pij;
                    }
                    self.h2[i * n + j] = mij;
                    self.h2[j * n + i] = mij;
                }
            }
        }
    }

    /// The damped step on the free joints into `d[..k]`: the Newton step with the full Hessian when the model
    /// is [`HessianModel::Full`] and that system is positive definite (near a minimum: quadratic convergence
    /// even with a non-zero residual), otherwise the Gauss-Newton step. False if neither system is positive
    /// definite.
    fn solve_step(
        &mut self,
        p: &Problem,
        e: &Evaluation,
        k: usize,
        lambda: f64,
        model: HessianModel,
    ) -> bool {
        (model == HessianModel::Full && self.damped_solve(p, e, k, lambda, true))
            || self.damped_solve(p, e, k, lambda, false)
    }

    /// Solves `(H + lambda diag(H) + ridge) d = -g` on the free joints, with `H` the Gauss-Newton matrix plus
    /// (if `second_order`) its second-order part.
    fn damped_solve(
        &mut self,
        p: &Problem,
        e: &Evaluation,
        k: usize,
        lambda: f64,
        second_order: bool,
    ) -> bool {
        let n = p.n;
        for a in 0..k {
            let i = self.idx[a];
            self.gred[a] = -e.g[i];
            for b in 0..k {
                let j = self.idx[b];
                let gn = self.h[i * n + j];
                let mut hij = if second_order {
                    gn + self.h2[i * n + j]
                } else {
                    gn
                };
                if a == b {
                    hij += lambda * (gn + 1e-12 * p.tnorm2.max(f64::MIN_POSITIVE));
                }
                self.hred[a * k + b] = hij;
            }
        }
        let system = RowMajor::new(&self.hred[..k * k], k, k);
        cholesky_solve(system, &self.gred, &mut self.lfac[..k * k], &mut self.d).is_ok()
    }

    /// The trial point `ut = u + d` on the free joints (steps capped at 3 decades of e, clamped into the
    /// bounds, snapped onto a bound within [`SNAP`]); returns the largest move.
    fn trial_point(&mut self, p: &Problem, u: &[f64], k: usize) -> f64 {
        self.ut.copy_from_slice(u);
        let mut moved = 0.0f64;
        for a in 0..k {
            let i = self.idx[a];
            let step = self.d[a].clamp(-3.0, 3.0);
            let mut v = (u[i] + step).clamp(p.lo[i], p.hi[i]);
            // Snap onto a bound the step (nearly) reaches: many optima sit exactly on a bound, and a joint left
            // a hair above it would count as free with a non-zero gradient.
            if v - p.lo[i] < SNAP {
                v = p.lo[i];
            } else if p.hi[i] - v < SNAP {
                v = p.hi[i];
            }
            self.ut[i] = v;
            moved = moved.max((self.ut[i] - u[i]).abs());
        }
        moved
    }
}
