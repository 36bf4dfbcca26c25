//! The immutable chain model: joints, limits, mass properties and the [`Chain`].

use nalgebra::{Matrix3, Unit, Vector3};

use crate::error::Result;
use crate::geometry::JointGeom;
use crate::se3::Pose;

/// The type of a movable joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis (rad), with limits (finite, or infinite when a URDF gives none).
    Revolute,
    /// Rotation about the axis (rad) without limits.
    Continuous,
    /// Translation along the axis (m).
    Prismatic,
}

impl JointKind {
    /// Whether the joint rotates (revolute or continuous).
    pub fn is_rotational(self) -> bool {
        !matches!(self, JointKind::Prismatic)
    }
}

/// Position limits of a joint (rad or m); `velocity` (rad/s or m/s) and `effort` (Nm or N) are carried
/// for later use and may be infinite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lower position limit.
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Velocity limit (may be infinite).
    pub velocity: f64,
    /// Effort limit (may be infinite).
    pub effort: f64,
}

impl JointLimits {
    /// Position limits `[lower, upper]` with infinite velocity and effort limits.
    pub fn new(lower: f64, upper: f64) -> Self {
        JointLimits {
            lower,
            upper,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        }
    }

    /// Symmetric limits `[-bound, bound]`.
    pub fn symmetric(bound: f64) -> Self {
        Self::new(-bound, bound)
    }

    /// No position limits (continuous joints).
    pub fn unlimited() -> Self {
        Self::new(f64::NEG_INFINITY, f64::INFINITY)
    }

    /// Whether a position limit is infinite (continuous joints, URDF revolute joints without `lower` and
    /// `upper`): kinematics accepts any value, and a posture search has to pick its own sampling range.
    pub fn is_unbounded(&self) -> bool {
        !self.lower.is_finite() || !self.upper.is_finite()
    }

    /// The range `[lower, upper]` capped at `[-pi, pi]`, what random postures are drawn from (see
    /// `random::uniform_configuration`); for an unbounded joint it is `[-pi, pi]`.
    ///
    /// ```
    /// use vsa_kinematics::JointLimits;
    /// let pi = std::f64::consts::PI;
    /// assert_eq!(JointLimits::unlimited().sampling_range(), (-pi, pi));
    /// assert_eq!(JointLimits::new(-1.0, 5.0).sampling_range(), (-1.0, pi));
    /// ```
    pub fn sampling_range(&self) -> (f64, f64) {
        use std::f64::consts::PI;
        (self.lower.max(-PI), self.upper.min(PI))
    }
}

/// The `<mimic>` relation of a URDF joint: `q = multiplier * q_joint + offset`. The chain keeps the joint as
/// its own coordinate (as Pinocchio's default URDF parser does) and carries the relation for the caller.
#[derive(Debug, Clone, PartialEq)]
pub struct Mimic {
    /// The joint that is mimicked.
    pub joint: String,
    /// Factor on the mimicked joint's value (URDF default 1).
    pub multiplier: f64,
    /// Offset added (rad or m, URDF default 0).
    pub offset: f64,
}

/// Mass properties of one rigid body: mass (kg), centre of mass (m) and rotational inertia about the centre of
/// mass (kg m^2), both expressed in the body's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialInertia {
    /// Mass in kg.
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, body-frame axes (kg m^2).
    pub inertia: Matrix3<f64>,
}

