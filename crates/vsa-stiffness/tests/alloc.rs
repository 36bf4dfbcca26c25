//! The warm re-solve (what the nullspace search calls thousands of times) allocates nothing after warm-up.
#![allow(unsafe_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use vsa_kinematics::{Chain, JacobianFrame, TaskSpace, compute_jacobian};
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, SolveOptions, StiffnessSolver, WarmStart,
    WeightMatrix,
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
        .solve_warm_into(
            &jt,
            &target,
            &g,
            &bounds,
            WarmStart {
                k0: &k,
                options: &opts,
            },
            &mut sol,
        )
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
            .solve_warm_into(
                &jt,
                &target,
                &g,
                &bounds,
                WarmStart {
                    k0: &k,
                    options: &opts,
                },
                &mut sol,
            )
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

/// A planar (x-y plane, z axes) arm of `n` unit links from a DH table.
fn planar(n: usize) -> Chain {
    use vsa_kinematics::{DhConvention, DhRow, JointLimits};
    let rows: Vec<DhRow> = (0..n)
        .map(|i| DhRow::revolute(format!("j{i}"), 1.0, 0.0, 0.0, JointLimits::symmetric(3.0)))
        .collect();
    Chain::from_dh("planar", &rows, DhConvention::Standard).unwrap()
}

/// A 3-joint spatial arm (waist, shoulder, elbow) whose translational Jacobian is square.
fn elbow_arm() -> Chain {
    use vsa_kinematics::{DhConvention, DhRow, JointLimits};
    let rows = [
        DhRow::revolute(
            "waist",
            0.0,
            std::f64::consts::FRAC_PI_2,
            0.4,
            JointLimits::symmetric(3.0),
        ),
        DhRow::revolute("shoulder", 0.5, 0.0, 0.0, JointLimits::symmetric(3.0)),
        DhRow::revolute("elbow", 0.4, 0.0, 0.0, JointLimits::symmetric(3.0)),
    ];
    Chain::from_dh("elbow", &rows, DhConvention::Standard).unwrap()
}

/// Every mode (exact for n = m; local, global and warm for n > m) allocates nothing after warm-up for the
/// task spaces with m < 6 too: the planar x-y (m = 2), planar x-y-yaw (m = 3) and translational (m = 3) tasks.
#[test]
fn task_spaces_below_six_do_not_allocate() {
    use vsa_stiffness::SolveMethod;
    let lwr = Chain::from_urdf_file(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/robots/lwr4.urdf"
        ),
        None,
        "lwr_flange",
    )
    .unwrap();
    let q7 = vec![0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];
    let cases: Vec<(&str, Chain, TaskSpace, Vec<f64>)> = vec![
        (
            "planar 2R, x-y",
            planar(2),
            TaskSpace::PLANAR_XY,
            vec![0.4, 1.1],
        ),
        (
            "planar 3R, x-y-yaw",
            planar(3),
            TaskSpace::PLANAR_XY_YAW,
            vec![0.4, 1.1, -0.7],
        ),
        (
            "elbow arm, translation",
            elbow_arm(),
            TaskSpace::TRANSLATION,
            vec![0.3, 0.6, 1.2],
        ),
        (
            "planar 3R, x-y",
            planar(3),
            TaskSpace::PLANAR_XY,
            vec![0.4, 1.1, -0.7],
        ),
        ("LWR4, x-y", lwr.clone(), TaskSpace::PLANAR_XY, q7.clone()),
        (
            "LWR4, x-y-yaw",
            lwr.clone(),
            TaskSpace::PLANAR_XY_YAW,
            q7.clone(),
        ),
        ("LWR4, translation", lwr, TaskSpace::TRANSLATION, q7),
    ];
    for (label, chain, space, q0) in cases {
        let (m, n) = (space.dim(), chain.dof());
        let diag = [1500.0, 1000.0, 300.0, 60.0, 40.0, 30.0];
        let target = CartesianStiffness::diagonal(&diag[..m]).unwrap();
        let g = WeightMatrix::uniform(m);
        let bounds = JointStiffnessBounds::uniform(n, 10.0, 1e4).unwrap();
        let mut data = chain.new_data();
        let mut jt = nalgebra::DMatrix::zeros(m, n);
        let mut jacobian = |q: &[f64], jt: &mut nalgebra::DMatrix<f64>| {
            space.select_jacobian(
                compute_jacobian(&chain, &mut data, q, JacobianFrame::Tool).unwrap(),
                jt,
            );
        };
        let methods: Vec<Option<SolveMethod>> = if n == m {
            vec![Some(SolveMethod::ExactLinear)]
        } else {
            vec![Some(SolveMethod::Local), Some(SolveMethod::Global), None]
        };
        for method in methods {
            let opts = SolveOptions {
                method: method.unwrap_or_default(),
                ..SolveOptions::default()
            };
            let mut solver = StiffnessSolver::new();
            let mut q = q0.clone();
            jacobian(&q, &mut jt);
            // Warm-up: buffers sized by the first solve (and, for the warm mode, the first warm re-solve).
            let mut sol = solver.solve(&jt, &target, &g, &bounds, &opts).unwrap();
            let mut k = sol.k.clone();
            if method.is_none() {
                solver
                    .solve_warm_into(
                        &jt,
                        &target,
                        &g,
                        &bounds,
                        WarmStart {
                            k0: &k,
                            options: &opts,
                        },
                        &mut sol,
                    )
                    .unwrap();
            }
            let before = allocations();
            for step in 0..10 {
                q[0] += 0.02;
                q[n - 1] -= 0.01 * (step % 3) as f64;
                jacobian(&q, &mut jt);
                match method {
                    Some(_) => solver.solve_into(&jt, &target, &g, &bounds, &opts, &mut sol),
                    None => solver.solve_warm_into(
                        &jt,
                        &target,
                        &g,
                        &bounds,
                        WarmStart {
                            k0: &k,
                            options: &opts,
                        },
                        &mut sol,
                    ),
                }
                .unwrap();
                k.copy_from_slice(&sol.k);
            }
            let after = allocations();
            assert!(sol.objective.is_finite() && sol.errors.is_none() && sol.k.len() == n);
            assert_eq!(
                after - before,
                0,
                "{label} (m = {m}, n = {n}) {method:?}: {} allocations in 10 solves",
                after - before
            );
        }
    }
}

