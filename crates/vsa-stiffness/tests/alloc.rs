//! The warm re-solve (what the nullspace search calls thousands of times) allocates nothing after warm-up.
#![allow(unsafe_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use vsa_kinematics::{Chain, JacobianFrame, TaskSpace, compute_jacobian};
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, SolveOptions, StiffnessSolver, WeightMatrix,
};

#[path = "../../vsa-kinematics/tests/common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn warm_resolve_does_not_allocate() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    let chain = Chain::from_urdf_file(path, None, "lwr_flange").unwrap();
    let mut data = chain.new_data();
    let mut q = vec![0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];
    let target = CartesianStiffness::diagonal(&[1500.0, 1000.0, 800.0, 60.0, 40.0, 30.0]).unwrap();
    let g = WeightMatrix::paper_eq17();
    let bounds = JointStiffnessBounds::uniform(7, 10.0, 1e4).unwrap();
    let mut solver = StiffnessSolver::new();
    let mut jt = nalgebra::DMatrix::zeros(6, 7);
    TaskSpace::SPATIAL.select_jacobian(
        compute_jacobian(&chain, &mut data, &q, JacobianFrame::Tool).unwrap(),
        &mut jt,
    );
    let mut sol = solver
        .solve(&jt, &target, &g, &bounds, &SolveOptions::default())
        .unwrap();
    let opts = SolveOptions::default();
    let mut k = sol.k.clone();
    // Warm-up of the warm path itself.
    solver
        .solve_warm_into(&jt, &target, &g, &bounds, &k, &opts, &mut sol)
        .unwrap();

    let c0 = allocations();
    let probe = std::hint::black_box(vec![0u8; 8]);
    assert!(allocations() > c0 && probe.len() == 8, "the counter works");

    let before = allocations();
    for step in 0..50 {
        q[2] += 0.01;
        q[0] -= 0.005 * (step % 3) as f64;
        TaskSpace::SPATIAL.select_jacobian(
            compute_jacobian(&chain, &mut data, &q, JacobianFrame::Tool).unwrap(),
            &mut jt,
        );
        solver
            .solve_warm_into(&jt, &target, &g, &bounds, &k, &opts, &mut sol)
            .unwrap();
        k.copy_from_slice(&sol.k);
    }
    let after = allocations();
    assert!(sol.objective.is_finite() && sol.errors.is_some());
    assert_eq!(
        after - before,
        0,
        "{} allocations in 50 warm re-solves",
        after - before
    );
}

/// The cold solves (exact n = m, local from the compliance fit, the global multi-start with its exact subset
/// starts) allocate nothing either once the solver and the output have been used with this (m, n).
#[test]
fn cold_solves_do_not_allocate() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/robots/");
    let target = CartesianStiffness::diagonal(&[1500.0, 1000.0, 800.0, 60.0, 40.0, 30.0]).unwrap();
    let g = WeightMatrix::paper_eq17();
    let cases: [(&str, &str, Vec<f64>); 3] = [
        ("ur5.urdf", "ur_tool", vec![0.3, -1.2, 1.4, -0.8, 1.2, 0.4]),
        (
            "lwr4.urdf",
            "lwr_flange",
            vec![0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2],
        ),
        (
            "lwr4_on_base.urdf",
            "lwr_flange",
            vec![0.2, -0.1, 0.4, 0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2],
        ),
    ];
    for (file, tip, q0) in cases {
        let chain = Chain::from_urdf_file(format!("{root}{file}"), None, tip).unwrap();
        let n = chain.dof();
        let mut data = chain.new_data();
        let mut q = q0.clone();
        let bounds = JointStiffnessBounds::uniform(n, 10.0, 1e4).unwrap();
        let mut jt = nalgebra::DMatrix::zeros(6, n);
        let methods: Vec<vsa_stiffness::SolveMethod> = if n == 6 {
            vec![vsa_stiffness::SolveMethod::ExactLinear]
        } else {
            vec![
                vsa_stiffness::SolveMethod::Local,
                vsa_stiffness::SolveMethod::Global,
            ]
        };
        for method in methods {
            let opts = SolveOptions {
                method,
                ..SolveOptions::default()
            };
            let mut solver = StiffnessSolver::new();
            TaskSpace::SPATIAL.select_jacobian(
                compute_jacobian(&chain, &mut data, &q, JacobianFrame::Tool).unwrap(),
                &mut jt,
            );
            // Warm-up: buffers sized by the first solve.
            let mut sol = solver.solve(&jt, &target, &g, &bounds, &opts).unwrap();
            let before = allocations();
            for step in 0..10 {
                q[1] += 0.02;
                q[0] -= 0.01 * (step % 3) as f64;
                TaskSpace::SPATIAL.select_jacobian(
                    compute_jacobian(&chain, &mut data, &q, JacobianFrame::Tool).unwrap(),
                    &mut jt,
                );
                solver
                    .solve_into(&jt, &target, &g, &bounds, &opts, &mut sol)
                    .unwrap();
            }
            let after = allocations();
            assert!(sol.objective.is_finite() && sol.errors.is_some());
            assert_eq!(
                after - before,
                0,
                "{file} {method:?}: {} allocations in 10 solves",
                after - before
            );
        }
    }
}
