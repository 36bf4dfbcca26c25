//! Rigid-body dynamics: mass matrix, gravity and nonlinear effects against Pinocchio 4.1
//! (`fixtures/reference/*.json`, written by `fixtures/reference/generate_pinocchio.py`), and the identities
//! RNEA = CRBA, C qd = nle - g, M_dot - 2 C skew-symmetric, forward dynamics inverts RNEA, energy balance.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use proptest::prelude::*;
use serde::Deserialize;
use vsa_kinematics::{
    DynamicsData, JacobianFrame, KinematicsError, compute_jacobian, coriolis_matrix, crba,
    forward_dynamics, forward_dynamics_with_tool_wrench, gravity_torques, kinetic_energy,
    nonlinear_effects, potential_energy, rnea,
};

#[derive(Deserialize)]
struct Case {
    q: Vec<f64>,
    qdot: Vec<f64>,
    mass_matrix: Vec<Vec<f64>>,
    gravity: Vec<f64>,
    nonlinear_effects: Vec<f64>,
}

#[derive(Deserialize)]
struct Reference {
    robot: String,
    cases: Vec<Case>,
}

#[test]
fn dynamics_match_pinocchio() {
    for name in ["planar2", "lwr4", "lwr4_on_base", "ur5", "panda"] {
        let text =
            std::fs::read_to_string(common::fixture(&format!("reference/{name}.json"))).unwrap();
        let r: Reference = serde_json::from_str(&text).unwrap();
        let chain = common::robot(&r.robot);
        let mut data = DynamicsData::new(&chain);
        let (mut dm, mut dg, mut dn) = (0.0f64, 0.0f64, 0.0f64);
        for c in &r.cases {
            let m = crba(&chain, &mut data, &c.q).unwrap().clone();
            let scale = m.abs().max().max(1.0);
            for (i, row) in c.mass_matrix.iter().enumerate() {
                for (j, x) in row.iter().enumerate() {
                    dm = dm.max((m[(i, j)] - x).abs() / scale);
                }
            }
            let g = gravity_torques(&chain, &mut data, &c.q).unwrap().to_vec();
            let gs = c.gravity.iter().fold(1.0f64, |a, x| a.max(x.abs()));
            for (a, b) in g.iter().zip(&c.gravity) {
                dg = dg.max((a - b).abs() / gs);
            }
            let nle = nonlinear_effects(&chain, &mut data, &c.q, &c.qdot)
                .unwrap()
                .to_vec();
            let ns = c
                .nonlinear_effects
                .iter()
                .fold(1.0f64, |a, x| a.max(x.abs()));
            for (a, b) in nle.iter().zip(&c.nonlinear_effects) {
                dn = dn.max((a - b).abs() / ns);
            }
        }
        println!("{name}: relative differences M {dm:.1e}, g {dg:.1e}, nle {dn:.1e}");
        assert!(
            dm < 1e-12 && dg < 1e-12 && dn < 1e-12,
            "{name}: M {dm:e} g {dg:e} nle {dn:e}"
        );
    }
}

