//! The stiffness-DoF question of section III.B.2: how many of the `m (m + 1) / 2` entries of a Cartesian
//! stiffness can a robot with `n` uncoupled joint springs set, counting the posture freedom of its nullspace?
//!
//! Counting gives `(n - m)` self-motion coordinates plus `n` joint stiffnesses, `2n - m` in all (`2n - 6` for
//! spatial arms: 14 joints for 21 parameters). Counting does not prove surjectivity, so
//! [`local_stiffness_rank`] measures the rank of the map (self-motion coordinates, ln k) -> upper triangle
//! of `K_C` at a posture from its analytic Jacobian.
//!
//! **Beyond the paper: 21 is never reached.** Every column of a revolute or prismatic joint is a screw of
//! pitch 0 or infinity, `J_i = [v_i; w_i]` with `v_i . w_i = 0`. Hence the compliance
//! `C_C = sum_i c_i J_i J_i^T` always satisfies `tr(C_TR) = sum_i c_i v_i . w_i = 0` (a frame-invariant
//! reciprocal-product condition), one equation on the 21 entries, whatever the posture and the joint
//! stiffnesses. A spatial arm of such joints can realise at most a 20-dimensional family of Cartesian
//! stiffnesses, and the local rank saturates at `min(2n - 6, 20)`: 20 for the 14-DoF fixture, where counting
//! promises 21. ([`StiffnessDofCount::max_rank`].)

use nalgebra::{DMatrix, Matrix6xX};
use vsa_kinematics::TaskSpace;

use crate::error::{Result, StiffnessError, shape};
use crate::maps::cartesian_stiffness;

/// The counting argument.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StiffnessDofCount {
    /// Joints `n`.
    pub dof: usize,
    /// Task dimension `m`.
    pub task_dim: usize,
    /// `2n - m`: `n - m` self-motion coordinates plus `n` joint stiffnesses (0 if `2n < m`).
    pub stiffness_dof: usize,
    /// `m (m + 1) / 2` entries of a symmetric stiffness.
    pub parameters: usize,
    /// The largest possible local rank: `min(2n - m, parameters)`, minus one for m = 6 because
    /// `tr(C_TR) = 0` for revolute and prismatic joints (module docs).
    pub max_rank: usize,
}

/// `2n - m` against `m (m + 1) / 2`.
pub fn stiffness_dof_count(n: usize, m: usize) -> StiffnessDofCount {
    let stiffness_dof = (2 * n).saturating_sub(m);
    let parameters = m * (m + 1) / 2;
    let reachable = if m == 6 { parameters - 1 } else { parameters };
    StiffnessDofCount {
        dof: n,
        task_dim: m,
        stiffness_dof,
        parameters,
        max_rank: stiffness_dof.min(reachable),
    }
}

/// Result of [`local_stiffness_rank`].
#[derive(Debug, Clone, PartialEq)]
pub struct LocalRank {
    /// Numerical rank of the map's Jacobian (relative tolerance 1e-9).
    pub rank: usize,
    /// Its singular values, descending.
    pub singular_values: Vec<f64>,
}

/// Rank of the map `(s, u) -> upper(K_C(q0 + N s, exp(u)))` at `s = 0`, `u = ln k`, where `N` (n x r) is a
/// nullspace basis of the task Jacobian `j` (m x n), `dj_dq` the 6 x n^2 derivative tensor of the same
/// Jacobian frame (`vsa_kinematics::KinematicsData::dj_dq_tensor`) and `task` its row selection.
///
/// Columns: `dK/du_i = c_i v_i v_i^T` (`v_i = K J_i`, `c_i = 1/k_i`) and
/// `dK/dq_l = -K (sum_i c_i (dJ_i/dq_l J_i^T + J_i dJ_i/dq_l^T)) K`, contracted with `N`.
pub fn local_stiffness_rank(
    j: &DMatrix<f64>,
    dj_dq: &Matrix6xX<f64>,
    task: &TaskSpace,
    nullspace: &DMatrix<f64>,
    k: &[f64],
) -> Result<LocalRank> {
    let (m, n) = j.shape();
    if dj_dq.ncols() != n * n || task.dim() != m {
        return Err(StiffnessError::DimensionMismatch {
            what: "dJ/dq tensor (6 x n^2) and task rows for the Jacobian",
            expected: shape(6, n * n),
            got: shape(6, dj_dq.ncols()),
        });
    }
    if nullspace.nrows() != n {
        return Err(StiffnessError::DimensionMismatch {
            what: "nullspace basis (n rows)",
            expected: n.to_string(),
            got: nullspace.nrows().to_string(),
        });
    }
    let kc = cartesian_stiffness(j, k)?;
    let kc = kc.matrix();
    let c: Vec<f64> = k.iter().map(|x| 1.0 / x).collect();
    let r = nullspace.ncols();
    let p = m * (m + 1) / 2;
    let upper = |a: &DMatrix<f64>, out: &mut DMatrix<f64>, col: usize| {
        let mut q = 0;
        for x in 0..m {
            for y in x..m {
                out[(q, col)] = a[(x, y)];
                q += 1;
            }
        }
    };
    let mut jac = DMatrix::zeros(p, r + n);
    // Posture part: dK/dq_l for every joint, then combined with the nullspace basis.
    let mut dk_dq: Vec<DMatrix<f64>> = Vec::with_capacity(n);
    for l in 0..n {
        let mut dc = DMatrix::zeros(m, m);
        for i in 0..n {
            let dji = nalgebra::DVector::from_fn(m, |a, _| dj_dq[(task.rows()[a], l * n + i)]);
            let ji = j.column(i);
            dc += (&dji * ji.transpose() + ji * dji.transpose()) * c[i];
        }
        dk_dq.push(-(kc * dc * kc));
    }
    for s in 0..r {
        let mut dk = DMatrix::zeros(m, m);
        for l in 0..n {
            dk += &dk_dq[l] * nullspace[(l, s)];
        }
        upper(&dk, &mut jac, s);
    }
    for i in 0..n {
        let v = kc * j.column(i);
        let dk = &v * v.transpose() * c[i];
        upper(&dk, &mut jac, r + i);
    }
    let sv = jac.svd(false, false).singular_values;
    let mut singular_values: Vec<f64> = sv.iter().copied().collect();
    singular_values.sort_by(|a, b| b.total_cmp(a));
    let smax = singular_values.first().copied().unwrap_or(0.0);
    let rank = singular_values.iter().filter(|&&s| s > 1e-9 * smax).count();
    Ok(LocalRank {
        rank,
        singular_values,
    })
}
