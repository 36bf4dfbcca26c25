//! The articulated-body algorithm: agreement with the joint-space route (CRBA mass matrix, RNEA
//! nonlinear effects, a Cholesky solve of `M qdd = tau - h`) on random states of the robot fixtures and of
//! random chains with revolute and prismatic joints; the tool wrench; Pinocchio 4.1's `aba` on stored values
//! (`fixtures/reference/aba.json`, written by `fixtures/reference/generate_pinocchio_aba.py`); bad input.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use nalgebra::{DMatrix, DVector, Matrix3, Vector3, Vector6};
use proptest::prelude::*;
use serde::Deserialize;
use vsa_kinematics::{
    AbaData, Chain, ChainBuilder, DynamicsData, JacobianFrame, JointKind, JointLimits,
    KinematicsError, SpatialInertia, aba, aba_with_tool_wrench, compute_jacobian, crba,
    forward_dynamics_with_tool_wrench, nonlinear_effects, pose_from_xyz_rpy, rotation_from_rpy,
};

/// `qdd` from `M qdd = tau - h` (nalgebra's Cholesky, independent of the crate's own solve) and the scale
/// of the right-hand side, `max(1, |tau|_inf, |h|_inf)`.
fn joint_space_solve(chain: &Chain, q: &[f64], qd: &[f64], tau: &[f64]) -> (DVector<f64>, f64) {
    let mut data = DynamicsData::new(chain);
    let m: DMatrix<f64> = crba(chain, &mut data, q).unwrap().clone();
    let h = DVector::from_column_slice(nonlinear_effects(chain, &mut data, q, qd).unwrap());
    let rhs = DVector::from_column_slice(tau) - &h;
    let scale = tau
        .iter()
        .chain(h.iter())
        .fold(1.0f64, |a, x| a.max(x.abs()));
    (
        m.cholesky().expect("M positive definite").solve(&rhs),
        scale,
    )
}

/// ABA against the joint-space solve: returns the backward error of the ABA accelerations in
/// `M qdd = tau - h` (the residual relative to the largest term of the equation), their difference from the
/// Cholesky solution relative to the largest acceleration, and the tolerance for that difference:
/// `max(1e-12, 8 eps cond(M))`. Two backward-stable solutions of one system differ by up to about
/// `eps cond(M)`; the LWR4 on its heavy prismatic base has `cond(M)` about 5.6e4 and differences up to
/// 1.4e-11 (1.1 `eps cond`), every other chain tested stays below 1e-12.
fn check_against_joint_space(chain: &Chain, q: &[f64], qd: &[f64], tau: &[f64]) -> (f64, f64, f64) {
    let mut data = AbaData::new(chain);
    let qdd = DVector::from_column_slice(aba(chain, &mut data, q, qd, tau).unwrap());
    let (reference, scale) = joint_space_solve(chain, q, qd, tau);
    let mut dyn_data = DynamicsData::new(chain);
    let m = crba(chain, &mut dyn_data, q).unwrap().clone();
    let h = DVector::from_column_slice(nonlinear_effects(chain, &mut dyn_data, q, qd).unwrap());
    // Backward error: the residual relative to the size of the terms of the equation.
    let scale = scale.max(m.amax() * qdd.amax());
    let residual = (&m * &qdd + h - DVector::from_column_slice(tau)).amax() / scale;
    let qscale = reference.amax().max(1.0);
    let diff = (&qdd - &reference).amax() / qscale;
    (residual, diff, tolerance(&m))
}

/// `max(1e-12, 8 eps cond(M))`, the tolerance for two solutions of `M qdd = b` (see above).
fn tolerance(m: &DMatrix<f64>) -> f64 {
    let sv = m.clone().singular_values();
    1e-12f64.max(8.0 * f64::EPSILON * sv.max() / sv.min())
}

fn state(chain: &Chain, u: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = chain.dof();
    let q = common::config_from_unit(chain, &u[..n]);
    let qd: Vec<f64> = u[n..2 * n].iter().map(|x| 4.0 * x - 2.0).collect();
    let tau: Vec<f64> = u[2 * n..3 * n].iter().map(|x| 60.0 * x - 30.0).collect();
    (q, qd, tau)
}

/// A chain of `kinds.len()` joints built from unit-interval numbers (20 per joint): random origins, axes
/// (not aligned with the frame axes, so the general geometry paths run), masses, centres of mass and
/// inertias.
fn random_chain(kinds: &[JointKind], u: &[f64]) -> Chain {
    let mut b = ChainBuilder::new("random");
    for (i, (kind, p)) in kinds.iter().zip(u.chunks(20)).enumerate() {
        let origin = pose_from_xyz_rpy(
            [p[0] - 0.5, p[1] - 0.5, 0.4 * p[2]],
            [6.0 * p[3] - 3.0, 3.0 * p[4] - 1.5, 6.0 * p[5] - 3.0],
        );
        let axis = Vector3::new(p[6] - 0.5, p[7] - 0.5, p[8] + 0.2);
        let limits = match kind {
            JointKind::Prismatic => JointLimits::new(-0.5, 0.5),
            _ => JointLimits::symmetric(3.0),
        };
        let r = rotation_from_rpy([6.0 * p[15], 3.0 * p[16], 6.0 * p[17]]);
        let principal = Matrix3::from_diagonal(&Vector3::new(
            0.01 + 0.2 * p[12],
            0.01 + 0.2 * p[13],
            0.01 + 0.2 * p[14],
        ));
        let inertia = SpatialInertia {
            mass: 0.3 + 5.0 * p[9],
            com: Vector3::new(p[10] - 0.5, p[11] - 0.5, 0.3 * p[18]),
            inertia: r.matrix() * principal * r.matrix().transpose(),
        };
        b = b
            .joint(format!("j{i}"), *kind, origin, axis, limits)
            .inertia(inertia);
    }
    b.build().unwrap()
}

