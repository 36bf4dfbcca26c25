//! The joint stiffness for a Cartesian stiffness `K_C` at a posture, shared by both controllers.

use nalgebra::{DMatrix, Matrix6, Vector6};
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, SolveOptions, TrackingSolver, WeightMatrix,
};

use crate::Result;

/// How a controller realises the joint stiffness for a Cartesian stiffness `K_C` at a posture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JointStiffnessMode {
    /// The bounded optimum `argmin ||K_C(q, k) - K_C||_G` of `vsa-stiffness` in the springs (eq. 12 done
    /// right; the global solve once, warm re-solves afterwards). Default.
    #[default]
    Optimised,
    /// `diag(J^T K_C J)` clamped to the bounds in the springs; the off-diagonal part is dropped (eq. 2
    /// projected on the diagonal).
    DiagonalOfJtKJ,
    /// `diag(J^T K_C J)` clamped to the bounds in the springs and the off-diagonal part of `J^T K_C J` as a
    /// software stiffness at the joint rate (the paper's second alternative after eq. 16: "the off-diagonal
    /// terms of the stiffness controller have to be implemented by the software").
    JtKJWithSoftwareOffDiagonal,
}

/// The stiffness selection of a controller: mode, bounds, weights and a warm-started solver.
#[derive(Debug)]
pub(crate) struct StiffnessChooser {
    mode: JointStiffnessMode,
    bounds: JointStiffnessBounds,
    weights: WeightMatrix,
    tracking: TrackingSolver,
}

impl StiffnessChooser {
    pub(crate) fn new(mode: JointStiffnessMode, bounds: JointStiffnessBounds) -> Self {
        StiffnessChooser {
            mode,
            bounds,
            weights: WeightMatrix::paper_eq17(),
            tracking: TrackingSolver::new(SolveOptions {
                error_vector: false,
                ..SolveOptions::default()
            }),
        }
    }

    /// The lower stiffness bounds.
    pub(crate) fn k_min(&self) -> &[f64] {
        self.bounds.k_min()
    }

    /// Writes the (clamped) joint stiffness for `k_c` with the world-aligned 6 x n Jacobian `j` into `k`
    /// and, in [`JointStiffnessMode::JtKJWithSoftwareOffDiagonal`], adds the off-diagonal part of
    /// `J^T K_C J` to the row-major n x n `coupling` (untouched otherwise). Returns the number of clamped
    /// joints.
    pub(crate) fn choose(
        &mut self,
        j: &DMatrix<f64>,
        k_c: &CartesianStiffness,
        k: &mut [f64],
        coupling: &mut [f64],
    ) -> Result<usize> {
        let n = j.ncols();
        let mut sat = 0;
        let mut clamp = |i: usize, v: f64| {
            let (lo, hi) = (self.bounds.k_min()[i], self.bounds.k_max()[i]);
            let c = if v.is_finite() { v.clamp(lo, hi) } else { hi };
            if c != v {
                sat += 1;
            }
            c
        };
        let kc = k_c.matrix();
        let kc = Matrix6::from_fn(|r, c| kc[(r, c)]);
        let col = |i: usize| Vector6::from_fn(|r, _| j[(r, i)]);
        match self.mode {
            JointStiffnessMode::Optimised => {
                let sol = self.tracking.solve(j, k_c, &self.weights, &self.bounds)?;
                // The optimum lies within the bounds (rigid joints: infinite, clamped to the upper bound).
                for (i, ki) in k.iter_mut().enumerate().take(n) {
                    *ki = clamp(i, sol.k[i]);
                }
            }
            JointStiffnessMode::DiagonalOfJtKJ
            | JointStiffnessMode::JtKJWithSoftwareOffDiagonal => {
                for (i, ki) in k.iter_mut().enumerate().take(n) {
                    let ji = col(i);
                    *ki = clamp(i, (kc * ji).dot(&ji));
                }
            }
        }
        if self.mode == JointStiffnessMode::JtKJWithSoftwareOffDiagonal {
            for i in 0..n {
                let kji = kc * col(i);
                for l in (0..n).filter(|&l| l != i) {
                    coupling[i * n + l] += col(l).dot(&kji);
                }
            }
        }
        Ok(sat)
    }
}
