//! The `finger` document: the planar 2-DoF finger of the paper's section III.A.

use serde::Serialize;
use vsa_stiffness::FingerStiffness;

/// Cartesian stiffness of the finger (`vsa finger --json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FingerDocument {
    /// Eigenvalues, ascending (N/m).
    pub eigenvalues: [f64; 2],
    /// Angle of the axis of the smaller eigenvalue from base x (degrees).
    pub theta_deg: f64,
    /// `lambda_2 / lambda_1`.
    pub ratio: f64,
    /// `K_C` (2 x 2, N/m).
    pub cartesian_stiffness: [[f64; 2]; 2],
}

impl From<&FingerStiffness> for FingerDocument {
    fn from(f: &FingerStiffness) -> Self {
        FingerDocument {
            eigenvalues: f.eigenvalues,
            theta_deg: f.theta_deg,
            ratio: f.ratio,
            cartesian_stiffness: [0, 1].map(|r| [0, 1].map(|c| f.matrix[(r, c)])),
        }
    }
}
