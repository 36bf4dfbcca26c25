//! One evaluation of `K_C(k)`: the stiffness, the weighted residuals, the gradient and the first derivatives
//! the Hessian is built from, all at one point `u = ln k`.

use nalgebra::{Matrix6, Vector6};

use super::problem::Problem;
use crate::dense::inverse6::spd_inverse6;
use crate::dense::{add_outer_lower, mirror_lower};

/// A Cholesky pivot of the compliance below this fraction of its diagonal entry is round-off: the compliance
/// is singular to working precision (an exactly singular one leaves about 1e-16).
const PIVOT_FLOOR: f64 = 1e-12;

/// `K_C`, residuals and derivatives at the last evaluated point.
#[derive(Debug, Clone)]
pub(super) struct Evaluation {
    /// Compliances `c_i = 1/k_i` at the point, 0 for rigid joints (n).
    pub(super) c: Vec<f64>,
    /// `K_C(k)` in the leading m x m block (the identity's inverse padding beyond m).
    pub(super) kmat: Matrix6<f64>,
    /// Weighted residuals `r_p = sw_p K_p - tw_p` (m(m+1)/2).
    pub(super) r: Vec<f64>,
    /// `v_i = K_C J_i` (n).
    pub(super) v: Vec<Vector6<f64>>,
    /// `R v_i`, R the weighted residual matrix (n).
    pub(super) rv: Vec<Vector6<f64>>,
    /// Gradient `g_i = d f / d u_i = c_i v_i^T R v_i` of `f = |r|^2` (n).
    pub(super) g: Vec<f64>,
    /// Evaluations of `K_C` since the start of the solve.
    pub(super) evaluations: usize,
}

impl Evaluation {
    /// An empty evaluation (n = 0).
    pub(super) fn new() -> Self {
        Evaluation {
            c: Vec::new(),
            kmat: Matrix6::identity(),
            r: Vec::new(),
            v: Vec::new(),
            rv: Vec::new(),
            g: Vec::new(),
            evaluations: 0,
        }
    }

    /// Buffers for n joints and `entries` residuals.
    pub(super) fn resize(&mut self, n: usize, entries: usize) {
        self.c = vec![0.0; n];
        self.r = vec![0.0; entries];
        self.v = vec![Vector6::zeros(); n];
        self.rv = vec![Vector6::zeros(); n];
        self.g = vec![0.0; n];
    }

    /// Builds `C = J diag(c) J^T` (padded with the identity beyond m) and inverts it into `kmat`; false if C
    /// is not positive definite.
    pub(super) fn eval_k(&mut self, p: &Problem, u: &[f64]) -> bool {
        self.evaluations += 1;
        let m = p.m;
        let mut cmat = Matrix6::<f64>::zeros();
        for i in m..6 {
            cmat[(i, i)] = 1.0;
        }
        for i in 0..p.n {
            let ci = if p.rigid[i] { 0.0 } else { (-u[i]).exp() };
            self.c[i] = ci;
            if ci == 0.0 {
                continue;
            }
            add_outer_lower(&mut cmat, ci, &p.cols[i], m);
        }
        mirror_lower(&mut cmat, m);
        // A compliance singular to working precision (a last pivot of round-off size) is refused when the
        // Jacobian itself is singular to `NEAR_SINGULAR` (1e-9); otherwise (stiffness bounds far apart on a
        // Jacobian of full rank) any positive pivot is accepted. The SVD runs only on that rare path.
        let inverse = spd_inverse6(&cmat, PIVOT_FLOOR).or_else(|e| {
            if p.jacobian_near_singular() {
                Err(e)
            } else {
                spd_inverse6(&cmat, 0.0)
            }
        });
        match inverse {
            Ok(k) => {
                self.kmat = k;
                true
            }
            Err(_) => false,
        }
    }

