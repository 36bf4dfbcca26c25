//! The stiffness maps between joint and Cartesian space, eq. (1)-(5) of the paper.
//!
//! `j` is always the m x n task Jacobian (rows of the 6 x n geometric Jacobian selected by a
//! `vsa_kinematics::TaskSpace`), in the frame the stiffness is expressed in.

use nalgebra::{DMatrix, Matrix6xX};
use vsa_kinematics::TaskSpace;

use crate::error::{Result, StiffnessError, check_finite, shape};
use crate::types::CartesianStiffness;

fn check_jacobian(j: &DMatrix<f64>) -> Result<()> {
    if j.nrows() == 0 || j.nrows() > 6 || j.ncols() == 0 {
        return Err(StiffnessError::DimensionMismatch {
            what: "Jacobian (m x n with 1 <= m <= 6)",
            expected: "m x n".into(),
            got: shape(j.nrows(), j.ncols()),
        });
    }
    check_finite("Jacobian", j.as_slice())
}

fn check_stiffness_for(j: &DMatrix<f64>, k_c: &CartesianStiffness) -> Result<()> {
    if k_c.dim() != j.nrows() {
        return Err(StiffnessError::DimensionMismatch {
            what: "Cartesian stiffness (m x m, m = rows of J)",
            expected: shape(j.nrows(), j.nrows()),
            got: shape(k_c.dim(), k_c.dim()),
        });
    }
    Ok(())
}

/// Joint compliances `c_i = 1 / k_i` from joint stiffnesses; `k_i = +inf` marks a rigid joint (c_i = 0).
fn compliances(j: &DMatrix<f64>, k: &[f64]) -> Result<Vec<f64>> {
    if k.len() != j.ncols() {
        return Err(StiffnessError::DimensionMismatch {
            what: "joint stiffness vector (one per Jacobian column)",
            expected: j.ncols().to_string(),
            got: k.len().to_string(),
        });
    }
    k.iter()
        .enumerate()
        .map(|(joint, &value)| {
            if value > 0.0 && !value.is_nan() {
                Ok(1.0 / value)
            } else {
                Err(StiffnessError::InvalidJointStiffness { joint, value })
            }
        })
        .collect()
}

/// Eq. (2): the joint stiffness `K_J = J^T K_C J` (n x n, in general full) that a Cartesian stiffness
/// induces at the equilibrium (`dx = 0`).
pub fn joint_stiffness(j: &DMatrix<f64>, k_c: &CartesianStiffness) -> Result<DMatrix<f64>> {
    check_jacobian(j)?;
    check_stiffness_for(j, k_c)?;
    Ok(j.transpose() * k_c.matrix() * j)
}

/// The n x n matrix `T(w)` with `T[i, k] = sum_r dJ[r, i]/dq_k w_r`, i.e. `(dJ^T/dq_k) w` as column k: the
/// contraction of the derivative tensor with a task-space wrench. `dj_dq` is the 6 x n^2 tensor of
/// `vsa_kinematics::KinematicsData::dj_dq_tensor` (column `k n + i` = dJ[:, i]/dq_k) in the frame of `w`, and
/// `task` selects its rows.
pub fn jacobian_transpose_derivative_times(
    dj_dq: &Matrix6xX<f64>,
    task: &TaskSpace,
    w: &[f64],
) -> Result<DMatrix<f64>> {
    let n2 = dj_dq.ncols();
    let n = (n2 as f64).sqrt().round() as usize;
    if n * n != n2 || n == 0 {
        return Err(StiffnessError::DimensionMismatch {
            what: "dJ/dq tensor (6 x n^2)",
            expected: "6 x n^2".into(),
            got: shape(6, n2),
        });
    }
    if w.len() != task.dim() {
        return Err(StiffnessError::DimensionMismatch {
            what: "wrench (task dimension)",
            expected: task.dim().to_string(),
            got: w.len().to_string(),
        });
    }
    check_finite("wrench", w)?;
    check_finite("dJ/dq tensor", dj_dq.as_slice())?;
    let mut t = DMatrix::zeros(n, n);
    for k in 0..n {
        for i in 0..n {
            t[(i, k)] = task
                .rows()
                .iter()
                .zip(w)
                .map(|(&r, wr)| dj_dq[(r, k * n + i)] * wr)
                .sum();
        }
    }
    Ok(t)
}

/// Eq. (1): the joint stiffness away from the equilibrium, `K_J = -d tau/dq = J^T K_C J - (dJ^T/dq) K_C dx`,
/// with `tau = J^T K_C dx` the spring torque and `dx = x_d - x` the Cartesian displacement (task components,
/// translation first). For `dx = 0` this is eq. (2). `dj_dq` and `task` as in
/// [`jacobian_transpose_derivative_times`]; the result is in general not symmetric.
pub fn joint_stiffness_displaced(
    j: &DMatrix<f64>,
    k_c: &CartesianStiffness,
    dj_dq: &Matrix6xX<f64>,
    task: &TaskSpace,
    dx: &[f64],
) -> Result<DMatrix<f64>> {
    let k_j = joint_stiffness(j, k_c)?;
    check_finite("displacement dx", dx)?;
    if dx.len() != k_c.dim() {
        return Err(StiffnessError::DimensionMismatch {
            what: "displacement dx (task dimension)",
            expected: k_c.dim().to_string(),
            got: dx.len().to_string(),
        });
    }
    let f = k_c.matrix() * nalgebra::DVector::from_row_slice(dx);
    let t = jacobian_transpose_derivative_times(dj_dq, task, f.as_slice())?;
    Ok(k_j - t)
}

