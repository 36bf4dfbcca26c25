//! Bounded linear least squares `min sum_p (A x - t)_p^2` subject to `lo <= x <= hi` for the small problems
//! of this crate (at most 21 residuals, n unknowns): an active-set method in the style of Lawson and Hanson's
//! NNLS, each subproblem solved by Householder QR of the free columns (never the normal equations, whose
//! squared conditioning lost two digits on stiffness ranges of 1e3 in our tests). When there are more
//! residuals than unknowns, one QR of the whole matrix first reduces the problem to its n x n triangular
//! factor (same minimiser, same gradients), and the active set starts from the unconstrained minimiser
//! clamped into the box.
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
    colscale: Vec<f64>,
    /// Held values (0 for free variables) and column norms of A.
    xheld: Vec<f64>,
    colnorm: Vec<f64>,
    /// Variables held because the free set was rank deficient.
    stuck: Vec<bool>,
    idx: Vec<usize>,
    /// `R` of the QR factorisation of `A` (n x n, row-major) and `Q^T t` (n entries), when `p > n`.
    rmat: Vec<f64>,
    tred: Vec<f64>,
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
            colscale: vec![0.0; n],
            stuck: vec![false; n],
            xheld: vec![0.0; n],
            colnorm: vec![0.0; n],
            idx: vec![0; n],
            rmat: vec![0.0; n * n],
            tred: vec![0.0; n],
        }
    }
}

/// One Householder step on the column-major `work` (`p` rows, column `c` at `work[c * p..]`): the reflector
/// that maps rows `c..p` of column `c` to `alpha e1`, stored in place of that column, applied to the columns
/// `c + 1..k` and to `rhs`. Returns `alpha = R_cc` (0 for a zero column, to which nothing is applied).
fn householder_column(work: &mut [f64], p: usize, c: usize, k: usize, rhs: &mut [f64]) -> f64 {
    let norm2: f64 = work[c * p + c..(c + 1) * p].iter().map(|x| x * x).sum();
    let norm = norm2.sqrt();
    let x0 = work[c * p + c];
    let alpha = if x0 > 0.0 { -norm } else { norm };
    // v = x - alpha e1 in place; v^T v = 2 (|x|^2 - alpha x0).
    let vtv = 2.0 * (norm2 - alpha * x0);
    if norm > 0.0 && vtv > 0.0 {
        work[c * p + c] = x0 - alpha;
        let beta = 2.0 / vtv;
        let (head, tail) = work.split_at_mut((c + 1) * p);
        let v = &head[c * p + c..(c + 1) * p];
        for cc in 0..k - c - 1 {
            let col = &mut tail[cc * p + c..(cc + 1) * p];
            let d: f64 = v.iter().zip(col.iter()).map(|(x, y)| x * y).sum::<f64>() * beta;
            for (y, x) in col.iter_mut().zip(v) {
                *y -= d * x;
            }
        }
        let col = &mut rhs[c..p];
        let d: f64 = v.iter().zip(col.iter()).map(|(x, y)| x * y).sum::<f64>() * beta;
        for (y, x) in col.iter_mut().zip(v) {
            *y -= d * x;
        }
    }
    alpha
}