fn state(chain: &vsa_kinematics::Chain, u: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = chain.dof();
    let q = common::config_from_unit(chain, &u[..n]);
    let qd: Vec<f64> = u[n..2 * n].iter().map(|x| 4.0 * x - 2.0).collect();
    let qdd: Vec<f64> = u[2 * n..3 * n].iter().map(|x| 10.0 * x - 5.0).collect();
    (q, qd, qdd)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    #[test]
    fn dynamics_identities(u in prop::collection::vec(0.0f64..1.0, 42), which in 0usize..4) {
        let name = ["lwr4", "lwr4_on_base", "ur5", "panda"][which];
        let chain = common::robot(name);
        let n = chain.dof();
        let (q, qd, qdd) = state(&chain, &u);
        let mut data = DynamicsData::new(&chain);
        let tau = rnea(&chain, &mut data, &q, &qd, &qdd).unwrap().to_vec();
        let nle = nonlinear_effects(&chain, &mut data, &q, &qd).unwrap().to_vec();
        let g = gravity_torques(&chain, &mut data, &q).unwrap().to_vec();
        let m = crba(&chain, &mut data, &q).unwrap().clone();
        let c = coriolis_matrix(&chain, &mut data, &q, &qd).unwrap().clone();
        let scale = tau.iter().chain(&nle).fold(1.0f64, |a, x| a.max(x.abs()));
        for i in 0..n {
            // RNEA and CRBA agree: tau(q, qd, qdd) - nle = M qdd; and with qd = 0: tau - g = M qdd.
            let mq: f64 = (0..n).map(|j| m[(i, j)] * qdd[j]).sum();
            prop_assert!((tau[i] - nle[i] - mq).abs() <= 1e-11 * scale, "row {i}");
            // C qd = nle - g.
            let cq: f64 = (0..n).map(|j| c[(i, j)] * qd[j]).sum();
            prop_assert!((cq - (nle[i] - g[i])).abs() <= 1e-11 * scale, "C qd row {i}");
        }
        let zero = vec![0.0; n];
        let tau0 = rnea(&chain, &mut data, &q, &zero, &qdd).unwrap().to_vec();
        for i in 0..n {
            let mq: f64 = (0..n).map(|j| m[(i, j)] * qdd[j]).sum();
            prop_assert!((tau0[i] - g[i] - mq).abs() <= 1e-11 * scale);
        }
        // M symmetric positive definite.
        prop_assert!((&m - m.transpose()).abs().max() <= 1e-14 * m.abs().max());
        prop_assert!(m.clone().cholesky().is_some());
        // M_dot - 2C is skew-symmetric, with M_dot by central differences along qd.
        let h = 1e-6;
        let qp: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + h * b).collect();
        let qm: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a - h * b).collect();
        let mp = crba(&chain, &mut data, &qp).unwrap().clone();
        let mm = crba(&chain, &mut data, &qm).unwrap().clone();
        let mdot = (mp - mm) / (2.0 * h);
        let s = &mdot - 2.0 * &c;
        let skew_err = (&s + s.transpose()).abs().max();
        prop_assert!(skew_err <= 1e-6 * mdot.abs().max().max(1.0), "M_dot - 2C not skew: {skew_err:e}");
        // Forward dynamics inverts RNEA.
        let qdd2 = forward_dynamics(&chain, &mut data, &q, &qd, &tau).unwrap().to_vec();
        for i in 0..n {
            prop_assert!((qdd2[i] - qdd[i]).abs() <= 1e-8 * (1.0 + qdd[i].abs()), "qdd {i}");
        }
        // Power balance: d/dt (T + V) = qd . tau  (central differences in time with qdd).
        let e = |data: &mut DynamicsData, t: f64| {
            let qt: Vec<f64> = (0..n).map(|i| q[i] + t * qd[i] + 0.5 * t * t * qdd[i]).collect();
            let qdt: Vec<f64> = (0..n).map(|i| qd[i] + t * qdd[i]).collect();
            kinetic_energy(&chain, data, &qt, &qdt).unwrap() + potential_energy(&chain, data, &qt).unwrap()
        };
        let de = (e(&mut data, h) - e(&mut data, -h)) / (2.0 * h);
        let power: f64 = qd.iter().zip(&tau).map(|(a, b)| a * b).sum();
        prop_assert!((de - power).abs() <= 1e-5 * (1.0 + power.abs()), "dE/dt {de} vs power {power}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// The tool-wrench forward dynamics (one kinematics pass, the wrench moved to the base origin) equals the
    /// plain forward dynamics with `tau + J^T w`, J the world-aligned tool Jacobian computed separately.
    #[test]
    fn tool_wrench_forward_dynamics_equals_jacobian_transpose(
        u in prop::collection::vec(0.0f64..1.0, 42),
        w in prop::collection::vec(-50.0f64..50.0, 6),
        which in 0usize..4,
    ) {
        let name = ["lwr4", "lwr4_on_base", "ur5", "panda"][which];
        let chain = common::robot(name);
        let n = chain.dof();
        let (q, qd, qdd) = state(&chain, &u);
        let mut data = DynamicsData::new(&chain);
        let tau: Vec<f64> = qdd.iter().map(|x| 3.0 * x).collect();
        let wrench = nalgebra::Vector6::from_column_slice(&w);
        let mut kin = chain.new_data();
        let j = compute_jacobian(&chain, &mut kin, &q, JacobianFrame::WorldAligned).unwrap().clone();
        let jtw = j.transpose() * wrench;
        let tau_full: Vec<f64> = (0..n).map(|i| tau[i] + jtw[i]).collect();
        let reference = forward_dynamics(&chain, &mut data, &q, &qd, &tau_full).unwrap().to_vec();
        let got = forward_dynamics_with_tool_wrench(&chain, &mut data, &q, &qd, &tau, &wrench)
            .unwrap()
            .to_vec();
        for i in 0..n {
            prop_assert!(
                (got[i] - reference[i]).abs() <= 1e-9 * (1.0 + reference[i].abs()),
                "{name} joint {i}: {} vs {}", got[i], reference[i]
            );
        }
    }
}

#[test]
fn bad_input_is_an_error() {
    let chain = common::robot("lwr4");
    let mut data = DynamicsData::new(&chain);
    let q = vec![0.1; 7];
    assert!(matches!(
        rnea(&chain, &mut data, &q, &[0.0; 6], &[0.0; 7]),
        Err(KinematicsError::DimensionMismatch { what: "qd", .. })
    ));
    assert!(matches!(
        crba(&chain, &mut data, &[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]),
        Err(KinematicsError::NonFinite {
            what: "q",
            index: 1,
            ..
        })
    ));
    let other = common::robot("ur5");
    assert!(gravity_torques(&other, &mut data, &[0.0; 6]).is_err());
    let bad = nalgebra::Vector6::new(0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0);
    assert!(matches!(
        forward_dynamics_with_tool_wrench(&chain, &mut data, &q, &[0.0; 7], &[0.0; 7], &bad),
        Err(KinematicsError::NonFinite {
            what: "tool wrench",
            index: 1,
            ..
        })
    ));
    // A chain whose last joint moves no mass: forward dynamics reports it instead of returning NaN.
    let massless = vsa_kinematics::ChainBuilder::new("massless")
        .continuous(
            "j1",
            vsa_kinematics::Pose::identity(),
            nalgebra::Vector3::z(),
        )
        .build()
        .unwrap();
    let mut d2 = DynamicsData::new(&massless);
    match forward_dynamics(&massless, &mut d2, &[0.0], &[0.0], &[1.0]) {
        Err(KinematicsError::MassMatrixNotPositiveDefinite { joint }) => assert_eq!(joint, "j1"),
        other => panic!("{other:?}"),
    }
}
