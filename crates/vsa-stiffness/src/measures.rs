//! The intuitive error vector of eq. (11): how far an obtained 6 x 6 stiffness is from the desired one, in
//! terms a user can read (principal-axis rotation angles, relative eigenvalue errors, coupling).
//!
//! Conventions (where the paper leaves them open; decided here):
//! - The principal axes of `K_T` (and `K_R`) of the desired and obtained stiffness are paired by sorted
//!   eigenvalue (ascending).
//! - Eigenvectors have arbitrary signs. Both frames are made proper rotations (`P_d`, `P_o`, det = +1); the
//!   remaining freedom is flipping two axes at once, i.e. `P_o diag(s)` with `s` in {(1,1,1), (1,-1,-1),
//!   (-1,1,-1), (-1,-1,1)}. The reported angle is the smallest rotation angle of `P_d^T P_o diag(s)` over
//!   those four choices.
//! - If two eigenvalues of either matrix are closer than [`AXIS_SEPARATION`] (relative to the largest),
//!   the axes in that plane are undefined: only the angle between the remaining (unique) axes is reported,
//!   flagged [`AxisDefinition::UniqueAxisOnly`]; if all three are equal the angle is undefined (`None`).
//! - `Delta_K` is the largest absolute entry of the coupling blocks `K_RT`, `K_TR` of the obtained stiffness
//!   (in stiffness units, N/rad).

use nalgebra::{Matrix3, Vector3};

use crate::error::{Result, StiffnessError, shape};
use crate::types::{CartesianStiffness, principal_axes};

/// Relative eigenvalue gap below which two principal axes are considered indistinguishable: 1e-6.
pub const AXIS_SEPARATION: f64 = 1e-6;

/// How well the principal-axis rotation angle is defined.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AxisDefinition {
    /// All three eigenvalues distinct in both matrices: the full rotation angle.
    Full,
    /// Two eigenvalues coincide (in the desired or the obtained matrix): the angle between the unique axes.
    UniqueAxisOnly,
    /// All eigenvalues coincide (isotropic): no axis is defined.
    Undefined,
}

/// A principal-axis rotation error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisError {
    /// Angle in degrees (`None` when undefined).
    pub angle_deg: Option<f64>,
    /// How well it is defined.
    pub definition: AxisDefinition,
}

/// The error vector of eq. (11).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorVector {
    /// `Delta_T^Rot`: rotation between the translational principal frames.
    pub axis_t: AxisError,
    /// `Delta_R^Rot`: rotation between the rotational principal frames.
    pub axis_r: AxisError,
    /// `Delta_T^Rel`: mean relative error of the translational eigenvalues (fraction, 0.01 = 1 %).
    pub rel_t: f64,
    /// `Delta_R^Rel`: mean relative error of the rotational eigenvalues (fraction).
    pub rel_r: f64,
    /// `Delta_K`: largest absolute coupling entry of the obtained stiffness.
    pub coupling: f64,
}

fn separated(v: &[f64; 3]) -> (bool, bool) {
    // (gap between 0 and 1, gap between 1 and 2), relative to the largest magnitude.
    let scale = v[2].abs().max(v[0].abs()).max(f64::MIN_POSITIVE);
    (
        (v[1] - v[0]) > AXIS_SEPARATION * scale,
        (v[2] - v[1]) > AXIS_SEPARATION * scale,
    )
}

fn rotation_angle(r: &Matrix3<f64>) -> f64 {
    // Robust angle: atan2(|vee(R - R^T)| / 2, (tr R - 1) / 2).
    let s = 0.5
        * Vector3::new(
            r[(2, 1)] - r[(1, 2)],
            r[(0, 2)] - r[(2, 0)],
            r[(1, 0)] - r[(0, 1)],
        );
    let c = 0.5 * (r.trace() - 1.0);
    s.norm().atan2(c)
}

/// The principal-axis error between two symmetric 3 x 3 blocks (conventions in the module docs).
pub fn axis_error(desired: &Matrix3<f64>, obtained: &Matrix3<f64>) -> AxisError {
    axis_error_of(&principal_axes(desired), &principal_axes(obtained))
}

