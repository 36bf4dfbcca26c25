//! FK, Jacobians, dJ/dq, IK, the SVD workspace and dynamics (RNEA, CRBA, forward dynamics, energies, ABA)
//! allocate nothing once their data is created (counting global allocator, counted per thread).
#![allow(unsafe_code)]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use nalgebra::{DMatrix, Matrix6xX};
use vsa_kinematics::{
    IkOptions, JacobianFrame, RankTolerance, SvdWorkspace, compute_jacobian,
    compute_jacobian_derivative, forward_kinematics, jacobian_time_derivative, solve_ik,
};

#[path = "common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

const Q: [f64; 7] = [0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0];

/// The counter sees this thread's allocations.
fn assert_counter_works() {
    let c0 = allocations();
    let probe = std::hint::black_box(vec![1u8; 16]);
    assert!(allocations() > c0 && probe.len() == 16, "the counter works");
}

/// `KinematicsData` is sized once by `Chain::new_data`: FK, the Jacobians in every frame, dJ/dq, J-dot and IK
/// allocate nothing from the first call on.
#[test]
fn kinematics_does_not_allocate() {
    assert_counter_works();
    let chain = common::robot("lwr4");
    let mut jdot = Matrix6xX::zeros(7);
    let qd = [0.3; 7];
    let target = {
        let mut d = chain.new_data();
        *forward_kinematics(&chain, &mut d, &[0.15, 0.45, -0.25, -1.1, 0.35, 0.75, 0.05]).unwrap()
    };
    let opts = IkOptions::default();
    let mut data = chain.new_data();

    let before = allocations();
    let mut acc = 0.0;
    for i in 0..1000 {
        let mut qi = Q;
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
        let mut qs = Q;
        solve_ik(&chain, &mut data, &target, &mut qs, &opts).unwrap();
        acc += qs[0];
    }
    let after = allocations();
    assert!(acc.is_finite());
    assert_eq!(
        after - before,
        0,
        "{} allocations in kinematics",
        after - before
    );
}

/// The SVD workspace decomposes, ranks and writes the nullspace into a buffer of the right shape without
/// allocating after `SvdWorkspace::new`.
#[test]
fn svd_workspace_does_not_allocate() {
    assert_counter_works();
    let chain = common::robot("lwr4");
    let mut data = chain.new_data();
    let mut j = DMatrix::zeros(6, 7);
    let mut basis = DMatrix::zeros(7, 1);
    let mut ws = SvdWorkspace::new(6, 7);

    let before = allocations();
    let mut acc = 0.0;
    for i in 0..100 {
        let mut qi = Q;
        qi[1] += i as f64 * 1e-3;
        j.copy_from(compute_jacobian(&chain, &mut data, &qi, JacobianFrame::WorldAligned).unwrap());
        ws.decompose(&j).unwrap();
        assert_eq!(ws.rank(RankTolerance::Default), 6);
        ws.nullspace_into(RankTolerance::Default, &mut basis);
        acc += ws.manipulability() + ws.inverse_condition() + ws.singular_values()[5] + basis[0];
    }
    let after = allocations();
    assert!(acc.is_finite());
    assert_eq!(
        after - before,
        0,
        "{} allocations in the SVD",
        after - before
    );
}

/// Every dynamics function allocates nothing after `DynamicsData::new` / `AbaData::new`.
#[test]
fn dynamics_does_not_allocate() {
    use vsa_kinematics::{
        AbaData, DynamicsData, aba, aba_with_tool_wrench, coriolis_matrix, crba, forward_dynamics,
        forward_dynamics_with_tool_wrench, gravity_torques, kinetic_energy, nonlinear_effects,
        potential_energy, rnea,
    };
    assert_counter_works();
    let chain = common::robot("lwr4");
    let qd = [0.3; 7];
    let wrench = nalgebra::Vector6::new(10.0, -5.0, 3.0, 0.5, 0.1, -0.2);
    let mut dyn_data = DynamicsData::new(&chain);
    let mut aba_data = AbaData::new(&chain);

    let before = allocations();
    let mut acc = 0.0;
    for _ in 0..100 {
        let (q, w) = (&Q, &wrench);
        acc += rnea(&chain, &mut dyn_data, q, &qd, &qd).unwrap()[0];
        acc += crba(&chain, &mut dyn_data, q).unwrap()[(0, 0)];
        acc += forward_dynamics(&chain, &mut dyn_data, q, &qd, &qd).unwrap()[0];
        acc += forward_dynamics_with_tool_wrench(&chain, &mut dyn_data, q, &qd, &qd, w).unwrap()[0];
        acc += gravity_torques(&chain, &mut dyn_data, q).unwrap()[0];
        acc += nonlinear_effects(&chain, &mut dyn_data, q, &qd).unwrap()[0];
        acc += coriolis_matrix(&chain, &mut dyn_data, q, &qd).unwrap()[(0, 1)];
        acc += kinetic_energy(&chain, &mut dyn_data, q, &qd).unwrap();
        acc += potential_energy(&chain, &mut dyn_data, q).unwrap();
        acc += aba(&chain, &mut aba_data, q, &qd, &qd).unwrap()[0];
        acc += aba_with_tool_wrench(&chain, &mut aba_data, q, &qd, &qd, w).unwrap()[1];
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
