//! The best bounded joint stiffness (eq. 12 done right): exactness, KKT conditions, global quality.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::DMatrix;
use proptest::prelude::*;
use vsa_kinematics::{Chain, JacobianFrame, TaskSpace, compute_jacobian};
use vsa_stiffness::{
    BoundState, CartesianStiffness, JointStiffnessBounds, MethodUsed, SolveMethod, SolveOptions,
    StiffnessSolver, WeightMatrix, cartesian_stiffness, unconstrained_linear,
};

fn robot(name: &str, tip: &str) -> Chain {
    let path = format!(
        "{}/../../fixtures/robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    Chain::from_urdf_file(path, None, tip).unwrap()
}

/// Tool-frame task Jacobian of a fixture at a posture given by unit samples.
fn tool_jacobian(chain: &Chain, u: &[f64]) -> DMatrix<f64> {
    let q: Vec<f64> = chain
        .lower_limits()
        .iter()
        .zip(chain.upper_limits())
        .zip(u)
        .map(|((l, h), t)| {
            let (l, h) = (l.max(-3.0), h.min(3.0));
            l + (h - l) * (0.1 + 0.8 * t)
        })
        .collect();
    let mut data = chain.new_data();
    let j = compute_jacobian(chain, &mut data, &q, JacobianFrame::Tool).unwrap();
    TaskSpace::SPATIAL.jacobian(j)
}

fn objective(j: &DMatrix<f64>, k: &[f64], target: &CartesianStiffness, g: &WeightMatrix) -> f64 {
    let kc = cartesian_stiffness(j, k).unwrap();
    g.norm(&(kc.matrix() - target.matrix())).unwrap()
}

/// `df/d ln k_i` of `f = ||K_C(k) - K_CD||_G^2` from the closed form `dK/d ln k_i = c_i v_i v_i^T`,
/// `v_i = K_C J_i` (an implementation independent of the solver's: full matrices, no residual vectors), with
/// `K_C` from eq. (4).
fn log_gradient(
    j: &DMatrix<f64>,
    k: &[f64],
    target: &CartesianStiffness,
    g: &WeightMatrix,
) -> Vec<f64> {
    let kc = cartesian_stiffness(j, k).unwrap();
    let e = (kc.matrix() - target.matrix()).component_mul(g.matrix());
    (0..k.len())
        .map(|i| {
            let v = kc.matrix() * j.column(i);
            let dk = &v * v.transpose() / k[i];
            2.0 * (e.component_mul(&dk)).sum()
        })
        .collect()
}

/// Checks the KKT conditions with the closed-form gradient, relative to max(||K_CD||_G^2, f): the gradient is a
/// sum of terms of the size of the objective, which sets its scale when the target is far from reachable.
fn check_kkt(
    j: &DMatrix<f64>,
    k: &[f64],
    bounds: &[BoundState],
    target: &CartesianStiffness,
    g: &WeightMatrix,
) -> Result<(), TestCaseError> {
    let f0 = objective(j, k, target, g).powi(2);
    let scale = g.norm(target.matrix()).unwrap().powi(2);
    let grad = log_gradient(j, k, target, g);
    for i in 0..k.len() {
        let d = grad[i] / scale.max(f0);
        let tol = 1e-6;
        match bounds[i] {
            BoundState::Free => prop_assert!(d.abs() < tol, "joint {i} free but df/dln k = {d:e}"),
            BoundState::Lower => {
                prop_assert!(d > -tol, "joint {i} at k_min but df/dln k = {d:e} < 0")
            }
            BoundState::Upper => {
                prop_assert!(d < tol, "joint {i} at k_max but df/dln k = {d:e} > 0")
            }
            BoundState::Rigid => {}
        }
    }
    Ok(())
}

fn log_k(n: usize) -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(1.0..3.5f64, n)
        .prop_map(|e| e.iter().map(|x| 10f64.powf(*x)).collect())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn realisable_target_is_recovered_by_the_exact_solver_n6(u in proptest::collection::vec(0.0..1.0f64, 6), k_star in log_k(6)) {
        let j = tool_jacobian(&robot("ur5", "ur_tool"), &u);
        let target = cartesian_stiffness(&j, &k_star).unwrap();
        let bounds = JointStiffnessBounds::uniform(6, 1.0, 1e5).unwrap();
        let g = WeightMatrix::paper_eq17();
        let sol = StiffnessSolver::new().solve(&j, &target, &g, &bounds, &SolveOptions::default()).unwrap();
        prop_assert_eq!(sol.method, MethodUsed::ExactLinear);
        // Forward error of recovering k from K = J^-T diag(k*) J^-1 in floating point: K carries rounding
        // errors of about eps ||J^-1||^2 max(k*), which reach k as eps cond(J)^2 max(k*) (near the UR5's wrist
        // singularity, q5 = 0, cond(J) is 1e4 and more). Away from singularities this is below 1e-6 k*, so
        // the test is tight there; next to one the bound is loose (the shrunk case: cond 5.7e5, error 2e-5 k*
        // against a bound of 0.36 k*), and `near_singular_posture_methods_agree` checks those postures.
        let sv = j.clone().svd(false, false).singular_values;
        let cond = sv.max() / sv.min();
        let k_max = k_star.iter().cloned().fold(0.0, f64::max);
        for i in 0..6 {
            let tol = 1e-6 * k_star[i] + 16.0 * f64::EPSILON * cond * cond * k_max;
            prop_assert!((sol.k[i] - k_star[i]).abs() < tol, "k[{i}] = {} vs {} (cond(J) {cond:.3e}, tolerance {tol:.3e})", sol.k[i], k_star[i]);
        }
        prop_assert!(sol.objective < 1e-8 * g.norm(target.matrix()).unwrap());
    }

    #[test]
    fn realisable_target_is_recovered_for_redundant_arms(u in proptest::collection::vec(0.0..1.0f64, 10), k_star in log_k(10), which in 0usize..2) {
        let chain = if which == 0 { robot("lwr4", "lwr_flange") } else { robot("lwr4_on_base", "lwr_flange") };
        let n = chain.dof();
        let j = tool_jacobian(&chain, &u[..n]);
        let target = cartesian_stiffness(&j, &k_star[..n]).unwrap();
        let bounds = JointStiffnessBounds::uniform(n, 1.0, 1e5).unwrap();
        let g = WeightMatrix::paper_eq17();
        let sol = StiffnessSolver::new().solve(&j, &target, &g, &bounds, &SolveOptions::default()).unwrap();
        prop_assert_eq!(sol.method, MethodUsed::Global);
        let rel = sol.objective / g.norm(target.matrix()).unwrap();
        prop_assert!(rel < 1e-7, "relative objective {rel:e}, stop {:?} after {} iterations, kkt {:e}, k = {:?}, k* = {:?}", sol.stop, sol.iterations, sol.kkt_residual, sol.k, &k_star[..n]);
    }

    #[test]
    fn kkt_conditions_hold_at_every_returned_optimum(u in proptest::collection::vec(0.0..1.0f64, 10),
        diag in proptest::collection::vec(1.0..4.0f64, 6), which in 0usize..3) {
        let (chain, tip) = [("ur5", "ur_tool"), ("lwr4", "lwr_flange"), ("lwr4_on_base", "lwr_flange")][which];
        let chain = robot(chain, tip);
        let n = chain.dof();
        let j = tool_jacobian(&chain, &u[..n]);
        // At a near-singularity K_C itself is only accurate to about cond^2 eps; those postures are checked
        // by `near_singular_posture_methods_agree` instead.
        let sv = j.clone().svd(false, false).singular_values;
        prop_assume!(sv.min() > 1e-3 * sv.max());
        // A target that is generally not realisable: diagonal, random scales.
        let vals: Vec<f64> = diag.iter().enumerate().map(|(i, x)| if i < 3 { 10f64.powf(*x) } else { 10f64.powf(*x - 2.0) }).collect();
        let target = CartesianStiffness::diagonal(&vals).unwrap();
        let bounds = JointStiffnessBounds::uniform(n, 10.0, 2e4).unwrap();
        let g = WeightMatrix::paper_eq17();
        let sol = StiffnessSolver::new().solve(&j, &target, &g, &bounds, &SolveOptions::default()).unwrap();
        prop_assert!((sol.objective - objective(&j, &sol.k, &target, &g)).abs() < 1e-9 * sol.objective.max(1.0));
        for i in 0..n {
            prop_assert!(sol.k[i] >= 10.0 && sol.k[i] <= 2e4);
        }
        check_kkt(&j, &sol.k, &sol.bounds, &target, &g)?;
    }

    #[test]
    fn scaling_the_target_and_bounds_scales_the_optimum(u in proptest::collection::vec(0.0..1.0f64, 7),
        diag in proptest::collection::vec(1.0..3.0f64, 6), s in 0.1..10.0f64) {
        let j = tool_jacobian(&robot("lwr4", "lwr_flange"), &u);
        let vals: Vec<f64> = diag.iter().map(|x| 10f64.powf(*x)).collect();
        let t1 = CartesianStiffness::diagonal(&vals).unwrap();
        let t2 = CartesianStiffness::diagonal(&vals.iter().map(|v| v * s).collect::<Vec<_>>()).unwrap();
        // K_C(s k) = s K_C(k): scaling the target and the bounds by s scales the optimum by s.
        let b1 = JointStiffnessBounds::uniform(7, 1.0, 1e5).unwrap();
        let b2 = JointStiffnessBounds::uniform(7, s, 1e5 * s).unwrap();
        let g = WeightMatrix::uniform(6);
        let mut solver = StiffnessSolver::new();
        let a = solver.solve(&j, &t1, &g, &b1, &SolveOptions::default()).unwrap();
        let b = solver.solve(&j, &t2, &g, &b2, &SolveOptions::default()).unwrap();
        prop_assert!((b.objective - s * a.objective).abs() < 1e-6 * b.objective.max(1e-9) + 1e-9,
            "{} vs {} * {}", b.objective, s, a.objective);
    }
}

