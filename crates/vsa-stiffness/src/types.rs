//! Validated stiffness types: Cartesian stiffness (eq. 8, 9), joint stiffness bounds, the weight matrix G.

use nalgebra::{DMatrix, Matrix3, Rotation3};

use crate::error::{Result, StiffnessError, check_finite, shape};

/// Relative symmetry tolerance used by [`CartesianStiffness::new`]: `|K - K^T| <= 1e-9 * max|K|`.
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// A symmetric positive definite `m x m` Cartesian stiffness (translation first; N/m, Nm/rad, N/rad).
///
/// Validated on construction: finite, symmetric to [`SYMMETRY_TOLERANCE`] (then symmetrised exactly), and
/// positive definite (Cholesky succeeds and the smallest eigenvalue is positive).
///
/// ```
/// use vsa_stiffness::CartesianStiffness;
/// let k = CartesianStiffness::diagonal(&[1000.0, 1000.0, 500.0, 50.0, 50.0, 20.0])?;
/// assert_eq!(k.dim(), 6);
/// let blocks = k.blocks().ok_or("not 6 x 6")?;
/// assert_eq!(blocks.k_r[(2, 2)], 20.0);
/// assert!(CartesianStiffness::diagonal(&[1.0, -1.0]).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianStiffness {
    k: DMatrix<f64>,
}

/// The blocks of a 6 x 6 stiffness, eq. (8): `K_C = [[K_T, K_RT], [K_TR, K_R]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessBlocks {
    /// Translational block (N/m).
    pub k_t: Matrix3<f64>,
    /// Upper-right coupling block (force per rotation, N/rad).
    pub k_rt: Matrix3<f64>,
    /// Lower-left coupling block (moment per translation, N); `K_TR = K_RT^T`.
    pub k_tr: Matrix3<f64>,
    /// Rotational block (Nm/rad).
    pub k_r: Matrix3<f64>,
}

/// Principal axes and stiffness values of a symmetric 3 x 3 block: `K = P diag(lambda) P^T` with `P` a proper
/// rotation whose columns are the axes, eigenvalues ascending.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrincipalAxes {
    /// Columns are the principal axes (a proper rotation, det = +1).
    pub axes: Rotation3<f64>,
    /// Eigenvalues, ascending.
    pub values: [f64; 3],
}

impl CartesianStiffness {
    /// Validates a full matrix.
    pub fn new(k: DMatrix<f64>) -> Result<Self> {
        validate_spd("Cartesian stiffness", k).map(|k| CartesianStiffness { k })
    }

    /// A diagonal stiffness.
    pub fn diagonal(values: &[f64]) -> Result<Self> {
        Self::new(DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(
            values,
        )))
    }

    /// The desired stiffness of eq. (9): translational and rotational eigenvalues along the columns of the
    /// same frame `axes`, no coupling: `K = blockdiag(P lambda_T P^T, P lambda_R P^T)` with `P` = `axes`.
    ///
    /// (The paper writes `P^T lambda P` with the axes as the rows of `P`; here the axes are the columns.)
    pub fn from_principal_axes(
        axes: &Rotation3<f64>,
        lambda_t: [f64; 3],
        lambda_r: [f64; 3],
    ) -> Result<Self> {
        let p = axes.matrix();
        let kt = p * Matrix3::from_diagonal(&lambda_t.into()) * p.transpose();
        let kr = p * Matrix3::from_diagonal(&lambda_r.into()) * p.transpose();
        let mut k = DMatrix::zeros(6, 6);
        k.view_mut((0, 0), (3, 3)).copy_from(&kt);
        k.view_mut((3, 3), (3, 3)).copy_from(&kr);
        Self::new(k)
    }

    /// Task dimension `m`.
    pub fn dim(&self) -> usize {
        self.k.nrows()
    }

    /// The matrix.
    pub fn matrix(&self) -> &DMatrix<f64> {
        &self.k
    }

    /// The blocks of eq. (8) (`None` unless m = 6).
    pub fn blocks(&self) -> Option<StiffnessBlocks> {
        if self.dim() != 6 {
            return None;
        }
        let b = |r: usize, c: usize| Matrix3::from_fn(|i, j| self.k[(r + i, c + j)]);
        Some(StiffnessBlocks {
            k_t: b(0, 0),
            k_rt: b(0, 3),
            k_tr: b(3, 0),
            k_r: b(3, 3),
        })
    }

    /// The same stiffness expressed in a frame rotated by `r` (common origin):
    /// `blockdiag(R, R)^T K blockdiag(R, R)`, where the columns of `r` are the new axes in the old frame.
    /// Only for m = 6; returns a dimension error otherwise.
    pub fn rotated(&self, r: &Rotation3<f64>) -> Result<Self> {
        if self.dim() != 6 {
            return Err(StiffnessError::DimensionMismatch {
                what: "stiffness to rotate",
                expected: shape(6, 6),
                got: shape(self.dim(), self.dim()),
            });
        }
        let mut b = DMatrix::zeros(6, 6);
        b.view_mut((0, 0), (3, 3)).copy_from(r.matrix());
        b.view_mut((3, 3), (3, 3)).copy_from(r.matrix());
        let k = b.transpose() * &self.k * &b;
        Self::new(k)
    }

    /// The compliance `C = K^-1`.
    pub fn compliance(&self) -> DMatrix<f64> {
        // Validated SPD: Cholesky succeeds.
        match self.k.clone().cholesky() {
            Some(c) => c.inverse(),
            None => DMatrix::zeros(self.dim(), self.dim()),
        }
    }
}

