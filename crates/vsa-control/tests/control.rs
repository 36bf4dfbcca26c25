//! The controllers of section V on the simulated VSA robot: small-force accuracy, the large-deflection
//! advantage of the two-layer controller, conservativeness in the quasi-static limit, and bad input.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use vsa_control::experiment::{ControllerKind, PushOptions, loop_experiment, push_experiment};
use vsa_control::{JointStiffnessController, JointStiffnessMode, Measurement, TwoLayerController};
use vsa_kinematics::{
    Chain, JacobianFrame, TaskSpace, compute_jacobian, forward_kinematics, pose_error,
};
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, cartesian_stiffness};

const Q0: [f64; 7] = [0.0, 0.6, 0.0, -1.6, 0.0, 0.9, 0.0];

/// The LWR4 fixture, its pose at Q0 and a stiffness low along y (soft base joint) and high elsewhere.
fn setup() -> (
    Chain,
    vsa_kinematics::Pose,
    CartesianStiffness,
    JointStiffnessBounds,
) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    let chain = Chain::from_urdf_file(path, None, "lwr_flange").unwrap();
    let mut data = chain.new_data();
    let x_d = *forward_kinematics(&chain, &mut data, &Q0).unwrap();
    let j = TaskSpace::SPATIAL
        .jacobian(compute_jacobian(&chain, &mut data, &Q0, JacobianFrame::WorldAligned).unwrap());
    let k =
        cartesian_stiffness(&j, &[60.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0]).unwrap();
    let bounds = JointStiffnessBounds::uniform(7, 10.0, 5000.0).unwrap();
    (chain, x_d, k, bounds)
}

fn options(peak: f64, ramp: f64, directions: usize) -> PushOptions {
    PushOptions {
        directions,
        peak_force: peak,
        ramp,
        hold: 1.0,
        params: vsa_plant::ActuatorParams {
            link_damping: 10.0,
            ..Default::default()
        },
        ..PushOptions::default()
    }
}

#[test]
fn small_forces_match_the_ideal_compliance_within_one_percent() {
    let (chain, x_d, k, bounds) = setup();
    let r = push_experiment(&chain, &x_d, &k, &bounds, &Q0, &options(0.5, 1.0, 4)).unwrap();
    assert_eq!(r.traces.len(), 8);
    for t in &r.traces {
        let e = t.peak_error();
        println!(
            "{} {:>5.0} deg: {:.3} %",
            t.controller.name(),
            t.direction_deg,
            100.0 * e
        );
        assert!(
            e < 0.01,
            "{} at {} deg: {e}",
            t.controller.name(),
            t.direction_deg
        );
        assert_eq!(t.saturated, 0);
    }
}

#[test]
fn two_layer_keeps_the_stiffness_for_large_deflections_where_eq13_drifts() {
    let (chain, x_d, k, bounds) = setup();
    let mut o = options(15.0, 3.0, 8);
    o.directions = 8;
    let r = push_experiment(&chain, &x_d, &k, &bounds, &Q0, &o).unwrap();
    for d in [1usize, 2] {
        // 45 and 90 degrees: the soft direction, deflections of several centimetres.
        let eq13 = &r.traces[d];
        let two = &r.traces[8 + d];
        assert_eq!(eq13.controller, ControllerKind::JointStiffness);
        assert_eq!(two.controller, ControllerKind::TwoLayer);
        let i = two.peak_index();
        let defl = (two.displacement[i][0].powi(2) + two.displacement[i][1].powi(2)).sqrt();
        println!(
            "{} deg: deflection {:.1} mm, error eq13 {:.2} %, two-layer {:.3} %",
            two.direction_deg,
            1e3 * defl,
            100.0 * eq13.peak_error(),
            100.0 * two.peak_error()
        );
        assert!(defl > 0.03, "deflection {defl} m is not large");
        assert!(
            eq13.peak_error() > 0.05,
            "eq13 should drift: {}",
            eq13.peak_error()
        );
        assert!(two.peak_error() < 0.2 * eq13.peak_error());
        assert!(two.peak_error() < 0.005);
    }
}

#[test]
fn two_layer_is_conservative_in_the_quasi_static_limit() {
    let (chain, x_d, k, bounds) = setup();
    let residual = |ramp: f64| {
        let t = loop_experiment(
            &chain,
            &x_d,
            &k,
            &bounds,
            &Q0,
            0.0,
            90.0,
            &options(15.0, ramp, 1),
        )
        .unwrap();
        let r: Vec<(f64, f64)> = t
            .iter()
            .map(|t| (t.net_work - t.dissipated, t.peak_work))
            .collect();
        r
    };
    let fast = residual(1.0);
    let slow = residual(4.0);
    println!("ramp 1 s: {fast:?}; ramp 4 s: {slow:?}");
    // Eq. (13) is a potential field: all work but the damping losses comes back.
    assert!(fast[0].0.abs() < 1e-3 * fast[0].1);
    // The two-layer controller absorbs (never generates) energy, and the absorbed part vanishes with the
    // speed of the loop: it is the motor servo's lag behind the moving spring equilibrium (a damping).
    assert!(fast[1].0 >= 0.0 && slow[1].0 >= 0.0);
    assert!(
        slow[1].0 < 0.4 * fast[1].0,
        "fast {} slow {}",
        fast[1].0,
        slow[1].0
    );
}

