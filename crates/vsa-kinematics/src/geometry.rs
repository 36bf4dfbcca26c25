//! The hot-path classification of each joint's fixed geometry (origin translation and rotation, axis), so
//! that forward kinematics does the least work for the common cases (axis-aligned joints, single-axis
//! offsets, identity or single-axis rotations). Built once with the chain; read by `kinematics.rs`.

use nalgebra::{Matrix3, Vector3};

use crate::se3::Pose;

/// A fixed rotation, with the identity singled out (it costs nothing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum RotKind {
    /// No rotation.
    Identity,
    /// A rotation about one coordinate axis (`index`) with the given cosine and sine (DH twists, URDF rpy
    /// with one non-zero angle).
    Plane { index: usize, cos: f64, sin: f64 },
    /// Any other rotation.
    General(Matrix3<f64>),
}

impl RotKind {
    pub(crate) fn classify(r: &Matrix3<f64>) -> RotKind {
        if *r == Matrix3::identity() {
            return RotKind::Identity;
        }
        for index in 0..3 {
            let (a, b) = ((index + 1) % 3, (index + 2) % 3);
            let axis_fixed = r[(index, index)] == 1.0
                && r[(index, a)] == 0.0
                && r[(index, b)] == 0.0
                && r[(a, index)] == 0.0
                && r[(b, index)] == 0.0;
            // Rotation about e_index: [[c, -s], [s, c]] in the (a, b) plane, exactly.
            if axis_fixed && r[(a, a)] == r[(b, b)] && r[(b, a)] == -r[(a, b)] {
                return RotKind::Plane {
                    index,
                    cos: r[(a, a)],
                    sin: r[(b, a)],
                };
            }
        }
        RotKind::General(*r)
    }
}

/// The joint axis in its own frame, classified so that axis-aligned joints cost a plane rotation of two
/// columns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum AxisKind {
    /// `sign * e_index`.
    Aligned { index: usize, sign: f64 },
    /// Any other unit axis.
    General(Vector3<f64>),
}

impl AxisKind {
    pub(crate) fn classify(a: &Vector3<f64>) -> AxisKind {
        let tol = 4.0 * f64::EPSILON;
        for index in 0..3 {
            if (a[index].abs() - 1.0).abs() <= tol
                && (0..3).all(|k| k == index || a[k].abs() <= tol)
            {
                return AxisKind::Aligned {
                    index,
                    sign: a[index].signum(),
                };
            }
        }
        AxisKind::General(*a)
    }
}

/// A fixed translation, with single-axis offsets singled out (the usual case in URDFs and DH tables).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum TransKind {
    /// No offset.
    Zero,
    /// Offset along one axis of the frame: (axis index, length).
    Axis(usize, f64),
    /// Any other offset.
    General(Vector3<f64>),
}

impl TransKind {
    pub(crate) fn classify(t: &Vector3<f64>) -> TransKind {
        let nonzero: Vec<usize> = (0..3).filter(|&k| t[k] != 0.0).collect();
        match nonzero.as_slice() {
            [] => TransKind::Zero,
            [k] => TransKind::Axis(*k, t[*k]),
            _ => TransKind::General(*t),
        }
    }
}

/// Precomputed geometry for the hot path.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct JointGeom {
    /// Translation of the origin (previous joint frame after motion to this joint frame).
    pub(crate) origin_t: TransKind,
    /// +-1 for rotational joints (the sign of an axis-aligned axis, 1 for a general one), 0 for prismatic.
    pub(crate) angle_sign: f64,
    /// Rotation of the origin.
    pub(crate) origin_r: RotKind,
    /// The joint axis in the joint frame.
    pub(crate) axis: AxisKind,
    /// Whether the joint rotates (revolute or continuous) rather than translates.
    pub(crate) rotational: bool,
}

impl JointGeom {
    /// The classified geometry of a joint with this `origin` and unit `axis`.
    pub(crate) fn new(origin: &Pose, axis: &Vector3<f64>, rotational: bool) -> Self {
        JointGeom {
            origin_t: TransKind::classify(&origin.translation.vector),
            angle_sign: match (rotational, AxisKind::classify(axis)) {
                (false, _) => 0.0,
                (true, AxisKind::Aligned { sign, .. }) => sign,
                (true, AxisKind::General(_)) => 1.0,
            },
            origin_r: RotKind::classify(origin.rotation.matrix()),
            axis: AxisKind::classify(axis),
            rotational,
        }
    }
}