#[test]
fn exact_linear_equals_qr_when_the_bounds_are_inactive() {
    let j = tool_jacobian(&robot("ur5", "ur_tool"), &[0.3, 0.6, 0.2, 0.7, 0.4, 0.5]);
    let k_star = [300.0, 800.0, 150.0, 90.0, 40.0, 25.0];
    let target = cartesian_stiffness(&j, &k_star).unwrap();
    let g = WeightMatrix::paper_eq17();
    let k = unconstrained_linear(&j, &target, &g).unwrap();
    for i in 0..6 {
        assert!((k[i] - k_star[i]).abs() < 1e-7 * k_star[i], "{k:?}");
    }
}

#[test]
fn method_choice_is_reported() {
    let j = tool_jacobian(
        &robot("lwr4", "lwr_flange"),
        &[0.3, 0.6, 0.2, 0.7, 0.4, 0.5, 0.5],
    );
    let target = CartesianStiffness::diagonal(&[1000.0, 800.0, 500.0, 20.0, 30.0, 10.0]).unwrap();
    let g = WeightMatrix::paper_eq17();
    let b = JointStiffnessBounds::uniform(7, 1.0, 1e4).unwrap();
    let mut s = StiffnessSolver::new();
    let fit = s
        .solve(
            &j,
            &target,
            &g,
            &b,
            &SolveOptions {
                method: SolveMethod::ComplianceFit,
                ..Default::default()
            },
        )
        .unwrap();
    let local = s
        .solve(
            &j,
            &target,
            &g,
            &b,
            &SolveOptions {
                method: SolveMethod::Local,
                ..Default::default()
            },
        )
        .unwrap();
    let global = s
        .solve(&j, &target, &g, &b, &SolveOptions::default())
        .unwrap();
    assert_eq!(fit.method, MethodUsed::ComplianceFit);
    assert_eq!(local.method, MethodUsed::Local);
    assert_eq!((global.method, global.starts), (MethodUsed::Global, 10)); // automatic: 8 + 2 (n - m)
    assert!(local.objective <= fit.objective * (1.0 + 1e-12));
    assert!(global.objective <= local.objective * (1.0 + 1e-9));
    assert!(
        s.solve(
            &j,
            &target,
            &g,
            &b,
            &SolveOptions {
                method: SolveMethod::ExactLinear,
                ..Default::default()
            }
        )
        .is_err()
    );
}

