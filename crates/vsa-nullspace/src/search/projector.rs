//! The tangent-cone projection of the analytic search: a motion projected onto the nullspace of the Jacobian,
//! with the joints that sit at a limit and would leave it held fixed.

use nalgebra::{Matrix6, Matrix6xX, Vector6};
use vsa_kinematics::{Chain, JacobianFrame, KinematicsData};

use crate::error::Result;
use crate::manifold::NullspaceBasis;

/// `(I - J^+ J) v` at `q` (world-aligned spatial Jacobian): by a Cholesky factorisation of `J J^T` when its
/// smallest pivot is above 1e-10 of the largest diagonal entry, else with the orthonormal SVD nullspace basis.
/// The factorisation of the last posture is kept: the search projects two vectors (the new gradient, then the
/// quasi-Newton direction) at every accepted posture. Allocates nothing after construction.
pub(super) struct Projector {
    q: Vec<f64>,
    j: Matrix6xX<f64>,
    chol: Option<nalgebra::Cholesky<f64, nalgebra::U6>>,
    basis: NullspaceBasis,
    coords: Vec<f64>,
    /// The motion to project, kept while joints at limits are held.
    orig: Vec<f64>,
    /// Joints free to move in the projection (false: held at a limit).
    free: Vec<bool>,
}

impl Projector {
    pub(super) fn new(n: usize) -> Self {
        Projector {
            q: Vec::with_capacity(n),
            j: Matrix6xX::zeros(n),
            chol: None,
            basis: NullspaceBasis::new(n),
            coords: vec![0.0; n],
            orig: vec![0.0; n],
            free: vec![true; n],
        }
    }

    /// Factorises `J J^T` at `q` unless it is the last posture.
    fn load(&mut self, chain: &Chain, data: &mut KinematicsData, q: &[f64]) -> Result<()> {
        if self.q == q {
            return Ok(());
        }
        let j = vsa_kinematics::compute_jacobian(chain, data, q, JacobianFrame::WorldAligned)?;
        self.j.copy_from(j);
        let n = self.j.ncols();
        let jjt = Matrix6::from_fn(|a, b| (0..n).map(|i| self.j[(a, i)] * self.j[(b, i)]).sum());
        self.chol = well_conditioned(jjt);
        self.q.clear();
        self.q.extend_from_slice(q);
        Ok(())
    }

    /// Projects the motion `v` at `q` onto the tangent cone: the nullspace of `J` with the joints that sit at
    /// a limit and would move out of it held fixed (added one round at a time until no free joint at a limit
    /// moves out). Without such a joint this is `(I - J^+ J) v`. If holding joints makes the free columns of
    /// `J` rank deficient, the plain tangent projection is used.
    pub(super) fn project(
        &mut self,
        chain: &Chain,
        data: &mut KinematicsData,
        q: &[f64],
        v: &mut [f64],
    ) -> Result<()> {
        self.load(chain, data, q)?;
        let n = v.len();
        if self.chol.is_none() {
            return self.project_svd(chain, data, q, v);
        }
        self.orig.copy_from_slice(v);
        self.free.fill(true);
        let (lo, hi) = (chain.lower_limits(), chain.upper_limits());
        for _ in 0..=n {
            if !self.project_free(v) {
                v.copy_from_slice(&self.orig);
                self.free.fill(true);
                self.project_free(v);
                return Ok(());
            }
            let mut held = false;
            for i in 0..n {
                let out = (q[i] <= lo[i] + AT_LIMIT && v[i] < 0.0)
                    || (q[i] >= hi[i] - AT_LIMIT && v[i] > 0.0);
                if self.free[i] && out {
                    self.free[i] = false;
                    held = true;
                }
            }
            if !held {
                return Ok(());
            }
            v.copy_from_slice(&self.orig);
        }
        // Not reached (each round holds a joint, and holding all n fails the fit above); should it be, the
        // plain projection rather than the raw motion.
        self.free.fill(true);
        self.project_free(v);
        Ok(())
    }

    /// `v` projected onto the nullspace of the free columns of `J` (held joints do not move); false if
    /// `J_F J_F^T` is near singular (`v` is then partly overwritten).
    fn project_free(&mut self, v: &mut [f64]) -> bool {
        let n = v.len();
        for (x, &f) in v.iter_mut().zip(&self.free) {
            if !f {
                *x = 0.0;
            }
        }
        let all = self.free.iter().all(|&f| f);
        let held;
        let ch = if all {
            match &self.chol {
                Some(c) => c,
                None => return false,
            }
        } else {
            let free = &self.free;
            let m = Matrix6::from_fn(|a, b| {
                (0..n)
                    .filter(|&i| free[i])
                    .map(|i| self.j[(a, i)] * self.j[(b, i)])
                    .sum()
            });
            match well_conditioned(m) {
                Some(c) => {
                    held = c;
                    &held
                }
                None => return false,
            }
        };
        let jv = Vector6::from_fn(|r, _| (0..n).map(|i| self.j[(r, i)] * v[i]).sum());
        let y = ch.solve(&jv);
        for (i, x) in v.iter_mut().enumerate() {
            if self.free[i] {
                *x -= self.j.column(i).dot(&y);
            }
        }
        true
    }