/// Principal axes and values of a symmetric 3 x 3 matrix (eigenvalues ascending, axes a proper rotation).
pub fn principal_axes(k: &Matrix3<f64>) -> PrincipalAxes {
    let sym = 0.5 * (k + k.transpose());
    let eig = sym.symmetric_eigen();
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let mut p = Matrix3::from_columns(&[
        eig.eigenvectors.column(idx[0]).into_owned(),
        eig.eigenvectors.column(idx[1]).into_owned(),
        eig.eigenvectors.column(idx[2]).into_owned(),
    ]);
    if p.determinant() < 0.0 {
        let c = -p.column(2).into_owned();
        p.set_column(2, &c);
    }
    PrincipalAxes {
        axes: Rotation3::from_matrix_unchecked(p),
        values: [
            eig.eigenvalues[idx[0]],
            eig.eigenvalues[idx[1]],
            eig.eigenvalues[idx[2]],
        ],
    }
}

/// Checks finiteness, symmetry (relative tolerance) and positive definiteness; returns the exactly
/// symmetrised matrix.
pub(crate) fn validate_spd(what: &'static str, k: DMatrix<f64>) -> Result<DMatrix<f64>> {
    if k.nrows() != k.ncols() || k.nrows() == 0 {
        return Err(StiffnessError::DimensionMismatch {
            what,
            expected: "square, non-empty".into(),
            got: shape(k.nrows(), k.ncols()),
        });
    }
    check_finite(what, k.as_slice())?;
    let scale = k.amax();
    let tolerance = SYMMETRY_TOLERANCE * scale.max(f64::MIN_POSITIVE);
    let m = k.nrows();
    let (mut worst, mut at) = (0.0, (0, 0));
    for r in 0..m {
        for c in r + 1..m {
            let d = (k[(r, c)] - k[(c, r)]).abs();
            if d > worst {
                worst = d;
                at = (r, c);
            }
        }
    }
    if worst > tolerance {
        return Err(StiffnessError::NotSymmetric {
            what,
            asymmetry: worst,
            row: at.0,
            col: at.1,
            tolerance,
        });
    }
    let sym = 0.5 * (&k + k.transpose());
    let min_eigenvalue = sym.clone().symmetric_eigenvalues().min();
    if sym.clone().cholesky().is_none() || min_eigenvalue <= 0.0 {
        return Err(StiffnessError::NotPositiveDefinite {
            what,
            min_eigenvalue,
        });
    }
    Ok(sym)
}

/// Per-joint stiffness bounds `0 < k_min <= k <= k_max` (N/m or Nm/rad); a joint may be rigid (compliance 0:
/// it moves the posture but adds no spring).
#[derive(Debug, Clone, PartialEq)]
pub struct JointStiffnessBounds {
    k_min: Vec<f64>,
    k_max: Vec<f64>,
    rigid: Vec<bool>,
}

impl JointStiffnessBounds {
    /// The same bounds for all `n` joints.
    pub fn uniform(n: usize, k_min: f64, k_max: f64) -> Result<Self> {
        Self::new(vec![k_min; n], vec![k_max; n])
    }

