//! # vsa-control
//!
//! The controllers of section V of the paper (Albu-Schäffer et al., IROS 2004) for robots with variable,
//! passively compliant joints:
//! - [`JointStiffnessController`], eq. (13): `q_d = IK(x_d)` once, the joint stiffness that realises the
//!   desired Cartesian stiffness at `q_d` (the bounded optimum of `vsa-stiffness`, or `diag(J^T K_C J)`),
//!   both held constant. Locally right, it drifts for large deflections because `J` changes.
//! - [`TwoLayerController`], eq. (14)-(16): a Cartesian loop with period `T_C` (1-6 ms on the DLR robots)
//!   measures `q_C`, computes `J(q_C)`, `f(q_C)` and `dx_C = x_d - f(q_C)` (a proper rotation error, the
//!   rotation vector of `R_d R_C^T`; no quaternion sign flips), and commands for the step the spring
//!   equilibrium `q_C`, the joint stiffness for `K_C` at `q_C` (term 2), and in software term 1 of
//!   eq. (16), `J^T(q_C) K_C dx_C`, and term 3, `dq_J^T dJ^T/dq K_C dx_C` with `dq_J = q_C - q` (a software
//!   stiffness evaluated at the joint rate; with [`JointStiffnessMode::JtKJWithSoftwareOffDiagonal`] also
//!   the off-diagonal part of `J^T K_C J`). [`Eq16Terms`] selects the terms.
//!
//! Both implement [`Controller`]: they consume a [`Measurement`] and return an [`ActuatorCommand`] (spring
//! equilibrium, joint stiffness, extra torque, software stiffness) that the actuators execute. This crate
//! does not depend on the simulator: the simulated robot of `vsa-plant` executes the same command a driver
//! for real joints would, and `vsa_plant::closed_loop::simulate` runs a controller on it in closed loop (the
//! reproduction's Fig. 6 experiments are built on it).
//! Stiffness commands outside the bounds are clamped and counted ([`CommandReport`]), never NaN.
//!
//! Conventions: the desired stiffness is given in base axes at the tool point (world-aligned), translation
//! first, SI units; [`world_aligned_stiffness`] converts one given in tool axes.

mod chooser;
mod command;
mod joint;
mod two_layer;

pub use chooser::JointStiffnessMode;
pub use command::ActuatorCommand;
pub use joint::{JointStiffnessController, JointStiffnessOptions};
pub use two_layer::{Eq16Terms, TwoLayerController, TwoLayerOptions};

use thiserror::Error;
use vsa_kinematics::Chain;
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds};

/// Everything that can go wrong in `vsa-control`.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A kinematics failure (IK, lengths, non-finite input).
    #[error(transparent)]
    Kinematics(#[from] vsa_kinematics::KinematicsError),
    /// A stiffness failure (singular posture, bounds).
    #[error(transparent)]
    Stiffness(#[from] vsa_stiffness::StiffnessError),
    /// A measurement with the wrong length or a non-finite entry.
    #[error("measurement {what}: {reason}")]
    BadMeasurement {
        /// Which signal.
        what: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A parameter out of range.
    #[error("invalid controller parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The valid range.
        reason: &'static str,
    },
}

/// Shorthand for `Result<T, ControlError>`.
pub type Result<T> = std::result::Result<T, ControlError>;

/// A controller: reads a measurement, returns the command the actuators execute until the next update.
pub trait Controller {
    /// One update. Errors on a measurement of the wrong length or with non-finite entries.
    fn update(&mut self, m: &Measurement<'_>) -> Result<(&ActuatorCommand, CommandReport)>;

    /// The period at which [`Controller::update`] must be called (s); `None`: the command is constant and
    /// one update is enough.
    fn period(&self) -> Option<f64>;
}

/// What a controller reads.
#[derive(Debug, Clone, Copy)]
pub struct Measurement<'a> {
    /// Link positions.
    pub q: &'a [f64],
    /// Link velocities. Checked (length, finite) but not used by the controllers of this crate: the
    /// damping `D_J qd` of eq. (13) is the actuators' own ("inherently available in the joint springs by
    /// design"), and both controllers are pure stiffness laws.
    pub qd: &'a [f64],
}

impl Measurement<'_> {
    fn check(&self, n: usize) -> Result<()> {
        for (what, v) in [("q", self.q), ("qd", self.qd)] {
            if v.len() != n {
                return Err(ControlError::BadMeasurement {
                    what,
                    reason: format!("{} entries, the chain has {n} joints", v.len()),
                });
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(ControlError::BadMeasurement {
                    what,
                    reason: format!("entry {i} is {}", v[i]),
                });
            }
        }
        Ok(())
    }
}

/// What a controller update reports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CommandReport {
    /// Joints whose stiffness command was clamped to the bounds.
    pub stiffness_saturated: usize,
}

/// `K` given in tool axes at the tool point, expressed in base axes at the tool point for a tool rotation
/// `r`: `blockdiag(R, R) K blockdiag(R, R)^T`.
pub fn world_aligned_stiffness(
    k_tool: &CartesianStiffness,
    r: &nalgebra::Rotation3<f64>,
) -> Result<CartesianStiffness> {
    Ok(k_tool.rotated(&r.inverse())?)
}

fn check_dims(
    chain: &Chain,
    k_c: &CartesianStiffness,
    bounds: &JointStiffnessBounds,
) -> Result<()> {
    if k_c.dim() != 6 {
        return Err(ControlError::InvalidParameter {
            name: "Cartesian stiffness dimension",
            value: k_c.dim() as f64,
            reason: "the controllers need a 6 x 6 stiffness",
        });
    }
    if bounds.len() != chain.dof() {
        return Err(ControlError::InvalidParameter {
            name: "joint stiffness bounds (one per joint)",
            value: bounds.len() as f64,
            reason: "need one bound per joint",
        });
    }
    Ok(())
}
