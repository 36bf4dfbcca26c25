//! The stiffness maps the paper could have optimised, and the inner joint-stiffness solve of each at one
//! posture.
//!
//! - [`StiffnessMap::Exact`]: eq. (4) `K_C = (J K_J^-1 J^T)^-1`, our optimiser (the posture search of
//!   `vsa-nullspace` with the bounded solve of `vsa-stiffness`).
//! - [`StiffnessMap::ComplianceFit`]: the joint stiffness of the bounded linear fit in compliance space
//!   (`C_C = sum_i c_i J_i J_i^T` fitted to `K_CD^-1`); the stiffness reported is the one those joints really
//!   give, eq. (4).
//! - [`StiffnessMap::PseudoinverseReported`] and [`StiffnessMap::PseudoinverseActual`]: the linear system of
//!   eq. (12) exactly as the paper writes it, which holds for `K_C = J^+T K_J J^+` with a fixed-metric
//!   (Moore-Penrose) pseudoinverse as in eq. (5), linear in `k`: a bounded linear least squares. "Reported"
//!   gives the errors of that same linear map (what a program built on it would print), "actual" the errors
//!   of the stiffness the robot really has with those joint stiffnesses, eq. (4).

use anyhow::{Result, anyhow};
use nalgebra::{DMatrix, DVector};
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, SolveMethod, SolveOptions, StiffnessSolver,
    WeightMatrix, cartesian_stiffness,
};

use super::boxqp;

/// Which stiffness map the optimisation of Table I used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StiffnessMap {
    /// Eq. (4), the exact map (ours).
    Exact,
    /// Joint stiffness from the bounded compliance-space fit, stiffness by eq. (4).
    ComplianceFit,
    /// Eq. (12) with the Moore-Penrose map; errors of that map.
    PseudoinverseReported,
    /// Eq. (12) with the Moore-Penrose map; errors of the real stiffness (eq. 4).
    PseudoinverseActual,
}

impl StiffnessMap {
    /// Every map, in report order.
    pub const ALL: [StiffnessMap; 4] = [
        StiffnessMap::Exact,
        StiffnessMap::ComplianceFit,
        StiffnessMap::PseudoinverseReported,
        StiffnessMap::PseudoinverseActual,
    ];

    /// Stable name (file names, JSON).
    pub fn name(self) -> &'static str {
        match self {
            StiffnessMap::Exact => "exact",
            StiffnessMap::ComplianceFit => "compliance-fit",
            StiffnessMap::PseudoinverseReported => "pseudoinverse-reported",
            StiffnessMap::PseudoinverseActual => "pseudoinverse-actual",
        }
    }

    /// One line for the report.
    pub fn describe(self) -> &'static str {
        match self {
            StiffnessMap::Exact => "eq. (4) exactly (our optimiser)",
            StiffnessMap::ComplianceFit => {
                "bounded fit in compliance space, real stiffness (eq. 4)"
            }
            StiffnessMap::PseudoinverseReported => {
                "eq. (12) as written (Moore-Penrose map, linear in k), errors of that map"
            }
            StiffnessMap::PseudoinverseActual => {
                "eq. (12) as written (Moore-Penrose map), errors of the real stiffness (eq. 4)"
            }
        }
    }
}

/// The inner solve of a map at one posture.
pub struct Inner {
    /// The objective the map's optimisation minimises (`||K - K_CD||_G` of its own stiffness).
    pub objective: f64,
    /// Joint stiffness.
    pub k: Vec<f64>,
    /// The stiffness whose errors are reported (task frame).
    pub reported: CartesianStiffness,
}

/// The problem data shared by the inner solves.
pub struct Target<'a> {
    /// Desired stiffness (task frame).
    pub stiffness: &'a CartesianStiffness,
    /// Weights (eq. 17).
    pub weights: &'a WeightMatrix,
    /// Joint stiffness bounds.
    pub bounds: &'a JointStiffnessBounds,
}

/// The inner solve of `map` (not [`StiffnessMap::Exact`], which the posture search does itself) for the
/// 6 x n task Jacobian `j`.
pub fn inner(map: StiffnessMap, j: &DMatrix<f64>, target: &Target<'_>) -> Result<Inner> {
    match map {
        StiffnessMap::Exact | StiffnessMap::ComplianceFit => {
            let method = if map == StiffnessMap::Exact {
                SolveMethod::Global
            } else {
                SolveMethod::ComplianceFit
            };
            let sol = StiffnessSolver::new().solve(
                j,
                target.stiffness,
                target.weights,
                target.bounds,
                &SolveOptions {
                    method,
                    error_vector: false,
                    ..SolveOptions::default()
                },
            )?;
            let reported = CartesianStiffness::new(sol.cartesian.clone())?;
            Ok(Inner {
                objective: sol.objective,
                k: sol.k,
                reported,
            })
        }
        StiffnessMap::PseudoinverseReported | StiffnessMap::PseudoinverseActual => {
            pseudoinverse(map, j, target)
        }
    }
}

/// Eq. (12) with `K_C = J^+T diag(k) J^+`, `J^+ = J^T (J J^T)^-1`.
fn pseudoinverse(map: StiffnessMap, j: &DMatrix<f64>, target: &Target<'_>) -> Result<Inner> {
    let n = j.ncols();
    let jjt = j * j.transpose();
    let inv = jjt
        .try_inverse()
        .ok_or_else(|| anyhow!("singular J J^T: the posture is singular"))?;
    let pinv = j.transpose() * inv; // n x 6, row i is p_i
    let g = target.weights.matrix();
    let kd = target.stiffness.matrix();
    let pairs: Vec<(usize, usize)> = (0..6).flat_map(|a| (a..6).map(move |b| (a, b))).collect();
    let w = |a: usize, b: usize| {
        if a == b {
            g[(a, b)].sqrt()
        } else {
            (g[(a, b)] + g[(b, a)]).sqrt()
        }
    };
    let design = DMatrix::from_fn(pairs.len(), n, |r, i| {
        let (a, b) = pairs[r];
        w(a, b) * pinv[(i, a)] * pinv[(i, b)]
    });
    let rhs = DVector::from_fn(pairs.len(), |r, _| {
        let (a, b) = pairs[r];
        w(a, b) * kd[(a, b)]
    });
    let (k, objective) = boxqp::solve(&design, &rhs, target.bounds.k_min(), target.bounds.k_max());
    let reported = if map == StiffnessMap::PseudoinverseReported {
        let mut kc = DMatrix::zeros(6, 6);
        for (i, ki) in k.iter().enumerate() {
            let p = pinv.row(i).transpose();
            kc += *ki * &p * p.transpose();
        }
        CartesianStiffness::new(kc)?
    } else {
        cartesian_stiffness(j, &k)?
    };
    Ok(Inner {
        objective,
        k,
        reported,
    })
}
