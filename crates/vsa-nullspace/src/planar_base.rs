//! Sampling in the arm's space for a chain on a planar mobile base (prismatic x, prismatic y, then a yaw
//! joint about z, as the first three joints): the base coordinates follow from the rest of the posture and
//! the tool pose, so a random posture of the arm is moved onto the tool pose by placing the base (the
//! heading and the horizontal position that match the tool pose best) before the IK corrects what the base
//! cannot (height and tilt of the tool).

use nalgebra::{Rotation3, Vector3};
use vsa_kinematics::{Chain, KinematicsData, Pose, forward_kinematics};

use crate::error::Result;

/// Where the samples of the self-motion manifold start from.
///
/// Only [`SampleSpace::Joints`] is a supported option; the arm's space of a chain on a planar base is a
/// measured alternative (docs/PERFORMANCE.md) that the reproduction and the benchmarks reach with the
/// `bench-support` feature. New variants may appear (the enum is `non_exhaustive`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum SampleSpace {
    /// A uniform random posture in every joint (each range capped at +-pi), base joints included. The
    /// default.
    #[default]
    Joints,
    /// For a chain on a planar base (joints 1-3: prismatic along x, prismatic along y, rotation about z, with
    /// unrotated origins): a uniform random posture of the joints after the base, the base placed so that
    /// the tool's heading and horizontal position match the pose. Other chains are sampled as
    /// [`SampleSpace::Joints`]. Only with the `bench-support` feature (not part of the stable API).
    #[cfg(feature = "bench-support")]
    Arm,
}

/// A detected planar base: the summed translation of the three base joints' origins. Only
/// [`SampleSpace::Arm`] detects one (without the `bench-support` feature none is ever built).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(not(feature = "bench-support"), allow(dead_code))]
pub(crate) struct PlanarBase {
    offset: Vector3<f64>,
}

impl PlanarBase {
    /// The planar base of `chain`, if its first three joints form one.
    #[cfg(feature = "bench-support")]
    pub(crate) fn detect(chain: &Chain) -> Option<Self> {
        let j = chain.joints();
        if j.len() < 4 {
            return None;
        }
        let along = |i: usize, e: Vector3<f64>| (j[i].axis.into_inner() - e).norm() < 1e-12;
        let kinds = j[0].kind == vsa_kinematics::JointKind::Prismatic
            && j[1].kind == vsa_kinematics::JointKind::Prismatic
            && j[2].kind.is_rotational();
        let axes = along(0, Vector3::x()) && along(1, Vector3::y()) && along(2, Vector3::z());
        let unrotated = j[..3].iter().all(|x| x.origin.rotation.angle() < 1e-12);
        (kinds && axes && unrotated).then(|| PlanarBase {
            offset: j[..3].iter().map(|x| x.origin.translation.vector).sum(),
        })
    }

    /// Sets the base coordinates of `q` (the rest kept) so that the tool's heading and horizontal position
    /// match `target` best, clamped into the base joints' limits.
    pub(crate) fn place(
        &self,
        chain: &Chain,
        data: &mut KinematicsData,
        target: &Pose,
        q: &mut [f64],
    ) -> Result<()> {
        q[..3].fill(0.0);
        let t0 = *forward_kinematics(chain, data, q)?;
        // yaw maximising trace(Rz(yaw) R0 Rd^T).
        let m = t0.rotation.matrix() * target.rotation.matrix().transpose();
        let yaw = (m[(0, 1)] - m[(1, 0)]).atan2(m[(0, 0)] + m[(1, 1)]);
        let rel = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw)
            * (t0.translation.vector - self.offset);
        let xy = target.translation.vector - self.offset - rel;
        q[0] = xy.x;
        q[1] = xy.y;
        q[2] = yaw;
        chain.clamp_to_limits(q)?;
        Ok(())
    }
}
