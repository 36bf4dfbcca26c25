//! Inverses of 6 x 6 arrays on the stack: the SPD inverse through a Cholesky factor (`K_C = C_C^-1`, padded
//! with the identity beyond m) and the complete-pivoting inverse of the leading m x m block (`J^-T` of a
//! square task Jacobian, 1 <= m <= 6), which is also the rank test of that Jacobian.

use nalgebra::{Matrix6, Vector6};

use super::cholesky::NonPositivePivot;

/// Relative pivot size below which a Jacobian counts as singular: the smallest pivot of the complete-pivoting
/// elimination against the largest (the same test as on the pivots of a fully pivoted LU). The same value as
/// `NEAR_SINGULAR` of the redundant case, so that a square Jacobian is refused where a redundant one is.
pub(crate) const RANK_TOLERANCE: f64 = crate::error::NEAR_SINGULAR;

/// Inverse of a symmetric positive definite 6 x 6 matrix through its Cholesky factor, written out for the
/// fixed size (the generic routine is about a third slower). Fails on the first pivot that is not above
/// `floor` times its diagonal entry (or NaN); `floor = 0` accepts any positive pivot. A matrix that is
/// singular in exact arithmetic leaves a last pivot of round-off size, about 1e-16 of its diagonal.
#[inline]
pub(crate) fn spd_inverse6(a: &Matrix6<f64>, floor: f64) -> Result<Matrix6<f64>, NonPositivePivot> {
    let mut l = [[0.0f64; 6]; 6];
    for j in 0..6 {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= l[j][k] * l[j][k];
        }
        if d.is_nan() || d <= floor * a[(j, j)] || d <= 0.0 {
            return Err(NonPositivePivot { index: j });
        }
        let djj = d.sqrt();
        l[j][j] = djj;
        let inv = 1.0 / djj;
        for i in j + 1..6 {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            l[i][j] = s * inv;
        }
    }
    // W = L^-1 (lower triangular).
    let mut w = [[0.0f64; 6]; 6];
    for i in 0..6 {
        w[i][i] = 1.0 / l[i][i];
        for j in 0..i {
            let mut s = 0.0;
            for k in j..i {
                s -= l[i][k] * w[k][j];
            }
            w[i][j] = s * w[i][i];
        }
    }
    // A^-1 = W^T W.
    let mut out = Matrix6::zeros();
    for i in 0..6 {
        for j in 0..=i {
            let mut s = 0.0;
            for k in i..6 {
                s += w[k][i] * w[k][j];
            }
            out[(i, j)] = s;
            out[(j, i)] = s;
        }
    }
    Ok(out)
}

/// Inverse of the leading `m x m` block of `a` (1 <= m <= 6; the rest of `a` is ignored) by Gauss-Jordan
/// elimination with complete pivoting. Returns the inverse (zero outside the block) and the smallest and
/// largest pivot magnitudes: the pivots are those of the fully pivoted LU factorisation (Gauss-Jordan leaves
/// the Schur complement of the remaining rows and columns as LU does), so `pmin / pmax` is its rank test. A
/// zero or NaN pivot stops the elimination and reports `pmin = 0` (no NaN in the inverse).
pub(crate) fn inverse_full_pivot(a: &Matrix6<f64>, m: usize) -> (Matrix6<f64>, f64, f64) {
    // The 6 x 6 case gets its own copy with the size known at compile time (fully unrolled loops).
    if m == 6 {
        full_pivot_block(a, 6)
    } else {
        full_pivot_block(a, m.min(6))
    }
}

