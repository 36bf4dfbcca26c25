//! Inverse kinematics round trips and the projection onto a pose.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use nalgebra::DVector;
use proptest::prelude::*;
use vsa_kinematics::{
    IkFailure, IkOptions, JacobianFrame, KinematicsError, LimitHandling, RankTolerance,
    SvdWorkspace, TaskSpace, compute_jacobian, forward_kinematics, pose_error, project_to_pose,
    solve_ik,
};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]
    #[test]
    fn ik_round_trip_from_perturbed_seed(
        u in proptest::collection::vec(0.0..1.0f64, 10),
        noise in proptest::collection::vec(-0.3..0.3f64, 10),
        which in 0usize..4,
    ) {
        let name = ["lwr4", "panda", "ur5", "lwr4_on_base"][which];
        let chain = common::robot(name);
        let n = chain.dof();
        let q_true = common::config_from_unit(&chain, &u[..n]);
        let mut data = chain.new_data();
        let target = *forward_kinematics(&chain, &mut data, &q_true).unwrap();
        let mut q: Vec<f64> = q_true.iter().zip(&noise).map(|(a, b)| a + b).collect();
        chain.clamp_to_limits(&mut q).unwrap();
        let report = solve_ik(&chain, &mut data, &target, &mut q, &IkOptions::default());
        let report = report.map_err(|e| TestCaseError::fail(format!("{name}: {e}")))?;
        let t = *forward_kinematics(&chain, &mut data, &q).unwrap();
        let e = pose_error(&target, &t);
        prop_assert!(e.fixed_rows::<3>(0).norm() <= 1e-10, "{name}: position error {:e}", e.fixed_rows::<3>(0).norm());
        prop_assert!(e.fixed_rows::<3>(3).norm() <= 1e-10, "{name}: rotation error {:e}", e.fixed_rows::<3>(3).norm());
        prop_assert!(report.position_error <= 1e-10 && report.rotation_error <= 1e-10);
        prop_assert!(chain.within_limits(&q).unwrap());
    }

    #[test]
    fn projection_after_nullspace_step_is_small_and_exact(
        u in proptest::collection::vec(0.0..1.0f64, 7),
        step in 0.005..0.05f64,
    ) {
        let chain = common::robot("lwr4");
        let q0 = common::config_from_unit(&chain, &u);
        let mut data = chain.new_data();
        let target = *forward_kinematics(&chain, &mut data, &q0).unwrap();
        let j = compute_jacobian(&chain, &mut data, &q0, JacobianFrame::WorldAligned).unwrap();
        let jt = TaskSpace::SPATIAL.jacobian(j);
        let mut ws = SvdWorkspace::new(6, 7);
        ws.decompose(&jt).unwrap();
        let nb = ws.nullspace(RankTolerance::Default);
        prop_assume!(nb.ncols() == 1);
        let opts = IkOptions::projection();
        let mut correction = |h: f64| -> Result<f64, TestCaseError> {
            let mut q: Vec<f64> = (0..7).map(|i| q0[i] + h * nb[(i, 0)]).collect();
            let before = q.clone();
            project_to_pose(&chain, &mut data, &target, &mut q, &opts)
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            let t = *forward_kinematics(&chain, &mut data, &q).unwrap();
            let e = pose_error(&target, &t);
            prop_assert!(e.fixed_rows::<3>(0).norm() <= 1e-10 && e.fixed_rows::<3>(3).norm() <= 1e-10);
            Ok((DVector::from_vec(q) - DVector::from_vec(before)).norm())
        };
        // The nullspace step changes the pose at second order only, so the correction is much smaller than
        // the step and shrinks quadratically with it.
        let c1 = correction(step)?;
        let c2 = correction(step / 2.0)?;
        prop_assert!(c1 <= step, "correction {c1} for step {step}");
        prop_assert!(c2 <= c1 / 3.0 + 1e-12, "not quadratic: {c1} at {step}, {c2} at half the step");
    }
}

#[test]
fn finger_ik_on_planar_task() {
    let chain = common::robot("planar2");
    let mut data = chain.new_data();
    let target = *forward_kinematics(&chain, &mut data, &[0.4, 1.1]).unwrap();
    let mut q = vec![0.2, 0.8];
    let opts = IkOptions {
        task: TaskSpace::PLANAR_XY,
        ..IkOptions::default()
    };
    solve_ik(&chain, &mut data, &target, &mut q, &opts).unwrap();
    assert!(
        (q[0] - 0.4).abs() < 1e-10 && (q[1] - 1.1).abs() < 1e-10,
        "{q:?}"
    );
}

