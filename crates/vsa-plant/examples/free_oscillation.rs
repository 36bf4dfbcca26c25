//! The LWR4 fixture on variable-stiffness joints: deflect the links from the motors, let go without damping,
//! and watch the energy stay constant (RK4, dt = 0.1 ms); then add damping and watch it decay.
//!
//! Run with `cargo run --release -p vsa-plant --example free_oscillation`.

use vsa_kinematics::Chain;
use vsa_plant::{ActuatorParams, Integrator, Plant};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    let arm = Chain::from_urdf_file(urdf, None, "lwr_flange")?;
    let q0 = [0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];
    let k = [800.0, 600.0, 400.0, 300.0, 150.0, 100.0, 50.0];
    for damping in [0.0, 2.0] {
        let params = ActuatorParams {
            link_damping: damping,
            ..ActuatorParams::default()
        };
        let mut plant = Plant::new(&arm, params, Integrator::Rk4, &q0, &k)?;
        let mut s = plant.state().clone();
        s.q[1] += 0.05;
        s.q[3] -= 0.05;
        plant.set_state(s)?;
        let e0 = plant.energy()?;
        for _ in 0..10_000 {
            plant.step(1e-4)?;
        }
        println!(
            "damping {damping} Nms/rad: energy {e0:.6} J -> {:.6} J after 1 s, tool at {:.4?}",
            plant.energy()?,
            plant.tool_pose()?.translation.vector.as_slice()
        );
    }
    Ok(())
}
