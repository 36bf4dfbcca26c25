//! The prepared problem: the inputs of one solve checked, weighted and padded to fixed 6-vectors, read by
//! every other part of the solver and written only by [`Problem::prepare`].

use nalgebra::{DMatrix, Matrix3, Matrix6, Vector6};

use crate::error::{Result, StiffnessError, check_finite, shape};
use crate::types::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};

/// One prepared problem `min_k ||K_C(k) - K_CD||_G` on `k_min <= k <= k_max`, for an m x n Jacobian. The
/// residual of a symmetric m x m matrix is stored by its upper-triangle entries `p = 0..m(m+1)/2`.
#[derive(Debug, Clone)]
pub(super) struct Problem {
    /// Task dimension m (rows of J, 1 to 6).
    pub(super) m: usize,
    /// Number of joints n (columns of J).
    pub(super) n: usize,
    /// The upper-triangle entries `(a, b)`, `a <= b`, in residual order (m(m+1)/2).
    pub(super) pairs: Vec<(usize, usize)>,
    /// Square root of each entry's weight: `sqrt(g_aa)` on the diagonal, `sqrt(g_ab + g_ba)` off it
    /// (m(m+1)/2).
    pub(super) sw: Vec<f64>,
    /// Weighted target entries `sw_p K_CD[a, b]` (m(m+1)/2).
    pub(super) tw: Vec<f64>,
    /// `||K_CD||_G^2 = |tw|^2`.
    pub(super) tnorm2: f64,
    /// The Jacobian columns `J_i`, zero-padded to 6 entries (n).
    pub(super) cols: Vec<Vector6<f64>>,
    /// The desired stiffness `K_CD`, zero-padded to 6 x 6.
    pub(super) tmat: Matrix6<f64>,
    /// The desired `K_T` and `K_R` blocks of eq. (8), for the error vector (m = 6 only).
    pub(super) target_blocks: Option<(Matrix3<f64>, Matrix3<f64>)>,
    /// Reference stiffness: the largest `J_i^T K_CD J_i` (at least the largest `k_min`).
    pub(super) kref: f64,
    /// Whether each joint is rigid (no spring) (n).
    pub(super) rigid: Vec<bool>,
    /// Number of compliant (not rigid) joints.
    pub(super) compliant: usize,
    /// Lower stiffness bounds `k_min` (n).
    pub(super) kmin: Vec<f64>,
    /// Upper stiffness bounds `k_max` (n; may be `+inf`).
    pub(super) kmax: Vec<f64>,
    /// Log bounds `ln k_min` (n).
    pub(super) lo: Vec<f64>,
    /// Log bounds `ln k_max` (n).
    pub(super) hi: Vec<f64>,
    /// Whether the Jacobian of the compliant joints is singular to `NEAR_SINGULAR`, once asked
    /// ([`Problem::jacobian_near_singular`]; forgotten by [`Problem::prepare`]).
    near_singular: std::cell::Cell<Option<bool>>,
}

impl Problem {
    /// An empty problem (m = n = 0).
    pub(super) fn new() -> Self {
        Problem {
            m: 0,
            n: 0,
            pairs: Vec::new(),
            sw: Vec::new(),
            tw: Vec::new(),
            tnorm2: 0.0,
            cols: Vec::new(),
            tmat: Matrix6::zeros(),
            target_blocks: None,
            kref: 1.0,
            rigid: Vec::new(),
            compliant: 0,
            kmin: Vec::new(),
            kmax: Vec::new(),
            lo: Vec::new(),
            hi: Vec::new(),
            near_singular: std::cell::Cell::new(None),
        }
    }

    /// Number of residual entries m(m+1)/2.
    pub(super) fn entries(&self) -> usize {
        self.pairs.len()
    }

    /// Checks the shapes of the inputs against each other (before anything is written).
    pub(super) fn check(
        j: &DMatrix<f64>,
        target: &CartesianStiffness,
        weights: &WeightMatrix,
        bounds: &JointStiffnessBounds,
    ) -> Result<()> {
        check_inputs(j, target, weights)?;
        if bounds.len() != j.ncols() {
            return Err(StiffnessError::DimensionMismatch {
                what: "joint stiffness bounds (one per Jacobian column)",
                expected: j.ncols().to_string(),
                got: bounds.len().to_string(),
            });
        }
        Ok(())
    }