    /// `K = sum_i k_i w_i w_i^T` with `w_i` the columns of `J^-T` in `basis` (n = m, no rigid joint).
    pub(super) fn eval_k_exact(&mut self, p: &Problem, basis: &[Vector6<f64>], u: &[f64]) {
        self.evaluations += 1;
        let m = p.m;
        let mut kmat = Matrix6::<f64>::zeros();
        for i in 0..p.n {
            let ki = u[i].exp();
            self.c[i] = 1.0 / ki;
            add_outer_lower(&mut kmat, ki, &basis[i], m);
        }
        mirror_lower(&mut kmat, m);
        self.kmat = kmat;
    }

    /// Weighted residuals `r_p = sw_p K_p - tw_p`; returns `f = |r|^2`.
    pub(super) fn residuals(&mut self, p: &Problem) -> f64 {
        let mut f = 0.0;
        for (q, &(a, b)) in p.pairs.iter().enumerate() {
            let r = p.sw[q] * self.kmat[(a, b)] - p.tw[q];
            self.r[q] = r;
            f += r * r;
        }
        f
    }

    /// First derivatives at the current point: `v_i = K J_i`, `R v_i` and the gradient
    /// `g_i = d f / d u_i = c_i v_i^T R v_i` (R the weighted residual matrix) for every joint. The second
    /// derivatives follow in the local solve, only for the joints the step moves.
    pub(super) fn derivatives(&mut self, p: &Problem) {
        let rm = self.residual_matrix(p);
        for i in 0..p.n {
            let v = self.kmat * p.cols[i];
            let rv = rm * v;
            self.v[i] = v;
            self.rv[i] = rv;
            self.g[i] = self.c[i] * v.dot(&rv);
        }
    }

    /// The weighted residual as a symmetric matrix `R` with `sum_ab R_ab X_ab = sum_p sw_p r_p X_p` for
    /// symmetric `X` (`R_aa = sw r`, `R_ab = R_ba = sw r / 2`).
    fn residual_matrix(&self, p: &Problem) -> Matrix6<f64> {
        let mut rm = Matrix6::<f64>::zeros();
        for (q, &(a, b)) in p.pairs.iter().enumerate() {
            let x = p.sw[q] * self.r[q];
            if a == b {
                rm[(a, a)] = x;
            } else {
                rm[(a, b)] = 0.5 * x;
                rm[(b, a)] = 0.5 * x;
            }
        }
        rm
    }

    /// Projected-gradient violation of joint i (log space).
    fn violation(&self, p: &Problem, i: usize, u: &[f64]) -> f64 {
        if p.rigid[i] {
            return 0.0;
        }
        let g = self.g[i];
        if u[i] <= p.lo[i] {
            (-g).max(0.0)
        } else if u[i] >= p.hi[i] {
            g.max(0.0)
        } else {
            g.abs()
        }
    }

    /// The projected gradient in log-stiffness relative to `max(||K_CD||_G^2, f)`: the gradient is a sum of
    /// terms of the size of the objective, so when `f` exceeds `||K_CD||^2` (targets far from reachable) it is
    /// the objective that sets its scale and its round-off.
    pub(super) fn kkt(&self, p: &Problem, u: &[f64], f: f64) -> f64 {
        let mut v: f64 = 0.0;
        for i in 0..p.n {
            v = v.max(self.violation(p, i, u));
        }
        v / p.tnorm2.max(f).max(f64::MIN_POSITIVE)
    }

    /// Multiplies all stiffnesses in `u` by the best global scale `s = <K, T>_G / <K, K>_G` (exact, since
    /// `K_C(s k) = s K_C(k)`), then clamps into the bounds; false if `K_C(u)` cannot be evaluated.
    pub(super) fn scale_start(&mut self, p: &Problem, u: &mut [f64]) -> bool {
        if !self.eval_k(p, u) {
            return false;
        }
        let (mut kt, mut kk) = (0.0, 0.0);
        for (q, &(a, b)) in p.pairs.iter().enumerate() {
            let kw = p.sw[q] * self.kmat[(a, b)];
            kt += kw * p.tw[q];
            kk += kw * kw;
        }
        if kt > 0.0 && kk > 0.0 {
            let ls = (kt / kk).ln();
            for i in 0..p.n {
                if !p.rigid[i] {
                    u[i] = (u[i] + ls).clamp(p.lo[i], p.hi[i]);
                }
            }
        }
        true
    }
}
