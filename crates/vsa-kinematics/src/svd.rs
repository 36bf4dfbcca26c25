//! Singular values, rank, manipulability and an orthonormal nullspace basis of a Jacobian (faer's SVD).

use faer::Mat;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::svd::{ComputeSvdVectors, svd, svd_scratch};
use nalgebra::DMatrix;

use crate::error::{KinematicsError, Result};

/// How singular values are judged to be zero when computing a rank or a nullspace.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum RankTolerance {
    /// `sigma <= max(m, n) * f64::EPSILON * sigma_max` (the LAPACK / NumPy default).
    #[default]
    Default,
    /// `sigma <= tol * sigma_max`.
    Relative(f64),
    /// `sigma <= tol`.
    Absolute(f64),
}

/// A reusable SVD workspace for m x n matrices: after [`SvdWorkspace::decompose`] it holds the singular
/// values (descending) and the full right singular vectors. Decomposing allocates nothing after creation.
///
/// ```
/// use vsa_kinematics::{SvdWorkspace, RankTolerance};
/// let j = nalgebra::DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 0.0, 0.0, 2.0, 0.0]);
/// let mut ws = SvdWorkspace::new(2, 3);
/// ws.decompose(&j)?;
/// assert_eq!(ws.rank(RankTolerance::Default), 2);
/// let n = ws.nullspace(RankTolerance::Default);
/// assert!((n[(2, 0)].abs() - 1.0).abs() < 1e-15);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct SvdWorkspace {
    m: usize,
    n: usize,
    a: Mat<f64>,
    u: Mat<f64>,
    v: Mat<f64>,
    s: Diag<f64>,
    buf: MemBuffer,
    sigma: Vec<f64>,
}

impl std::fmt::Debug for SvdWorkspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SvdWorkspace")
            .field("m", &self.m)
            .field("n", &self.n)
            .field("singular_values", &self.sigma)
            .finish_non_exhaustive()
    }
}

impl SvdWorkspace {
    /// A workspace for m x n matrices.
    pub fn new(m: usize, n: usize) -> Self {
        let k = m.min(n);
        let req = svd_scratch::<f64>(
            m,
            n,
            ComputeSvdVectors::Full,
            ComputeSvdVectors::Full,
            faer::Par::Seq,
            Default::default(),
        );
        SvdWorkspace {
            m,
            n,
            a: Mat::zeros(m, n),
            u: Mat::zeros(m, m),
            v: Mat::zeros(n, n),
            s: Diag::zeros(k),
            buf: MemBuffer::new(req),
            sigma: vec![0.0; k],
        }
    }

    /// Decomposes `j` (must be m x n and finite).
    pub fn decompose(&mut self, j: &DMatrix<f64>) -> Result<()> {
        if j.shape() != (self.m, self.n) {
            return Err(KinematicsError::DimensionMismatch {
                what: "matrix columns for this SVD workspace",
                expected: self.n,
                got: j.ncols(),
            });
        }
        crate::error::check_finite("matrix", j.as_slice())?;
        for c in 0..self.n {
            for r in 0..self.m {
                self.a[(r, c)] = j[(r, c)];
            }
        }
        svd(
            self.a.as_ref(),
            self.s.as_mut(),
            Some(self.u.as_mut()),
            Some(self.v.as_mut()),
            faer::Par::Seq,
            MemStack::new(&mut self.buf),
            Default::default(),
        )
        .map_err(|_| KinematicsError::SvdFailed)?;
        for (i, x) in self.sigma.iter_mut().enumerate() {
            *x = self.s[i];
        }
        Ok(())
    }

    /// Singular values in descending order (min(m, n) of them).
    pub fn singular_values(&self) -> &[f64] {
        &self.sigma
    }

    /// The threshold below which a singular value counts as zero.
    pub fn threshold(&self, tol: RankTolerance) -> f64 {
        let smax = self.sigma.first().copied().unwrap_or(0.0);
        match tol {
            RankTolerance::Default => self.m.max(self.n) as f64 * f64::EPSILON * smax,
            RankTolerance::Relative(t) => t * smax,
            RankTolerance::Absolute(t) => t,
        }
    }

    /// Numerical rank.
    pub fn rank(&self, tol: RankTolerance) -> usize {
        let th = self.threshold(tol);
        self.sigma.iter().filter(|&&s| s > th).count()
    }

    /// Yoshikawa's manipulability `sqrt(det(J J^T))`, the product of the singular values (0 if m > n).
    pub fn manipulability(&self) -> f64 {
        if self.m > self.n {
            return 0.0;
        }
        self.sigma.iter().product()
    }

    /// Smallest over largest singular value (0 for a singular matrix), the inverse condition number.
    pub fn inverse_condition(&self) -> f64 {
        match (self.sigma.first(), self.sigma.last()) {
            (Some(&a), Some(&b)) if a > 0.0 && self.m <= self.n => b / a,
            _ => 0.0,
        }
    }

    /// Writes an orthonormal nullspace basis (n x (n - rank)) into `out`, resizing it only when the shape
    /// changes. Columns are the right singular vectors of the zero singular values.
    pub fn nullspace_into(&self, tol: RankTolerance, out: &mut DMatrix<f64>) {
        let r = self.rank(tol);
        let k = self.n - r;
        if out.shape() != (self.n, k) {
            *out = DMatrix::zeros(self.n, k);
        }
        for c in 0..k {
            for i in 0..self.n {
                out[(i, c)] = self.v[(i, r + c)];
            }
        }
    }

    /// An orthonormal nullspace basis as a new matrix.
    pub fn nullspace(&self, tol: RankTolerance) -> DMatrix<f64> {
        let mut out = DMatrix::zeros(0, 0);
        self.nullspace_into(tol, &mut out);
        out
    }

    /// The right singular vectors (n x n), columns ordered like the singular values.
    pub fn right_singular_vectors(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.n, self.n, |i, j| self.v[(i, j)])
    }
}

/// Singular values, rank, manipulability and nullspace of `j` in one go (allocating convenience wrapper
/// around [`SvdWorkspace`]).
#[derive(Debug, Clone, PartialEq)]
pub struct JacobianAnalysis {
    /// Singular values, descending.
    pub singular_values: Vec<f64>,
    /// Numerical rank under the tolerance used.
    pub rank: usize,
    /// `sqrt(det(J J^T))`.
    pub manipulability: f64,
    /// Orthonormal nullspace basis, n x (n - rank).
    pub nullspace: DMatrix<f64>,
}

/// Analyses `j` (m x n) with the given rank tolerance.
pub fn analyze_jacobian(j: &DMatrix<f64>, tol: RankTolerance) -> Result<JacobianAnalysis> {
    let mut ws = SvdWorkspace::new(j.nrows(), j.ncols());
    ws.decompose(j)?;
    Ok(JacobianAnalysis {
        singular_values: ws.singular_values().to_vec(),
        rank: ws.rank(tol),
        manipulability: ws.manipulability(),
        nullspace: ws.nullspace(tol),
    })
}