fn axis_error_of(d: &crate::types::PrincipalAxes, o: &crate::types::PrincipalAxes) -> AxisError {
    let (d01, d12) = separated(&d.values);
    let (o01, o12) = separated(&o.values);
    let (s01, s12) = (d01 && o01, d12 && o12);
    if s01 && s12 {
        let rel = d.axes.matrix().transpose() * o.axes.matrix();
        let mut best = f64::INFINITY;
        for s in [
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ] {
            let m = rel * Matrix3::from_diagonal(&Vector3::new(s[0], s[1], s[2]));
            best = best.min(rotation_angle(&m));
        }
        return AxisError {
            angle_deg: Some(best.to_degrees()),
            definition: AxisDefinition::Full,
        };
    }
    // One unique axis: the smallest if 1 and 2 coincide, the largest if 0 and 1 coincide.
    let unique = if s01 && !s12 {
        Some(0)
    } else if !s01 && s12 {
        Some(2)
    } else {
        None
    };
    match unique {
        Some(i) => {
            let a = d.axes.matrix().column(i).into_owned();
            let b = o.axes.matrix().column(i).into_owned();
            let c = a.dot(&b).abs().min(1.0);
            let angle = a.cross(&b).norm().atan2(c);
            AxisError {
                angle_deg: Some(angle.to_degrees()),
                definition: AxisDefinition::UniqueAxisOnly,
            }
        }
        None => AxisError {
            angle_deg: None,
            definition: AxisDefinition::Undefined,
        },
    }
}

/// Mean relative eigenvalue error `1/3 sum |l_i - l~_i| / ((l_i + l~_i) / 2)` with sorted pairing.
pub fn relative_eigenvalue_error(desired: &Matrix3<f64>, obtained: &Matrix3<f64>) -> f64 {
    relative_of(
        &principal_axes(desired).values,
        &principal_axes(obtained).values,
    )
}

fn relative_of(d: &[f64; 3], o: &[f64; 3]) -> f64 {
    (0..3)
        .map(|i| {
            let mean = 0.5 * (d[i] + o[i]);
            if mean > 0.0 {
                (d[i] - o[i]).abs() / mean
            } else {
                0.0
            }
        })
        .sum::<f64>()
        / 3.0
}

/// The error vector of eq. (11) of `obtained` against `desired` (both 6 x 6, same frame).
///
/// ```
/// use vsa_stiffness::{CartesianStiffness, error_vector};
/// let d = CartesianStiffness::diagonal(&[1000.0, 500.0, 200.0, 30.0, 20.0, 10.0])?;
/// let e = error_vector(&d, &d)?;
/// assert_eq!(e.axis_t.angle_deg, Some(0.0));
/// assert_eq!((e.rel_t, e.rel_r, e.coupling), (0.0, 0.0, 0.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn error_vector(
    desired: &CartesianStiffness,
    obtained: &CartesianStiffness,
) -> Result<ErrorVector> {
    let (Some(d), Some(o)) = (desired.blocks(), obtained.blocks()) else {
        return Err(StiffnessError::DimensionMismatch {
            what: "stiffness for the error vector of eq. (11) (6 x 6)",
            expected: shape(6, 6),
            got: shape(
                desired.dim().min(obtained.dim()),
                desired.dim().min(obtained.dim()),
            ),
        });
    };
    Ok(from_blocks(
        &d.k_t, &d.k_r, &o.k_t, &o.k_r, &o.k_rt, &o.k_tr,
    ))
}

/// The error vector from the blocks directly (no allocation).
pub(crate) fn from_blocks(
    d_t: &Matrix3<f64>,
    d_r: &Matrix3<f64>,
    o_t: &Matrix3<f64>,
    o_r: &Matrix3<f64>,
    o_rt: &Matrix3<f64>,
    o_tr: &Matrix3<f64>,
) -> ErrorVector {
    // One eigen-decomposition per block.
    let (pdt, pdr, pot, por) = (
        principal_axes(d_t),
        principal_axes(d_r),
        principal_axes(o_t),
        principal_axes(o_r),
    );
    ErrorVector {
        axis_t: axis_error_of(&pdt, &pot),
        axis_r: axis_error_of(&pdr, &por),
        rel_t: relative_of(&pdt.values, &pot.values),
        rel_r: relative_of(&pdr.values, &por.values),
        coupling: o_rt.amax().max(o_tr.amax()),
    }
}