/// A near-singular UR5 posture (elbow stretched, sigma_min / sigma_max = 1.2e-4, found by the KKT property test):
/// the exact bounded solve, the local and the global stiffness-space solves must agree.
#[test]
fn near_singular_posture_methods_agree() {
    let chain = robot("ur5", "ur_tool");
    let u = [
        0.0,
        0.8224482517197013,
        0.5005041001893498,
        0.43051423959363766,
        0.0,
        0.0,
    ];
    let j = tool_jacobian(&chain, &u);
    let target = CartesianStiffness::diagonal(&[10.0, 10.0, 10.0, 0.1, 0.1, 0.1]).unwrap();
    let g = WeightMatrix::paper_eq17();
    let b = JointStiffnessBounds::uniform(6, 10.0, 2e4).unwrap();
    let mut solver = StiffnessSolver::new();
    let objectives: Vec<f64> = [
        SolveMethod::ExactLinear,
        SolveMethod::Local,
        SolveMethod::Global,
    ]
    .iter()
    .map(|&method| {
        solver
            .solve(
                &j,
                &target,
                &g,
                &b,
                &SolveOptions {
                    method,
                    ..Default::default()
                },
            )
            .unwrap()
            .objective
    })
    .collect();
    for o in &objectives {
        assert!(
            (o - objectives[0]).abs() <= 1e-9 * objectives[0],
            "{objectives:?}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    /// The closed-form gradient used by the KKT check agrees with central differences at well-conditioned
    /// postures.
    #[test]
    fn closed_form_gradient_matches_finite_differences(u in proptest::collection::vec(0.0..1.0f64, 7), k in log_k(7)) {
        let j = tool_jacobian(&robot("lwr4", "lwr_flange"), &u);
        let sv = j.clone().svd(false, false).singular_values;
        prop_assume!(sv.min() > 1e-2 * sv.max());
        let target = CartesianStiffness::diagonal(&[1000.0, 800.0, 500.0, 20.0, 30.0, 10.0]).unwrap();
        let g = WeightMatrix::paper_eq17();
        let grad = log_gradient(&j, &k, &target, &g);
        let h: f64 = 1e-5;
        for i in 0..7 {
            let mut kp = k.clone();
            let mut km = k.clone();
            kp[i] *= h.exp();
            km[i] *= (-h).exp();
            let fd = (objective(&j, &kp, &target, &g).powi(2) - objective(&j, &km, &target, &g).powi(2)) / (2.0 * h);
            let f0 = objective(&j, &k, &target, &g).powi(2);
            prop_assert!((fd - grad[i]).abs() < 1e-5 * f0.max(1.0), "joint {i}: closed form {} vs FD {fd}", grad[i]);
        }
    }
}

/// The Hessian model changes the path, not the optimum: on targets that are not realisable (non-zero residual)
/// the full Hessian needs fewer iterations in total than pure Gauss-Newton over a set of postures, and both
/// reach the same objectives.
#[test]
fn hessian_model_changes_the_iterations_not_the_optimum() {
    use vsa_stiffness::HessianModel;
    assert_eq!(HessianModel::default(), HessianModel::Full);
    let chain = robot("lwr4", "lwr_flange");
    let target = CartesianStiffness::diagonal(&[3000.0, 200.0, 900.0, 15.0, 150.0, 40.0]).unwrap();
    let g = WeightMatrix::paper_eq17();
    let bounds = JointStiffnessBounds::uniform(7, 10.0, 1e4).unwrap();
    let mut solver = StiffnessSolver::new();
    let (mut its_full, mut its_gn) = (0, 0);
    for case in 0..12 {
        let u: Vec<f64> = (0..7)
            .map(|i| ((case * 7 + i) as f64 * 0.618).fract())
            .collect();
        let j = tool_jacobian(&chain, &u);
        let mut solve = |hessian| {
            let opts = SolveOptions {
                method: SolveMethod::Local,
                hessian,
                max_iterations: 1000,
                ..SolveOptions::default()
            };
            solver.solve(&j, &target, &g, &bounds, &opts).unwrap()
        };
        let full = solve(HessianModel::Full);
        let gauss_newton = solve(HessianModel::GaussNewton);
        assert!(
            full.objective > 1.0,
            "case {case}: residual {}",
            full.objective
        );
        assert!(
            (full.objective - gauss_newton.objective).abs() <= 1e-6 * full.objective,
            "case {case}: {} vs {}",
            full.objective,
            gauss_newton.objective
        );
        its_full += full.iterations;
        its_gn += gauss_newton.iterations;
    }
    assert!(
        its_full < its_gn,
        "full {its_full} vs Gauss-Newton {its_gn} iterations"
    );
}

/// Fewer compliant joints than task dimensions is its own error (the Jacobian itself has full rank).
#[test]
fn too_few_compliant_joints_is_reported_as_such() {
    use vsa_stiffness::StiffnessError;
    let chain = robot("ur5", "ur_tool");
    let j = tool_jacobian(&chain, &[0.3, 0.7, 0.4, 0.2, 0.6, 0.5]);
    let target = CartesianStiffness::diagonal(&[1500.0, 1000.0, 800.0, 60.0, 40.0, 30.0]).unwrap();
    let bounds = JointStiffnessBounds::uniform(6, 10.0, 1e4)
        .unwrap()
        .with_rigid(2);
    let err = StiffnessSolver::new()
        .solve(
            &j,
            &target,
            &WeightMatrix::paper_eq17(),
            &bounds,
            &SolveOptions::default(),
        )
        .unwrap_err();
    assert_eq!(
        err,
        StiffnessError::TooFewCompliantJoints {
            compliant: 5,
            joints: 6,
            m: 6
        }
    );
    assert!(
        err.to_string()
            .starts_with("only 5 of the 6 joints are compliant (1 declared rigid)"),
        "{err}"
    );
    // Without rigid joints, too few joints: the advice is the task space alone.
    let short = j.columns(0, 5).into_owned();
    let e = StiffnessSolver::new()
        .solve(
            &short,
            &target,
            &WeightMatrix::paper_eq17(),
            &JointStiffnessBounds::uniform(5, 1.0, 1e5).unwrap(),
            &SolveOptions::default(),
        )
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("the chain has 5 joint(s) for a task of dimension 6") && !e.contains("rigid"),
        "{e}"
    );
}
