//! A controller of `vsa-control` in closed loop on the plant under an external wrench: the controller is
//! updated at its period from the measured link state, the wrench profile is applied at the tool, and the
//! work it does, the energy the link damping dissipates and the stiffness saturations are summed.
//!
//! ```
//! use vsa_control::{TwoLayerController, TwoLayerOptions};
//! use vsa_kinematics::{Chain, JacobianFrame, TaskSpace, compute_jacobian, forward_kinematics};
//! use vsa_plant::closed_loop::{ClosedLoopOptions, simulate};
//! use vsa_plant::{ActuatorParams, HandPush, Integrator, Plant};
//! use vsa_stiffness::{JointStiffnessBounds, cartesian_stiffness};
//! let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/robots/lwr4.urdf");
//! let arm = Chain::from_urdf_file(urdf, None, "lwr_flange")?;
//! let q0 = [0.0, 0.6, 0.0, -1.6, 0.0, 0.9, 0.0];
//! let mut data = arm.new_data();
//! let x_d = *forward_kinematics(&arm, &mut data, &q0)?;
//! let j = compute_jacobian(&arm, &mut data, &q0, JacobianFrame::WorldAligned)?;
//! let target = cartesian_stiffness(&TaskSpace::SPATIAL.jacobian(j), &[500.0; 7])?;
//! let bounds = JointStiffnessBounds::uniform(7, 10.0, 5000.0)?;
//! let mut controller =
//!     TwoLayerController::new(&arm, &x_d, &target, bounds, &TwoLayerOptions::default())?;
//! let mut plant = Plant::new(&arm, ActuatorParams::default(), Integrator::Rk4, &q0, &[500.0; 7])?;
//! plant.set_gravity(nalgebra::Vector3::zeros());
//! let push = HandPush {
//!     direction: nalgebra::Vector3::y(),
//!     peak: 5.0,
//!     start: 0.0,
//!     ramp: 0.05,
//!     hold: 0.05,
//! };
//! let options = ClosedLoopOptions { duration: push.end(), ..ClosedLoopOptions::default() };
//! let mut largest = 0.0f64;
//! let report = simulate(&mut plant, &mut controller, &push, &options, |s| {
//!     largest = largest.max((s.tool.translation.vector - x_d.translation.vector).norm());
//! })?;
//! assert!(largest > 0.0 && report.net_work.is_finite());
//! assert_eq!(report.steps, (push.end() / options.dt).round() as usize);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use nalgebra::{Vector3, Vector6};
use vsa_control::{Controller, Measurement};
use vsa_kinematics::Pose;

use crate::{Plant, PlantError, PlantState, Result, WrenchProfile};

/// Options of [`simulate`], with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedLoopOptions {
    /// Integration step (s, default 1e-4).
    pub dt: f64,
    /// Simulated time (s, default 1.0), rounded to a whole number of steps.
    pub duration: f64,
    /// Interval between the samples shown to the observer (s, default 5e-3), rounded to a whole number of
    /// steps (at least one).
    pub sample_every: f64,
}

impl Default for ClosedLoopOptions {
    fn default() -> Self {
        ClosedLoopOptions {
            dt: 1e-4,
            duration: 1.0,
            sample_every: 5e-3,
        }
    }
}

impl ClosedLoopOptions {
    /// Checks every option: `dt` and `sample_every` positive and finite, `duration` at least 0 and finite.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [("dt", self.dt), ("sample_every", self.sample_every)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(PlantError::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be positive and finite",
                });
            }
        }
        if !(self.duration >= 0.0 && self.duration.is_finite()) {
            return Err(PlantError::InvalidParameter {
                name: "duration",
                value: self.duration,
                reason: "must be >= 0 and finite",
            });
        }
        Ok(())
    }
}

/// What the observer of [`simulate`] sees at a sample (before the step from `time`).
#[derive(Debug, Clone, Copy)]
pub struct ClosedLoopSample<'s> {
    /// Time since the start of the run (s).
    pub time: f64,
    /// The wrench applied at the tool (base axes at the tool point, force first).
    pub wrench: Vector6<f64>,
    /// The tool pose.
    pub tool: Pose,
    /// The plant's state.
    pub state: &'s PlantState,
}

/// What one run of [`simulate`] measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedLoopReport {
    /// Net work of the wrench's force on the tool, `integral f . dx` (J), summed over the steps.
    pub net_work: f64,
    /// The work done up to the (last) sample of the largest force magnitude (J), the scale of `net_work`.
    pub peak_work: f64,
    /// Energy the link damping dissipated, `integral d |qd|^2 dt` (J): for a conservative controller
    /// `net_work - dissipated` is about 0 over a closed force loop.
    pub dissipated: f64,
    /// Stiffness commands clamped to the bounds, summed over the updates.
    pub saturated: usize,
    /// Controller updates.
    pub updates: usize,
    /// Integration steps.
    pub steps: usize,
}

/// Runs `controller` on `plant` from its current state for `options.duration` seconds under `wrench`
/// (evaluated at the time since the start of the run). The controller is updated at step 0 and then
/// every `period / dt` steps (once if its period is `None`); the wrench is set before every step; the
/// observer sees step 0 and then every `sample_every / dt`-th step.
pub fn simulate(
    plant: &mut Plant<'_>,
    controller: &mut dyn Controller,
    wrench: &dyn WrenchProfile,
    options: &ClosedLoopOptions,
    mut observe: impl FnMut(&ClosedLoopSample<'_>),
) -> Result<ClosedLoopReport> {
    options.validate()?;
    let dt = options.dt;
    let steps = (options.duration / dt).round() as usize;
    let per_update = controller
        .period()
        .map(|p| ((p / dt).round() as usize).max(1));
    let per_sample = ((options.sample_every / dt).round() as usize).max(1);
    let damping = plant.params().link_damping;
    let mut report = ClosedLoopReport {
        net_work: 0.0,
        peak_work: 0.0,
        dissipated: 0.0,
        saturated: 0,
        updates: 0,
        steps,
    };
    let mut prev_x = plant.tool_pose()?.translation.vector;
    let mut fmax = 0.0;
    for s in 0..=steps {
        let time = s as f64 * dt;
        if per_update.map_or(s == 0, |every| s % every == 0) {
            let st = plant.state();
            let m = Measurement {
                q: &st.q,
                qd: &st.qd,
            };
            let (cmd, rep) = controller.update(&m)?;
            report.saturated += rep.stiffness_saturated;
            report.updates += 1;
            plant.set_command(cmd)?;
        }
        let w = wrench.wrench(time);
        plant.set_wrench(w)?;
        let tool = plant.tool_pose()?;
        let x = tool.translation.vector;
        let f = Vector3::new(w[0], w[1], w[2]);
        report.net_work += f.dot(&(x - prev_x));
        prev_x = x;
        if f.norm() >= fmax {
            fmax = f.norm();
            report.peak_work = report.net_work;
        }
        if s % per_sample == 0 {
            observe(&ClosedLoopSample {
                time,
                wrench: w,
                tool,
                state: plant.state(),
            });
        }
        if s < steps {
            report.dissipated += damping * plant.state().qd.iter().map(|v| v * v).sum::<f64>() * dt;
            plant.step(dt)?;
        }
    }
    Ok(report)
}
