//! The controllers of `vsa-control` in closed loop on the simulated robot: the terms of eq. (16) reach the
//! plant, and `closed_loop::simulate` updates the controller at its period, samples at its interval and
//! balances the work (the experiments of Fig. 6 built on it are the reproduction's, in xtask).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use vsa_control::{
    Controller, JointStiffnessController, JointStiffnessOptions, Measurement, TwoLayerController,
    TwoLayerOptions,
};
use vsa_kinematics::{
    Chain, DynamicsData, JacobianFrame, TaskSpace, compute_jacobian, forward_dynamics,
    forward_kinematics, pose_error,
};
use vsa_plant::closed_loop::{ClosedLoopOptions, simulate};
use vsa_plant::{ActuatorParams, HandPush, Integrator, Plant, PlantState};
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, cartesian_stiffness};

const Q0: [f64; 7] = [0.0, 0.6, 0.0, -1.6, 0.0, 0.9, 0.0];

fn lwr4() -> Chain {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    Chain::from_urdf_file(path, None, "lwr_flange").unwrap()
}

/// The pose at Q0 and a stiffness low along y (soft base joint) and high elsewhere.
fn setup() -> (
    Chain,
    vsa_kinematics::Pose,
    CartesianStiffness,
    JointStiffnessBounds,
) {
    let chain = lwr4();
    let mut data = chain.new_data();
    let x_d = *forward_kinematics(&chain, &mut data, &Q0).unwrap();
    let j = TaskSpace::SPATIAL
        .jacobian(compute_jacobian(&chain, &mut data, &Q0, JacobianFrame::WorldAligned).unwrap());
    let k =
        cartesian_stiffness(&j, &[60.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0]).unwrap();
    let bounds = JointStiffnessBounds::uniform(7, 10.0, 5000.0).unwrap();
    (chain, x_d, k, bounds)
}

/// A push along y (the soft direction) of `peak` N: 0.1 s up, 0.05 s held, 0.1 s down.
fn push(peak: f64) -> HandPush {
    HandPush {
        direction: nalgebra::Vector3::y(),
        peak,
        start: 0.0,
        ramp: 0.1,
        hold: 0.05,
    }
}

/// A controller that counts its updates and holds `q` with `k`.
struct Counting {
    hold: vsa_control::ActuatorCommand,
    period: Option<f64>,
    updates: usize,
}

impl Controller for Counting {
    fn update(
        &mut self,
        _m: &Measurement<'_>,
    ) -> vsa_control::Result<(&vsa_control::ActuatorCommand, vsa_control::CommandReport)> {
        self.updates += 1;
        Ok((&self.hold, vsa_control::CommandReport::default()))
    }

    fn period(&self) -> Option<f64> {
        self.period
    }
}

#[test]
fn the_controller_is_updated_at_its_period_and_the_observer_at_the_sample_interval() {
    let chain = lwr4();
    let p = push(2.0);
    let options = ClosedLoopOptions {
        dt: 1e-3,
        duration: 0.25,
        sample_every: 0.01,
    };
    for (period, want) in [(Some(0.005), 51), (None, 1)] {
        let mut c = Counting {
            hold: vsa_control::ActuatorCommand::hold(&Q0, &[500.0; 7]),
            period,
            updates: 0,
        };
        let mut plant = Plant::new(
            &chain,
            ActuatorParams::default(),
            Integrator::Rk4,
            &Q0,
            &[500.0; 7],
        )
        .unwrap();
        plant.set_gravity(nalgebra::Vector3::zeros());
        let mut times = Vec::new();
        let r = simulate(&mut plant, &mut c, &p, &options, |s| {
            assert_eq!(s.wrench, p.wrench(s.time));
            times.push(s.time);
        })
        .unwrap();
        assert_eq!(
            (r.steps, r.updates, c.updates),
            (250, want, want),
            "{period:?}"
        );
        assert_eq!(times.len(), 26);
        assert!((times[25] - 0.25).abs() < 1e-12 && times[1] > 0.0099);
        assert!((plant.state().time - 0.25).abs() < 1e-9);
    }
}

/// The energy balance of a run: the work of the wrench on the tool is what the link damping dissipated plus
/// what the plant stored (`Plant::energy`: kinetic and spring energy; gravity off, and eq. 13 holds the motors
/// still, so they do no work).
#[test]
fn the_work_of_a_push_is_the_damping_loss_plus_the_energy_stored() {
    let (chain, x_d, k, bounds) = setup();
    let opts = JointStiffnessOptions::default();
    let mut c = JointStiffnessController::new(&chain, &x_d, &k, bounds, &Q0, &opts).unwrap();
    let params = ActuatorParams {
        link_damping: 10.0,
        ..ActuatorParams::default()
    };
    let (cmd, _) = c
        .update(&Measurement {
            q: &Q0,
            qd: &[0.0; 7],
        })
        .unwrap();
    let k0 = cmd.stiffness.clone();
    let mut plant = Plant::new(&chain, params, Integrator::Rk4, &Q0, &k0).unwrap();
    plant.set_gravity(nalgebra::Vector3::zeros());
    let e0 = plant.energy().unwrap();
    let p = push(10.0);
    let options = ClosedLoopOptions {
        duration: p.end() + 0.3,
        ..ClosedLoopOptions::default()
    };
    let mut largest = 0.0f64;
    let r = simulate(&mut plant, &mut c, &p, &options, |s| {
        largest = largest.max((s.tool.translation.vector - x_d.translation.vector).norm());
    })
    .unwrap();
    let stored = plant.energy().unwrap() - e0;
    assert!(largest > 1e-3, "the push moved the tool {largest} m");
    assert!(r.peak_work > 0.0 && r.dissipated > 0.0, "{r:?}");
    assert!(
        (r.net_work - r.dissipated - stored).abs() < 0.01 * r.peak_work,
        "{r:?}, stored {stored}"
    );
}

