//! The bounded linear fits: the exact solve for n = m (`K_C` is linear in k), the compliance-space fit for
//! n > m (`C_C` is linear in c = 1/k) and the global mode's exact fits on m-joint subsets.

use nalgebra::Vector6;

use super::problem::Problem;
use crate::boxls::{self, BoxLsProblem, BoxLsWorkspace};
use crate::dense::householder::RowMajor;
use crate::dense::inverse6::inverse_transpose_cols;
use crate::error::Result;

/// The space in which a bounded linear fit is linear.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum FitSpace {
    /// Unknowns are the compliances `c = 1/k` (any n >= m): `C(c) = sum c_i J_i J_i^T` is linear in `c`; to
    /// first order `K(c) - K_CD = -K_CD (C(c) - C_CD) K_CD`, so the fit is of
    /// `K_CD C(c) K_CD = sum c_i (K_CD J_i)(K_CD J_i)^T` to `K_CD` in the same weighted norm (bounds
    /// `1/k_max <= c <= 1/k_min`; basis `K_CD J`). (A plain fit of `C(c)` to `K_CD^-1` weights the compliant
    /// directions far too much.)
    Compliance,
    /// Unknowns are the stiffnesses (n = m, or an m-joint subset): `K = sum k_i w_i w_i^T` exactly, basis `J^-T`.
    Stiffness,
}

/// Buffers of the linear fits for n joints and p = m(m+1)/2 residuals.
#[derive(Debug, Clone)]
pub(super) struct LinearFits {
    /// Basis of the current fit, `K = sum x_i w_i w_i^T` with `w_i = basis[i]` (`J^-T` or `K_CD J`) (n).
    pub(super) basis: Vec<Vector6<f64>>,
    /// Weighted design matrix `design[q * n + i] = sw_q w_i[a] w_i[b]`, q = (a, b) (p x n, row-major).
    design: Vec<f64>,
    /// Its right-hand side `sw_q K_CD[a, b]` (p).
    rhs: Vec<f64>,
    /// Lower bounds of the unknowns (n).
    xlo: Vec<f64>,
    /// Upper bounds of the unknowns (n).
    xhi: Vec<f64>,
    /// Unknowns pinned at their start: rigid joints, and the joints outside a subset (n).
    xfix: Vec<bool>,
    /// The unknowns (compliances or stiffnesses) of the last fit (n).
    x: Vec<f64>,
    /// The bounded least-squares scratch.
    boxls: BoxLsWorkspace,
}

impl LinearFits {
    /// An empty workspace (n = 0).
    pub(super) fn new() -> Self {
        Self::sized(0, 0)
    }

    /// Buffers for n joints and `entries` residuals.
    pub(super) fn sized(n: usize, entries: usize) -> Self {
        LinearFits {
            basis: vec![Vector6::zeros(); n],
            design: vec![0.0; entries * n],
            rhs: vec![0.0; entries],
            xlo: vec![0.0; n],
            xhi: vec![0.0; n],
            xfix: vec![false; n],
            x: vec![0.0; n],
            boxls: BoxLsWorkspace::new(entries, n),
        }
    }

    /// `basis = J^-T` of the square Jacobian (n = m) for [`FitSpace::Stiffness`]; the rank error if J is
    /// singular.
    pub(super) fn exact_basis(&mut self, p: &Problem) -> Result<()> {
        if inverse_transpose_cols(&p.cols, p.m, &mut self.basis) {
            Ok(())
        } else {
            Err(p.rank_error())
        }
    }

    /// Bounded linear fit in `space` with only the rigid joints pinned, the result into `u` as log-stiffness;
    /// returns the active-set iterations. [`FitSpace::Compliance`] computes its basis here;
    /// [`FitSpace::Stiffness`] needs [`LinearFits::exact_basis`] first.
    pub(super) fn fit(&mut self, p: &Problem, space: FitSpace, u: &mut [f64]) -> usize {
        if space == FitSpace::Compliance {
            for (b, col) in self.basis.iter_mut().zip(&p.cols) {
                *b = p.tmat * col;
            }
        }
        self.xfix.copy_from_slice(&p.rigid);
        self.pinned_fit(p, space, u)
    }

