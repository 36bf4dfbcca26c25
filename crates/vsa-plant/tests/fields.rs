//! Every actuator parameter, command field, integrator and hand-push field changes the simulated motion.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::Vector3;
use vsa_kinematics::Chain;
use vsa_plant::{
    ActuatorCommand, ActuatorParams, HandPush, Integrator, Plant, PlantState, SpringModel,
};

fn lwr4() -> Chain {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    Chain::from_urdf_file(path, None, "lwr_flange").unwrap()
}

const Q0: [f64; 7] = [0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];

/// A command that exercises every part of the actuator: a stiffness step (joint 0 below `k_min`, joint 1
/// above `k_max`, the others up by a large step that hits the rate limit), a motor step, an extra torque
/// and a software stiffness.
fn command() -> ActuatorCommand {
    let mut cmd = ActuatorCommand::hold(&Q0, &[5.0, 1e6, 3000.0, 3000.0, 3000.0, 3000.0, 3000.0]);
    cmd.equilibrium[3] += 0.1;
    cmd.torque[5] = 0.4;
    cmd.coupling = (0..49)
        .map(|r| if r % 8 == 0 { 50.0 } else { 0.0 })
        .collect();
    cmd
}

/// 50 ms from a deflected, moving start under `cmd` and a tool force; the final state.
fn run(params: ActuatorParams, integ: Integrator, cmd: &ActuatorCommand) -> PlantState {
    let chain = lwr4();
    let mut plant = Plant::new(&chain, params, integ, &Q0, &[500.0; 7]).unwrap();
    let mut s = plant.state().clone();
    s.q[1] += 0.02;
    s.qd[2] = 0.3;
    s.k[1] = 4900.0; // reaches k_max within the run
    plant.set_state(s).unwrap();
    plant.set_command(cmd).unwrap();
    plant
        .set_wrench(nalgebra::Vector6::new(4.0, -2.0, 1.0, 0.0, 0.0, 0.0))
        .unwrap();
    for _ in 0..500 {
        plant.step(1e-4).unwrap();
    }
    plant.state().clone()
}

#[test]
fn every_actuator_parameter_changes_the_motion() {
    let p = ActuatorParams::default();
    let cmd = command();
    let base = run(p, Integrator::Rk4, &cmd);
    let variants = [
        ("k_min", ActuatorParams { k_min: 2.0, ..p }),
        ("k_max", ActuatorParams { k_max: 8000.0, ..p }),
        (
            "stiffness_time_constant",
            ActuatorParams {
                stiffness_time_constant: 0.1,
                ..p
            },
        ),
        (
            "stiffness_rate_limit",
            ActuatorParams {
                stiffness_rate_limit: 5000.0,
                ..p
            },
        ),
        (
            "motor_bandwidth_hz",
            ActuatorParams {
                motor_bandwidth_hz: 10.0,
                ..p
            },
        ),
        (
            "motor_damping_ratio",
            ActuatorParams {
                motor_damping_ratio: 0.5,
                ..p
            },
        ),
        (
            "link_damping",
            ActuatorParams {
                link_damping: 6.0,
                ..p
            },
        ),
        (
            "spring",
            ActuatorParams {
                spring: SpringModel::Antagonistic { a: 3.0 },
                ..p
            },
        ),
    ];
    for (name, v) in variants {
        let s = run(v, Integrator::Rk4, &cmd);
        assert_ne!(s, base, "{name} changed nothing");
    }
    // The antagonistic nonlinearity itself.
    let a3 = run(
        ActuatorParams {
            spring: SpringModel::Antagonistic { a: 3.0 },
            ..p
        },
        Integrator::Rk4,
        &cmd,
    );
    let a6 = run(
        ActuatorParams {
            spring: SpringModel::Antagonistic { a: 6.0 },
            ..p
        },
        Integrator::Rk4,
        &cmd,
    );
    assert_ne!(a3, a6, "spring a changed nothing");
}

#[test]
fn every_command_field_and_the_integrator_change_the_motion() {
    let p = ActuatorParams::default();
    let cmd = command();
    let base = run(p, Integrator::Rk4, &cmd);
    let mut c = cmd.clone();
    c.equilibrium[1] += 0.01;
    assert_ne!(run(p, Integrator::Rk4, &c), base, "equilibrium");
    let mut c = cmd.clone();
    c.stiffness[4] = 800.0;
    assert_ne!(run(p, Integrator::Rk4, &c), base, "stiffness");
    let mut c = cmd.clone();
    c.torque[2] = -0.3;
    assert_ne!(run(p, Integrator::Rk4, &c), base, "torque");
    let mut c = cmd.clone();
    c.coupling[3 * 7 + 1] = 40.0;
    assert_ne!(run(p, Integrator::Rk4, &c), base, "coupling");
    assert_ne!(
        run(p, Integrator::SemiImplicitEuler, &cmd),
        base,
        "integrator"
    );
}

/// `PlantState::time` is the one field that does not enter the dynamics: the model is time-invariant (a
/// time-varying wrench is set by the caller, see `WrenchProfile`). Every other state field does.
#[test]
fn state_fields_enter_the_dynamics_but_time_does_not() {
    let chain = lwr4();
    let cmd = command();
    let step_from = |s: PlantState| {
        let mut plant = Plant::new(
            &chain,
            ActuatorParams::default(),
            Integrator::Rk4,
            &Q0,
            &[500.0; 7],
        )
        .unwrap();
        plant.set_state(s).unwrap();
        plant.set_command(&cmd).unwrap();
        plant.step(1e-3).unwrap();
        let mut s = plant.state().clone();
        s.time = 0.0;
        s
    };
    let s0 = Plant::new(
        &chain,
        ActuatorParams::default(),
        Integrator::Rk4,
        &Q0,
        &[500.0; 7],
    )
    .unwrap()
    .state()
    .clone();
    let base = step_from(s0.clone());
    assert_eq!(
        step_from(PlantState {
            time: 7.0,
            ..s0.clone()
        }),
        base
    );
    for field in 0..5 {
        let mut s = s0.clone();
        let v = match field {
            0 => &mut s.q,
            1 => &mut s.qd,
            2 => &mut s.theta,
            3 => &mut s.theta_d,
            _ => &mut s.k,
        };
        v[3] += 0.05;
        assert_ne!(step_from(s), base, "state field {field}");
    }
}

#[test]
fn hand_push_direction_sets_the_force() {
    let push = HandPush {
        direction: Vector3::new(0.0, 0.6, 0.8),
        peak: 10.0,
        start: 0.0,
        ramp: 1.0,
        hold: 0.0,
    };
    let w = push.wrench(0.5);
    assert_eq!(
        [w[0], w[1], w[2], w[3], w[4], w[5]],
        [0.0, 3.0, 4.0, 0.0, 0.0, 0.0]
    );
}
