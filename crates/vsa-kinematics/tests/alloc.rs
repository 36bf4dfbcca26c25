//! FK, Jacobian, dJ/dq, IK and dynamics (RNEA, CRBA, forward dynamics, ABA) evaluations allocate nothing after warm-up (counting global allocator).
#![allow(unsafe_code)]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use nalgebra::Matrix6xX;
use vsa_kinematics::{
    IkOptions, JacobianFrame, compute_jacobian, compute_jacobian_derivative, forward_kinematics,
    jacobian_time_derivative, solve_ik,
};

#[path = "common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn hot_paths_do_not_allocate() {
    // The counter itself works.
    let c0 = allocations();
    let probe = std::hint::black_box(vec![1u8; 16]);
    assert!(allocations() > c0 && probe.len() == 16);

    let chain = common::robot("lwr4");
    let mut data = chain.new_data();
    let mut jdot = Matrix6xX::zeros(7);
    let q = [0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0];
    let qd = [0.3; 7];
    let target = *forward_kinematics(
        &chain,
        &mut data,
        &[0.15, 0.45, -0.25, -1.1, 0.35, 0.75, 0.05],
    )
    .unwrap();
    let opts = IkOptions::default();
    let mut qik = q;
    // Warm-up.
    compute_jacobian_derivative(&chain, &mut data, &q, JacobianFrame::Tool).unwrap();
    solve_ik(&chain, &mut data, &target, &mut qik, &opts).unwrap();

    let before = allocations();
    let mut acc = 0.0;
    for i in 0..1000 {
        let mut qi = q;
        qi[0] += i as f64 * 1e-3;
        acc += forward_kinematics(&chain, &mut data, &qi)
            .unwrap()
            .translation
            .x;
        for frame in [
            JacobianFrame::World,
            JacobianFrame::WorldAligned,
            JacobianFrame::Tool,
        ] {
            acc += compute_jacobian(&chain, &mut data, &qi, frame).unwrap()[(0, 0)];
        }
        compute_jacobian_derivative(&chain, &mut data, &qi, JacobianFrame::WorldAligned).unwrap();
        jacobian_time_derivative(&chain, &mut data, &qi, &qd, JacobianFrame::Tool, &mut jdot)
            .unwrap();
    }
    for _ in 0..20 {
        let mut qs = q;
        solve_ik(&chain, &mut data, &target, &mut qs, &opts).unwrap();
        acc += qs[0];
    }
    let mid = allocations();
    assert_eq!(
        mid - before,
        0,
        "{} allocations in kinematics",
        mid - before
    );
    // Dynamics (after creating its data and one warm-up call).
    let mut dyn_data = vsa_kinematics::DynamicsData::new(&chain);
    vsa_kinematics::forward_dynamics(&chain, &mut dyn_data, &q, &qd, &qd).unwrap();
    vsa_kinematics::coriolis_matrix(&chain, &mut dyn_data, &q, &qd).unwrap();
    let mut aba_data = vsa_kinematics::AbaData::new(&chain);
    let wrench = nalgebra::Vector6::new(10.0, -5.0, 3.0, 0.5, 0.1, -0.2);
    vsa_kinematics::aba(&chain, &mut aba_data, &q, &qd, &qd).unwrap();
    let before = allocations();
    for _ in 0..100 {
        acc += vsa_kinematics::rnea(&chain, &mut dyn_data, &q, &qd, &qd).unwrap()[0];
        acc += vsa_kinematics::crba(&chain, &mut dyn_data, &q).unwrap()[(0, 0)];
        acc += vsa_kinematics::forward_dynamics(&chain, &mut dyn_data, &q, &qd, &qd).unwrap()[0];
        acc += vsa_kinematics::gravity_torques(&chain, &mut dyn_data, &q).unwrap()[0];
        acc += vsa_kinematics::coriolis_matrix(&chain, &mut dyn_data, &q, &qd).unwrap()[(0, 1)];
        acc += vsa_kinematics::kinetic_energy(&chain, &mut dyn_data, &q, &qd).unwrap();
        acc += vsa_kinematics::aba(&chain, &mut aba_data, &q, &qd, &qd).unwrap()[0];
        acc += vsa_kinematics::aba_with_tool_wrench(&chain, &mut aba_data, &q, &qd, &qd, &wrench)
            .unwrap()[1];
    }
    let after = allocations();
    assert!(acc.is_finite());
    assert_eq!(
        after - before,
        0,
        "{} allocations in the dynamics loop",
        after - before
    );
}
