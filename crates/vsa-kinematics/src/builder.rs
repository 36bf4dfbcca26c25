//! [`ChainBuilder`]: chains built in code, joint by joint; the URDF and DH readers use it too, so every
//! chain is validated by one mechanism.

use nalgebra::{Unit, Vector3};

use crate::error::{KinematicsError, Result};
use crate::model::{Chain, Joint, JointKind, JointLimits, Mimic, SpatialInertia};
use crate::se3::Pose;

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
        Ok(Chain::assemble(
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
