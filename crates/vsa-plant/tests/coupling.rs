//! The command's software stiffness `K_s (theta_cmd - q)` acts on the links at the joint rate, in both
//! integrators: one step is compared with an independent step written here from `forward_dynamics` with
//! the hand-computed torque added (at every RK4 stage), and a zero `K_s` changes nothing.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::Vector6;
use vsa_kinematics::{Chain, DynamicsData, forward_dynamics_with_tool_wrench};
use vsa_plant::{ActuatorCommand, ActuatorParams, Integrator, Plant, PlantState};

fn lwr4() -> Chain {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    Chain::from_urdf_file(path, None, "lwr_flange").unwrap()
}

const Q0: [f64; 7] = [0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];
const DT: f64 = 1e-3;

/// A state away from rest (moving links, deflected springs, moving motors).
fn start() -> PlantState {
    PlantState {
        time: 0.0,
        q: Q0.to_vec(),
        qd: (0..7).map(|i| 0.3 * (i as f64).cos()).collect(),
        theta: Q0
            .iter()
            .enumerate()
            .map(|(i, q)| q + 0.02 * (i as f64).sin())
            .collect(),
        theta_d: vec![0.1; 7],
        k: vec![700.0, 650.0, 500.0, 400.0, 300.0, 200.0, 100.0],
    }
}

/// A command whose equilibrium is away from `Q0` and a non-symmetric software stiffness.
fn command(coupling: Vec<f64>) -> ActuatorCommand {
    let mut cmd = ActuatorCommand::hold(&Q0, &[700.0, 650.0, 500.0, 400.0, 300.0, 200.0, 100.0]);
    for (i, e) in cmd.equilibrium.iter_mut().enumerate() {
        *e += 0.04 * (1.0 + i as f64).sin();
    }
    cmd.torque = vec![0.5, -0.2, 0.1, 0.0, 0.3, -0.1, 0.05];
    cmd.coupling = coupling;
    cmd
}

fn software_stiffness() -> Vec<f64> {
    (0..49)
        .map(|r| {
            let (i, l) = (r / 7, r % 7);
            if i == l {
                300.0
            } else {
                20.0 * ((i * 7 + l) as f64).sin()
            }
        })
        .collect()
}

const WRENCH: Vector6<f64> = Vector6::new(3.0, -2.0, 1.0, 0.1, 0.0, -0.2);

fn plant_step(chain: &Chain, integ: Integrator, cmd: &ActuatorCommand) -> PlantState {
    let mut plant =
        Plant::new(chain, ActuatorParams::default(), integ, &Q0, &cmd.stiffness).unwrap();
    plant.set_state(start()).unwrap();
    plant.set_command(cmd).unwrap();
    plant.set_wrench(WRENCH).unwrap();
    plant.step(DT).unwrap();
    plant.state().clone()
}

/// The state derivative written from the model equations, with the software stiffness computed by hand.
fn derivative(chain: &Chain, cmd: &ActuatorCommand, s: &PlantState) -> [Vec<f64>; 5] {
    let p = ActuatorParams::default();
    let n = 7;
    let tau: Vec<f64> = (0..n)
        .map(|i| {
            let soft: f64 = (0..n)
                .map(|l| {
                    cmd.coupling.get(i * n + l).copied().unwrap_or(0.0)
                        * (cmd.equilibrium[l] - s.q[l])
                })
                .sum();
            p.spring.torque(s.k[i], s.theta[i] - s.q[i]) - p.link_damping * s.qd[i]
                + cmd.torque[i]
                + soft
        })
        .collect();
    let mut dd = DynamicsData::new(chain);
    let qdd = forward_dynamics_with_tool_wrench(chain, &mut dd, &s.q, &s.qd, &tau, &WRENCH)
        .unwrap()
        .to_vec();
    let w = 2.0 * std::f64::consts::PI * p.motor_bandwidth_hz;
    let thdd = (0..n)
        .map(|i| {
            w * w * (cmd.equilibrium[i] - s.theta[i])
                - 2.0 * p.motor_damping_ratio * w * s.theta_d[i]
        })
        .collect();
    let kd = (0..n)
        .map(|i| {
            ((cmd.stiffness[i] - s.k[i]) / p.stiffness_time_constant)
                .clamp(-p.stiffness_rate_limit, p.stiffness_rate_limit)
        })
        .collect();
    [s.qd.clone(), qdd, s.theta_d.clone(), thdd, kd]
}

fn advance(s: &PlantState, d: &[Vec<f64>; 5], h: f64) -> PlantState {
    let add = |x: &[f64], dx: &[f64]| x.iter().zip(dx).map(|(a, b)| a + h * b).collect();
    PlantState {
        time: s.time + h,
        q: add(&s.q, &d[0]),
        qd: add(&s.qd, &d[1]),
        theta: add(&s.theta, &d[2]),
        theta_d: add(&s.theta_d, &d[3]),
        k: add(&s.k, &d[4]),
    }
}