    /// Fills the problem from checked inputs ([`Problem::check`]), re-sizing the buffers only when (m, n)
    /// changes. Fails if fewer than m joints are compliant (K_C would be singular for every k).
    pub(super) fn prepare(
        &mut self,
        j: &DMatrix<f64>,
        target: &CartesianStiffness,
        weights: &WeightMatrix,
        bounds: &JointStiffnessBounds,
    ) -> Result<()> {
        let (m, n) = j.shape();
        self.near_singular.set(None);
        self.resize(m, n);
        let g = weights.matrix();
        let t = target.matrix();
        self.tnorm2 = 0.0;
        for (p, &(a, b)) in self.pairs.iter().enumerate() {
            self.sw[p] = sqrt_weight(g, a, b);
            self.tw[p] = self.sw[p] * t[(a, b)];
            self.tnorm2 += self.tw[p] * self.tw[p];
        }
        for i in 0..n {
            self.cols[i] = Vector6::from_fn(|r, _| if r < m { j[(r, i)] } else { 0.0 });
            self.rigid[i] = bounds.rigid()[i];
            self.kmin[i] = bounds.k_min()[i];
            self.kmax[i] = bounds.k_max()[i];
            self.lo[i] = self.kmin[i].ln();
            self.hi[i] = self.kmax[i].ln();
        }
        self.target_blocks = target.blocks().map(|b| (b.k_t, b.k_r));
        self.tmat = Matrix6::from_fn(|a, b| if a < m && b < m { t[(a, b)] } else { 0.0 });
        self.kref = self.kmin.iter().cloned().fold(0.0, f64::max);
        for col in &self.cols {
            // J_i^T K_CD J_i.
            self.kref = self.kref.max(col.dot(&(self.tmat * col)));
        }
        self.compliant = self.rigid.iter().filter(|r| !**r).count();
        if self.compliant < m {
            return Err(StiffnessError::TooFewCompliantJoints {
                compliant: self.compliant,
                joints: self.rigid.len(),
                m,
            });
        }
        Ok(())
    }

    fn resize(&mut self, m: usize, n: usize) {
        if self.m == m && self.n == n {
            return;
        }
        self.m = m;
        self.n = n;
        self.pairs = pairs(m);
        let p = self.pairs.len();
        self.sw = vec![0.0; p];
        self.tw = vec![0.0; p];
        self.cols = vec![Vector6::zeros(); n];
        self.rigid = vec![false; n];
        for v in [&mut self.kmin, &mut self.kmax, &mut self.lo, &mut self.hi] {
            *v = vec![0.0; n];
        }
    }

    /// The rank error of this problem's Jacobian (with its singular values; allocates).
    pub(super) fn rank_error(&self) -> StiffnessError {
        crate::error::rank_deficient(&self.compliant_cols(), self.m)
    }

    /// The Jacobian columns of the compliant joints (rigid joints add no compliance). Allocates: for errors
    /// and the rare near-singular path only.
    fn compliant_cols(&self) -> Vec<Vector6<f64>> {
        let cols = self.cols.iter().zip(&self.rigid);
        cols.filter(|(_, r)| !**r).map(|(c, _)| *c).collect()
    }

    /// Whether the Jacobian of the compliant joints is singular to [`crate::error::NEAR_SINGULAR`]: an SVD
    /// the first time it is asked after [`Problem::prepare`] (for the rare case of a compliance that is
    /// singular to working precision), the stored answer afterwards.
    pub(super) fn jacobian_near_singular(&self) -> bool {
        if let Some(known) = self.near_singular.get() {
            return known;
        }
        let cols = self.compliant_cols();
        let singular = crate::error::near_singular(cols.iter(), self.m);
        self.near_singular.set(Some(singular));
        singular
    }

    /// `ln` of the diagonal baseline `J_i^T K_CD J_i` of joint i, clamped into its bounds.
    pub(super) fn log_baseline(&self, i: usize) -> f64 {
        let d = self.cols[i].dot(&(self.tmat * self.cols[i]));
        d.max(self.kmin[i]).min(self.kmax[i]).ln()
    }
}

/// Upper-triangle index pairs (row <= col) of an m x m symmetric matrix.
pub(super) fn pairs(m: usize) -> Vec<(usize, usize)> {
    let mut v = Vec::with_capacity(m * (m + 1) / 2);
    for a in 0..m {
        for b in a..m {
            v.push((a, b));
        }
    }
    v
}

/// `sqrt` of the weight of the upper-triangle entry (a, b): `g_aa` on the diagonal, `g_ab + g_ba` off it
/// (both symmetric entries of the error count).
pub(super) fn sqrt_weight(g: &DMatrix<f64>, a: usize, b: usize) -> f64 {
    if a == b {
        g[(a, a)].sqrt()
    } else {
        (g[(a, b)] + g[(b, a)]).sqrt()
    }
}

/// The shapes and finiteness of a Jacobian, a desired stiffness and a weight matrix for one solve.
pub(super) fn check_inputs(
    j: &DMatrix<f64>,
    target: &CartesianStiffness,
    weights: &WeightMatrix,
) -> Result<()> {
    let (m, n) = j.shape();
    if m == 0 || m > 6 || n == 0 {
        return Err(StiffnessError::DimensionMismatch {
            what: "Jacobian (m x n, 1 <= m <= 6)",
            expected: "m x n".into(),
            got: shape(m, n),
        });
    }
    check_finite("Jacobian", j.as_slice())?;
    if target.dim() != m {
        return Err(StiffnessError::DimensionMismatch {
            what: "desired stiffness (m x m, m = rows of J)",
            expected: shape(m, m),
            got: shape(target.dim(), target.dim()),
        });
    }
    if weights.dim() != m {
        return Err(StiffnessError::DimensionMismatch {
            what: "weight matrix G (m x m, m = rows of J)",
            expected: shape(m, m),
            got: shape(weights.dim(), weights.dim()),
        });
    }
    Ok(())
}
