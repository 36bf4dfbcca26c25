//! The simulated VSA robot: energy conservation, static equilibria, actuator dynamics and bad input.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::{Vector3, Vector6};
use vsa_kinematics::{Chain, DynamicsData, JacobianFrame, compute_jacobian, gravity_torques};
use vsa_plant::{
    ActuatorCommand, ActuatorParams, HandPush, History, Integrator, Plant, PlantError, PlantState,
    SpringModel,
};

fn lwr4() -> Chain {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    Chain::from_urdf_file(path, None, "lwr_flange").unwrap()
}

const Q0: [f64; 7] = [0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];

fn undamped() -> ActuatorParams {
    ActuatorParams {
        link_damping: 0.0,
        ..ActuatorParams::default()
    }
}

/// Energy drift of a free oscillation (no damping, motors and stiffness constant, no wrench).
fn drift(spring: SpringModel, gravity: bool) -> f64 {
    let chain = lwr4();
    let params = ActuatorParams {
        spring,
        ..undamped()
    };
    let k = [800.0, 600.0, 400.0, 300.0, 150.0, 100.0, 50.0];
    let mut plant = Plant::new(&chain, params, Integrator::Rk4, &Q0, &k).unwrap();
    if !gravity {
        plant.set_gravity(Vector3::zeros());
    }
    // Deflect the links from the (fixed) motor positions and let go.
    let mut s = plant.state().clone();
    for (i, q) in s.q.iter_mut().enumerate() {
        *q += 0.05 * (i as f64 + 1.0).sin();
    }
    plant.set_state(s).unwrap();
    let e0 = plant.energy().unwrap();
    let mut worst: f64 = 0.0;
    let mut tmax: f64 = 0.0;
    for _ in 0..10_000 {
        plant.step(1e-4).unwrap();
        let st = plant.state().clone();
        let mut dd = DynamicsData::new(&chain);
        tmax = tmax.max(vsa_kinematics::kinetic_energy(&chain, &mut dd, &st.q, &st.qd).unwrap());
        worst = worst.max((plant.energy().unwrap() - e0).abs());
    }
    assert!(tmax > 1e-3, "the arm must actually move (T_max {tmax})");
    // Relative to the energy that sloshes between kinetic and potential forms.
    worst / tmax
}

#[test]
fn energy_is_conserved_without_damping_and_input() {
    for (spring, gravity) in [
        (SpringModel::Linear, false),
        (SpringModel::Linear, true),
        (SpringModel::Antagonistic { a: 3.0 }, true),
    ] {
        let d = drift(spring, gravity);
        println!("{spring:?}, gravity {gravity}: relative energy drift over 1 s {d:.2e}");
        assert!(d <= 1e-6, "{spring:?}: drift {d:e}");
    }
}

#[test]
fn static_equilibrium_matches_the_spring_and_gravity_balance() {
    let chain = lwr4();
    let k = [2000.0, 2000.0, 1500.0, 1500.0, 800.0, 500.0, 300.0];
    // Strong link damping so that it settles within the simulated 3 s.
    let params = ActuatorParams {
        link_damping: 20.0,
        ..ActuatorParams::default()
    };
    let mut plant = Plant::new(&chain, params, Integrator::Rk4, &Q0, &k).unwrap();
    let f = Vector6::new(5.0, -3.0, 2.0, 0.0, 0.0, 0.0);
    plant.set_wrench(f).unwrap();
    for _ in 0..30_000 {
        plant.step(1e-4).unwrap();
    }
    // At rest: k (theta - q) + J^T f = g(q).
    let s = plant.state().clone();
    assert!(
        s.qd.iter().all(|v| v.abs() < 1e-4),
        "not at rest: {:?}",
        s.qd
    );
    let mut dd = DynamicsData::new(&chain);
    let g = gravity_torques(&chain, &mut dd, &s.q).unwrap().to_vec();
    let mut data = chain.new_data();
    let j = compute_jacobian(&chain, &mut data, &s.q, JacobianFrame::WorldAligned)
        .unwrap()
        .clone();
    for i in 0..7 {
        let jt: f64 = (0..6).map(|r| j[(r, i)] * f[r]).sum();
        let res = k[i] * (s.theta[i] - s.q[i]) + jt - g[i];
        assert!(res.abs() < 1e-3, "joint {i}: residual {res}");
    }
}

