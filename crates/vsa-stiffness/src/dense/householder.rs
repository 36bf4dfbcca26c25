//! Householder QR steps of the bounded least squares: the reduction of a tall problem to its triangular factor
//! and the least-squares solve on a subset of columns. Never the normal equations: their squared conditioning
//! lost two digits on stiffness ranges of 1e3 in our tests.

/// A read-only row-major matrix view: entry `(r, c)` is `data[r * cols + c]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RowMajor<'a> {
    /// The entries, row after row (at least `rows * cols`).
    pub(crate) data: &'a [f64],
    /// Number of rows.
    pub(crate) rows: usize,
    /// Number of columns (the leading dimension).
    pub(crate) cols: usize,
}

impl<'a> RowMajor<'a> {
    /// The view of `data` as a `rows x cols` matrix.
    pub(crate) fn new(data: &'a [f64], rows: usize, cols: usize) -> Self {
        debug_assert!(data.len() >= rows * cols);
        RowMajor { data, rows, cols }
    }

    /// Entry `(r, c)`.
    #[inline]
    pub(crate) fn at(&self, r: usize, c: usize) -> f64 {
        self.data[r * self.cols + c]
    }

    /// The rows as slices of `cols` entries.
    #[inline]
    pub(crate) fn row_slices(&self) -> impl Iterator<Item = &'a [f64]> {
        self.data.chunks_exact(self.cols).take(self.rows)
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

/// Caller-provided scratch of [`reduce`] and [`qr_lstsq`].
#[derive(Debug)]
pub(crate) struct QrScratch<'a> {
    /// Column-major copy of the matrix being factored (at least `rows * cols` entries).
    pub(crate) work: &'a mut [f64],
    /// The right-hand side being reflected (at least `rows` entries).
    pub(crate) rhs: &'a mut [f64],
}

/// Householder QR of `a` (p x n, p > n) against `t` (p entries): `R` (n x n, row-major, upper triangular) into
/// `r` and the first n entries of `Q^T t` into `tq`. The bounded problem on `(R, Q^T t)` has the same
/// minimiser and gradients as on `(A, t)`: `|A x - t|^2 = |R x - Q^T t|^2 + const`, and
/// `A^T (A x - t) = R^T (R x - Q^T t)`.
pub(crate) fn reduce(a: RowMajor<'_>, t: &[f64], s: QrScratch<'_>, r: &mut [f64], tq: &mut [f64]) {
    let (p, n) = (a.rows, a.cols);
    for c in 0..n {
        for row in 0..p {
            s.work[c * p + row] = a.at(row, c);
        }
    }
    s.rhs[..p].copy_from_slice(&t[..p]);
    for c in 0..n {
        let alpha = householder_column(s.work, p, c, n, s.rhs);
        // Row c of R: alpha on the diagonal, the reflected entries of the later columns to the right.
        for cc in 0..n {
            r[c * n + cc] = if cc < c {
                0.0
            } else if cc == c {
                alpha
            } else {
                s.work[cc * p + c]
            };
        }
        tq[c] = s.rhs[c];
    }
}