/// Householder QR of the row-major `p x n` matrix `a` (p > n): `R` (n x n, row-major, upper triangular) into
/// `r` and the first n entries of `Q^T t` into `tq`. `work` holds `p * n` entries and `tw` p. The bounded
/// problem on `(R, Q^T t)` has the same minimiser and gradients as on `(A, t)`: `|A x - t|^2 = |R x - Q^T t|^2
/// + const`, and `A^T (A x - t) = R^T (R x - Q^T t)`.
#[allow(clippy::too_many_arguments)]
fn reduce(
    a: &[f64],
    p: usize,
    n: usize,
    t: &[f64],
    work: &mut [f64],
    tw: &mut [f64],
    r: &mut [f64],
    tq: &mut [f64],
) {
    for c in 0..n {
        for row in 0..p {
            work[c * p + row] = a[row * n + c];
        }
    }
    tw[..p].copy_from_slice(&t[..p]);
    for c in 0..n {
        let alpha = householder_column(work, p, c, n, tw);
        // Row c of R: alpha on the diagonal, the reflected entries of the later columns to the right.
        for cc in 0..n {
            r[c * n + cc] = if cc < c {
                0.0
            } else if cc == c {
                alpha
            } else {
                work[cc * p + c]
            };
        }
        tq[c] = tw[c];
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
/// `p * k` entries, `colscale` `k`, `y` receives `k`. Returns false if `A_F` is numerically rank deficient.
#[allow(clippy::too_many_arguments)]
fn qr_lstsq(
    a: &[f64],
    p: usize,
    n: usize,
    idx: &[usize],
    k: usize,
    rhs: &mut [f64],
    work: &mut [f64],
    colscale: &mut [f64],
    y: &mut [f64],
) -> bool {
    // Column-major copy of A_F, each column scaled to unit norm (undone after the solve): the rank test
    // then judges directions, not units.
    for (c, &i) in idx[..k].iter().enumerate() {
        let mut nrm = 0.0;
        for r in 0..p {
            nrm += a[r * n + i] * a[r * n + i];
        }
        let inv = if nrm > 0.0 { 1.0 / nrm.sqrt() } else { 0.0 };
        for r in 0..p {
            work[c * p + r] = a[r * n + i] * inv;
        }
        colscale[c] = inv;
    }
    let mut rmax: f64 = 0.0;
    for c in 0..k {
        let alpha = householder_column(work, p, c, k, rhs);
        if alpha == 0.0 {
            return false;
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
    for c in 0..k {
        y[c] = rhs[c] * colscale[c];
    }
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
    let tnorm: f64 = t[..p].iter().map(|v| v * v).sum::<f64>().sqrt();
    if p > n {
        // One QR of the whole design matrix, then every active-set subproblem has n rows instead of p.
        let mut r = std::mem::take(&mut ws.rmat);
        let mut tq = std::mem::take(&mut ws.tred);
        reduce(a, p, n, t, &mut ws.qr, &mut ws.rhs, &mut r, &mut tq);
        // Start from the unconstrained minimiser (one back substitution with R) clamped into the box, when
        // R is well conditioned and nothing is pinned: the clamped set is usually the optimal active set, so the
        // first subproblem is often the last.
        let dmax = (0..n).map(|i| r[i * n + i].abs()).fold(0.0, f64::max);
        if !fixed[..n].iter().any(|f| *f) && (0..n).all(|i| r[i * n + i].abs() > 1e-10 * dmax) {
            for i in (0..n).rev() {
                let mut s = tq[i];
                for c in i + 1..n {
                    s -= r[i * n + c] * ws.sub[c];
                }
                ws.sub[i] = s / r[i * n + i];
            }
            for i in 0..n {
                x[i] = ws.sub[i].clamp(lo[i], hi[i]);
            }
        }
        let its = active_set(ws, &r, n, &tq, tnorm, lo, hi, fixed, x);
        ws.rmat = r;
        ws.tred = tq;
        its
    } else {
        active_set(ws, a, p, t, tnorm, lo, hi, fixed, x)
    }
}

/// The active-set iterations of [`solve`] on `(a, t)` (`p` rows); `tnorm` sets the scale of the optimality test.
#[allow(clippy::too_many_arguments)]
fn active_set(
    ws: &mut BoxLsWorkspace,
    a: &[f64],
    p: usize,
    t: &[f64],
    tnorm: f64,
    lo: &[f64],
    hi: &[f64],
    fixed: &[bool],
    x: &mut [f64],
) -> usize {
    let n = ws.n;
    for i in 0..n {
        ws.free[i] = !fixed[i] && x[i] > lo[i] && x[i] < hi[i];
        ws.stuck[i] = false;
        let mut cn = 0.0;
        for r in 0..p {
            cn += a[r * n + i] * a[r * n + i];
        }
        ws.colnorm[i] = cn.sqrt().max(f64::MIN_POSITIVE);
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
            // rhs = t - A_B x_B (branch-free: the free variables contribute zero).
            for j in 0..n {
                ws.xheld[j] = if ws.free[j] { 0.0 } else { x[j] };
            }
            for (r, row) in a.chunks_exact(n).take(p).enumerate() {
                let s: f64 = row.iter().zip(&ws.xheld).map(|(aij, xj)| aij * xj).sum();
                ws.rhs[r] = t[r] - s;
            }
            if !qr_lstsq(
                a,
                p,
                n,
                &ws.idx,
                k,
                &mut ws.rhs,
                &mut ws.qr,
                &mut ws.colscale,
                &mut ws.sub,
            ) {
                // Rank-deficient free set (more free variables than independent equations): hold the last
                // freed variable where it is and never release it again in this solve.
                let i = ws.idx[k - 1];
                ws.free[i] = false;
                ws.stuck[i] = true;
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
        for (r, row) in a.chunks_exact(n).take(p).enumerate() {
            let s: f64 = row.iter().zip(x.iter()).map(|(aij, xj)| aij * xj).sum();
            ws.res[r] = s - t[r];
        }
        let mut worst = 0.0;
        let mut release = None;
        for i in 0..n {
            if ws.free[i] || fixed[i] || ws.stuck[i] {
                continue;
            }
            let mut gr = 0.0;
            for r in 0..p {
                gr += a[r * n + i] * ws.res[r];
            }
            let scale = ws.colnorm[i];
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
            Some(i) => ws.free[i] = true,
            None => break,
        }
    }
    iterations
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: every assignment of (lower, upper, free) to the variables; keep the best feasible one.
    fn brute(a: &[f64], p: usize, n: usize, t: &[f64], lo: &[f64], hi: &[f64]) -> f64 {
        let mut best = f64::INFINITY;
        let total = 3usize.pow(n as u32);
        for code in 0..total {
            let mut c = code;
            let mut x = vec![0.0; n];
            let mut free = Vec::new();
            for i in 0..n {
                match c % 3 {
                    0 => x[i] = lo[i],
                    1 => x[i] = hi[i],
                    _ => free.push(i),
                }
                c /= 3;
            }
            if !free.is_empty() {
                let af = nalgebra::DMatrix::from_fn(p, free.len(), |r, k| a[r * n + free[k]]);
                let rhs = nalgebra::DVector::from_fn(p, |r, _| {
                    t[r] - (0..n)
                        .filter(|i| !free.contains(i))
                        .map(|i| a[r * n + i] * x[i])
                        .sum::<f64>()
                });
                let Ok(sol) = af.clone().svd(true, true).solve(&rhs, 1e-14) else {
                    continue;
                };
                for (k, &i) in free.iter().enumerate() {
                    x[i] = sol[k];
                }
                if free
                    .iter()
                    .any(|&i| x[i] < lo[i] - 1e-12 || x[i] > hi[i] + 1e-12)
                {
                    continue;
                }
            }
            let f: f64 = (0..p)
                .map(|r| ((0..n).map(|i| a[r * n + i] * x[i]).sum::<f64>() - t[r]).powi(2))
                .sum();
            best = best.min(f);
        }
        best
    }

    #[test]
    fn active_set_matches_brute_force() {
        let mut state = 12345u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..300 {
            let (n, p) = (2 + case % 4, 6 + case % 5);
            let scale: Vec<f64> = (0..n).map(|_| 10f64.powf(4.0 * rnd() - 2.0)).collect();
            let a: Vec<f64> = (0..p * n).map(|k| (rnd() - 0.5) * scale[k % n]).collect();
            let t: Vec<f64> = (0..p).map(|_| rnd() - 0.5).collect();
            let lo: Vec<f64> = (0..n).map(|i| (rnd() - 0.8) / scale[i]).collect();
            let hi: Vec<f64> = (0..n).map(|i| lo[i] + rnd() / scale[i]).collect();
            let mut ws = BoxLsWorkspace::new(n);
            let mut x: Vec<f64> = (0..n).map(|i| 0.5 * (lo[i] + hi[i])).collect();
            solve(&mut ws, &a, p, &t, &lo, &hi, &vec![false; n], &mut x);
            let f: f64 = (0..p)
                .map(|r| ((0..n).map(|i| a[r * n + i] * x[i]).sum::<f64>() - t[r]).powi(2))
                .sum();
            let b = brute(&a, p, n, &t, &lo, &hi);
            assert!(
                f <= b * (1.0 + 1e-9) + 1e-14,
                "case {case}: active set {f} vs brute force {b}"
            );
            assert!((0..n).all(|i| x[i] >= lo[i] && x[i] <= hi[i]));
        }
    }
}

#[cfg(test)]
mod exact_tests {
    use super::*;

    #[test]
    fn interior_exact_solution_is_recovered() {
        let mut state = 777u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..50 {
            let (n, p) = (6 + case % 5, 21);
            let a: Vec<f64> = (0..p * n).map(|_| rnd() - 0.5).collect();
            let xs: Vec<f64> = (0..n).map(|_| 0.2 + 0.6 * rnd()).collect();
            let t: Vec<f64> = (0..p)
                .map(|r| (0..n).map(|i| a[r * n + i] * xs[i]).sum())
                .collect();
            let mut ws = BoxLsWorkspace::new(n);
            let mut x = vec![0.5; n];
            solve(
                &mut ws,
                &a,
                p,
                &t,
                &vec![0.0; n],
                &vec![1.0; n],
                &vec![false; n],
                &mut x,
            );
            for i in 0..n {
                assert!((x[i] - xs[i]).abs() < 1e-10, "case {case}: {x:?} vs {xs:?}");
            }
        }
    }
}
