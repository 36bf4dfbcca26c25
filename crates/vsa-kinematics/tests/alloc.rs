//! FK, Jacobian, dJ/dq and IK evaluations allocate nothing after warm-up (counting global allocator).
#![allow(unsafe_code)]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::Matrix6xX;
use vsa_kinematics::{
    IkOptions, JacobianFrame, compute_jacobian, compute_jacobian_derivative, forward_kinematics,
    jacobian_time_derivative, solve_ik,
};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator and only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn hot_paths_do_not_allocate() {
    // The counter itself works.
    let c0 = ALLOCATIONS.load(Ordering::SeqCst);
    let probe = std::hint::black_box(vec![1u8; 16]);
    assert!(ALLOCATIONS.load(Ordering::SeqCst) > c0 && probe.len() == 16);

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

    let before = ALLOCATIONS.load(Ordering::SeqCst);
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
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(acc.is_finite());
    assert_eq!(
        after - before,
        0,
        "{} allocations in the hot loop",
        after - before
    );
}
