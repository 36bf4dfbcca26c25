//! One closed-loop run: a controller of `vsa-control` on the plant under a wrench profile.

use nalgebra::{DVector, Vector3, Vector6};
use vsa_control::{
    Controller, JointStiffnessController, JointStiffnessOptions, Measurement, TwoLayerController,
    TwoLayerOptions,
};

use super::{ControllerKind, PushOptions, PushTrace, Scenario, Setup};
use crate::{Integrator, Plant, Result, WrenchProfile};

/// Which controller a run uses, with its options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum ControllerSpec {
    /// Eq. (13).
    JointStiffness(JointStiffnessOptions),
    /// Eq. (14)-(16).
    TwoLayer(TwoLayerOptions),
}

impl ControllerSpec {
    /// Both controllers with the options of `o` (eq. 13 first).
    pub(crate) fn both(o: &PushOptions) -> [ControllerSpec; 2] {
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
/// plant starts at rest at `q_d` with the springs at `k_d`, the controller is updated at its period (once
/// if its command is constant) and the work `integral f . dx`, the damping losses and samples are recorded.
pub(crate) fn simulate(
    scenario: &Scenario<'_>,
    setup: &Setup,
    spec: ControllerSpec,
    push: &dyn WrenchProfile,
    end: f64,
    o: &PushOptions,
) -> Result<PushTrace> {
    let chain = scenario.chain;
    let k0: Vec<f64> = setup
        .k_d
        .iter()
        .map(|k| if k.is_finite() { *k } else { o.params.k_max })
        .collect();
    let mut plant = Plant::new(chain, o.params, Integrator::Rk4, &setup.q_d, &k0)?;
    plant.set_gravity(Vector3::zeros());
    let mut controller = spec.build(scenario, setup)?;
    let x_d = &scenario.x_d;
    let steps = (end / o.dt).round() as usize;
    let per_update = controller
        .period()
        .map(|p| ((p / o.dt).round() as usize).max(1));
    let per_sample = ((o.sample_every / o.dt).round() as usize).max(1);
    let p_d = x_d.translation.vector;
    let mut trace = PushTrace::empty(spec.kind());
    let mut prev_x = plant.tool_pose()?.translation.vector;
    let mut fmax = 0.0;
    for s in 0..=steps {
        let t = s as f64 * o.dt;
        if per_update.map_or(s == 0, |every| s % every == 0) {
            let st = plant.state();
            let m = Measurement {
                q: &st.q,
                qd: &st.qd,
            };
            let (cmd, rep) = controller.update(&m)?;
            trace.saturated += rep.stiffness_saturated;
            plant.set_command(cmd)?;
        }
        let w = push.wrench(t);
        plant.set_wrench(w)?;
        let x = plant.tool_pose()?.translation.vector;
        let f = Vector3::new(w[0], w[1], w[2]);
        trace.net_work += f.dot(&(x - prev_x));
        prev_x = x;
        if f.norm() >= fmax {
            fmax = f.norm();
            trace.peak_work = trace.net_work;
        }
        if s % per_sample == 0 {
            let force = Vector6::new(w[0], w[1], w[2], 0.0, 0.0, 0.0);
            let ideal = &setup.compliance * DVector::from_column_slice(force.as_slice());
            let d = x - p_d;
            trace.time.push(t);
            trace.force.push([w[0], w[1], w[2]]);
            trace.displacement.push([d.x, d.y, d.z]);
            trace.ideal.push([ideal[0], ideal[1], ideal[2]]);
        }
        if s < steps {
            let d = o.params.link_damping;
            trace.dissipated += d * plant.state().qd.iter().map(|v| v * v).sum::<f64>() * o.dt;
            plant.step(o.dt)?;
        }
    }
    if let Some(f) = trace.force.iter().find(|f| f[0] != 0.0 || f[1] != 0.0) {
        trace.direction_deg = f[1].atan2(f[0]).to_degrees().rem_euclid(360.0);
    }
    Ok(trace)
}
