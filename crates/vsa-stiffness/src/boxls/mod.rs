//! Bounded linear least squares `min sum_p (A x - t)_p^2` subject to `lo <= x <= hi` for the small problems
//! of this crate (at most m(m+1)/2 = 21 residuals, n unknowns): an active-set method in the style of Lawson
//! and Hanson's NNLS, each subproblem solved by Householder QR of the free columns (never the normal
//! equations; see [`crate::dense::householder`]). When there are more residuals than unknowns, one QR of the
//! whole matrix first reduces the problem to its n x n triangular factor (same minimiser, same gradients), and
//! the active set starts from the unconstrained minimiser clamped into the box.
//!
//! The rows of `A` and `t` are already weighted (multiplied by `sqrt(w_p)`). All buffers live in a
//! [`BoxLsWorkspace`] sized for the largest problem; solving allocates nothing.

use crate::dense::householder::{QrScratch, RowMajor, qr_lstsq, reduce};

/// One bounded least-squares problem: `min |A x - t|^2` subject to `lo <= x <= hi`, with `x_i` pinned at its
/// start where `fixed[i]`. `lo[i]` may be `-inf` and `hi[i]` `+inf`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BoxLsProblem<'a> {
    /// The weighted design matrix (p x n).
    pub(crate) a: RowMajor<'a>,
    /// The weighted right-hand side (p entries).
    pub(crate) t: &'a [f64],
    /// Lower bounds (n entries).
    pub(crate) lo: &'a [f64],
    /// Upper bounds (n entries).
    pub(crate) hi: &'a [f64],
    /// Variables held at their start (n entries).
    pub(crate) fixed: &'a [bool],
}

/// Scratch for [`solve`], sized by [`BoxLsWorkspace::new`] for at most `max_rows` residuals and `n` unknowns.
#[derive(Debug, Clone)]
pub(crate) struct BoxLsWorkspace {
    /// The triangular reduction of a tall problem.
    reduced: Reduced,
    /// The buffers of the active-set iterations.
    iter: ActiveSetWork,
}

/// `R` and `Q^T t` of the QR reduction of a problem with more rows than unknowns.
#[derive(Debug, Clone)]
struct Reduced {
    /// `R` (n x n, row-major, upper triangular).
    rmat: Vec<f64>,
    /// The first n entries of `Q^T t`.
    tred: Vec<f64>,
}

/// The active-set state and the buffers of its subproblems.
#[derive(Debug, Clone)]
struct ActiveSetWork {
    /// Number of unknowns.
    n: usize,
    /// Whether each variable is in the free set (n).
    free: Vec<bool>,
    /// Variables held because the free set was rank deficient, never released again in this solve (n).
    stuck: Vec<bool>,
    /// The free variables in order, `idx[..k]` (n).
    idx: Vec<usize>,
    /// Solution of the current subproblem, one entry per free variable (n).
    sub: Vec<f64>,
    /// Right-hand side of the subproblem, `t - A_B x_B` (max(max_rows, n) entries).
    rhs: Vec<f64>,
    /// Residual `A x - t` of the optimality test (max_rows).
    res: Vec<f64>,
    /// Column-major QR work space (max_rows x n).
    qr: Vec<f64>,
    /// Unit-norm scaling of each free column in the subproblem QR (n).
    colscale: Vec<f64>,
    /// Held values, 0 for free variables (n).
    xheld: Vec<f64>,
    /// Column norms of A, the scale of the gradient test (n).
    colnorm: Vec<f64>,
}

impl BoxLsWorkspace {
    /// Buffers for problems of at most `max_rows` residuals and exactly `n` unknowns.
    pub(crate) fn new(max_rows: usize, n: usize) -> Self {
        BoxLsWorkspace {
            reduced: Reduced {
                rmat: vec![0.0; n * n],
                tred: vec![0.0; n],
            },
            iter: ActiveSetWork {
                n,
                free: vec![false; n],
                stuck: vec![false; n],
                idx: vec![0; n],
                sub: vec![0.0; n],
                rhs: vec![0.0; max_rows.max(n)],
                res: vec![0.0; max_rows],
                qr: vec![0.0; max_rows * n],
                colscale: vec![0.0; n],
                xheld: vec![0.0; n],
                colnorm: vec![0.0; n],
            },
        }
    }

