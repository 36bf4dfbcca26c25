//! One closed-loop run of the experiments: a controller of `vsa-control` on the plant under a wrench
//! profile (through `vsa_plant::closed_loop::simulate`), recorded as a [`PushTrace`].

use anyhow::Result;
use nalgebra::{DVector, Vector3, Vector6};
use vsa_control::{
    Controller, JointStiffnessController, JointStiffnessOptions, TwoLayerController,
    TwoLayerOptions,
};
use vsa_plant::closed_loop::{ClosedLoopOptions, simulate as closed_loop};
use vsa_plant::{Integrator, Plant, WrenchProfile};

use super::setup::{ControllerKind, PushOptions, Scenario, Setup};
use super::trace::PushTrace;

/// Which controller a run uses, with its options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControllerSpec {
    /// Eq. (13).
    JointStiffness(JointStiffnessOptions),
    /// Eq. (14)-(16).
    TwoLayer(TwoLayerOptions),
}

impl ControllerSpec {
    /// Both controllers with the options of `o` (eq. 13 first).
    pub fn both(o: &PushOptions) -> [ControllerSpec; 2] {
        [
            ControllerSpec::JointStiffness(o.joint),
            ControllerSpec::TwoLayer(o.two_layer),
        ]
    }

    /// The controller for the target of `setup` (eq. 13 from `q_d`).
    fn build<'a>(
        &self,
        scenario: &Scenario<'a>,
        setup: &Setup,
    ) -> Result<Box<dyn Controller + 'a>> {
        let (chain, x_d, target) = (scenario.chain, &scenario.x_d, &setup.target);
        let bounds = scenario.bounds.clone();
        Ok(match self {
            ControllerSpec::JointStiffness(opts) => Box::new(JointStiffnessController::new(
                chain, x_d, target, bounds, &setup.q_d, opts,
            )?),
            ControllerSpec::TwoLayer(opts) => {
                Box::new(TwoLayerController::new(chain, x_d, target, bounds, opts)?)
            }
        })
    }

    fn kind(&self) -> ControllerKind {
        match self {
            ControllerSpec::JointStiffness(_) => ControllerKind::JointStiffness,
            ControllerSpec::TwoLayer(_) => ControllerKind::TwoLayer,
        }
    }
}

/// One simulation of `spec` under the wrench profile `push` until `end` (s), from the common `setup`: the
/// plant (no gravity, RK4) starts at rest at `q_d` with the springs at `k_d`; the force, the displacement
/// from `x_d` and the ideal `K_C^-1 f` are sampled, the work and the damping losses summed.
pub fn simulate(
    scenario: &Scenario<'_>,
    setup: &Setup,
    spec: ControllerSpec,
    push: &dyn WrenchProfile,
    end: f64,
    o: &PushOptions,
) -> Result<PushTrace> {
    let k0: Vec<f64> = setup
        .k_d
        .iter()
        .map(|k| if k.is_finite() { *k } else { o.params.k_max })
        .collect();
    let mut plant = Plant::new(scenario.chain, o.params, Integrator::Rk4, &setup.q_d, &k0)?;
    plant.set_gravity(Vector3::zeros());
    let mut controller = spec.build(scenario, setup)?;
    let p_d = scenario.x_d.translation.vector;
    let mut trace = PushTrace::empty(spec.kind());
    let options = ClosedLoopOptions {
        dt: o.dt,
        duration: end,
        sample_every: o.sample_every,
    };
    let report = closed_loop(&mut plant, controller.as_mut(), push, &options, |s| {
        let w = s.wrench;
        let force = Vector6::new(w[0], w[1], w[2], 0.0, 0.0, 0.0);
        let ideal = &setup.compliance * DVector::from_column_slice(force.as_slice());
        let d = s.tool.translation.vector - p_d;
        trace.time.push(s.time);
        trace.force.push([w[0], w[1], w[2]]);
        trace.displacement.push([d.x, d.y, d.z]);
        trace.ideal.push([ideal[0], ideal[1], ideal[2]]);
    })?;
    trace.net_work = report.net_work;
    trace.peak_work = report.peak_work;
    trace.dissipated = report.dissipated;
    trace.saturated = report.saturated;
    if let Some(f) = trace.force.iter().find(|f| f[0] != 0.0 || f[1] != 0.0) {
        trace.direction_deg = f[1].atan2(f[0]).to_degrees().rem_euclid(360.0);
    }
    Ok(trace)
}