/// `TrackingSolver::solve` (what the posture search and the stiffness chooser call at every step) allocates
/// nothing after its first solve: the warm re-solves, a cold solve after `reset` and a warm solve from
/// `set_warm_start`, for the spatial task of a 7-DoF arm and the x-y task of a planar 3R arm.
#[test]
fn tracking_solves_do_not_allocate() {
    use vsa_stiffness::{MethodUsed, TrackingSolver};
    let lwr = Chain::from_urdf_file(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/robots/lwr4.urdf"
        ),
        None,
        "lwr_flange",
    )
    .unwrap();
    let cases: Vec<(&str, Chain, TaskSpace, Vec<f64>)> = vec![
        (
            "LWR4, spatial",
            lwr,
            TaskSpace::SPATIAL,
            vec![0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2],
        ),
        (
            "planar 3R, x-y",
            planar(3),
            TaskSpace::PLANAR_XY,
            vec![0.4, 1.1, -0.7],
        ),
    ];
    for (label, chain, space, mut q) in cases {
        let (m, n) = (space.dim(), chain.dof());
        let diag = [1500.0, 1000.0, 800.0, 60.0, 40.0, 30.0];
        let target = CartesianStiffness::diagonal(&diag[..m]).unwrap();
        let g = WeightMatrix::uniform(m);
        let bounds = JointStiffnessBounds::uniform(n, 10.0, 1e4).unwrap();
        let mut data = chain.new_data();
        let mut jt = nalgebra::DMatrix::zeros(m, n);
        let mut jacobian = |q: &[f64], jt: &mut nalgebra::DMatrix<f64>| {
            space.select_jacobian(
                compute_jacobian(&chain, &mut data, q, JacobianFrame::Tool).unwrap(),
                jt,
            );
        };
        let mut tracking = TrackingSolver::new(SolveOptions::default());
        jacobian(&q, &mut jt);
        // The first solve (cold) sizes every buffer.
        let first = tracking.solve(&jt, &target, &g, &bounds).unwrap();
        assert_eq!(first.method, MethodUsed::Global);
        let mut k = first.k.clone();
        let mut methods = Vec::with_capacity(32);

        let before = allocations();
        for step in 0..20 {
            q[0] += 0.01;
            q[n - 1] -= 0.005 * (step % 3) as f64;
            jacobian(&q, &mut jt);
            if step == 10 {
                tracking.reset();
            }
            if step == 15 {
                tracking.set_warm_start(&k);
            }
            let sol = tracking.solve(&jt, &target, &g, &bounds).unwrap();
            assert!(sol.objective.is_finite() && sol.k.len() == n);
            methods.push(sol.method);
            k.copy_from_slice(&sol.k);
        }
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "{label}: {} allocations in 20 tracking solves",
            after - before
        );
        // The loop went through every kind of solve it claims to cover.
        assert_eq!(methods[10], MethodUsed::Global, "{label}: cold after reset");
        assert!(
            methods
                .iter()
                .enumerate()
                .all(|(i, &mu)| i == 10 || mu == MethodUsed::Warm),
            "{label}: {methods:?}"
        );
    }
}
