//! A plant step (RK4 and semi-implicit Euler, with a wrench and a software stiffness) allocates nothing.
#![allow(unsafe_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use vsa_kinematics::Chain;
use vsa_plant::{ActuatorCommand, ActuatorParams, Integrator, Plant};

struct Counting;
thread_local! {
    // Per thread: the test harness's other threads may allocate at any time.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

// SAFETY: forwards to the system allocator and only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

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
