//! Plant benchmarks (see the plant section of docs/PERFORMANCE.md):
//! - the two forward-dynamics routes the plant can take, the joint-space one (RNEA + CRBA + Cholesky,
//!   `forward_dynamics_with_tool_wrench`) and the articulated-body algorithm (`aba_with_tool_wrench`), on the
//!   last n = 7..10 joints of the LWR4 on its base (n = 10 is the whole fixture: two prismatic axes, a yaw
//!   axis and the arm);
//! - one RK4 step (dt = 0.1 ms) of the 7-DoF (LWR4) and 10-DoF (LWR4 on its base) plant;
//! - a 10 s hand push with the two-layer controller at 3 ms and RK4 at 0.1 ms. Criterion's throughput line
//!   of this group counts simulated seconds: its `elem/s` is the real-time factor.
//!
//! Run: `cargo bench -p vsa-benches --bench plant -- --warm-up-time 1 --measurement-time 3`.
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Vector3, Vector6};
use vsa_control::{Controller, Measurement, TwoLayerController, TwoLayerOptions};
use vsa_kinematics::{
    AbaData, Chain, DynamicsData, JacobianFrame, TaskSpace, aba_with_tool_wrench, compute_jacobian,
    forward_dynamics_with_tool_wrench, forward_kinematics,
};
use vsa_plant::{ActuatorCommand, ActuatorParams, HandPush, Integrator, Plant};
use vsa_stiffness::{JointStiffnessBounds, cartesian_stiffness};

/// The LWR4 posture of the control benches, and for the 10-DoF chain the base at rest before it.
const ARM_Q0: [f64; 7] = [0.0, 0.6, 0.0, -1.6, 0.0, 0.9, 0.0];
const BASE_Q0: [f64; 3] = [0.1, -0.1, 0.2];
/// Joint stiffnesses (Nm/rad or N/m) the plant starts with and the target is made from.
const ARM_K: [f64; 7] = [60.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0];
const BASE_K: [f64; 3] = [5000.0, 5000.0, 2000.0];

/// A fixture chain (the benches' inputs are known to load).
fn fixture(name: &str) -> Chain {
    vsa_benches::chains::lwr_fixture(name).unwrap()
}

/// The last `n` joints of `full` as a chain of its own.
fn last_joints(full: &Chain, n: usize) -> Chain {
    vsa_benches::chains::last_joints(full, n).unwrap()
}

/// The start posture, stiffnesses and a test wrench of an `n`-joint tail of the LWR4 on its base.
fn posture(n: usize) -> (Vec<f64>, Vec<f64>) {
    let q: Vec<f64> = BASE_Q0.iter().chain(&ARM_Q0).copied().collect();
    let k: Vec<f64> = BASE_K.iter().chain(&ARM_K).copied().collect();
    (q[10 - n..].to_vec(), k[10 - n..].to_vec())
}

fn forward_dynamics_routes(c: &mut Criterion) {
    let full = fixture("lwr4_on_base");
    let wrench = Vector6::new(10.0, -15.0, 5.0, 0.3, -0.2, 0.1);
    let mut g = c.benchmark_group("forward_dynamics");
    for n in 7..=10 {
        let chain = last_joints(&full, n);
        let (q, _) = posture(n);
        let qd = vec![0.2; n];
        let tau = vec![1.0; n];
        let mut d = DynamicsData::new(&chain);
        g.bench_function(BenchmarkId::new("crba_cholesky", n), |b| {
            b.iter(|| {
                black_box(
                    forward_dynamics_with_tool_wrench(&chain, &mut d, &q, &qd, &tau, &wrench)
                        .unwrap()[0],
                )
            })
        });
        let mut a = AbaData::new(&chain);
        g.bench_function(BenchmarkId::new("aba", n), |b| {
            b.iter(|| {
                black_box(aba_with_tool_wrench(&chain, &mut a, &q, &qd, &tau, &wrench).unwrap()[0])
            })
        });
    }
    g.finish();
}

fn rk4_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("plant_rk4_step");
    for (name, chain) in [
        ("lwr4_7dof", fixture("lwr4")),
        ("lwr4_on_base_10dof", fixture("lwr4_on_base")),
    ] {
        let (q0, k) = posture(chain.dof());
        let mut p =
            Plant::new(&chain, ActuatorParams::default(), Integrator::Rk4, &q0, &k).unwrap();
        let mut cmd = ActuatorCommand::hold(&q0, &k);
        let last = chain.dof() - 6;
        cmd.equilibrium[last] += 0.05;
        p.set_command(&cmd).unwrap();
        p.set_wrench(Vector6::new(5.0, 0.0, 0.0, 0.0, 0.0, 0.0))
            .unwrap();
        g.bench_function(name, |b| b.iter(|| p.step(1e-4).unwrap()));
    }
    g.finish();
}

/// 10 s of a 15 N hand push along y (4 s ramps, 2 s hold) with the two-layer controller at 3 ms (every 30
/// steps), RK4 at 0.1 ms, no gravity (as the Fig. 6 experiments).
fn push_10s(chain: &Chain, ctl: &mut TwoLayerController<'_>, q0: &[f64], k: &[f64]) -> f64 {
    let mut p = Plant::new(chain, ActuatorParams::default(), Integrator::Rk4, q0, k).unwrap();
    p.set_gravity(Vector3::zeros());
    let push = HandPush {
        direction: Vector3::y(),
        peak: 15.0,
        start: 0.0,
        ramp: 4.0,
        hold: 2.0,
    };
    for s in 0..100_000usize {
        if s % 30 == 0 {
            let st = p.state();
            let (cmd, _) = ctl
                .update(&Measurement {
                    q: &st.q,
                    qd: &st.qd,
                })
                .unwrap();
            p.set_command(cmd).unwrap();
        }
        p.set_wrench(push.wrench(s as f64 * 1e-4)).unwrap();
        p.step(1e-4).unwrap();
    }
    p.state().q[0]
}

fn push(c: &mut Criterion) {
    let mut g = c.benchmark_group("push_10s_two_layer_rk4");
    g.sample_size(10).throughput(Throughput::Elements(10));
    for (name, chain) in [
        ("lwr4_7dof", fixture("lwr4")),
        ("lwr4_on_base_10dof", fixture("lwr4_on_base")),
    ] {
        let n = chain.dof();
        let (q0, k) = posture(n);
        let mut data = chain.new_data();
        let x_d = *forward_kinematics(&chain, &mut data, &q0).unwrap();
        let j = TaskSpace::SPATIAL.jacobian(
            compute_jacobian(&chain, &mut data, &q0, JacobianFrame::WorldAligned).unwrap(),
        );
        let target = cartesian_stiffness(&j, &k).unwrap();
        let bounds = JointStiffnessBounds::uniform(n, 10.0, 5000.0).unwrap();
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut ctl = TwoLayerController::new(
                    &chain,
                    &x_d,
                    &target,
                    bounds.clone(),
                    &TwoLayerOptions::default(),
                )
                .unwrap();
                black_box(push_10s(&chain, &mut ctl, &q0, &k))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, forward_dynamics_routes, rk4_step, push);
criterion_main!(benches);