/// Least squares `min |A_F y - rhs|` over the columns `idx` of `a` (p x n), by Householder QR (the conditioning
/// is that of `A_F`, not its square). `s.rhs` holds the right-hand side on entry (p entries) and is
/// overwritten; `s.work` needs `p * min(p, idx.len())` entries, `colscale` and `y` `idx.len()`. Returns false if `A_F`
/// is numerically rank deficient.
pub(crate) fn qr_lstsq(
    a: RowMajor<'_>,
    idx: &[usize],
    s: QrScratch<'_>,
    colscale: &mut [f64],
    y: &mut [f64],
) -> bool {
    let (p, k) = (a.rows, idx.len());
    if k > p {
        // More free columns than rows: rank deficient (and `work` holds only p columns of p).
        return false;
    }
    let (work, rhs) = (s.work, s.rhs);
    // Column-major copy of A_F, each column scaled to unit norm (undone after the solve): the rank test
    // then judges directions, not units.
    for (c, &i) in idx.iter().enumerate() {
        let mut nrm = 0.0;
        for r in 0..p {
            nrm += a.at(r, i) * a.at(r, i);
        }
        let inv = if nrm > 0.0 { 1.0 / nrm.sqrt() } else { 0.0 };
        for r in 0..p {
            work[c * p + r] = a.at(r, i) * inv;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dense::splitmix;

    /// The reduction keeps the least-squares problem: `|A x - t|^2 - |R x - Q^T t|^2` is the same constant for
    /// every x, and `R` is upper triangular.
    #[test]
    fn reduction_preserves_the_objective_up_to_a_constant() {
        let mut state = 21u64;
        let (p, n) = (9, 4);
        let a: Vec<f64> = (0..p * n).map(|_| splitmix(&mut state) - 0.5).collect();
        let t: Vec<f64> = (0..p).map(|_| splitmix(&mut state) - 0.5).collect();
        let (mut work, mut rhs) = (vec![0.0; p * n], vec![0.0; p]);
        let (mut r, mut tq) = (vec![0.0; n * n], vec![0.0; n]);
        let scratch = QrScratch {
            work: &mut work,
            rhs: &mut rhs,
        };
        reduce(RowMajor::new(&a, p, n), &t, scratch, &mut r, &mut tq);
        let mut constant = None;
        for _ in 0..5 {
            let x: Vec<f64> = (0..n).map(|_| splitmix(&mut state) * 4.0 - 2.0).collect();
            let full: f64 = (0..p)
                .map(|i| ((0..n).map(|c| a[i * n + c] * x[c]).sum::<f64>() - t[i]).powi(2))
                .sum();
            let red: f64 = (0..n)
                .map(|i| ((0..n).map(|c| r[i * n + c] * x[c]).sum::<f64>() - tq[i]).powi(2))
                .sum();
            let d = full - red;
            assert!(constant.is_none_or(|c: f64| (c - d).abs() < 1e-12), "{d}");
            constant = Some(d);
        }
        for i in 0..n {
            for c in 0..i {
                assert_eq!(r[i * n + c], 0.0);
            }
        }
    }

    #[test]
    fn column_subset_least_squares_and_rank_test() {
        // A (4 x 3) with column 2 = column 0: the subset {0, 1} solves, {0, 1, 2} is rank deficient.
        let a = [
            1.0, 2.0, 1.0, //
            0.0, 1.0, 0.0, //
            1.0, 0.0, 1.0, //
            2.0, 1.0, 2.0,
        ];
        let view = RowMajor::new(&a, 4, 3);
        let xs = [0.5, -2.0];
        let t: Vec<f64> = (0..4)
            .map(|r| view.at(r, 0) * xs[0] + view.at(r, 1) * xs[1])
            .collect();
        let (mut work, mut rhs) = (vec![0.0; 12], t.clone());
        let (mut cs, mut y) = ([0.0; 3], [0.0; 3]);
        let s = QrScratch {
            work: &mut work,
            rhs: &mut rhs,
        };
        assert!(qr_lstsq(view, &[0, 1], s, &mut cs, &mut y));
        assert!(
            (y[0] - xs[0]).abs() < 1e-14 && (y[1] - xs[1]).abs() < 1e-14,
            "{y:?}"
        );
        let mut rhs = t.clone();
        let s = QrScratch {
            work: &mut work,
            rhs: &mut rhs,
        };
        assert!(!qr_lstsq(view, &[0, 1, 2], s, &mut cs, &mut y));
        // More columns than rows: rank deficient, with a work buffer of only p x p entries.
        let wide = RowMajor::new(&a[..6], 2, 3);
        let (mut small, mut rhs) = (vec![0.0; 4], vec![1.0, 1.0]);
        let s = QrScratch {
            work: &mut small,
            rhs: &mut rhs,
        };
        assert!(!qr_lstsq(wide, &[0, 1, 2], s, &mut cs, &mut y));
    }
}
