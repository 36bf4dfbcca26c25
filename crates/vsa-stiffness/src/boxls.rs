//! Bounded linear least squares `min sum_p (A x - t)_p^2` subject to `lo <= x <= hi` for the small problems
//! of this crate (at most 21 residuals, n unknowns): an active-set method in the style of Lawson and Hanson's
//! NNLS, each subproblem solved by Householder QR of the free columns (never the normal equations, whose
//! squared conditioning lost two digits on stiffness ranges of 1e3 in our tests).
//!
//! The rows of `A` and `t` are already weighted (multiplied by `sqrt(w_p)`). All buffers live in a
//! [`BoxLsWorkspace`]; solving allocates nothing.

/// Scratch for [`solve`].
#[derive(Debug, Clone)]
pub(crate) struct BoxLsWorkspace {
    n: usize,
    free: Vec<bool>,
    /// Solution of the reduced system.
    sub: Vec<f64>,
    /// Right-hand side (p entries).
    rhs: Vec<f64>,
    /// Residual (p entries).
    res: Vec<f64>,
    /// QR work space (p x n).
    qr: Vec<f64>,
    idx: Vec<usize>,
}

impl BoxLsWorkspace {
    pub(crate) fn new(n: usize) -> Self {
        BoxLsWorkspace {
            n,
            free: vec![false; n],
            sub: vec![0.0; n],
            rhs: vec![0.0; 21.max(n)],
            res: vec![0.0; 21],
            qr: vec![0.0; 21 * n],
            idx: vec![0; n],
        }
    }
}

/// Cholesky solve of the `k x k` system in `a` (row-major, leading dimension `ld`), right-hand side `b`,
/// solution into `x`. A tiny ridge (relative 1e-14 of the diagonal) keeps rank-deficient systems solvable.
/// Returns false if the matrix is not positive (semi)definite.
pub(crate) fn cholesky_solve(
    a: &[f64],
    ld: usize,
    k: usize,
    b: &[f64],
    l: &mut [f64],
    x: &mut [f64],
) -> bool {
    let mut dmax: f64 = 0.0;
    for i in 0..k {
        dmax = dmax.max(a[i * ld + i].abs());
    }
    let ridge = 1e-14 * dmax.max(f64::MIN_POSITIVE);
    for i in 0..k {
        for j in 0..=i {
            let mut s = a[i * ld + j];
            if i == j {
                s += ridge;
            }
            for p in 0..j {
                s -= l[i * k + p] * l[j * k + p];
            }
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return false;
                }
                l[i * k + i] = s.sqrt();
            } else {
                l[i * k + j] = s / l[j * k + j];
            }
        }
    }
    for i in 0..k {
        let mut s = b[i];
        for p in 0..i {
            s -= l[i * k + p] * x[p];
        }
        x[i] = s / l[i * k + i];
    }
    for i in (0..k).rev() {
        let mut s = x[i];
        for p in i + 1..k {
            s -= l[p * k + i] * x[p];
        }
        x[i] = s / l[i * k + i];
    }
    true
}

/// Least squares `min |A_F y - rhs|` over the columns `idx[..k]` of the row-major `p x n` matrix `a`, by
/// Householder QR (no normal equations: the conditioning is that of `A_F`, not its square). `work` holds
/// `p * k` entries, `y` receives `k`. Returns false if `A_F` is numerically rank deficient.
#[allow(clippy::too_many_arguments)]
fn qr_lstsq(
    a: &[f64],
    p: usize,
    n: usize,
    idx: &[usize],
    k: usize,
    rhs: &mut [f64],
    work: &mut [f64],
    y: &mut [f64],
) -> bool {
    // Column-major copy of A_F.
    for (c, &i) in idx[..k].iter().enumerate() {
        for r in 0..p {
            work[c * p + r] = a[r * n + i];
        }
    }
    let mut rmax: f64 = 0.0;
    for c in 0..k {
        // Householder reflector for column c, rows c..p.
        let mut norm = 0.0;
        for r in c..p {
            norm += work[c * p + r] * work[c * p + r];
        }
        let norm = norm.sqrt();
        if norm == 0.0 {
            return false;
        }
        let x0 = work[c * p + c];
        let alpha = if x0 > 0.0 { -norm } else { norm };
        // v = x - alpha e1, stored in place; beta = 2 / v^T v.
        work[c * p + c] = x0 - alpha;
        let mut vtv = 0.0;
        for r in c..p {
            vtv += work[c * p + r] * work[c * p + r];
        }
        if vtv > 0.0 {
            let beta = 2.0 / vtv;
            for cc in c + 1..k {
                let mut d = 0.0;
                for r in c..p {
                    d += work[c * p + r] * work[cc * p + r];
                }
                let d = d * beta;
                for r in c..p {
                    work[cc * p + r] -= d * work[c * p + r];
                }
            }
            let mut d = 0.0;
            for r in c..p {
                d += work[c * p + r] * rhs[r];
            }
            let d = d * beta;
            for r in c..p {
                rhs[r] -= d * work[c * p + r];
            }
        }
        // R_cc = alpha (the reflected column is alpha e1); keep it on the diagonal slot of y for now.
        y[c] = alpha;
        rmax = rmax.max(alpha.abs());
    }
    for c in 0..k {
        if y[c].abs() <= 1e-13 * rmax {
            return false;
        }
    }
    // Back substitution with R: R_cc = y[c] (saved), R_{c,cc} = work[cc * p + c] for cc > c.
    for c in (0..k).rev() {
        let mut s = rhs[c];
        for cc in c + 1..k {
            s -= work[cc * p + c] * rhs[cc];
        }
        rhs[c] = s / y[c];
    }
    y[..k].copy_from_slice(&rhs[..k]);
    true
}