const ROBOTS: [&str; 5] = ["planar2", "lwr4", "panda", "ur5", "lwr4_on_base"];

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// The fixtures: 2, 7 (LWR4, Panda), 6 and 10 DoF (the LWR4 on a two-axis prismatic base).
    #[test]
    fn aba_equals_crba_cholesky_on_fixtures(u in prop::collection::vec(0.0f64..1.0, 30), which in 0usize..5) {
        let chain = common::robot(ROBOTS[which]);
        let (q, qd, tau) = state(&chain, &u);
        let (residual, diff, tol) = check_against_joint_space(&chain, &q, &qd, &tau);
        prop_assert!(residual <= 1e-12, "{}: residual {residual:e}", ROBOTS[which]);
        prop_assert!(diff <= tol, "{}: qdd differs by {diff:e} (tolerance {tol:e})", ROBOTS[which]);
    }

    /// Random chains of 1 to 8 joints, each revolute or prismatic.
    #[test]
    fn aba_equals_crba_cholesky_on_random_chains(
        prismatic in prop::collection::vec(any::<bool>(), 1..=8),
        u in prop::collection::vec(0.0f64..1.0, 8 * 20),
        s in prop::collection::vec(0.0f64..1.0, 24),
    ) {
        let kinds: Vec<JointKind> = prismatic
            .iter()
            .map(|p| if *p { JointKind::Prismatic } else { JointKind::Revolute })
            .collect();
        let chain = random_chain(&kinds, &u);
        let n = chain.dof();
        let (q, qd, tau) = state(&chain, &[&s[..n], &s[8..8 + n], &s[16..16 + n]].concat());
        let (residual, diff, tol) = check_against_joint_space(&chain, &q, &qd, &tau);
        prop_assert!(residual <= 1e-12, "{kinds:?}: residual {residual:e}");
        prop_assert!(diff <= tol, "{kinds:?}: qdd differs by {diff:e} (tolerance {tol:e})");
    }

    /// The tool wrench: the same accelerations as the joint-space route with `tau + J^T w`.
    #[test]
    fn aba_tool_wrench_equals_joint_space(
        u in prop::collection::vec(0.0f64..1.0, 30),
        w in prop::collection::vec(-50.0f64..50.0, 6),
        which in 0usize..5,
    ) {
        let chain = common::robot(ROBOTS[which]);
        let n = chain.dof();
        let (q, qd, tau) = state(&chain, &u);
        let wrench = Vector6::from_column_slice(&w);
        let mut data = AbaData::new(&chain);
        let got = aba_with_tool_wrench(&chain, &mut data, &q, &qd, &tau, &wrench).unwrap().to_vec();
        let mut kin = chain.new_data();
        let j = compute_jacobian(&chain, &mut kin, &q, JacobianFrame::WorldAligned).unwrap().clone();
        let jtw = j.transpose() * wrench;
        let tau_full: Vec<f64> = (0..n).map(|i| tau[i] + jtw[i]).collect();
        let (reference, _) = joint_space_solve(&chain, &q, &qd, &tau_full);
        let mut dyn_data = DynamicsData::new(&chain);
        let crate_route = forward_dynamics_with_tool_wrench(&chain, &mut dyn_data, &q, &qd, &tau, &wrench)
            .unwrap()
            .to_vec();
        let tol = reference.amax().max(1.0) * tolerance(crba(&chain, &mut dyn_data, &q).unwrap());
        for i in 0..n {
            prop_assert!((got[i] - reference[i]).abs() <= tol, "joint {i}: {} vs {}", got[i], reference[i]);
            prop_assert!((got[i] - crate_route[i]).abs() <= tol, "joint {i}");
        }
    }
}

#[derive(Deserialize)]
struct PinCase {
    q: Vec<f64>,
    qdot: Vec<f64>,
    tau: Vec<f64>,
    qddot: Vec<f64>,
    tool_wrench: Vec<f64>,
    qddot_tool_wrench: Vec<f64>,
}

#[derive(Deserialize)]
struct PinRobot {
    joint_names: Vec<String>,
    cases: Vec<PinCase>,
}

#[derive(Deserialize)]
struct PinReference {
    pinocchio_version: String,
    robots: std::collections::BTreeMap<String, PinRobot>,
}