    /// Grows the row buffers to `p` rows (only if a problem is larger than the workspace was sized for).
    fn ensure_rows(&mut self, p: usize) {
        let w = &mut self.iter;
        if w.res.len() < p {
            w.res.resize(p, 0.0);
            w.rhs.resize(p.max(w.n), 0.0);
        }
        if w.qr.len() < p * w.n {
            w.qr.resize(p * w.n, 0.0);
        }
    }
}

/// Solves the bounded problem. `x` holds a start on entry (it is clamped into the box) and the solution on
/// exit. Returns the number of active-set iterations.
pub(crate) fn solve(ws: &mut BoxLsWorkspace, problem: &BoxLsProblem<'_>, x: &mut [f64]) -> usize {
    let (p, n) = (problem.a.rows, problem.a.cols);
    debug_assert_eq!(n, ws.iter.n);
    ws.ensure_rows(p);
    for i in 0..n {
        x[i] = x[i].clamp(problem.lo[i], problem.hi[i]);
    }
    let tnorm: f64 = problem.t[..p].iter().map(|v| v * v).sum::<f64>().sqrt();
    if p <= n {
        return active_set(&mut ws.iter, problem, tnorm, x);
    }
    // One QR of the whole design matrix, then every active-set subproblem has n rows instead of p.
    let (red, w) = (&mut ws.reduced, &mut ws.iter);
    let scratch = QrScratch {
        work: &mut w.qr,
        rhs: &mut w.rhs,
    };
    reduce(problem.a, problem.t, scratch, &mut red.rmat, &mut red.tred);
    let (r, tq) = (&red.rmat, &red.tred);
    // Start from the unconstrained minimiser (one back substitution with R) clamped into the box, when R is
    // well conditioned and nothing is pinned: the clamped set is usually the optimal active set, so the first
    // subproblem is often the last.
    let dmax = (0..n).map(|i| r[i * n + i].abs()).fold(0.0, f64::max);
    if !problem.fixed[..n].iter().any(|f| *f) && (0..n).all(|i| r[i * n + i].abs() > 1e-10 * dmax) {
        for i in (0..n).rev() {
            let mut s = tq[i];
            for c in i + 1..n {
                s -= r[i * n + c] * w.sub[c];
            }
            w.sub[i] = s / r[i * n + i];
        }
        for i in 0..n {
            x[i] = w.sub[i].clamp(problem.lo[i], problem.hi[i]);
        }
    }
    let reduced = BoxLsProblem {
        a: RowMajor::new(r, n, n),
        t: tq,
        ..*problem
    };
    active_set(w, &reduced, tnorm, x)
}

/// The active-set iterations of [`solve`] on `problem`; `tnorm` (the norm of the original `t`) sets the scale
/// of the optimality test.
fn active_set(
    w: &mut ActiveSetWork,
    problem: &BoxLsProblem<'_>,
    tnorm: f64,
    x: &mut [f64],
) -> usize {
    let n = w.n;
    let a = problem.a;
    for i in 0..n {
        w.free[i] = !problem.fixed[i] && x[i] > problem.lo[i] && x[i] < problem.hi[i];
        w.stuck[i] = false;
        let mut cn = 0.0;
        for r in 0..a.rows {
            cn += a.at(r, i) * a.at(r, i);
        }
        w.colnorm[i] = cn.sqrt().max(f64::MIN_POSITIVE);
    }
    let mut iterations = 0;
    let max_iter = 6 * n + 10;
    while iterations < max_iter {
        iterations += 1;
        let mut k = 0;
        for i in 0..n {
            if w.free[i] {
                w.idx[k] = i;
                k += 1;
            }
        }
        if k > 0 && w.solve_free_set(problem, k, x) {
            continue;
        }
        if !w.release_worst_violator(problem, tnorm, x) {
            break;
        }
    }
    iterations
}

