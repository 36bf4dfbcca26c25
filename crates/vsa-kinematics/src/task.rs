//! Task-space selection: which rows of the 6 x n Jacobian (and which twist components) a task uses.

use nalgebra::{DMatrix, Matrix6xX, Vector6};

use crate::error::{KinematicsError, Result};

/// A selection of `m <= 6` of the six twist components `[vx, vy, vz, wx, wy, wz]` (indices 0..6,
/// translation first).
///
/// ```
/// use vsa_kinematics::TaskSpace;
/// assert_eq!(TaskSpace::PLANAR_XY.dim(), 2);
/// assert_eq!(TaskSpace::PLANAR_XY_YAW.rows(), &[0, 1, 5]);
/// assert!(TaskSpace::from_rows(&[0, 0]).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TaskSpace {
    rows: [usize; 6],
    m: usize,
}

impl TaskSpace {
    /// All six components (spatial arms).
    pub const SPATIAL: TaskSpace = TaskSpace {
        rows: [0, 1, 2, 3, 4, 5],
        m: 6,
    };
    /// Translational x and y (the planar finger of the paper's section III.A).
    pub const PLANAR_XY: TaskSpace = TaskSpace {
        rows: [0, 1, 0, 0, 0, 0],
        m: 2,
    };
    /// Translational x, y and rotation about z (planar x-y-yaw).
    pub const PLANAR_XY_YAW: TaskSpace = TaskSpace {
        rows: [0, 1, 5, 0, 0, 0],
        m: 3,
    };
    /// Translation only (x, y, z).
    pub const TRANSLATION: TaskSpace = TaskSpace {
        rows: [0, 1, 2, 0, 0, 0],
        m: 3,
    };

    /// A selection from explicit row indices (strictly increasing, each < 6, at least one).
    pub fn from_rows(rows: &[usize]) -> Result<Self> {
        if rows.is_empty() || rows.len() > 6 {
            return Err(KinematicsError::DimensionMismatch {
                what: "task-space rows (1 to 6)",
                expected: 6,
                got: rows.len(),
            });
        }
        let mut out = [0usize; 6];
        for (i, &r) in rows.iter().enumerate() {
            if r >= 6 || (i > 0 && r <= rows[i - 1]) {
                return Err(KinematicsError::InvalidParameter {
                    name: "task-space row",
                    value: r as f64,
                    reason: "rows must be strictly increasing indices in 0..6",
                });
            }
            out[i] = r;
        }
        Ok(TaskSpace {
            rows: out,
            m: rows.len(),
        })
    }

    /// Task dimension `m`.
    pub fn dim(&self) -> usize {
        self.m
    }

    /// The selected row indices.
    pub fn rows(&self) -> &[usize] {
        &self.rows[..self.m]
    }

    /// Copies the selected rows of `j` into `out` (m x n), resizing `out` only if its shape differs.
    pub fn select_jacobian(&self, j: &Matrix6xX<f64>, out: &mut DMatrix<f64>) {
        let n = j.ncols();
        if out.shape() != (self.m, n) {
            *out = DMatrix::zeros(self.m, n);
        }
        for (a, &r) in self.rows().iter().enumerate() {
            for c in 0..n {
                out[(a, c)] = j[(r, c)];
            }
        }
    }

    /// The selected rows of `j` as a new m x n matrix.
    pub fn jacobian(&self, j: &Matrix6xX<f64>) -> DMatrix<f64> {
        let mut out = DMatrix::zeros(self.m, j.ncols());
        self.select_jacobian(j, &mut out);
        out
    }

    /// The selected components of a twist; the remaining entries of the returned 6-vector are zero and the
    /// first `m` hold the selection.
    pub fn select_vector(&self, v: &Vector6<f64>) -> Vector6<f64> {
        let mut out = Vector6::zeros();
        for (a, &r) in self.rows().iter().enumerate() {
            out[a] = v[r];
        }
        out
    }
}