#[test]
fn actuators_follow_their_commands_with_limits() {
    let chain = lwr4();
    let p = ActuatorParams::default();
    let mut plant = Plant::new(&chain, p, Integrator::SemiImplicitEuler, &Q0, &[100.0; 7]).unwrap();
    let mut cmd = ActuatorCommand::hold(&Q0, &[1e6; 7]);
    cmd.equilibrium[3] += 0.1;
    let rep = plant.set_command(&cmd).unwrap();
    assert_eq!(rep.stiffness_saturated, 7, "1e6 is above k_max");
    // Rate limit: after 10 ms the stiffness rose by at most rate * t.
    for _ in 0..100 {
        plant.step(1e-4).unwrap();
    }
    let k = plant.state().k[0];
    assert!(
        k > 100.0 && k <= 100.0 + p.stiffness_rate_limit * 0.01 + 1e-6,
        "k {k}"
    );
    for _ in 0..9_900 {
        plant.step(1e-4).unwrap();
    }
    let s = plant.state();
    assert!((s.k[0] - p.k_max).abs() < 1e-6 * p.k_max, "k {}", s.k[0]);
    assert!(
        (s.theta[3] - (Q0[3] + 0.1)).abs() < 1e-6,
        "theta {}",
        s.theta[3]
    );
    assert!(s.k.iter().all(|&k| k <= p.k_max));
}

#[test]
fn hand_push_profile_and_history() {
    let push = HandPush {
        direction: Vector3::x(),
        peak: 10.0,
        start: 0.1,
        ramp: 0.2,
        hold: 0.3,
    };
    assert_eq!(push.magnitude(0.05), 0.0);
    assert!((push.magnitude(0.2) - 5.0).abs() < 1e-12);
    assert_eq!(push.magnitude(0.45), 10.0);
    assert!((push.magnitude(0.7) - 5.0).abs() < 1e-12);
    assert_eq!(push.magnitude(0.9), 0.0);
    assert!((push.end() - 0.8).abs() < 1e-12);
    let chain = lwr4();
    let mut plant = Plant::new(
        &chain,
        ActuatorParams::default(),
        Integrator::Rk4,
        &Q0,
        &[500.0; 7],
    )
    .unwrap();
    let mut h = History::default();
    for i in 0..100 {
        plant.set_wrench(push.wrench(i as f64 * 1e-3)).unwrap();
        plant.step(1e-3).unwrap();
        h.record(&mut plant).unwrap();
    }
    assert_eq!(h.time.len(), 100);
    assert!((h.time[99] - 0.1).abs() < 1e-12);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let chain = lwr4();
    let p = ActuatorParams::default();
    assert!(Plant::new(&chain, p, Integrator::Rk4, &Q0[..6], &[1.0; 7]).is_err());
    assert!(Plant::new(&chain, p, Integrator::Rk4, &Q0, &[f64::NAN; 7]).is_err());
    let bad = ActuatorParams { k_min: -1.0, ..p };
    assert!(matches!(
        Plant::new(&chain, bad, Integrator::Rk4, &Q0, &[1.0; 7]),
        Err(PlantError::InvalidParameter { name: "k_min", .. })
    ));
    let bad = ActuatorParams {
        spring: SpringModel::Antagonistic { a: 0.0 },
        ..p
    };
    assert!(Plant::new(&chain, bad, Integrator::Rk4, &Q0, &[1.0; 7]).is_err());
    let mut plant = Plant::new(&chain, p, Integrator::Rk4, &Q0, &[100.0; 7]).unwrap();
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            plant.step(dt),
            Err(PlantError::InvalidParameter { name: "dt", .. })
        ));
    }
    let mut cmd = ActuatorCommand::hold(&Q0, &[100.0; 7]);
    cmd.torque[2] = f64::NAN;
    assert!(plant.set_command(&cmd).is_err());
    assert!(
        plant
            .set_wrench(Vector6::new(f64::INFINITY, 0.0, 0.0, 0.0, 0.0, 0.0))
            .is_err()
    );
    let s = PlantState {
        q: vec![0.0; 3],
        ..plant.state().clone()
    };
    assert!(plant.set_state(s).is_err());
    // A step size far too large for the stiffness: reported as divergence, never NaN in the state.
    let mut stiff = Plant::new(
        &chain,
        ActuatorParams { k_min: 5000.0, ..p },
        Integrator::SemiImplicitEuler,
        &Q0,
        &[5000.0; 7],
    )
    .unwrap();
    let mut s = stiff.state().clone();
    s.q[6] += 0.3;
    stiff.set_state(s).unwrap();
    let mut diverged = false;
    for _ in 0..2000 {
        match stiff.step(0.05) {
            Ok(()) => {}
            Err(PlantError::Diverged { .. }) => {
                diverged = true;
                break;
            }
            Err(e) => {
                // The dynamics may also reject the blown-up state first (non-finite q).
                println!("stopped with {e}");
                diverged = true;
                break;
            }
        }
    }
    assert!(diverged);
}