impl ActiveSetWork {
    /// Minimises over the free variables `idx[..k]` with the others held and moves `x` towards that minimiser
    /// as far as the box allows. Returns true if the free set changed (a variable hit a bound, or a
    /// rank-deficient free set had its last variable held): the caller then iterates again.
    fn solve_free_set(&mut self, problem: &BoxLsProblem<'_>, k: usize, x: &mut [f64]) -> bool {
        let (a, t, lo, hi) = (problem.a, problem.t, problem.lo, problem.hi);
        // rhs = t - A_B x_B (branch-free: the free variables contribute zero).
        for j in 0..self.n {
            self.xheld[j] = if self.free[j] { 0.0 } else { x[j] };
        }
        for (r, row) in a.row_slices().enumerate() {
            let s: f64 = row.iter().zip(&self.xheld).map(|(aij, xj)| aij * xj).sum();
            self.rhs[r] = t[r] - s;
        }
        let scratch = QrScratch {
            work: &mut self.qr,
            rhs: &mut self.rhs,
        };
        if !qr_lstsq(
            a,
            &self.idx[..k],
            scratch,
            &mut self.colscale,
            &mut self.sub,
        ) {
            // Rank-deficient free set (more free variables than independent equations): hold the last
            // freed variable where it is and never release it again in this solve.
            let i = self.idx[k - 1];
            self.free[i] = false;
            self.stuck[i] = true;
            return true;
        }
        let mut alpha: f64 = 1.0;
        let mut blocking = None;
        for (a_i, &i) in self.idx[..k].iter().enumerate() {
            let target = self.sub[a_i];
            let d = target - x[i];
            if target < lo[i] && d < 0.0 {
                let s = (lo[i] - x[i]) / d;
                if s < alpha {
                    alpha = s;
                    blocking = Some((i, lo[i]));
                }
            } else if target > hi[i] && d > 0.0 {
                let s = (hi[i] - x[i]) / d;
                if s < alpha {
                    alpha = s;
                    blocking = Some((i, hi[i]));
                }
            }
        }
        let alpha = alpha.max(0.0);
        for (a_i, &i) in self.idx[..k].iter().enumerate() {
            x[i] += alpha * (self.sub[a_i] - x[i]);
            x[i] = x[i].clamp(lo[i], hi[i]);
        }
        match blocking {
            Some((i, b)) => {
                x[i] = b;
                self.free[i] = false;
                true
            }
            None => false,
        }
    }

    /// At the minimiser on the free set: checks the held variables' gradients `A^T (A x - t)` and frees the
    /// one that violates optimality most (relative to its column norm). Returns false if none does (optimal).
    fn release_worst_violator(
        &mut self,
        problem: &BoxLsProblem<'_>,
        tnorm: f64,
        x: &[f64],
    ) -> bool {
        let (a, t, lo, hi) = (problem.a, problem.t, problem.lo, problem.hi);
        for (r, row) in a.row_slices().enumerate() {
            let s: f64 = row.iter().zip(x.iter()).map(|(aij, xj)| aij * xj).sum();
            self.res[r] = s - t[r];
        }
        let mut worst = 0.0;
        let mut release = None;
        for i in 0..self.n {
            if self.free[i] || problem.fixed[i] || self.stuck[i] {
                continue;
            }
            let mut gr = 0.0;
            for r in 0..a.rows {
                gr += a.at(r, i) * self.res[r];
            }
            let scale = self.colnorm[i];
            let viol = if x[i] <= lo[i] {
                -gr
            } else if x[i] >= hi[i] {
                gr
            } else {
                gr.abs()
            } / scale;
            if viol > worst && viol > 1e-13 * tnorm {
                worst = viol;
                release = Some(i);
            }
        }
        match release {
            Some(i) => {
                self.free[i] = true;
                true
            }
            None => false,
        }
    }
}

#[cfg(test)]
mod tests;
