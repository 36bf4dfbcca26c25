//! The planar 2-DoF finger of section III.A (eq. 6, 7): what diagonal joint stiffness can give in the plane.
//!
//! With `K_J = alpha diag(1, beta)` the Cartesian stiffness is `K_C = alpha J^-T diag(1, beta) J^-1`: `alpha`
//! scales both eigenvalues and leaves the principal axes alone, `beta` moves the axes and the eigenvalue ratio
//! together (they cannot be chosen independently).

use nalgebra::{Matrix2, Vector2};

use crate::error::{Result, StiffnessError};

/// The Cartesian stiffness of the finger at one posture and joint stiffness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerStiffness {
    /// `K_C` (2 x 2, N/m), x-y of the base frame.
    pub matrix: Matrix2<f64>,
    /// Eigenvalues, ascending (`lambda_1 <= lambda_2`).
    pub eigenvalues: [f64; 2],
    /// Angle of the principal axis of the smaller eigenvalue from the base x axis, degrees in (-90, 90].
    pub theta_deg: f64,
    /// `lambda_2 / lambda_1`.
    pub ratio: f64,
}

/// The 2 x 2 translational Jacobian of the finger with link lengths `l1, l2` (m) at angles `q1, q2` (rad):
/// `[[-l1 s1 - l2 s12, -l2 s12], [l1 c1 + l2 c12, l2 c12]]`.
pub fn finger_jacobian(l1: f64, l2: f64, q1: f64, q2: f64) -> Matrix2<f64> {
    let (s1, c1) = q1.sin_cos();
    let (s12, c12) = (q1 + q2).sin_cos();
    Matrix2::new(-l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12)
}

/// Eigenvalues (ascending) and the principal angle of a symmetric 2 x 2 matrix, in closed form.
pub fn planar_principal(k: &Matrix2<f64>) -> ([f64; 2], f64) {
    let (a, b, c) = (k[(0, 0)], 0.5 * (k[(0, 1)] + k[(1, 0)]), k[(1, 1)]);
    let mean = 0.5 * (a + c);
    let rad = (0.25 * (a - c) * (a - c) + b * b).sqrt();
    let (l1, l2) = (mean - rad, mean + rad);
    // The eigenvector of the larger eigenvalue is at phi = 0.5 atan2(2b, a - c); the smaller is at phi + 90.
    let phi = 0.5 * (2.0 * b).atan2(a - c);
    let mut theta = (phi + std::f64::consts::FRAC_PI_2).to_degrees();
    while theta > 90.0 {
        theta -= 180.0;
    }
    while theta <= -90.0 {
        theta += 180.0;
    }
    ([l1, l2], theta)
}

/// The finger's Cartesian stiffness (eq. 4 with the 2 x 2 Jacobian) for joint stiffnesses `k1, k2 > 0`.
///
/// ```
/// use vsa_stiffness::finger_stiffness;
/// let s = finger_stiffness(1.0, 1.0, 0.3, 1.2, 10.0, 10.0)?;
/// assert!(s.eigenvalues[0] <= s.eigenvalues[1] && s.ratio >= 1.0);
/// // alpha scales the eigenvalues and leaves the axes alone.
/// let t = finger_stiffness(1.0, 1.0, 0.3, 1.2, 30.0, 30.0)?;
/// assert!((t.eigenvalues[1] - 3.0 * s.eigenvalues[1]).abs() < 1e-9 && (t.theta_deg - s.theta_deg).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn finger_stiffness(
    l1: f64,
    l2: f64,
    q1: f64,
    q2: f64,
    k1: f64,
    k2: f64,
) -> Result<FingerStiffness> {
    for (what, v) in [("l1", l1), ("l2", l2), ("q1", q1), ("q2", q2)] {
        if !v.is_finite() {
            return Err(StiffnessError::NonFinite {
                what,
                index: 0,
                value: v,
            });
        }
    }
    for (joint, k) in [(0, k1), (1, k2)] {
        if k.is_nan() || k <= 0.0 || !k.is_finite() {
            return Err(StiffnessError::InvalidJointStiffness { joint, value: k });
        }
    }
    let j = finger_jacobian(l1, l2, q1, q2);
    // K_C = J^-T K_J J^-1; det J = l1 l2 sin(q2).
    let det = j.determinant();
    let scale = (l1.abs() + l2.abs()).powi(2).max(f64::MIN_POSITIVE);
    if det.is_nan() || det.abs() <= 1e-12 * scale {
        let sv = j.svd(false, false).singular_values;
        return Err(StiffnessError::RankDeficient {
            rank: sv.iter().filter(|&&s| s > 1e-12 * sv.max()).count(),
            m: 2,
            singular_values: sv.iter().copied().collect(),
        });
    }
    let jinv = Matrix2::new(j[(1, 1)], -j[(0, 1)], -j[(1, 0)], j[(0, 0)]) / det;
    let kj = Matrix2::from_diagonal(&Vector2::new(k1, k2));
    let mut m = jinv.transpose() * kj * jinv;
    let off = 0.5 * (m[(0, 1)] + m[(1, 0)]);
    m[(0, 1)] = off;
    m[(1, 0)] = off;
    let (eigenvalues, theta_deg) = planar_principal(&m);
    Ok(FingerStiffness {
        matrix: m,
        eigenvalues,
        theta_deg,
        ratio: eigenvalues[1] / eigenvalues[0],
    })
}
