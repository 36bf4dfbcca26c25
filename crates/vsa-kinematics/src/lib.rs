#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod aba;
mod bodies;
mod builder;
mod dh;
mod dynamics;
mod error;
mod geometry;
mod ik;
mod kinematics;
mod model;
pub mod random;
mod se3;
mod svd;
mod task;
mod task_fit;
mod urdf;

pub use aba::{AbaData, aba, aba_with_tool_wrench};
pub use builder::ChainBuilder;
pub use dh::{DhConvention, DhRow};
pub use dynamics::{
    DynamicsData, coriolis_matrix, crba, forward_dynamics, forward_dynamics_with_tool_wrench,
    gravity_torques, kinetic_energy, nonlinear_effects, potential_energy, rnea,
};
pub use error::{IkFailure, KinematicsError, Result};
pub use ik::{IkOptions, IkReport, LimitHandling, project_to_pose, solve_ik};
pub use kinematics::{
    JacobianFrame, KinematicsData, compute_jacobian, compute_jacobian_derivative,
    forward_kinematics, jacobian_time_derivative,
};
pub use model::{Chain, Joint, JointKind, JointLimits, Mimic, SpatialInertia};
pub use se3::{Pose, pose_error, pose_from_xyz_rpy, rotation_from_rpy, rotation_log, skew};
pub use svd::{JacobianAnalysis, RankTolerance, SvdWorkspace, analyze_jacobian};
pub use task::{TaskSpace, TwistDirection};
pub use task_fit::{RankAdvice, TaskSpaceFit, TaskSpaceFitKind, fit_task_space, rank_advice};
pub use urdf::{UrdfJoint, UrdfJointType, UrdfLink, UrdfModel};

/// Re-export of the `nalgebra` version used in this crate's API.
pub use nalgebra;

/// The workspace README's example, compiled and run as a doctest of this crate.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct WorkspaceReadme;