/// The conservative congruence transformation under an external load (Chen and Kao):
/// `K_J = J^T K_C J + (dJ^T/dq) F` with `F` the external wrench applied at the tool, balanced by the
/// springs. With `F = -K_C dx` this equals eq. (1).
pub fn joint_stiffness_under_load(
    j: &DMatrix<f64>,
    k_c: &CartesianStiffness,
    dj_dq: &Matrix6xX<f64>,
    task: &TaskSpace,
    wrench: &[f64],
) -> Result<DMatrix<f64>> {
    let k_j = joint_stiffness(j, k_c)?;
    let t = jacobian_transpose_derivative_times(dj_dq, task, wrench)?;
    Ok(k_j + t)
}

/// Eq. (3): the Cartesian compliance `C_C = J C_J J^T` of diagonal joint compliances `c` (`c_i >= 0`;
/// `c_i = 0` is a rigid joint).
pub fn cartesian_compliance(j: &DMatrix<f64>, c: &[f64]) -> Result<DMatrix<f64>> {
    check_jacobian(j)?;
    if c.len() != j.ncols() {
        return Err(StiffnessError::DimensionMismatch {
            what: "joint compliance vector (one per Jacobian column)",
            expected: j.ncols().to_string(),
            got: c.len().to_string(),
        });
    }
    for (joint, &value) in c.iter().enumerate() {
        if !(value >= 0.0 && value.is_finite()) {
            return Err(StiffnessError::InvalidJointStiffness { joint, value });
        }
    }
    let m = j.nrows();
    let mut cc = DMatrix::zeros(m, m);
    for (i, &ci) in c.iter().enumerate() {
        let col = j.column(i);
        for r in 0..m {
            for s in 0..m {
                cc[(r, s)] += ci * col[r] * col[s];
            }
        }
    }
    Ok(cc)
}

/// Eq. (4): the Cartesian stiffness `K_C = (J K_J^-1 J^T)^-1` of diagonal joint stiffnesses `k`
/// (`k_i > 0`; `k_i = +inf` marks a rigid joint). Needs `J` (restricted to the compliant joints) of full row
/// rank m; a rank loss is an error that carries the singular values, never inf or NaN.
pub fn cartesian_stiffness(j: &DMatrix<f64>, k: &[f64]) -> Result<CartesianStiffness> {
    check_jacobian(j)?;
    let c = compliances(j, k)?;
    let m = j.nrows();
    // Rank test on J diag(sqrt(c)), whose Gram matrix is C_C.
    let mut js = j.clone();
    for (i, ci) in c.iter().enumerate() {
        js.column_mut(i).scale_mut(ci.sqrt());
    }
    let sv = js.clone().svd(false, false).singular_values;
    let smax = sv.max();
    let tol = (m.max(j.ncols()) as f64) * f64::EPSILON * smax;
    let rank = sv.iter().filter(|&&s| s > tol).count();
    if rank < m {
        let mut singular_values: Vec<f64> = sv.iter().copied().collect();
        singular_values.sort_by(|a, b| b.total_cmp(a));
        return Err(StiffnessError::RankDeficient {
            rank,
            m,
            singular_values,
        });
    }
    let cc = &js * js.transpose();
    let kc = match cc.cholesky() {
        Some(ch) => ch.inverse(),
        None => {
            return Err(StiffnessError::RankDeficient {
                rank: m - 1,
                m,
                singular_values: sv.iter().copied().collect(),
            });
        }
    };
    CartesianStiffness::new(0.5 * (&kc + kc.transpose()))
}

/// Which metric the pseudoinverse of eq. (5) uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PseudoinverseMetric {
    /// `A = K_J`: `J^+ = K_J^-1 J^T (J K_J^-1 J^T)^-1`. The only choice for which eq. (5) equals eq. (4).
    JointStiffness,
    /// `A = I`, the Moore-Penrose pseudoinverse. Gives a different (wrong) stiffness for n > m; provided to
    /// show exactly that.
    MoorePenrose,
}

/// Eq. (5): `K_C = J^+T K_J J^+` with the pseudoinverse `J^+ = A^-1 J^T (J A^-1 J^T)^-1` (`J J^+ = I`).
/// With [`PseudoinverseMetric::JointStiffness`] this equals [`cartesian_stiffness`]; with
/// [`PseudoinverseMetric::MoorePenrose`] it does not unless n = m. Returns the raw m x m matrix (the
/// Moore-Penrose variant need not be a meaningful stiffness).
pub fn cartesian_stiffness_pseudoinverse(
    j: &DMatrix<f64>,
    k: &[f64],
    metric: PseudoinverseMetric,
) -> Result<DMatrix<f64>> {
    check_jacobian(j)?;
    let c = compliances(j, k)?;
    if c.contains(&0.0) {
        return Err(StiffnessError::InvalidJointStiffness {
            joint: c.iter().position(|&ci| ci == 0.0).unwrap_or(0),
            value: f64::INFINITY,
        });
    }
    let n = j.ncols();
    let a_inv = match metric {
        PseudoinverseMetric::JointStiffness => {
            DMatrix::from_diagonal(&nalgebra::DVector::from_vec(c))
        }
        PseudoinverseMetric::MoorePenrose => DMatrix::identity(n, n),
    };
    let gram = j * &a_inv * j.transpose();
    let m = j.nrows();
    let Some(ch) = gram.clone().cholesky() else {
        let sv = j.clone().svd(false, false).singular_values;
        return Err(StiffnessError::RankDeficient {
            rank: sv.iter().filter(|&&s| s > 1e-12 * sv.max()).count(),
            m,
            singular_values: sv.iter().copied().collect(),
        });
    };
    let j_pinv = &a_inv * j.transpose() * ch.inverse();
    let k_j = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(n, k.iter().copied()));
    Ok(j_pinv.transpose() * k_j * j_pinv)
}