    /// `(I - J^+ J) v` with the orthonormal SVD nullspace basis (near-singular `J J^T`).
    fn project_svd(
        &mut self,
        chain: &Chain,
        data: &mut KinematicsData,
        q: &[f64],
        v: &mut [f64],
    ) -> Result<()> {
        let n = v.len();
        let basis = self.basis.compute(chain, data, q)?;
        let r = basis.ncols();
        for c in 0..r {
            self.coords[c] = (0..n).map(|i| basis[(i, c)] * v[i]).sum();
        }
        for (i, x) in v.iter_mut().enumerate() {
            *x = (0..r).map(|c| basis[(i, c)] * self.coords[c]).sum();
        }
        Ok(())
    }
}

/// A joint within this distance of a limit (rad or m) sits at it (the retraction clamps to the limit).
const AT_LIMIT: f64 = 1e-6;

/// The Cholesky factor of `m` (6 x 6, symmetric) when its smallest pivot is above 1e-10 of the largest
/// diagonal entry.
fn well_conditioned(m: Matrix6<f64>) -> Option<nalgebra::Cholesky<f64, nalgebra::U6>> {
    let diag_max = (0..6).map(|i| m[(i, i)]).fold(0.0, f64::max);
    m.cholesky().filter(|ch| {
        let l = ch.l_dirty();
        let dmin = (0..6)
            .map(|i| l[(i, i)] * l[(i, i)])
            .fold(f64::INFINITY, f64::min);
        dmin > 1e-10 * diag_max
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// `(I - J^+ J) v` by nalgebra's pseudo-inverse (independent of the Cholesky path).
    fn plain(chain: &Chain, q: &[f64], v: &[f64]) -> Vec<f64> {
        let mut data = chain.new_data();
        let j = vsa_kinematics::compute_jacobian(chain, &mut data, q, JacobianFrame::WorldAligned)
            .unwrap();
        let j = DMatrix::from_iterator(6, q.len(), j.iter().copied());
        let pinv = j.clone().pseudo_inverse(1e-12).unwrap();
        let v = DVector::from_column_slice(v);
        (&v - pinv * (j * &v)).iter().copied().collect()
    }

    /// At a limit a motion that would leave it holds the joint (and stays tangent); a motion into the range,
    /// or any motion away from the limit, is the plain tangent projection.
    #[test]
    fn joints_at_a_limit_do_not_leave_it() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/robots/lwr4_on_base.urdf"
        );
        let chain = Chain::from_urdf_file(path, None, "lwr_flange").unwrap();
        let n = chain.dof();
        let at = 5;
        let mut q = vec![0.1, -0.2, 0.3, 0.4, 0.6, 0.0, -0.8, 0.5, 0.3, 0.2];
        q[at] = chain.upper_limits()[at];
        let mut v: Vec<f64> = (0..n).map(|k| ((k * 7 + 3) % 5) as f64 - 2.0).collect();
        v[at] = 5.0;
        let mut data = chain.new_data();
        let mut p = Projector::new(n);
        let free = plain(&chain, &q, &v);
        assert!(
            free[at] > 0.1,
            "the plain projection leaves the limit: {free:?}"
        );
        let mut held = v.clone();
        p.project(&chain, &mut data, &q, &mut held).unwrap();
        assert!(held[at].abs() < 1e-12, "{held:?}");
        let mut data2 = chain.new_data();
        let j =
            vsa_kinematics::compute_jacobian(&chain, &mut data2, &q, JacobianFrame::WorldAligned)
                .unwrap();
        let jv: f64 = (0..6)
            .map(|r| (0..n).map(|c| j[(r, c)] * held[c]).sum::<f64>().powi(2))
            .sum();
        assert!(jv.sqrt() < 1e-10, "not tangent: {jv}");
        assert!(held.iter().map(|x| x * x).sum::<f64>() > 1e-3);
        // Into the range: not held.
        let mut inward: Vec<f64> = v.iter().map(|x| -x).collect();
        p.project(&chain, &mut data, &q, &mut inward).unwrap();
        for (a, b) in inward.iter().zip(&free) {
            assert!((a + b).abs() < 1e-9, "{inward:?} vs {free:?}");
        }
        // Away from the limit: the plain projection.
        q[at] -= 1e-3;
        let mut inside = v.clone();
        p.project(&chain, &mut data, &q, &mut inside).unwrap();
        for (a, b) in inside.iter().zip(plain(&chain, &q, &v)) {
            assert!((a - b).abs() < 1e-9, "{inside:?}");
        }
    }
}