#[test]
fn unreachable_pose_reports_residual() {
    let chain = common::robot("lwr4");
    let mut data = chain.new_data();
    let mut target =
        *forward_kinematics(&chain, &mut data, &[0.1, 0.2, 0.3, -0.4, 0.5, 0.6, 0.7]).unwrap();
    target.translation.vector *= 3.0; // far outside the ~1.2 m workspace
    let mut q = vec![0.1; 7];
    let err = solve_ik(&chain, &mut data, &target, &mut q, &IkOptions::default()).unwrap_err();
    match err {
        KinematicsError::IkFailed {
            position_error,
            iterations,
            ..
        } => {
            assert!(position_error > 0.5, "{position_error}");
            assert!(iterations > 0);
        }
        other => panic!("unexpected error {other}"),
    }
    assert!(q.iter().all(|x| x.is_finite()));
    assert!(chain.within_limits(&q).unwrap());
}

#[test]
fn failures_say_why_the_solver_stopped() {
    let chain = common::robot("lwr4");
    let mut data = chain.new_data();
    let q_goal = [0.1, 0.2, 0.3, -0.4, 0.5, 0.6, 0.7];
    let target = *forward_kinematics(&chain, &mut data, &q_goal).unwrap();
    // Reachable, but one step is not enough.
    let opts = IkOptions {
        max_iterations: 1,
        ..IkOptions::default()
    };
    let mut q = vec![-0.5; 7];
    match solve_ik(&chain, &mut data, &target, &mut q, &opts).unwrap_err() {
        KinematicsError::IkFailed {
            reason, iterations, ..
        } => {
            assert_eq!(reason, IkFailure::IterationLimit);
            assert_eq!(iterations, 1);
        }
        other => panic!("unexpected error {other}"),
    }
    // Unreachable: the damping saturates or the steps vanish, and the message says which.
    let mut far = target;
    far.translation.vector *= 3.0;
    let mut q = vec![0.1; 7];
    let e = solve_ik(&chain, &mut data, &far, &mut q, &IkOptions::default()).unwrap_err();
    let KinematicsError::IkFailed { reason, .. } = e else {
        panic!("unexpected error {e}");
    };
    assert!(
        matches!(reason, IkFailure::DampingSaturated | IkFailure::NoProgress),
        "{reason:?}"
    );
    assert!(e.to_string().contains(&reason.to_string()), "{e}");
}

#[test]
fn ik_respects_joint_limits_when_the_solution_is_outside() {
    // Target reached by a configuration beyond joint 4's limit: with limits enforced the solver must stay inside.
    let chain = common::robot("lwr4");
    let mut data = chain.new_data();
    let outside = [0.2, 0.5, 0.1, -2.5, 0.3, 0.4, 0.1];
    let target = *forward_kinematics(&chain, &mut data, &outside).unwrap();
    let mut q = vec![0.2, 0.5, 0.1, -1.9, 0.3, 0.4, 0.1];
    let _ = solve_ik(&chain, &mut data, &target, &mut q, &IkOptions::default());
    assert!(chain.within_limits(&q).unwrap(), "{q:?}");
    let mut q2 = vec![0.2, 0.5, 0.1, -2.3, 0.3, 0.4, 0.1];
    let opts = IkOptions {
        limits: LimitHandling::Ignore,
        ..IkOptions::default()
    };
    solve_ik(&chain, &mut data, &target, &mut q2, &opts).unwrap();
}

#[test]
fn ik_rejects_bad_options_and_seeds() {
    let chain = common::robot("lwr4");
    let mut data = chain.new_data();
    let target = *forward_kinematics(&chain, &mut data, &[0.0; 7]).unwrap();
    let mut q = vec![0.0; 6];
    assert!(matches!(
        solve_ik(&chain, &mut data, &target, &mut q, &IkOptions::default()),
        Err(KinematicsError::DimensionMismatch {
            expected: 7,
            got: 6,
            ..
        })
    ));
    let mut q = vec![0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0];
    assert!(matches!(
        solve_ik(&chain, &mut data, &target, &mut q, &IkOptions::default()),
        Err(KinematicsError::NonFinite { index: 1, .. })
    ));
    let mut q = vec![0.0; 7];
    let bad = IkOptions {
        damping: -1.0,
        ..IkOptions::default()
    };
    assert!(matches!(
        solve_ik(&chain, &mut data, &target, &mut q, &bad),
        Err(KinematicsError::InvalidParameter { .. })
    ));
}