#[test]
fn two_layer_update_terms() {
    let (chain, x_d, k, bounds) = setup();
    let mut c = TwoLayerController::new(
        &chain,
        &x_d,
        &k,
        bounds.clone(),
        JointStiffnessMode::Optimised,
        3e-3,
        false,
    )
    .unwrap();
    let zero = [0.0; 7];
    // At the desired pose: no software torque, equilibrium = q, stiffness = the design.
    let (cmd, rep) = c.update(&Measurement { q: &Q0, qd: &zero }).unwrap();
    assert_eq!(rep.stiffness_saturated, 0);
    assert!(
        cmd.torque.iter().all(|t| t.abs() < 1e-9),
        "{:?}",
        cmd.torque
    );
    assert!(cmd.coupling.iter().all(|t| t.abs() < 1e-9));
    assert!(
        (cmd.stiffness[0] - 60.0).abs() < 1e-3 && (cmd.stiffness[3] - 2000.0).abs() < 1e-1,
        "{:?}",
        cmd.stiffness
    );
    // Displaced: term 1 = J^T(q_C) K dx_C with a proper rotation error.
    let mut q = Q0;
    q[0] += 0.2;
    q[3] -= 0.1;
    let (cmd, _) = c.update(&Measurement { q: &q, qd: &zero }).unwrap();
    let mut data = chain.new_data();
    let j = compute_jacobian(&chain, &mut data, &q, JacobianFrame::WorldAligned)
        .unwrap()
        .clone();
    let dx = pose_error(&x_d, data.tool_pose());
    let km = k.matrix();
    for i in 0..7 {
        let expect: f64 = (0..6)
            .map(|r| j[(r, i)] * (0..6).map(|c| km[(r, c)] * dx[c]).sum::<f64>())
            .sum();
        assert!((cmd.torque[i] - expect).abs() < 1e-9 * (1.0 + expect.abs()));
    }
    assert!(
        cmd.coupling.iter().any(|t| t.abs() > 1e-6),
        "term 3 is active away from x_d"
    );
    assert_eq!(cmd.equilibrium, q.to_vec());
}

#[test]
fn bad_input_errors_and_saturation_flags() {
    let (chain, x_d, k, bounds) = setup();
    let mut c = TwoLayerController::new(
        &chain,
        &x_d,
        &k,
        bounds.clone(),
        JointStiffnessMode::DiagonalOfJtKJ,
        3e-3,
        true,
    )
    .unwrap();
    let zero = [0.0; 7];
    let mut q = Q0;
    q[2] = f64::NAN;
    assert!(c.update(&Measurement { q: &q, qd: &zero }).is_err());
    assert!(
        c.update(&Measurement {
            q: &Q0[..6],
            qd: &zero
        })
        .is_err()
    );
    let inf = [f64::INFINITY; 7];
    assert!(c.update(&Measurement { q: &Q0, qd: &inf }).is_err());
    for period in [0.0, -1e-3, f64::NAN, 1.0] {
        assert!(
            TwoLayerController::new(
                &chain,
                &x_d,
                &k,
                bounds.clone(),
                JointStiffnessMode::Optimised,
                period,
                false
            )
            .is_err()
        );
    }
    // diag(J^T K J) above the actuator range: clamped and flagged, never NaN.
    let stiff = CartesianStiffness::new(k.matrix() * 100.0).unwrap();
    let mut c = TwoLayerController::new(
        &chain,
        &x_d,
        &stiff,
        bounds.clone(),
        JointStiffnessMode::DiagonalOfJtKJ,
        3e-3,
        true,
    )
    .unwrap();
    let (cmd, rep) = c.update(&Measurement { q: &Q0, qd: &zero }).unwrap();
    assert!(rep.stiffness_saturated > 0);
    assert!(
        cmd.stiffness
            .iter()
            .all(|k| k.is_finite() && *k <= 5000.0 && *k >= 10.0)
    );
    let e = JointStiffnessController::new(
        &chain,
        &x_d,
        &k,
        JointStiffnessBounds::uniform(6, 1.0, 2.0).unwrap(),
        JointStiffnessMode::Optimised,
        &Q0,
    );
    assert!(e.is_err());
    let mut far = x_d;
    far.translation.vector *= 5.0;
    assert!(
        JointStiffnessController::new(
            &chain,
            &far,
            &k,
            bounds.clone(),
            JointStiffnessMode::Optimised,
            &Q0
        )
        .is_err()
    );
    assert!(
        push_experiment(
            &chain,
            &x_d,
            &k,
            &bounds,
            &Q0,
            &PushOptions {
                directions: 0,
                ..Default::default()
            }
        )
        .is_err()
    );
    assert!(
        push_experiment(
            &chain,
            &x_d,
            &k,
            &bounds,
            &Q0,
            &PushOptions {
                dt: -1.0,
                ..Default::default()
            }
        )
        .is_err()
    );
}

/// The torque the plant applies under a two-layer command is the sum of the controller's terms: term 2 is
/// the physical spring `K_J (q_C - q)` (motor at `q_C`), term 1 the constant `J^T K_C dx_C`, term 3 the
/// software stiffness `dq_J^T dJ^T/dq K_C dx_C` (here from central differences of `J`), minus the link
/// damping. Checked on the plant's reported torques and on one Euler step of its dynamics.
#[test]
fn two_layer_terms_reach_the_plant() {
    use vsa_kinematics::{DynamicsData, forward_dynamics};
    use vsa_plant::{ActuatorParams, Integrator, Plant};
    let (chain, x_d, k, bounds) = setup();
    let mut c = TwoLayerController::new(
        &chain,
        &x_d,
        &k,
        bounds,
        JointStiffnessMode::Optimised,
        3e-3,
        false,
    )
    .unwrap();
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
    let state = vsa_plant::PlantState {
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