    /// The fit in the current basis with the joints marked in `xfix` pinned (rigid joints must be among
    /// them); a pinned compliant joint ends at `ln k_min` in `u`.
    fn pinned_fit(&mut self, p: &Problem, space: FitSpace, u: &mut [f64]) -> usize {
        let n = p.n;
        self.fill_design(p);
        for i in 0..n {
            match space {
                FitSpace::Compliance => {
                    // An infinite k_max is taken as 1e6 x the reference stiffness in this starting fit.
                    self.xlo[i] = 1.0 / p.kmax[i].min(1e6 * p.kref);
                    self.xhi[i] = 1.0 / p.kmin[i];
                    self.x[i] = if p.rigid[i] {
                        0.0
                    } else {
                        (self.xlo[i] * self.xhi[i]).sqrt().max(self.xlo[i])
                    };
                    if p.rigid[i] {
                        self.xlo[i] = 0.0;
                    }
                }
                FitSpace::Stiffness => {
                    self.xlo[i] = p.kmin[i];
                    self.xhi[i] = p.kmax[i];
                    self.x[i] = p.kmin[i];
                }
            }
        }
        let problem = BoxLsProblem {
            a: RowMajor::new(&self.design, p.entries(), n),
            t: &self.rhs,
            lo: &self.xlo,
            hi: &self.xhi,
            fixed: &self.xfix,
        };
        let its = boxls::solve(&mut self.boxls, &problem, &mut self.x);
        for i in 0..n {
            u[i] = if p.rigid[i] {
                f64::INFINITY
            } else {
                match space {
                    FitSpace::Compliance => (1.0 / self.x[i].max(1e-300)).ln(),
                    FitSpace::Stiffness => self.x[i].max(p.kmin[i]).ln(),
                }
            };
            u[i] = u[i].clamp(p.lo[i], p.hi[i]);
        }
        its
    }

    /// The weighted design matrix of a linear fit in the current basis, `design[q, i] = sw_q w_i[a] w_i[b]` for
    /// the upper-triangle entry q = (a, b), and its right-hand side `sw_q T_q`.
    fn fill_design(&mut self, p: &Problem) {
        let n = p.n;
        for (q, &(a, b)) in p.pairs.iter().enumerate() {
            self.rhs[q] = p.tw[q];
            let sw = p.sw[q];
            for (d, w) in self.design[q * n..(q + 1) * n].iter_mut().zip(&self.basis) {
                *d = sw * w[a] * w[b];
            }
        }
    }

    /// Start of the global mode from an exact fit on m compliant joints: the compliant joints from position
    /// `startpos` on (a window of `compliant - m`, cyclic, in the order of the compliant joints) are dropped,
    /// the remaining m are fitted exactly (bounded linear least squares with `J_sub^-T`), and the dropped ones
    /// start three decades stiffer than the stiffest fitted joint (within their bounds), all into `u`. Returns
    /// false if `J_sub` is singular. Allocates nothing, for every m.
    pub(super) fn subset_fit(&mut self, p: &Problem, startpos: usize, u: &mut [f64]) -> bool {
        let (m, n, compliant) = (p.m, p.n, p.compliant);
        let extra = compliant - m;
        // Mark the subset in `xfix` (false = in the subset) and gather its columns.
        let mut sub = [0usize; 6];
        let mut cols = [Vector6::zeros(); 6];
        let mut k = 0;
        let mut rank = 0;
        for i in 0..n {
            let mut keep = !p.rigid[i];
            if keep {
                let offset = (rank + compliant - startpos) % compliant;
                keep = offset >= extra;
                rank += 1;
            }
            self.xfix[i] = !keep;
            if keep {
                sub[k] = i;
                cols[k] = p.cols[i];
                k += 1;
            }
        }
        debug_assert_eq!(k, m);
        let mut w = [Vector6::zeros(); 6];
        // A singular subset is only skipped, so no error (and its SVD) is built.
        if !inverse_transpose_cols(&cols, m, &mut w) {
            return false;
        }
        for b in self.basis.iter_mut() {
            *b = Vector6::zeros();
        }
        for a in 0..m {
            self.basis[sub[a]] = w[a];
        }
        self.pinned_fit(p, FitSpace::Stiffness, u);
        let kmax_sub = sub[..m]
            .iter()
            .map(|&i| u[i])
            .fold(f64::NEG_INFINITY, f64::max);
        for i in 0..n {
            if self.xfix[i] {
                u[i] = (kmax_sub + 3.0 * 10f64.ln()).min(p.hi[i]);
            }
        }
        true
    }
}
