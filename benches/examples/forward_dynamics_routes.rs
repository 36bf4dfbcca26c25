//! The measurement behind the plant's choice of forward dynamics (`vsa-plant`'s `DynamicsRoute`), robust to
//! a loaded machine: the minimum over 300 interleaved batches of 2000 calls of each route, the joint-space
//! one (`forward_dynamics_with_tool_wrench`: RNEA + CRBA + Cholesky) and the articulated-body algorithm
//! (`aba_with_tool_wrench`), on the last n = 1..10 joints of the LWR4 on its base, and forward kinematics
//! alone for scale; then the minimum of 300 batches of 200 RK4 plant steps (dt = 0.1 ms) for the 7- and
//! 10-DoF plant. Criterion's medians (`benches/benches/plant.rs`) measure the same calls but move with the
//! load of the other processes.
//!
//! Run: `cargo run --profile bench -p vsa-benches --example forward_dynamics_routes`.
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;
use std::time::Instant;

use nalgebra::Vector6;
use vsa_kinematics::{
    AbaData, Chain, DynamicsData, aba_with_tool_wrench, forward_dynamics_with_tool_wrench,
    forward_kinematics,
};
use vsa_plant::{ActuatorCommand, ActuatorParams, Integrator, Plant};

const Q10: [f64; 10] = [0.1, -0.1, 0.2, 0.0, 0.6, 0.0, -1.6, 0.0, 0.9, 0.0];
const K10: [f64; 10] = [
    5000.0, 5000.0, 2000.0, 60.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0,
];

/// A fixture chain (the benches' inputs are known to load).
fn fixture(name: &str) -> Chain {
    vsa_benches::chains::lwr_fixture(name).unwrap()
}

/// The last `n` joints of `full` as a chain of its own.
fn last_joints(full: &Chain, n: usize) -> Chain {
    vsa_benches::chains::last_joints(full, n).unwrap()
}

/// Seconds per call of `f`: the minimum over `batches` batches of `reps` calls.
fn min_time(batches: usize, reps: usize, mut f: impl FnMut()) -> f64 {
    let mut best = f64::MAX;
    for _ in 0..batches {
        let t = Instant::now();
        for _ in 0..reps {
            f();
        }
        best = best.min(t.elapsed().as_secs_f64() / reps as f64);
    }
    best
}

fn main() {
    let full = fixture("lwr4_on_base");
    let w = Vector6::new(10.0, -15.0, 5.0, 0.3, -0.2, 0.1);
    for n in (1..=10).rev() {
        let chain = last_joints(&full, n);
        let q = &Q10[10 - n..];
        let (qd, tau) = (vec![0.2; n], vec![1.0; n]);
        let mut d = DynamicsData::new(&chain);
        let mut a = AbaData::new(&chain);
        let mut k = chain.new_data();
        let (mut crba, mut aba, mut fk) = (f64::MAX, f64::MAX, f64::MAX);
        for _ in 0..300 {
            crba = crba.min(min_time(1, 2000, || {
                black_box(
                    forward_dynamics_with_tool_wrench(&chain, &mut d, q, &qd, &tau, &w).unwrap()[0],
                );
            }));
            aba = aba.min(min_time(1, 2000, || {
                black_box(aba_with_tool_wrench(&chain, &mut a, q, &qd, &tau, &w).unwrap()[0]);
            }));
            fk = fk.min(min_time(1, 2000, || {
                black_box(forward_kinematics(&chain, &mut k, q).unwrap().translation.x);
            }));
        }
        println!(
            "n = {n:2}: joint space {:4.0} ns, ABA {:4.0} ns, FK alone {:3.0} ns",
            crba * 1e9,
            aba * 1e9,
            fk * 1e9
        );
    }
    for name in ["lwr4", "lwr4_on_base"] {
        let chain = fixture(name);
        let n = chain.dof();
        let (q0, k) = (&Q10[10 - n..], &K10[10 - n..]);
        let mut p = Plant::new(&chain, ActuatorParams::default(), Integrator::Rk4, q0, k).unwrap();
        let mut cmd = ActuatorCommand::hold(q0, k);
        cmd.equilibrium[n - 6] += 0.05;
        p.set_command(&cmd).unwrap();
        p.set_wrench(Vector6::new(5.0, 0.0, 0.0, 0.0, 0.0, 0.0))
            .unwrap();
        let t = min_time(300, 200, || p.step(1e-4).unwrap());
        println!("{name} ({n} DoF): RK4 plant step {:.2} us", t * 1e6);
    }
}
