//! `TrackingSolver`: cold first, warm afterwards, and the same optimum as a fresh solve for small changes.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use vsa_kinematics::{Chain, JacobianFrame, TaskSpace, compute_jacobian};
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, MethodUsed, SolveOptions, StiffnessSolver,
    StopReason, TrackingSolver, WeightMatrix,
};

/// The LWR4, a diagonal target stiffness, the weights of eq. (17) and uniform bounds: the problem both
/// tracking tests solve.
fn lwr4_problem() -> (
    Chain,
    CartesianStiffness,
    WeightMatrix,
    JointStiffnessBounds,
) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    let chain = Chain::from_urdf_file(path, None, "lwr_flange").unwrap();
    let target = CartesianStiffness::diagonal(&[1500.0, 1000.0, 800.0, 60.0, 40.0, 30.0]).unwrap();
    let bounds = JointStiffnessBounds::uniform(7, 10.0, 1e4).unwrap();
    (chain, target, WeightMatrix::paper_eq17(), bounds)
}

#[test]
fn tracking_solver_follows_a_moving_posture() {
    let (chain, target, g, bounds) = lwr4_problem();
    let mut data = chain.new_data();
    let opts = SolveOptions::default();
    let mut tracking = TrackingSolver::new(opts);
    let mut fresh = StiffnessSolver::new();
    let mut q = vec![0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];
    let jac = |data: &mut vsa_kinematics::KinematicsData, q: &[f64]| {
        TaskSpace::SPATIAL.jacobian(compute_jacobian(&chain, data, q, JacobianFrame::Tool).unwrap())
    };
    let j = jac(&mut data, &q);
    let first = tracking.solve(&j, &target, &g, &bounds).unwrap().clone();
    assert_eq!(first.method, MethodUsed::Global);
    let reference = fresh.solve(&j, &target, &g, &bounds, &opts).unwrap();
    assert_eq!(
        first.objective, reference.objective,
        "the cold solve is the global one"
    );
    for step in 0..10 {
        q[2] += 0.005;
        q[4] -= 0.003 * step as f64;
        let j = jac(&mut data, &q);
        let warm = tracking.solve(&j, &target, &g, &bounds).unwrap().clone();
        assert_eq!(warm.method, MethodUsed::Warm);
        let global = fresh.solve(&j, &target, &g, &bounds, &opts).unwrap();
        // A warm solve converges to a local optimum (KKT) in the basin it follows; the problem is not convex,
        // so after larger changes that basin can stop being the global one (here by 0.5 % at the last step):
        // equal to the global optimum for the first small steps, close afterwards.
        assert!(
            matches!(warm.stop, StopReason::Converged | StopReason::Stalled),
            "step {step}: {:?}",
            warm.stop
        );
        let tol = if step < 5 { 1e-8 } else { 1e-2 };
        assert!(
            warm.objective <= global.objective * (1.0 + tol),
            "step {step}: warm {} vs global {}",
            warm.objective,
            global.objective
        );
        // The reporting solve leaves the tracked state alone.
        let _ = tracking
            .solve_fresh(&j, &target, &g, &bounds, &opts)
            .unwrap();
        assert_eq!(tracking.solution().objective, warm.objective);
    }
    tracking.reset();
    let j = jac(&mut data, &q);
    assert_eq!(
        tracking.solve(&j, &target, &g, &bounds).unwrap().method,
        MethodUsed::Global
    );
    tracking.set_warm_start(&[100.0; 7]);
    assert_eq!(
        tracking.solve(&j, &target, &g, &bounds).unwrap().method,
        MethodUsed::Warm
    );
}

/// A warm solve that fails (a Jacobian with a NaN) keeps the warm start: the next solve is warm, from the
/// same stiffness, and gives the same result as without the failure.
#[test]
fn a_failed_warm_solve_keeps_the_warm_start() {
    let (chain, target, g, bounds) = lwr4_problem();
    let mut data = chain.new_data();
    let q = [0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];
    let j = TaskSpace::SPATIAL
        .jacobian(compute_jacobian(&chain, &mut data, &q, JacobianFrame::Tool).unwrap());
    let mut q2 = q;
    q2[2] += 0.01;
    let j2 = TaskSpace::SPATIAL
        .jacobian(compute_jacobian(&chain, &mut data, &q2, JacobianFrame::Tool).unwrap());
    let mut bad = j2.clone();
    bad[(0, 0)] = f64::NAN;

    let mut plain = TrackingSolver::new(SolveOptions::default());
    plain.solve(&j, &target, &g, &bounds).unwrap();
    let expected = plain.solve(&j2, &target, &g, &bounds).unwrap().clone();

    let mut tracking = TrackingSolver::new(SolveOptions::default());
    let k_cold = tracking.solve(&j, &target, &g, &bounds).unwrap().k.clone();
    assert!(tracking.solve(&bad, &target, &g, &bounds).is_err());
    assert_eq!(tracking.solution().k, k_cold, "the warm start is kept");
    let after = tracking.solve(&j2, &target, &g, &bounds).unwrap();
    assert_eq!(after.method, MethodUsed::Warm);
    assert_eq!(after.k, expected.k);
    assert_eq!(after.objective, expected.objective);
}