#[test]
fn aba_matches_pinocchio() {
    let text = std::fs::read_to_string(common::fixture("reference/aba.json")).unwrap();
    let r: PinReference = serde_json::from_str(&text).unwrap();
    assert_eq!(r.robots.len(), ROBOTS.len());
    for (name, robot) in &r.robots {
        let chain = common::robot(name);
        assert_eq!(
            chain.joint_names(),
            robot.joint_names,
            "{name}: joint order"
        );
        let mut data = AbaData::new(&chain);
        let mut worst = 0.0f64;
        for c in &robot.cases {
            let wrench = Vector6::from_column_slice(&c.tool_wrench);
            let plain = aba(&chain, &mut data, &c.q, &c.qdot, &c.tau)
                .unwrap()
                .to_vec();
            let scale = c.qddot.iter().fold(1.0f64, |a, x| a.max(x.abs()));
            for (a, b) in plain.iter().zip(&c.qddot) {
                worst = worst.max((a - b).abs() / scale);
            }
            let pushed = aba_with_tool_wrench(&chain, &mut data, &c.q, &c.qdot, &c.tau, &wrench)
                .unwrap()
                .to_vec();
            let scale = c
                .qddot_tool_wrench
                .iter()
                .fold(1.0f64, |a, x| a.max(x.abs()));
            for (a, b) in pushed.iter().zip(&c.qddot_tool_wrench) {
                worst = worst.max((a - b).abs() / scale);
            }
        }
        println!(
            "{name}: largest relative difference to Pinocchio {} aba: {worst:.1e}",
            r.pinocchio_version
        );
        assert!(worst < 1e-10, "{name}: {worst:e}");
    }
}

#[test]
fn gravity_field_is_used() {
    let chain = common::robot("lwr4");
    let q = [0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0];
    let zero = [0.0; 7];
    let mut data = AbaData::new(&chain);
    let with_gravity = aba(&chain, &mut data, &q, &zero, &zero).unwrap().to_vec();
    data.gravity = Vector3::zeros();
    let without = aba(&chain, &mut data, &q, &zero, &zero).unwrap().to_vec();
    // At rest with no torque: falling under gravity, nothing without it.
    assert!(
        with_gravity.iter().any(|x| x.abs() > 1e-2),
        "{with_gravity:?}"
    );
    assert!(without.iter().all(|x| x.abs() < 1e-14), "{without:?}");
    // A tilted gravity gives what the joint-space route gives with the same field.
    let g = Vector3::new(1.0, -2.0, -9.0);
    data.gravity = g;
    let mut dyn_data = DynamicsData::new(&chain);
    dyn_data.gravity = g;
    let tilted = aba(&chain, &mut data, &q, &zero, &zero).unwrap().to_vec();
    let reference =
        vsa_kinematics::forward_dynamics(&chain, &mut dyn_data, &q, &zero, &zero).unwrap();
    for (a, b) in tilted.iter().zip(reference) {
        assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{a} vs {b}");
    }
    assert_eq!(data.joint_accelerations(), &tilted[..]);
    assert!(data.kinematics().joint_frame(6).is_some());
}

#[test]
fn bad_input_is_an_error() {
    let chain = common::robot("lwr4");
    let mut data = AbaData::new(&chain);
    let q = [0.1; 7];
    assert!(matches!(
        aba(&chain, &mut data, &q, &[0.0; 6], &[0.0; 7]),
        Err(KinematicsError::DimensionMismatch { what: "qd", .. })
    ));
    assert!(matches!(
        aba(
            &chain,
            &mut data,
            &q,
            &[0.0; 7],
            &[0.0, 0.0, f64::INFINITY, 0.0, 0.0, 0.0, 0.0]
        ),
        Err(KinematicsError::NonFinite {
            what: "tau",
            index: 2,
            ..
        })
    ));
    let bad = Vector6::new(0.0, 0.0, 0.0, f64::NAN, 0.0, 0.0);
    assert!(matches!(
        aba_with_tool_wrench(&chain, &mut data, &q, &[0.0; 7], &[0.0; 7], &bad),
        Err(KinematicsError::NonFinite {
            what: "tool wrench",
            index: 3,
            ..
        })
    ));
    // A data made for another chain.
    let other = common::robot("ur5");
    match aba(&other, &mut data, &[0.0; 6], &[0.0; 6], &[0.0; 6]) {
        Err(KinematicsError::DimensionMismatch { what, .. }) => assert!(what.contains("AbaData")),
        other => panic!("{other:?}"),
    }
    // A last joint that moves no mass: reported by name instead of returning NaN.
    let massless = ChainBuilder::new("massless")
        .continuous("j1", vsa_kinematics::Pose::identity(), Vector3::z())
        .build()
        .unwrap();
    let mut d2 = AbaData::new(&massless);
    match aba(&massless, &mut d2, &[0.0], &[0.0], &[1.0]) {
        Err(KinematicsError::MassMatrixNotPositiveDefinite { joint }) => assert_eq!(joint, "j1"),
        other => panic!("{other:?}"),
    }
}
