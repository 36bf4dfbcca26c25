//! Small SE(3) helpers: poses from URDF-style `xyz`/`rpy`, pose errors, skew matrices.

use nalgebra::{Matrix3, Rotation3, Translation3, Vector3, Vector6};

/// A rigid transform (rotation matrix + translation). `a * b` composes, `a.inverse()` inverts.
///
/// A pose `T_ab` maps coordinates in frame `b` to frame `a`: `p_a = T_ab * p_b`.
pub type Pose = nalgebra::IsometryMatrix3<f64>;

/// Builds a pose from a translation (m) and URDF roll-pitch-yaw angles (rad).
///
/// The rotation is `Rz(yaw) * Ry(pitch) * Rx(roll)`, as in the URDF specification (fixed axes x, y, z).
///
/// ```
/// use vsa_kinematics::pose_from_xyz_rpy;
/// let t = pose_from_xyz_rpy([1.0, 2.0, 3.0], [0.0, 0.0, std::f64::consts::FRAC_PI_2]);
/// let p = t * nalgebra::Point3::new(1.0, 0.0, 0.0);
/// assert!((p - nalgebra::Point3::new(1.0, 3.0, 3.0)).norm() < 1e-15);
/// ```
pub fn pose_from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Pose {
    Pose::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        rotation_from_rpy(rpy),
    )
}

/// The URDF roll-pitch-yaw rotation `Rz(yaw) * Ry(pitch) * Rx(roll)` (angles in rad).
pub fn rotation_from_rpy(rpy: [f64; 3]) -> Rotation3<f64> {
    Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2])
}

/// The skew-symmetric matrix `[v]x` with `[v]x w = v x w`.
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The error twist that moves pose `current` to pose `target`, in world (base) axes at the tool point:
/// `[p_target - p_current; log(R_target R_current^T)]` (translation first, rotation as a rotation vector
/// in rad, |angle| <= pi).
///
/// This is a proper orientation error (axis-angle of the relative rotation), not a difference of Euler
/// angles; it is zero exactly when the poses coincide.
pub fn pose_error(target: &Pose, current: &Pose) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = rotation_log(&(target.rotation.matrix() * current.rotation.matrix().transpose()));
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// The rotation vector `theta * axis` (|theta| <= pi) of a rotation matrix, accurate to machine precision
/// for every angle.
///
/// Unlike an `acos` of the trace (which loses half the digits near 0, so that a 1e-10 rad error reads as
/// 0), the angle is `atan2(|vee(R - R^T)|/2, (tr R - 1)/2)`; near pi the axis comes from the symmetric part.
///
/// ```
/// use vsa_kinematics::rotation_log;
/// let r = nalgebra::Rotation3::from_scaled_axis(nalgebra::Vector3::new(1e-11, -2e-11, 0.0));
/// let w = rotation_log(r.matrix());
/// assert!((w - nalgebra::Vector3::new(1e-11, -2e-11, 0.0)).norm() < 1e-25);
/// ```
pub fn rotation_log(r: &Matrix3<f64>) -> Vector3<f64> {
    let s = 0.5
        * Vector3::new(
            r[(2, 1)] - r[(1, 2)],
            r[(0, 2)] - r[(2, 0)],
            r[(1, 0)] - r[(0, 1)],
        );
    let c = 0.5 * (r[(0, 0)] + r[(1, 1)] + r[(2, 2)] - 1.0);
    let sn = s.norm();
    let theta = sn.atan2(c);
    if c > -0.9 {
        if sn == 0.0 {
            return Vector3::zeros();
        }
        return s * (theta / sn);
    }
    // Near pi: (R + R^T)/2 - c I = (1 - c) a a^T.
    let b = 0.5 * (r + r.transpose()) - Matrix3::identity() * c;
    let i = (0..3)
        .max_by(|&x, &y| b[(x, x)].total_cmp(&b[(y, y)]))
        .unwrap_or(0);
    let mut a: Vector3<f64> = b.column(i).into_owned();
    let na = a.norm();
    if na == 0.0 {
        return Vector3::zeros();
    }
    a /= na;
    if a.dot(&s) < 0.0 {
        a = -a;
    }
    a * theta
}
