//! Small dense kernels of the solver, hand-written for fixed or tiny sizes (faer is built for large
//! matrices, nalgebra's generic 6 x 6 routines are slower here and allocate for dynamic sizes): they run on the
//! stack or in caller-provided buffers and allocate nothing.
//!
//! - [`inverse6`]: the SPD 6 x 6 inverse of `K_C = C_C^-1` and the complete-pivoting inverse of an m x m
//!   Jacobian block (`J^-T`), 1 <= m <= 6;
//! - [`cholesky`]: the Cholesky solve of the Levenberg-Marquardt step;
//! - [`householder`]: the Householder QR steps of the bounded least squares.

pub(crate) mod cholesky;
pub(crate) mod householder;
pub(crate) mod inverse6;

use nalgebra::{Matrix6, Vector6};

/// `a . b` over the common length, with four independent accumulators so that the compiler can pipeline the
/// multiply-adds (the summation order is fixed: results are reproducible to the bit).
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let chunks = a.len() / 4;
    for c in 0..chunks {
        for l in 0..4 {
            acc[l] += a[4 * c + l] * b[4 * c + l];
        }
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for i in 4 * chunks..a.len().min(b.len()) {
        s += a[i] * b[i];
    }
    s
}

/// Adds `s v v^T` to the lower triangle (rows and columns `< m`) of `mat`.
#[inline]
pub(crate) fn add_outer_lower(mat: &mut Matrix6<f64>, s: f64, v: &Vector6<f64>, m: usize) {
    for b in 0..m {
        let sb = s * v[b];
        for a in b..m {
            mat[(a, b)] += sb * v[a];
        }
    }
}

/// Copies the lower triangle of the leading `m x m` block of `mat` to its upper triangle.
#[inline]
pub(crate) fn mirror_lower(mat: &mut Matrix6<f64>, m: usize) {
    for b in 0..m {
        for a in b + 1..m {
            mat[(b, a)] = mat[(a, b)];
        }
    }
}

/// `[0, 1)` numbers of the kernel tests: the workspace's seeded splitmix64.
#[cfg(test)]
pub(crate) fn splitmix(state: &mut u64) -> f64 {
    let mut rng = vsa_kinematics::random::SplitMix64::new(*state);
    let u = rng.uniform();
    *state = rng.state;
    u
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot_matches_the_plain_sum_for_every_length() {
        let mut state = 5u64;
        for len in 0..23 {
            let a: Vec<f64> = (0..len).map(|_| splitmix(&mut state) - 0.5).collect();
            let b: Vec<f64> = (0..len).map(|_| splitmix(&mut state) - 0.5).collect();
            let plain: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert!(
                (dot(&a, &b) - plain).abs() <= 1e-15 * len as f64,
                "len {len}"
            );
        }
        // Unequal lengths: the common prefix.
        assert_eq!(dot(&[1.0, 2.0, 3.0], &[4.0, 5.0]), 14.0);
    }

    #[test]
    fn outer_product_fills_the_lower_block_and_mirrors() {
        let v = Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
        let mut mat = Matrix6::zeros();
        add_outer_lower(&mut mat, 2.0, &v, 3);
        mirror_lower(&mut mat, 3);
        for a in 0..6 {
            for b in 0..6 {
                let want = if a < 3 && b < 3 {
                    2.0 * v[a] * v[b]
                } else {
                    0.0
                };
                assert_eq!(mat[(a, b)], want, "({a}, {b})");
            }
        }
    }
}
