//! Bounded linear least squares `min ||A x - t||^2, lo <= x <= hi` for the few (<= 10) unknowns of a
//! linear stiffness map, by cyclic coordinate descent on the normal equations with exact clamped
//! coordinate minimisation.
//!
//! Hand-written because the problem is tiny (10 unknowns) and convex, so coordinate descent converges to the
//! unique minimiser of the strictly convex case; the library's bounded least squares (`vsa-stiffness`) is
//! internal to its solver and specialised to the exact stiffness map.

use nalgebra::{DMatrix, DVector};

/// Sweeps at most this many times over the coordinates.
const MAX_SWEEPS: usize = 5000;

/// The minimiser (to a relative step of 1e-13) and the residual norm `||A x - t||`.
pub fn solve(a: &DMatrix<f64>, t: &DVector<f64>, lo: &[f64], hi: &[f64]) -> (Vec<f64>, f64) {
    let n = a.ncols();
    let h = a.transpose() * a;
    let g = a.transpose() * t;
    let mut x: Vec<f64> = (0..n).map(|i| 0.5 * (lo[i] + hi[i])).collect();
    for _ in 0..MAX_SWEEPS {
        let mut change = 0.0f64;
        let mut size = 0.0f64;
        for i in 0..n {
            if h[(i, i)] <= 0.0 {
                continue;
            }
            let mut r = g[i];
            for j in 0..n {
                if j != i {
                    r -= h[(i, j)] * x[j];
                }
            }
            let xi = (r / h[(i, i)]).clamp(lo[i], hi[i]);
            change = change.max((xi - x[i]).abs());
            size = size.max(xi.abs());
            x[i] = xi;
        }
        if change <= 1e-13 * size.max(f64::MIN_POSITIVE) {
            break;
        }
    }
    let r = a * DVector::from_column_slice(&x) - t;
    (x, r.norm())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every choice of (lower, upper, free) per unknown, solved exactly on the free ones: the best feasible
    /// one is the constrained minimiser.
    fn brute_force(a: &DMatrix<f64>, t: &DVector<f64>, lo: &[f64], hi: &[f64]) -> f64 {
        let n = a.ncols();
        let mut best = f64::INFINITY;
        for code in 0..3usize.pow(n as u32) {
            let mut state = vec![0; n];
            let mut c = code;
            for s in state.iter_mut() {
                *s = c % 3;
                c /= 3;
            }
            let free: Vec<usize> = (0..n).filter(|&i| state[i] == 2).collect();
            let mut x: Vec<f64> = (0..n)
                .map(|i| if state[i] == 0 { lo[i] } else { hi[i] })
                .collect();
            if !free.is_empty() {
                let mut rhs = t.clone();
                for i in 0..n {
                    if state[i] != 2 {
                        rhs -= a.column(i) * x[i];
                    }
                }
                let af = DMatrix::from_fn(a.nrows(), free.len(), |r, c| a[(r, free[c])]);
                let Ok(sol) = af.clone().svd(true, true).solve(&rhs, 1e-14) else {
                    continue;
                };
                for (c, &i) in free.iter().enumerate() {
                    x[i] = sol[c];
                }
                if free
                    .iter()
                    .any(|&i| x[i] < lo[i] - 1e-12 || x[i] > hi[i] + 1e-12)
                {
                    continue;
                }
            }
            let r = (a * DVector::from_column_slice(&x) - t).norm();
            best = best.min(r);
        }
        best
    }

    #[test]
    fn matches_brute_force_on_seeded_problems() {
        let mut s = 7u64;
        let mut u = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for _ in 0..40 {
            let a = DMatrix::from_fn(8, 4, |_, _| u());
            let t = DVector::from_fn(8, |_, _| 3.0 * u());
            let lo = [0.1, -0.5, 0.0, 0.2];
            let hi = [1.0, 0.5, 2.0, 0.3];
            let (x, r) = solve(&a, &t, &lo, &hi);
            let want = brute_force(&a, &t, &lo, &hi);
            assert!((r - want).abs() <= 1e-9 * want.max(1.0), "{r} vs {want}");
            assert!(
                x.iter()
                    .zip(lo.iter().zip(&hi))
                    .all(|(v, (l, h))| l <= v && v <= h)
            );
        }
    }
}