#[inline(always)]
fn full_pivot_block(a: &Matrix6<f64>, m: usize) -> (Matrix6<f64>, f64, f64) {
    let mut w = [[0.0f64; 6]; 6];
    let mut e = [[0.0f64; 6]; 6];
    for r in 0..m {
        for c in 0..m {
            w[r][c] = a[(r, c)];
        }
        e[r][r] = 1.0;
    }
    // colperm[k]: the original column now in position k.
    let mut colperm = [0usize, 1, 2, 3, 4, 5];
    let (mut pmin, mut pmax) = (f64::INFINITY, 0.0f64);
    for k in 0..m {
        let (mut pr, mut pc, mut best) = (k, k, -1.0f64);
        for (r, row) in w.iter().enumerate().take(m).skip(k) {
            for (c, v) in row.iter().enumerate().take(m).skip(k) {
                if v.abs() > best {
                    best = v.abs();
                    pr = r;
                    pc = c;
                }
            }
        }
        if best.is_nan() || best <= 0.0 {
            return (Matrix6::zeros(), 0.0, pmax.max(best.max(0.0)));
        }
        pmin = pmin.min(best);
        pmax = pmax.max(best);
        w.swap(k, pr);
        e.swap(k, pr);
        if pc != k {
            for row in w.iter_mut() {
                row.swap(k, pc);
            }
            colperm.swap(k, pc);
        }
        let inv = 1.0 / w[k][k];
        for c in 0..m {
            w[k][c] *= inv;
            e[k][c] *= inv;
        }
        let (wk, ek) = (w[k], e[k]);
        for r in 0..m {
            if r == k {
                continue;
            }
            let f = w[r][k];
            if f != 0.0 {
                for c in 0..m {
                    w[r][c] -= f * wk[c];
                    e[r][c] -= f * ek[c];
                }
            }
        }
    }
    // E (A P) = I, so A^-1 = P E: row colperm[k] of A^-1 is row k of E.
    let mut out = Matrix6::zeros();
    for k in 0..m {
        for c in 0..m {
            out[(colperm[k], c)] = e[k][c];
        }
    }
    (out, pmin, pmax)
}

