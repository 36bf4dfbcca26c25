//! A plant step (RK4 and semi-implicit Euler, with a wrench and a software stiffness) allocates nothing.
#![allow(unsafe_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use vsa_kinematics::Chain;
use vsa_plant::{ActuatorCommand, ActuatorParams, Integrator, Plant};

#[path = "../../vsa-kinematics/tests/common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn plant_steps_do_not_allocate() {
    let c0 = allocations();
    let probe = std::hint::black_box(vec![0u8; 8]);
    assert!(allocations() > c0 && probe.len() == 8, "the counter works");
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    let chain = Chain::from_urdf_file(path, None, "lwr_flange").unwrap();
    let q0 = [0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];
    for integ in [Integrator::Rk4, Integrator::SemiImplicitEuler] {
        let mut plant =
            Plant::new(&chain, ActuatorParams::default(), integ, &q0, &[500.0; 7]).unwrap();
        let mut cmd = ActuatorCommand::hold(&q0, &[800.0; 7]);
        cmd.coupling = vec![0.1; 49];
        cmd.equilibrium[2] += 0.05;
        plant.set_command(&cmd).unwrap();
        plant
            .set_wrench(nalgebra::Vector6::new(3.0, 0.0, -2.0, 0.0, 0.1, 0.0))
            .unwrap();
        plant.step(1e-4).unwrap();
        let before = allocations();
        for _ in 0..500 {
            plant.step(1e-4).unwrap();
        }
        plant.set_command(&cmd).unwrap();
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "{integ:?}: {} allocations",
            after - before
        );
    }
}
