//! Fig. 6 in numbers: the LWR4 fixture holds a pose with a stiffness that is low along x and high along y
//! and z; a hand force of 40 N is applied slowly in 8 directions of the x-y plane. Prints, per controller,
//! the stiffness error at the peak force and the net work over the push.
//!
//! Run with `cargo run --release -p vsa-plant --example hand_push`.

use vsa_kinematics::{Chain, forward_kinematics};
use vsa_plant::closed_loop::{ForceLoop, PushOptions, Scenario, loop_experiment, push_experiment};
use vsa_stiffness::JointStiffnessBounds;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    let arm = Chain::from_urdf_file(urdf, None, "lwr_flange")?;
    let q0 = [0.0, 0.6, 0.0, -1.6, 0.0, 0.9, 0.0];
    let mut data = arm.new_data();
    let x_d = *forward_kinematics(&arm, &mut data, &q0)?;
    // Low along y, high in the other directions: a soft base joint (the arm points along x, so joint 1
    // moves the tool along y), every other joint stiff. Built from joint stiffnesses, hence exactly
    // realisable at q0.
    let k_design = [60.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0];
    let j = vsa_kinematics::TaskSpace::SPATIAL.jacobian(vsa_kinematics::compute_jacobian(
        &arm,
        &mut data,
        &q0,
        vsa_kinematics::JacobianFrame::WorldAligned,
    )?);
    let desired = vsa_stiffness::cartesian_stiffness(&j, &k_design)?;
    println!("tool at {:.3?}", x_d.translation.vector.as_slice());
    println!(
        "desired K_T diagonal: {:.0?}",
        (0..3).map(|i| desired.matrix()[(i, i)]).collect::<Vec<_>>()
    );
    let bounds = JointStiffnessBounds::uniform(7, 10.0, 5000.0)?;
    let t = std::time::Instant::now();
    let opts = PushOptions {
        peak_force: 15.0,
        ramp: 3.0,
        hold: 1.0,
        params: vsa_plant::ActuatorParams {
            link_damping: 10.0,
            ..Default::default()
        },
        ..PushOptions::default()
    };
    let scenario = Scenario {
        chain: &arm,
        x_d,
        desired,
        bounds,
        q_seed: q0.to_vec(),
    };
    let r = push_experiment(&scenario, &opts)?;
    println!("q_d = {:.3?}\nk_d = {:.1?}", r.q_d, r.k_d);
    for tr in &r.traces {
        let peak = tr
            .displacement
            .iter()
            .map(|d| (d[0] * d[0] + d[1] * d[1]).sqrt())
            .fold(0.0, f64::max);
        println!(
            "{:>9} {:>5.0} deg: peak |dx_xy| {:.1} mm, stiffness error at peak {:>6.2} %, net work - dissipated {:+.2e} J of {:.2e} J",
            tr.controller.name(),
            tr.direction_deg,
            1e3 * peak,
            100.0 * tr.peak_error(),
            tr.net_work - tr.dissipated,
            tr.peak_work
        );
    }
    for ramp in [3.0, 12.0] {
        let lo = PushOptions {
            ramp,
            ..opts.clone()
        };
        let turn = ForceLoop {
            from_deg: 0.0,
            to_deg: 90.0,
        };
        let loops = loop_experiment(&scenario, &turn, &lo)?;
        println!("ramp {ramp} s");
        for tr in &loops {
            println!(
                "closed force loop 0 -> 90 deg, {:>9}: net work {:+.3e} J, dissipated {:.3e} J, difference {:+.2e} J ({:.2} % of the work put in)",
                tr.controller.name(),
                tr.net_work,
                tr.dissipated,
                tr.net_work - tr.dissipated,
                100.0 * (tr.net_work - tr.dissipated).abs() / tr.peak_work.abs().max(1e-12)
            );
        }
    }
    println!(
        "simulated {} pushes in {:.2} s",
        r.traces.len(),
        t.elapsed().as_secs_f64()
    );
    Ok(())
}
