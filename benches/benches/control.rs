//! Plant and controller benchmarks (see docs/PERFORMANCE.md): one RK4 / semi-implicit Euler step of the
//! 7-DoF plant, one Cartesian step of the two-layer controller, a 10 s hand push at dt = 0.1 ms, and the
//! dynamics kernels.
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use vsa_control::{
    Controller, JointStiffnessMode, Measurement, TwoLayerController, TwoLayerOptions,
};
use vsa_kinematics::{
    Chain, DynamicsData, JacobianFrame, TaskSpace, compute_jacobian, crba, forward_dynamics,
    forward_kinematics, rnea,
};
use vsa_plant::{ActuatorCommand, ActuatorParams, HandPush, Integrator, Plant};
use vsa_stiffness::{JointStiffnessBounds, cartesian_stiffness};

const Q0: [f64; 7] = [0.0, 0.6, 0.0, -1.6, 0.0, 0.9, 0.0];
const K: [f64; 7] = [60.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0];

fn lwr4() -> Chain {
    let path = format!(
        "{}/../fixtures/robots/lwr4.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    Chain::from_urdf_file(path, None, "lwr_flange").unwrap()
}

fn dynamics(c: &mut Criterion) {
    let chain = lwr4();
    let mut d = DynamicsData::new(&chain);
    let qd = [0.1; 7];
    let tau = [1.0; 7];
    let mut g = c.benchmark_group("dynamics_lwr4");
    g.bench_function("rnea", |b| {
        b.iter(|| black_box(rnea(&chain, &mut d, &Q0, &qd, &qd).unwrap()[0]))
    });
    g.bench_function("crba", |b| {
        b.iter(|| black_box(crba(&chain, &mut d, &Q0).unwrap()[(0, 0)]))
    });
    g.bench_function("forward_dynamics", |b| {
        b.iter(|| black_box(forward_dynamics(&chain, &mut d, &Q0, &qd, &tau).unwrap()[0]))
    });
    g.finish();
}

fn plant(c: &mut Criterion) {
    let chain = lwr4();
    let mut g = c.benchmark_group("plant_lwr4");
    for (name, integ) in [
        ("rk4_step", Integrator::Rk4),
        ("euler_step", Integrator::SemiImplicitEuler),
    ] {
        let mut p = Plant::new(&chain, ActuatorParams::default(), integ, &Q0, &K).unwrap();
        let mut cmd = ActuatorCommand::hold(&Q0, &K);
        cmd.equilibrium[1] += 0.05;
        p.set_command(&cmd).unwrap();
        g.bench_function(name, |b| b.iter(|| p.step(1e-4).unwrap()));
    }
    g.finish();
}

fn controller_and_push(c: &mut Criterion) {
    let chain = lwr4();
    let mut data = chain.new_data();
    let x_d = *forward_kinematics(&chain, &mut data, &Q0).unwrap();
    let j = TaskSpace::SPATIAL
        .jacobian(compute_jacobian(&chain, &mut data, &Q0, JacobianFrame::WorldAligned).unwrap());
    let target = cartesian_stiffness(&j, &K).unwrap();
    let bounds = JointStiffnessBounds::uniform(7, 10.0, 5000.0).unwrap();
    let mut ctl = TwoLayerController::new(
        &chain,
        &x_d,
        &target,
        bounds.clone(),
        &TwoLayerOptions::default(),
    )
    .unwrap();
    let mut q = Q0;
    q[0] += 0.05;
    let qd = [0.0; 7];
    ctl.update(&Measurement { q: &q, qd: &qd }).unwrap();
    let mut flip = false;
    let mut g = c.benchmark_group("control_lwr4");
    g.bench_function("two_layer_cartesian_step", |b| {
        b.iter(|| {
            flip = !flip;
            q[0] = if flip { 0.05 } else { 0.06 };
            black_box(
                ctl.update(&Measurement { q: &q, qd: &qd })
                    .unwrap()
                    .0
                    .torque[0],
            )
        })
    });
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    for (name, integ, mode) in [
        (
            "push_10s_rk4",
            Integrator::Rk4,
            JointStiffnessMode::Optimised,
        ),
        (
            "push_10s_euler",
            Integrator::SemiImplicitEuler,
            JointStiffnessMode::Optimised,
        ),
        (
            "push_10s_euler_diag",
            Integrator::SemiImplicitEuler,
            JointStiffnessMode::DiagonalOfJtKJ,
        ),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut p = Plant::new(&chain, ActuatorParams::default(), integ, &Q0, &K).unwrap();
                p.set_gravity(nalgebra::Vector3::zeros());
                let options = TwoLayerOptions {
                    stiffness: mode,
                    ..TwoLayerOptions::default()
                };
                let mut ctl =
                    TwoLayerController::new(&chain, &x_d, &target, bounds.clone(), &options)
                        .unwrap();
                let push = HandPush {
                    direction: nalgebra::Vector3::y(),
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
                black_box(p.state().q[0])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, dynamics, plant, controller_and_push);
criterion_main!(benches);