impl SpatialInertia {
    /// A massless body.
    pub fn zero() -> Self {
        SpatialInertia {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// The same body expressed in another frame: `pose` maps this body's frame into the new frame.
    pub fn transformed(&self, pose: &Pose) -> Self {
        let r = pose.rotation.matrix();
        SpatialInertia {
            mass: self.mass,
            // A point: rotated and translated (`pose * vector` would only rotate).
            com: pose
                .transform_point(&nalgebra::Point3::from(self.com))
                .coords,
            inertia: r * self.inertia * r.transpose(),
        }
    }

    /// The rigid union of two bodies given in the same frame (parallel-axis theorem).
    pub fn combined(&self, other: &SpatialInertia) -> Self {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return SpatialInertia::zero();
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |b: &SpatialInertia| {
            let d = b.com - com;
            b.inertia + b.mass * (Matrix3::identity() * d.norm_squared() - d * d.transpose())
        };
        SpatialInertia {
            mass,
            com,
            inertia: shift(self) + shift(other),
        }
    }
}

/// One movable joint of a chain, as the user described it (URDF / DH / builder conventions).
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name (URDF name, or the name given to the builder).
    pub name: String,
    /// Joint type.
    pub kind: JointKind,
    /// Transform from the previous joint's frame (after its motion; the base frame for the first joint) to
    /// this joint's frame at zero joint value. Fixed joints in between are folded in.
    pub origin: Pose,
    /// Unit joint axis in this joint's frame. The axis passes through the frame origin.
    pub axis: Unit<Vector3<f64>>,
    /// Position limits.
    pub limits: JointLimits,
    /// Mass properties of the body this joint moves (up to the next movable joint), in this joint's frame
    /// after its motion.
    pub inertia: SpatialInertia,
    /// The mimic relation of a URDF mimic joint (`None` otherwise). Kinematics treats the joint as
    /// independent.
    pub mimic: Option<Mimic>,
}

/// An immutable serial kinematic chain: movable joints in order from base to tip, a fixed tool offset, limits
/// and mass properties. Algorithms never mutate it; they write into a [`crate::KinematicsData`]
/// ([`Chain::new_data`]).
///
/// Build one from a URDF ([`Chain::from_urdf_file`]), from DH parameters ([`Chain::from_dh`]) or in code
/// ([`crate::ChainBuilder`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    name: String,
    base_link: String,
    tip_link: String,
    joints: Vec<Joint>,
    tip_offset: Pose,
    tool_offset: Pose,
    pub(crate) geom: Vec<JointGeom>,
    /// Last joint frame to the tool frame (tip offset then tool offset).
    pub(crate) tool_total: Pose,
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl Chain {
    /// Chain (robot) name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Name of the base link (the frame all world quantities are expressed in).
    pub fn base_link(&self) -> &str {
        &self.base_link
    }

    /// Name of the tip link.
    pub fn tip_link(&self) -> &str {
        &self.tip_link
    }

    /// Number of movable joints `n`.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The movable joints, base to tip.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Joint names, base to tip (the order of every `q` vector).
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Lower position limits, one per joint (`-inf` for continuous joints).
    pub fn lower_limits(&self) -> &[f64] {
        &self.lower
    }

    /// Upper position limits, one per joint (`+inf` for continuous joints).
    pub fn upper_limits(&self) -> &[f64] {
        &self.upper
    }

    /// Fixed transform from the last joint's frame (after motion) to the tip link frame.
    pub fn tip_offset(&self) -> &Pose {
        &self.tip_offset
    }

    /// The user tool offset from the tip link frame to the tool (TCP) frame (identity unless set).
    pub fn tool_offset(&self) -> &Pose {
        &self.tool_offset
    }

    /// The same chain with a tool (TCP) frame `offset` fixed to the tip link (replaces any earlier tool).
    pub fn with_tool_offset(mut self, offset: Pose) -> Self {
        self.tool_offset = offset;
        self.refresh_tool();
        self
    }

    fn refresh_tool(&mut self) {
        self.tool_total = self.tip_offset * self.tool_offset;
    }

    /// Whether `q` lies within the position limits (inclusive). Returns an error for a wrong length or NaN.
    pub fn within_limits(&self, q: &[f64]) -> Result<bool> {
        crate::error::check_vector("q", q, self.dof())?;
        Ok(q.iter()
            .zip(self.lower.iter().zip(&self.upper))
            .all(|(x, (l, u))| *x >= *l && *x <= *u))
    }

    /// Clamps `q` into the position limits in place.
    pub fn clamp_to_limits(&self, q: &mut [f64]) -> Result<()> {
        crate::error::check_vector("q", q, self.dof())?;
        for (x, (l, u)) in q.iter_mut().zip(self.lower.iter().zip(&self.upper)) {
            *x = x.clamp(*l, *u);
        }
        Ok(())
    }

    /// The middle of each joint's range (0 for continuous joints).
    pub fn neutral_configuration(&self) -> Vec<f64> {
        self.lower
            .iter()
            .zip(&self.upper)
            .map(|(l, u)| {
                if l.is_finite() && u.is_finite() {
                    0.5 * (l + u)
                } else {
                    0.0
                }
            })
            .collect()
    }
}

impl Chain {
    /// The chain of validated `joints` (the builder checked them), with its hot-path geometry.
    pub(crate) fn assemble(
        name: String,
        base_link: String,
        tip_link: String,
        joints: Vec<Joint>,
        tip_offset: Pose,
    ) -> Chain {
        let geom = joints
            .iter()
            .map(|j| JointGeom::new(&j.origin, &j.axis, j.kind.is_rotational()))
            .collect();
        let lower = joints.iter().map(|j| j.limits.lower).collect();
        let upper = joints.iter().map(|j| j.limits.upper).collect();
        let mut chain = Chain {
            name,
            base_link,
            tip_link,
            joints,
            tip_offset,
            tool_offset: Pose::identity(),
            geom,
            tool_total: Pose::identity(),
            lower,
            upper,
        };
        chain.refresh_tool();
        chain
    }
}
