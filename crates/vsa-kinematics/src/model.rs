//! The immutable chain model and its builder.

use nalgebra::{Matrix3, Unit, Vector3};

use crate::error::{KinematicsError, Result};
use crate::kinematics::KinematicsData;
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
    fn classify(r: &Matrix3<f64>) -> RotKind {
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
    fn classify(a: &Vector3<f64>) -> AxisKind {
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
    Zero,
    /// Offset along one axis of the frame: (axis index, length).
    Axis(usize, f64),
    General(Vector3<f64>),
}

impl TransKind {
    fn classify(t: &Vector3<f64>) -> TransKind {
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
    pub(crate) axis: AxisKind,
    pub(crate) rotational: bool,
}

/// An immutable serial kinematic chain: movable joints in order from base to tip, a fixed tool offset, limits
/// and mass properties. Algorithms never mutate it; they write into a [`KinematicsData`].
///
/// Build one from a URDF ([`Chain::from_urdf_file`]), from DH parameters ([`Chain::from_dh`]) or in code
/// ([`ChainBuilder`]).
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

    /// A fresh data/workspace sized for this chain.
    pub fn new_data(&self) -> KinematicsData {
        KinematicsData::new(self)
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

/// One entry of a chain under construction.
#[derive(Debug, Clone)]
enum Pending {
    Fixed(Pose),
    Joint {
        name: String,
        kind: JointKind,
        origin: Pose,
        axis: Vector3<f64>,
        limits: JointLimits,
    },
    /// Inertia expressed in the frame reached so far.
    Inertia(SpatialInertia),
    /// Mimic relation of the last joint.
    Mimic(Mimic),
}

/// Builds a [`Chain`] in code, joint by joint from base to tip.
///
/// Each joint is placed by its `origin` relative to the frame reached so far (the previous joint's frame after
/// its motion, followed by any `fixed` transforms). Mass properties given with [`ChainBuilder::inertia`] are
/// expressed in the frame reached so far and belong to the body of the last joint.
///
/// ```
/// use vsa_kinematics::{ChainBuilder, JointLimits, pose_from_xyz_rpy};
/// use nalgebra::Vector3;
/// let finger = ChainBuilder::new("finger")
///     .revolute("j1", pose_from_xyz_rpy([0.0; 3], [0.0; 3]), Vector3::z(), JointLimits::symmetric(3.0))
///     .revolute("j2", pose_from_xyz_rpy([1.0, 0.0, 0.0], [0.0; 3]), Vector3::z(), JointLimits::symmetric(3.0))
///     .fixed(pose_from_xyz_rpy([1.0, 0.0, 0.0], [0.0; 3]))
///     .build()
///     ?;
/// assert_eq!(finger.dof(), 2);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct ChainBuilder {
    name: String,
    base_link: String,
    tip_link: String,
    items: Vec<Pending>,
}

impl ChainBuilder {
    /// Starts an empty chain called `name` (base link `"base"`, tip link `"tip"`).
    pub fn new(name: impl Into<String>) -> Self {
        ChainBuilder {
            name: name.into(),
            base_link: "base".into(),
            tip_link: "tip".into(),
            items: Vec::new(),
        }
    }

    /// Names the base and tip links (used in messages and by the CLI).
    pub fn links(mut self, base: impl Into<String>, tip: impl Into<String>) -> Self {
        self.base_link = base.into();
        self.tip_link = tip.into();
        self
    }

    /// Appends a fixed transform.
    pub fn fixed(mut self, origin: Pose) -> Self {
        self.items.push(Pending::Fixed(origin));
        self
    }

    /// Appends a revolute joint with limits (rad; infinite limits make it unbounded).
    pub fn revolute(
        self,
        name: impl Into<String>,
        origin: Pose,
        axis: Vector3<f64>,
        limits: JointLimits,
    ) -> Self {
        self.joint(name, JointKind::Revolute, origin, axis, limits)
    }

    /// Appends a continuous (unlimited revolute) joint.
    pub fn continuous(self, name: impl Into<String>, origin: Pose, axis: Vector3<f64>) -> Self {
        self.joint(
            name,
            JointKind::Continuous,
            origin,
            axis,
            JointLimits::unlimited(),
        )
    }

    /// Appends a prismatic joint with finite limits (m).
    pub fn prismatic(
        self,
        name: impl Into<String>,
        origin: Pose,
        axis: Vector3<f64>,
        limits: JointLimits,
    ) -> Self {
        self.joint(name, JointKind::Prismatic, origin, axis, limits)
    }

    /// Appends a joint of any kind.
    pub fn joint(
        mut self,
        name: impl Into<String>,
        kind: JointKind,
        origin: Pose,
        axis: Vector3<f64>,
        limits: JointLimits,
    ) -> Self {
        self.items.push(Pending::Joint {
            name: name.into(),
            kind,
            origin,
            axis,
            limits,
        });
        self
    }

    /// Marks the last joint as mimicking another one (see [`Mimic`]; kinematics is unchanged).
    pub fn mimic(mut self, mimic: Mimic) -> Self {
        self.items.push(Pending::Mimic(mimic));
        self
    }

    /// Adds mass properties, expressed in the frame reached so far, to the body of the last joint (bodies
    /// before the first joint are fixed to the base and ignored).
    pub fn inertia(mut self, inertia: SpatialInertia) -> Self {
        self.items.push(Pending::Inertia(inertia));
        self
    }

    /// Validates and builds the chain. Errors name the offending joint and value.
    pub fn build(self) -> Result<Chain> {
        let mut joints: Vec<Joint> = Vec::new();
        let mut pending = Pose::identity();
        for item in self.items {
            match item {
                Pending::Fixed(t) => {
                    check_pose("fixed transform", &t)?;
                    pending *= t;
                }
                Pending::Mimic(m) => {
                    if let Some(j) = joints.last_mut() {
                        j.mimic = Some(m);
                    }
                }
                Pending::Inertia(b) => {
                    let valid = b.mass.is_finite()
                        && b.mass >= 0.0
                        && b.com.iter().all(|x| x.is_finite())
                        && b.inertia.iter().all(|x| x.is_finite());
                    if !valid {
                        let joint = joints.last().map(|j| j.name.clone()).unwrap_or_default();
                        return Err(KinematicsError::InvalidJoint {
                            joint,
                            reason: format!("invalid mass properties (mass {})", b.mass),
                        });
                    }
                    if let Some(j) = joints.last_mut() {
                        j.inertia = j.inertia.combined(&b.transformed(&pending));
                    }
                }
                Pending::Joint {
                    name,
                    kind,
                    origin,
                    axis,
                    limits,
                } => {
                    check_pose(&name, &origin).map_err(|_| KinematicsError::InvalidJoint {
                        joint: name.clone(),
                        reason: "origin contains a non-finite number".into(),
                    })?;
                    let norm = axis.norm();
                    if !norm.is_finite() || norm < 1e-12 {
                        return Err(KinematicsError::InvalidJoint {
                            joint: name,
                            reason: format!(
                                "axis [{}, {}, {}] has zero (or non-finite) length",
                                axis.x, axis.y, axis.z
                            ),
                        });
                    }
                    check_limits(&name, kind, &limits)?;
                    joints.push(Joint {
                        name,
                        kind,
                        origin: pending * origin,
                        axis: Unit::new_normalize(axis),
                        limits,
                        inertia: SpatialInertia::zero(),
                        mimic: None,
                    });
                    pending = Pose::identity();
                }
            }
        }
        if joints.is_empty() {
            return Err(KinematicsError::EmptyChain {
                base: self.base_link,
                tip: self.tip_link,
            });
        }
        Ok(assemble(
            self.name,
            self.base_link,
            self.tip_link,
            joints,
            pending,
        ))
    }
}

fn check_pose(what: &str, t: &Pose) -> Result<()> {
    let ok = t.translation.vector.iter().all(|x| x.is_finite())
        && t.rotation.matrix().iter().all(|x| x.is_finite());
    if ok {
        Ok(())
    } else {
        Err(KinematicsError::InvalidJoint {
            joint: what.to_string(),
            reason: "transform contains a non-finite number".into(),
        })
    }
}

fn check_limits(name: &str, kind: JointKind, l: &JointLimits) -> Result<()> {
    let bad = |reason: String| {
        Err(KinematicsError::InvalidJoint {
            joint: name.to_string(),
            reason,
        })
    };
    if l.lower.is_nan() || l.upper.is_nan() {
        return bad(format!(
            "limit is NaN (lower {}, upper {})",
            l.lower, l.upper
        ));
    }
    match kind {
        JointKind::Continuous => {}
        JointKind::Revolute | JointKind::Prismatic => {
            if kind == JointKind::Prismatic && (!l.lower.is_finite() || !l.upper.is_finite()) {
                return bad(format!(
                    "prismatic joint needs finite limits, got [{}, {}]",
                    l.lower, l.upper
                ));
            }
            if l.lower >= l.upper {
                return bad(format!(
                    "lower limit {} is not below upper limit {} (an empty range: a joint that cannot move should be fixed)",
                    l.lower, l.upper
                ));
            }
        }
    }
    Ok(())
}

fn assemble(
    name: String,
    base_link: String,
    tip_link: String,
    joints: Vec<Joint>,
    tip_offset: Pose,
) -> Chain {
    let geom = joints
        .iter()
        .map(|j| JointGeom {
            origin_t: TransKind::classify(&j.origin.translation.vector),
            angle_sign: match (j.kind.is_rotational(), AxisKind::classify(&j.axis)) {
                (false, _) => 0.0,
                (true, AxisKind::Aligned { sign, .. }) => sign,
                (true, AxisKind::General(_)) => 1.0,
            },
            origin_r: RotKind::classify(j.origin.rotation.matrix()),
            axis: AxisKind::classify(&j.axis),
            rotational: j.kind.is_rotational(),
        })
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