#[test]
fn bad_closed_loop_options_are_errors() {
    let chain = lwr4();
    let mut plant = Plant::new(
        &chain,
        ActuatorParams::default(),
        Integrator::Rk4,
        &Q0,
        &[500.0; 7],
    )
    .unwrap();
    let mut c = Counting {
        hold: vsa_control::ActuatorCommand::hold(&Q0, &[500.0; 7]),
        period: None,
        updates: 0,
    };
    let base = ClosedLoopOptions::default();
    for o in [
        ClosedLoopOptions { dt: 0.0, ..base },
        ClosedLoopOptions {
            dt: f64::NAN,
            ..base
        },
        ClosedLoopOptions {
            duration: -1.0,
            ..base
        },
        ClosedLoopOptions {
            sample_every: f64::INFINITY,
            ..base
        },
    ] {
        let e = simulate(&mut plant, &mut c, &push(1.0), &o, |_| {}).unwrap_err();
        assert!(e.to_string().contains("invalid plant parameter"), "{e}");
    }
    assert_eq!(c.updates, 0, "nothing ran");
}

/// The torque the plant applies under a two-layer command is the sum of the controller's terms: term 2 is
/// the physical spring `K_J (q_C - q)` (motor at `q_C`), term 1 the constant `J^T K_C dx_C`, term 3 the
/// software stiffness `dq_J^T dJ^T/dq K_C dx_C` (here from central differences of `J`), minus the link
/// damping. Checked on the plant's reported torques and on one Euler step of its dynamics.
#[test]
fn two_layer_terms_reach_the_plant() {
    let (chain, x_d, k, bounds) = setup();
    let mut c =
        TwoLayerController::new(&chain, &x_d, &k, bounds, &TwoLayerOptions::default()).unwrap();
    let mut q_c = Q0;
    q_c[0] += 0.15;
    q_c[3] -= 0.1;
    q_c[5] += 0.05;
    let zero = [0.0; 7];
    let (cmd, _) = c.update(&Measurement { q: &q_c, qd: &zero }).unwrap();
    let cmd = cmd.clone();
    // The links have moved on from q_C since the measurement.
    let q: Vec<f64> = q_c
        .iter()
        .enumerate()
        .map(|(i, v)| v - 0.01 * (1.0 + i as f64).cos())
        .collect();
    let dq_j: Vec<f64> = (0..7).map(|i| q_c[i] - q[i]).collect();
    let p = ActuatorParams::default();
    let mut plant = Plant::new(
        &chain,
        p,
        Integrator::SemiImplicitEuler,
        &q_c,
        &cmd.stiffness,
    )
    .unwrap();
    plant.set_gravity(nalgebra::Vector3::zeros());
    let state = PlantState {
        time: 0.0,
        q: q.clone(),
        qd: vec![0.05; 7],
        theta: q_c.to_vec(),
        theta_d: vec![0.0; 7],
        k: cmd.stiffness.clone(),
    };
    plant.set_state(state.clone()).unwrap();
    plant.set_command(&cmd).unwrap();

    // Independent terms at q_C.
    let mut data = chain.new_data();
    let jac = |data: &mut vsa_kinematics::KinematicsData, q: &[f64]| {
        compute_jacobian(&chain, data, q, JacobianFrame::WorldAligned)
            .unwrap()
            .clone()
    };
    let j = jac(&mut data, &q_c);
    let dx = pose_error(&x_d, data.tool_pose());
    let w = k.matrix() * nalgebra::DVector::from_column_slice(dx.as_slice());
    let h = 1e-6;
    let mut term3 = [0.0; 7];
    for (l, dql) in dq_j.iter().enumerate() {
        let (mut qp, mut qm) = (q_c, q_c);
        qp[l] += h;
        qm[l] -= h;
        let dj = (jac(&mut data, &qp) - jac(&mut data, &qm)) / (2.0 * h);
        for (i, t) in term3.iter_mut().enumerate() {
            *t += dql * dj.column(i).dot(&w);
        }
    }
    let mut want = [0.0; 7];
    for i in 0..7 {
        let term1 = j.column(i).dot(&w);
        let term2 = cmd.stiffness[i] * dq_j[i];
        want[i] = term1 + term2 + term3[i] - p.link_damping * state.qd[i];
    }
    assert!(
        term3.iter().any(|t| t.abs() > 1e-3),
        "term 3 is not negligible here: {term3:?}"
    );
    let applied = plant.applied_torques();
    for i in 0..7 {
        assert!(
            (applied[i] - want[i]).abs() < 1e-6 * (1.0 + want[i].abs()),
            "joint {i}: {} vs {}",
            applied[i],
            want[i]
        );
    }
    // The dynamics use exactly that torque.
    let dt = 1e-4;
    plant.step(dt).unwrap();
    let mut dd = DynamicsData::new(&chain);
    dd.gravity = nalgebra::Vector3::zeros();
    let qdd = forward_dynamics(&chain, &mut dd, &q, &state.qd, &want).unwrap();
    for i in 0..7 {
        let got = (plant.state().qd[i] - state.qd[i]) / dt;
        assert!(
            (got - qdd[i]).abs() < 1e-5 * (1.0 + qdd[i].abs()),
            "joint {i}: qdd {got} vs {}",
            qdd[i]
        );
    }
}
