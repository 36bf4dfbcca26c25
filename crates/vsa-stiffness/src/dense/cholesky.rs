//! Cholesky solve of a small symmetric positive (semi)definite system in caller-provided buffers: the
//! Levenberg-Marquardt step on the free joints (k x k, k <= n).

use super::householder::RowMajor;

/// A Cholesky factorisation met a pivot that is not positive (or NaN): the matrix is not positive definite.
/// `index` is the row of that pivot (faer's `LltError::NonPositivePivot` in miniature).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct NonPositivePivot {
    /// Row (and column) of the failing pivot.
    pub(crate) index: usize,
}

/// Solves `A x = b` for the square `k x k` matrix `a` (row-major, `a.rows == a.cols == k`) by Cholesky, the
/// factor into `l` (k * k entries, row-major lower triangle) and the solution into `x[..k]`. A tiny ridge
/// (relative 1e-14 of the largest diagonal entry) keeps rank-deficient semidefinite systems solvable.
pub(crate) fn cholesky_solve(
    a: RowMajor<'_>,
    b: &[f64],
    l: &mut [f64],
    x: &mut [f64],
) -> Result<(), NonPositivePivot> {
    let (k, ld, a) = (a.rows, a.cols, a.data);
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
                    return Err(NonPositivePivot { index: i });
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
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dense::splitmix;

    #[test]
    fn solves_random_spd_systems() {
        let mut state = 11u64;
        for k in 1..=10 {
            let b0: Vec<f64> = (0..k * k).map(|_| splitmix(&mut state) - 0.5).collect();
            // A = B B^T + 0.1 I.
            let a: Vec<f64> = (0..k * k)
                .map(|e| {
                    let (i, j) = (e / k, e % k);
                    let s: f64 = (0..k).map(|p| b0[i * k + p] * b0[j * k + p]).sum();
                    s + if i == j { 0.1 } else { 0.0 }
                })
                .collect();
            let xs: Vec<f64> = (0..k).map(|i| i as f64 - 1.5).collect();
            let b: Vec<f64> = (0..k)
                .map(|i| (0..k).map(|j| a[i * k + j] * xs[j]).sum())
                .collect();
            let (mut l, mut x) = (vec![0.0; k * k], vec![0.0; k]);
            let view = RowMajor::new(&a, k, k);
            cholesky_solve(view, &b, &mut l, &mut x).unwrap();
            for i in 0..k {
                assert!((x[i] - xs[i]).abs() < 1e-9, "k {k}: {x:?} vs {xs:?}");
            }
        }
    }

    #[test]
    fn names_the_first_non_positive_pivot() {
        // diag(1, 4, -1): the third pivot fails.
        let a = [1.0, 0.0, 0.0, 0.0, 4.0, 0.0, 0.0, 0.0, -1.0];
        let (mut l, mut x) = ([0.0; 9], [0.0; 3]);
        let r = cholesky_solve(RowMajor::new(&a, 3, 3), &[1.0; 3], &mut l, &mut x);
        assert_eq!(r, Err(NonPositivePivot { index: 2 }));
        let nan = [f64::NAN];
        let r = cholesky_solve(RowMajor::new(&nan, 1, 1), &[1.0], &mut l, &mut x);
        assert_eq!(r, Err(NonPositivePivot { index: 0 }));
    }
}