/// `J^-T` of the square `m x m` Jacobian whose columns are `cols[..m]` (entries beyond m zero), column by
/// column into `out[..m]` (zero beyond m), on the stack. Returns false (and leaves `out` untouched) if J is
/// singular by the pivot test ([`RANK_TOLERANCE`]) or the inverse is not finite.
pub(crate) fn inverse_transpose_cols(
    cols: &[Vector6<f64>],
    m: usize,
    out: &mut [Vector6<f64>],
) -> bool {
    let j = Matrix6::from_fn(|r, c| if r < m && c < m { cols[c][r] } else { 0.0 });
    let (inv, pmin, pmax) = inverse_full_pivot(&j, m);
    if pmin > RANK_TOLERANCE * pmax && inv.iter().all(|x| x.is_finite()) {
        // Column i of J^-T is row i of J^-1.
        for (i, o) in out.iter_mut().enumerate().take(m) {
            *o = inv.row(i).transpose();
        }
        true
    } else {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dense::splitmix;

    #[test]
    fn inverse6_full_pivot_matches_nalgebra() {
        let mut state = 99u64;
        for case in 0..200 {
            // Random matrices with column scales over six decades, and permuted near-triangular ones.
            let a = Matrix6::from_fn(|_, c| {
                (splitmix(&mut state) - 0.5) * 10f64.powi((c as i32) - 3 + (case % 3))
            });
            let (inv, pmin, pmax) = inverse_full_pivot(&a, 6);
            let lu = a.full_piv_lu();
            let reference = lu.try_inverse().unwrap();
            let (mut umin, mut umax) = (f64::INFINITY, 0.0f64);
            for i in 0..6 {
                umin = umin.min(lu.u()[(i, i)].abs());
                umax = umax.max(lu.u()[(i, i)].abs());
            }
            assert!(
                (pmin - umin).abs() <= 1e-12 * umin,
                "case {case}: {pmin} vs {umin}"
            );
            assert!(
                (pmax - umax).abs() <= 1e-12 * umax,
                "case {case}: {pmax} vs {umax}"
            );
            let err = (inv - reference).norm() / reference.norm();
            assert!(err < 1e-11, "case {case}: relative difference {err:e}");
            assert!(
                (a * inv - Matrix6::identity()).norm() < 1e-10,
                "case {case}"
            );
        }
        // Exactly singular: reported by a zero pivot, no NaN.
        let mut s = Matrix6::from_fn(|r, c| (r * 6 + c) as f64 + 1.0);
        s.set_column(5, &(s.column(0) * 2.0));
        let (inv, pmin, pmax) = inverse_full_pivot(&s, 6);
        assert!(pmin <= 1e-12 * pmax, "{pmin} {pmax}");
        assert!(inv.iter().all(|x| x.is_finite()));
    }

    /// The leading-block inverse (m < 6) against nalgebra's fully pivoted LU of the block alone; the entries
    /// outside the block are ignored on input and zero on output.
    #[test]
    fn leading_block_inverse_matches_nalgebra_for_every_m() {
        let mut state = 17u64;
        for m in 1..6 {
            for case in 0..100 {
                let a = Matrix6::from_fn(|_, c| {
                    (splitmix(&mut state) - 0.5) * 10f64.powi((c as i32) - 2 + (case % 3))
                });
                let (inv, pmin, pmax) = inverse_full_pivot(&a, m);
                let block = nalgebra::DMatrix::from_fn(m, m, |r, c| a[(r, c)]);
                let lu = block.clone().full_piv_lu();
                let reference = lu.try_inverse().unwrap();
                let (mut umin, mut umax) = (f64::INFINITY, 0.0f64);
                for i in 0..m {
                    umin = umin.min(lu.u()[(i, i)].abs());
                    umax = umax.max(lu.u()[(i, i)].abs());
                }
                assert!((pmin - umin).abs() <= 1e-12 * umin, "m {m} case {case}");
                assert!((pmax - umax).abs() <= 1e-12 * umax, "m {m} case {case}");
                let mine = nalgebra::DMatrix::from_fn(m, m, |r, c| inv[(r, c)]);
                let err = (&mine - &reference).norm() / reference.norm();
                assert!(
                    err < 1e-11,
                    "m {m} case {case}: relative difference {err:e}"
                );
                for r in 0..6 {
                    for c in 0..6 {
                        if r >= m || c >= m {
                            assert_eq!(inv[(r, c)], 0.0, "m {m}: ({r}, {c}) outside the block");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn inverse_transpose_cols_reports_a_singular_block() {
        let mut cols = [Vector6::zeros(); 6];
        cols[0] = Vector6::new(1.0, 2.0, 0.0, 0.0, 0.0, 0.0);
        cols[1] = Vector6::new(3.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        let mut out = [Vector6::repeat(7.0); 6];
        assert!(inverse_transpose_cols(&cols, 2, &mut out));
        // J^T w_i = e_i: column i of J^-T against column j of J.
        for i in 0..2 {
            for j in 0..2 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((cols[j].dot(&out[i]) - want).abs() < 1e-15);
            }
            assert_eq!(out[i].rows(2, 4).amax(), 0.0);
        }
        assert_eq!(out[2], Vector6::repeat(7.0), "only m columns are written");
        cols[1] = cols[0] * 3.0;
        let mut untouched = [Vector6::repeat(7.0); 2];
        assert!(!inverse_transpose_cols(&cols, 2, &mut untouched));
        assert_eq!(untouched[0], Vector6::repeat(7.0));
    }

    #[test]
    fn spd_inverse6_matches_nalgebra() {
        let mut state = 3u64;
        for _ in 0..100 {
            let a = Matrix6::from_fn(|_, _| splitmix(&mut state) - 0.5);
            let spd = a * a.transpose() + Matrix6::identity() * 1e-3;
            let mine = spd_inverse6(&spd, 0.0).unwrap();
            let theirs = spd.try_inverse().unwrap();
            assert!(
                (mine - theirs).amax() <= 1e-9 * theirs.amax(),
                "{}",
                (mine - theirs).amax()
            );
            assert!((mine * spd - Matrix6::identity()).amax() < 1e-8);
        }
        let mut bad = Matrix6::identity();
        bad[(3, 3)] = -1.0;
        assert_eq!(spd_inverse6(&bad, 0.0), Err(NonPositivePivot { index: 3 }));
        bad[(3, 3)] = f64::NAN;
        assert_eq!(spd_inverse6(&bad, 0.0), Err(NonPositivePivot { index: 3 }));
        // Two rows that agree to 1e-14: a last pivot of 2e-14 of its diagonal, positive, so it passes
        // without a floor and fails with one; agreeing to 1e-6, it passes both.
        let mut nearly = Matrix6::identity();
        nearly[(0, 5)] = 1.0 - 1e-14;
        nearly[(5, 0)] = 1.0 - 1e-14;
        assert!(spd_inverse6(&nearly, 0.0).is_ok());
        assert!(spd_inverse6(&nearly, 1e-12).is_err());
        nearly[(0, 5)] = 1.0 - 1e-6;
        nearly[(5, 0)] = 1.0 - 1e-6;
        assert!(spd_inverse6(&nearly, 1e-12).is_ok());
    }
}
