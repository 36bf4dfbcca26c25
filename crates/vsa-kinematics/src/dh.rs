//! Building a [`Chain`] from Denavit-Hartenberg parameters (standard and modified).

use nalgebra::{Rotation3, Translation3, Vector3};

use crate::builder::ChainBuilder;
use crate::error::Result;
use crate::model::{Chain, JointKind, JointLimits};
use crate::se3::Pose;

/// Which Denavit-Hartenberg convention a table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DhConvention {
    /// Standard (distal) DH: `T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`; joint `i` moves about/along the
    /// z axis of frame `i-1`.
    Standard,
    /// Modified (proximal, Craig) DH: `T_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)`; row `i` holds
    /// `a_{i-1}, alpha_{i-1}, d_i, theta_i` and joint `i` moves about/along the z axis of frame `i`.
    Modified,
}

/// One row of a DH table (lengths in m, angles in rad).
#[derive(Debug, Clone, PartialEq)]
pub struct DhRow {
    /// Joint name.
    pub name: String,
    /// Revolute (theta varies) or prismatic (d varies).
    pub kind: JointKind,
    /// Link length `a`.
    pub a: f64,
    /// Link twist `alpha`.
    pub alpha: f64,
    /// Link offset `d` (for prismatic joints: the offset at q = 0).
    pub d: f64,
    /// Joint angle `theta` at q = 0 (the offset added to q for revolute joints).
    pub theta: f64,
    /// Position limits of the joint variable q.
    pub limits: JointLimits,
}

impl DhRow {
    /// A revolute row with the given `a, alpha, d` and zero angle offset.
    pub fn revolute(
        name: impl Into<String>,
        a: f64,
        alpha: f64,
        d: f64,
        limits: JointLimits,
    ) -> Self {
        DhRow {
            name: name.into(),
            kind: JointKind::Revolute,
            a,
            alpha,
            d,
            theta: 0.0,
            limits,
        }
    }
}

fn rz(t: f64) -> Pose {
    Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::z_axis(), t),
    )
}
fn rx(t: f64) -> Pose {
    Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::x_axis(), t),
    )
}
fn tz(d: f64) -> Pose {
    Pose::from_parts(Translation3::new(0.0, 0.0, d), Rotation3::identity())
}
fn tx(a: f64) -> Pose {
    Pose::from_parts(Translation3::new(a, 0.0, 0.0), Rotation3::identity())
}

impl Chain {
    /// Builds a chain from a DH table. The tool frame is the last DH frame (frame `n`); add a further offset
    /// with [`Chain::with_tool_offset`].
    ///
    /// ```
    /// use vsa_kinematics::{Chain, DhConvention, DhRow, JointLimits};
    /// let rows = [
    ///     DhRow::revolute("j1", 1.0, 0.0, 0.0, JointLimits::symmetric(3.0)),
    ///     DhRow::revolute("j2", 1.0, 0.0, 0.0, JointLimits::symmetric(3.0)),
    /// ];
    /// let finger = Chain::from_dh("finger", &rows, DhConvention::Standard)?;
    /// let mut data = finger.new_data();
    /// let tool = vsa_kinematics::forward_kinematics(&finger, &mut data, &[0.0, std::f64::consts::FRAC_PI_2])?;
    /// assert!((tool.translation.vector - nalgebra::Vector3::new(1.0, 1.0, 0.0)).norm() < 1e-15);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_dh(name: &str, rows: &[DhRow], convention: DhConvention) -> Result<Chain> {
        let mut b = ChainBuilder::new(name);
        // The fixed part that follows the motion of the previous joint.
        let mut after = Pose::identity();
        for row in rows {
            // For revolute joints Rz(q + theta) Tz(d) = Rz(q) [Rz(theta) Tz(d)]; for prismatic
            // Rz(theta) Tz(q + d) = Tz(q) [Rz(theta) Tz(d)] since Rz and Tz commute.
            let (origin, post) = match convention {
                DhConvention::Standard => {
                    (after, rz(row.theta) * tz(row.d) * tx(row.a) * rx(row.alpha))
                }
                DhConvention::Modified => {
                    (after * rx(row.alpha) * tx(row.a), rz(row.theta) * tz(row.d))
                }
            };
            b = b.joint(row.name.clone(), row.kind, origin, Vector3::z(), row.limits);
            after = post;
        }
        b.fixed(after).build()
    }
}
