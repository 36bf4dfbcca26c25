//! A hand push on the simulated LWR4: the arm holds a pose with a stiffness that is low along y (a soft
//! base joint) and high elsewhere; a force of 15 N is applied slowly at the tool in 4 directions of the x-y
//! plane, once under the joint stiffness controller (eq. 13) and once under the two-layer controller
//! (eq. 14-16). Prints, per run, the stiffness error at the peak force (the displacement against the ideal
//! `K_C^-1 f`) and the work the hand did beside what the link damping dissipated.
//!
//! Run with `cargo run --release -p vsa-plant --example hand_push`.

use nalgebra::{DVector, Vector3, Vector6};
use vsa_control::{
    Controller, JointStiffnessController, JointStiffnessOptions, TwoLayerController,
    TwoLayerOptions,
};
use vsa_kinematics::{Chain, JacobianFrame, TaskSpace, compute_jacobian, forward_kinematics};
use vsa_plant::closed_loop::{ClosedLoopOptions, simulate};
use vsa_plant::{ActuatorParams, HandPush, Integrator, Plant};
use vsa_stiffness::{JointStiffnessBounds, cartesian_stiffness};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    let arm = Chain::from_urdf_file(urdf, None, "lwr_flange")?;
    let q0 = [0.0, 0.6, 0.0, -1.6, 0.0, 0.9, 0.0];
    let mut data = arm.new_data();
    let x_d = *forward_kinematics(&arm, &mut data, &q0)?;
    // Built from joint stiffnesses, hence exactly realisable at q0 (the arm points along x, so the base
    // joint moves the tool along y).
    let k_design = [60.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0];
    let j = compute_jacobian(&arm, &mut data, &q0, JacobianFrame::WorldAligned)?;
    let target = cartesian_stiffness(&TaskSpace::SPATIAL.jacobian(j), &k_design)?;
    let compliance = target.compliance();
    let bounds = JointStiffnessBounds::uniform(7, 10.0, 5000.0)?;
    let params = ActuatorParams {
        link_damping: 10.0,
        ..ActuatorParams::default()
    };
    for direction_deg in [0.0f64, 45.0, 90.0, 135.0] {
        let a = direction_deg.to_radians();
        let push = HandPush {
            direction: Vector3::new(a.cos(), a.sin(), 0.0),
            peak: 15.0,
            start: 0.0,
            ramp: 3.0,
            hold: 1.0,
        };
        let controllers: [(&str, Box<dyn Controller + '_>); 2] = [
            (
                "eq. (13)",
                Box::new(JointStiffnessController::new(
                    &arm,
                    &x_d,
                    &target,
                    bounds.clone(),
                    &q0,
                    &JointStiffnessOptions::default(),
                )?),
            ),
            (
                "two-layer",
                Box::new(TwoLayerController::new(
                    &arm,
                    &x_d,
                    &target,
                    bounds.clone(),
                    &TwoLayerOptions::default(),
                )?),
            ),
        ];
        for (name, mut controller) in controllers {
            let mut plant = Plant::new(&arm, params, Integrator::Rk4, &q0, &k_design)?;
            // An ideally gravity-compensated arm: only the stiffness acts.
            plant.set_gravity(Vector3::zeros());
            let options = ClosedLoopOptions {
                duration: push.end(),
                ..ClosedLoopOptions::default()
            };
            // The error at the last sample of the peak force (the most settled one).
            let mut at_peak = 0.0;
            let report = simulate(&mut plant, controller.as_mut(), &push, &options, |s| {
                if push.magnitude(s.time) >= push.peak {
                    let f = Vector6::new(s.wrench[0], s.wrench[1], s.wrench[2], 0.0, 0.0, 0.0);
                    let ideal = (&compliance * DVector::from_column_slice(f.as_slice()))
                        .fixed_rows::<3>(0)
                        .into_owned();
                    let d = s.tool.translation.vector - x_d.translation.vector;
                    at_peak = (d - ideal).norm() / ideal.norm();
                }
            })?;
            println!(
                "{direction_deg:>5.0} deg, {name:>9}: stiffness error at the peak {:>6.2} %, work {:+.3e} J, \
                 dissipated {:.3e} J, {} updates",
                100.0 * at_peak,
                report.net_work,
                report.dissipated,
                report.updates
            );
        }
    }
    Ok(())
}