/// Solves the bounded problem. `a` is `p x n` row-major (`a[r * n + i]`), `t` has `p` entries. `x` holds a
/// feasible start on entry (it is clamped) and the solution on exit. `lo[i]` may be `-inf`, `hi[i]` `+inf`;
/// `fixed[i]` pins `x[i]` at its start. Returns the number of active-set iterations.
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve(
    ws: &mut BoxLsWorkspace,
    a: &[f64],
    p: usize,
    t: &[f64],
    lo: &[f64],
    hi: &[f64],
    fixed: &[bool],
    x: &mut [f64],
) -> usize {
    let n = ws.n;
    if ws.res.len() < p {
        ws.res.resize(p, 0.0);
        ws.rhs.resize(p.max(n), 0.0);
    }
    if ws.qr.len() < p * n {
        ws.qr.resize(p * n, 0.0);
    }
    for i in 0..n {
        x[i] = x[i].clamp(lo[i], hi[i]);
    }
    for i in 0..n {
        ws.free[i] = !fixed[i] && x[i] > lo[i] && x[i] < hi[i];
    }
    let mut iterations = 0;
    let max_iter = 6 * n + 10;
    while iterations < max_iter {
        iterations += 1;
        let mut k = 0;
        for i in 0..n {
            if ws.free[i] {
                ws.idx[k] = i;
                k += 1;
            }
        }
        let mut blocked = false;
        if k > 0 {
            // rhs = t - A_B x_B.
            for r in 0..p {
                let mut s = t[r];
                for j in 0..n {
                    if !ws.free[j] {
                        s -= a[r * n + j] * x[j];
                    }
                }
                ws.rhs[r] = s;
            }
            if !qr_lstsq(a, p, n, &ws.idx, k, &mut ws.rhs, &mut ws.qr, &mut ws.sub) {
                // Rank-deficient free set: hold the last freed variable and retry.
                let i = ws.idx[k - 1];
                ws.free[i] = false;
                continue;
            }
            let mut alpha: f64 = 1.0;
            let mut blocking = None;
            for (a_i, &i) in ws.idx[..k].iter().enumerate() {
                let target = ws.sub[a_i];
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
            for (a_i, &i) in ws.idx[..k].iter().enumerate() {
                x[i] += alpha * (ws.sub[a_i] - x[i]);
                x[i] = x[i].clamp(lo[i], hi[i]);
            }
            if let Some((i, b)) = blocking {
                x[i] = b;
                ws.free[i] = false;
                blocked = true;
            }
        }
        if blocked {
            continue;
        }
        // Optimal on the free set: check the held variables' gradients A^T (A x - t) and free the worst.
        for r in 0..p {
            let mut s = -t[r];
            for j in 0..n {
                s += a[r * n + j] * x[j];
            }
            ws.res[r] = s;
        }
        let mut worst = 0.0;
        let mut release = None;
        for i in 0..n {
            if ws.free[i] || fixed[i] {
                continue;
            }
            let (mut gr, mut cn) = (0.0, 0.0);
            for r in 0..p {
                gr += a[r * n + i] * ws.res[r];
                cn += a[r * n + i] * a[r * n + i];
            }
            let scale = cn.sqrt().max(f64::MIN_POSITIVE);
            let viol = if x[i] <= lo[i] {
                -gr
            } else if x[i] >= hi[i] {
                gr
            } else {
                gr.abs()
            } / scale;
            let tnorm: f64 = t[..p].iter().map(|v| v * v).sum::<f64>().sqrt();
            if viol > worst && viol > 1e-13 * tnorm {
                worst = viol;
                release = Some(i);
            }
        }
        match release {
            Some(i) => ws.free[i] = true,
            None => break,
        }
    }
    iterations
}