    /// Per-joint bounds. `k_max` may be infinite (no upper limit); `k_min` must be positive and finite.
    pub fn new(k_min: Vec<f64>, k_max: Vec<f64>) -> Result<Self> {
        if k_min.len() != k_max.len() {
            return Err(StiffnessError::DimensionMismatch {
                what: "k_max (one per joint, like k_min)",
                expected: k_min.len().to_string(),
                got: k_max.len().to_string(),
            });
        }
        for (joint, (&lo, &hi)) in k_min.iter().zip(&k_max).enumerate() {
            let bad = |reason| {
                Err(StiffnessError::InvalidBounds {
                    joint,
                    k_min: lo,
                    k_max: hi,
                    reason,
                })
            };
            if lo.is_nan() || hi.is_nan() {
                return bad("NaN");
            }
            if lo <= 0.0 || !lo.is_finite() {
                return bad("k_min must be positive and finite: a zero stiffness is not a spring");
            }
            if lo > hi {
                return bad("k_min > k_max");
            }
        }
        let n = k_min.len();
        Ok(JointStiffnessBounds {
            k_min,
            k_max,
            rigid: vec![false; n],
        })
    }

    /// Declares joint `i` rigid (compliance 0). Ignored if `i` is out of range.
    pub fn with_rigid(mut self, i: usize) -> Self {
        if let Some(r) = self.rigid.get_mut(i) {
            *r = true;
        }
        self
    }

    /// Number of joints.
    pub fn len(&self) -> usize {
        self.k_min.len()
    }

    /// Whether there are no joints.
    pub fn is_empty(&self) -> bool {
        self.k_min.is_empty()
    }

    /// Lower bounds.
    pub fn k_min(&self) -> &[f64] {
        &self.k_min
    }

    /// Upper bounds.
    pub fn k_max(&self) -> &[f64] {
        &self.k_max
    }

    /// Which joints are rigid.
    pub fn rigid(&self) -> &[bool] {
        &self.rigid
    }
}

/// The weight matrix `G` of the weighted Frobenius norm `||A||_G = sqrt(sum_ij g_ij a_ij^2)`: m x m,
/// symmetric use, positive entries.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightMatrix {
    g: DMatrix<f64>,
}

impl WeightMatrix {
    /// Validates a weight matrix (square, entries positive and finite).
    pub fn new(g: DMatrix<f64>) -> Result<Self> {
        if g.nrows() != g.ncols() || g.nrows() == 0 {
            return Err(StiffnessError::DimensionMismatch {
                what: "weight matrix G",
                expected: "square, non-empty".into(),
                got: shape(g.nrows(), g.ncols()),
            });
        }
        for c in 0..g.ncols() {
            for r in 0..g.nrows() {
                let value = g[(r, c)];
                if !(value.is_finite() && value > 0.0) {
                    return Err(StiffnessError::InvalidWeight {
                        row: r,
                        col: c,
                        value,
                    });
                }
            }
        }
        Ok(WeightMatrix { g })
    }

    /// All weights 1 (the plain Frobenius norm).
    pub fn uniform(m: usize) -> Self {
        WeightMatrix {
            g: DMatrix::from_element(m.max(1), m.max(1), 1.0),
        }
    }

    /// The paper's eq. (17): 3 on the translational diagonal, 30 off it; 10 on the rotational diagonal, 100
    /// off it; 3 on the coupling blocks.
    pub fn paper_eq17() -> Self {
        WeightMatrix {
            g: DMatrix::from_fn(6, 6, |r, c| match (r < 3, c < 3) {
                (true, true) => {
                    if r == c {
                        3.0
                    } else {
                        30.0
                    }
                }
                (false, false) => {
                    if r == c {
                        10.0
                    } else {
                        100.0
                    }
                }
                _ => 3.0,
            }),
        }
    }

    /// Dimension m.
    pub fn dim(&self) -> usize {
        self.g.nrows()
    }

    /// The weights.
    pub fn matrix(&self) -> &DMatrix<f64> {
        &self.g
    }

    /// `||A||_G`.
    pub fn norm(&self, a: &DMatrix<f64>) -> Result<f64> {
        self.norm_squared(a).map(f64::sqrt)
    }

    /// `||A||_G^2 = sum_ij g_ij a_ij^2`.
    pub fn norm_squared(&self, a: &DMatrix<f64>) -> Result<f64> {
        if a.shape() != self.g.shape() {
            return Err(StiffnessError::DimensionMismatch {
                what: "matrix for the weighted norm",
                expected: shape(self.dim(), self.dim()),
                got: shape(a.nrows(), a.ncols()),
            });
        }
        check_finite("matrix for the weighted norm", a.as_slice())?;
        Ok(a.iter().zip(self.g.iter()).map(|(x, g)| g * x * x).sum())
    }
}
