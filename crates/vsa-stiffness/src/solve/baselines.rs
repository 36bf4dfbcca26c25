//! Baselines to compare the bounded optimum with: the diagonal of eq. (2) that existing drivers command, and
//! the unconstrained linear least squares of eq. (12).

use nalgebra::{DMatrix, Vector6};

use super::problem::{check_inputs, pairs, sqrt_weight};
use crate::dense::inverse6::inverse_transpose_cols;
use crate::error::{Result, StiffnessError, rank_deficient, shape};
use crate::types::{CartesianStiffness, WeightMatrix};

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
    let g = weights.matrix();
    let a = faer::Mat::from_fn(pairs.len(), n, |r, i| {
        let (x, y) = pairs[r];
        sqrt_weight(g, x, y) * w[i][x] * w[i][y]
    });
    let b = faer::Mat::from_fn(pairs.len(), 1, |r, _| {
        let (x, y) = pairs[r];
        sqrt_weight(g, x, y) * target.matrix()[(x, y)]
    });
    let sol = a.qr().solve_lstsq(&b);
    Ok((0..n).map(|i| sol[(i, 0)]).collect())
}

/// The columns of `J^-T` of the square (m x m, checked) Jacobian on the stack, or the rank error.
fn inverse_transpose(j: &DMatrix<f64>) -> Result<[Vector6<f64>; 6]> {
    let m = j.nrows();
    let cols: [Vector6<f64>; 6] = std::array::from_fn(|c| {
        Vector6::from_fn(|r, _| if r < m && c < m { j[(r, c)] } else { 0.0 })
    });
    let mut w = [Vector6::zeros(); 6];
    if inverse_transpose_cols(&cols, m, &mut w) {
        Ok(w)
    } else {
        Err(rank_deficient(&cols[..m], m))
    }
}