fn reference_rk4(chain: &Chain, cmd: &ActuatorCommand) -> PlantState {
    let s = start();
    let a = derivative(chain, cmd, &s);
    let b = derivative(chain, cmd, &advance(&s, &a, 0.5 * DT));
    let c = derivative(chain, cmd, &advance(&s, &b, 0.5 * DT));
    let d = derivative(chain, cmd, &advance(&s, &c, DT));
    let comb: [Vec<f64>; 5] = std::array::from_fn(|x| {
        (0..7)
            .map(|i| (a[x][i] + 2.0 * b[x][i] + 2.0 * c[x][i] + d[x][i]) / 6.0)
            .collect()
    });
    advance(&s, &comb, DT)
}

fn reference_euler(chain: &Chain, cmd: &ActuatorCommand) -> PlantState {
    let s = start();
    let d = derivative(chain, cmd, &s);
    let qd: Vec<f64> = (0..7).map(|i| s.qd[i] + DT * d[1][i]).collect();
    let theta_d: Vec<f64> = (0..7).map(|i| s.theta_d[i] + DT * d[3][i]).collect();
    PlantState {
        time: DT,
        q: (0..7).map(|i| s.q[i] + DT * qd[i]).collect(),
        theta: (0..7).map(|i| s.theta[i] + DT * theta_d[i]).collect(),
        k: (0..7).map(|i| s.k[i] + DT * d[4][i]).collect(),
        qd,
        theta_d,
    }
}

fn max_diff(a: &PlantState, b: &PlantState) -> f64 {
    let pairs = [
        (&a.q, &b.q),
        (&a.qd, &b.qd),
        (&a.theta, &b.theta),
        (&a.theta_d, &b.theta_d),
        (&a.k, &b.k),
    ];
    pairs
        .iter()
        .flat_map(|(x, y)| x.iter().zip(y.iter()).map(|(u, v)| (u - v).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn software_stiffness_changes_one_step_by_the_hand_computed_torque() {
    let chain = lwr4();
    for (integ, reference) in [
        (
            Integrator::Rk4,
            reference_rk4 as fn(&Chain, &ActuatorCommand) -> PlantState,
        ),
        (Integrator::SemiImplicitEuler, reference_euler),
    ] {
        let coupled = command(software_stiffness());
        let got = plant_step(&chain, integ, &coupled);
        let want = reference(&chain, &coupled);
        let without = plant_step(&chain, integ, &command(Vec::new()));
        let effect = max_diff(&got, &without);
        let err = max_diff(&got, &want);
        println!(
            "{integ:?}: effect of K_s on one step {effect:.3e}, deviation from the reference {err:.3e}"
        );
        assert!(
            effect > 1e-4,
            "{integ:?}: the software stiffness must move the links ({effect:e})"
        );
        assert!(
            err < 1e-12,
            "{integ:?}: {err:e} from the hand-computed step"
        );
        // And the reference itself sees the torque: without K_s it is the uncoupled step.
        assert!(max_diff(&without, &reference(&chain, &command(Vec::new()))) < 1e-12);
    }
}

#[test]
fn zero_software_stiffness_leaves_the_step_bit_identical() {
    let chain = lwr4();
    for integ in [Integrator::Rk4, Integrator::SemiImplicitEuler] {
        let empty = plant_step(&chain, integ, &command(Vec::new()));
        let zeros = plant_step(&chain, integ, &command(vec![0.0; 49]));
        assert_eq!(empty, zeros, "{integ:?}");
    }
}

#[test]
fn applied_torques_include_the_software_stiffness() {
    let chain = lwr4();
    let cmd = command(software_stiffness());
    let mut plant = Plant::new(
        &chain,
        ActuatorParams::default(),
        Integrator::Rk4,
        &Q0,
        &cmd.stiffness,
    )
    .unwrap();
    plant.set_state(start()).unwrap();
    plant.set_command(&cmd).unwrap();
    let tau = plant.applied_torques();
    let s = start();
    let p = ActuatorParams::default();
    for i in 0..7 {
        let soft: f64 = (0..7)
            .map(|l| cmd.coupling[i * 7 + l] * (cmd.equilibrium[l] - s.q[l]))
            .sum();
        let want = p.spring.torque(s.k[i], s.theta[i] - s.q[i]) - p.link_damping * s.qd[i]
            + cmd.torque[i]
            + soft;
        assert!(
            (tau[i] - want).abs() < 1e-12 * (1.0 + want.abs()),
            "joint {i}: {} vs {want}",
            tau[i]
        );
    }
}
