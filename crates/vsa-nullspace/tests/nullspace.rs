//! Self-motion tools and the paper's local search.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use vsa_kinematics::{
    Chain, JacobianFrame, TaskSpace, compute_jacobian, forward_kinematics, pose_error,
};
use vsa_nullspace::bench_support::random_task;
use vsa_nullspace::{
    AnalyticSearchOptions, Evaluator, NullspaceError, PaperSearchOptions, SearchMethod,
    SelfMotionOptions, StiffnessFrame, StiffnessTask, farthest_point_representatives,
    local_search_paper, random_walk, sample_manifold, self_motion_sweep,
};
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, WeightMatrix, cartesian_stiffness};

fn lwr4() -> Chain {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    Chain::from_urdf_file(path, None, "lwr_flange").unwrap()
}

const Q_STAR: [f64; 7] = [0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];

fn on_pose(chain: &Chain, target: &vsa_kinematics::Pose, q: &[f64]) -> (f64, f64) {
    let mut data = chain.new_data();
    let t = *forward_kinematics(chain, &mut data, q).unwrap();
    let e = pose_error(target, &t);
    (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm())
}

#[test]
fn samples_walks_and_sweeps_stay_on_the_pose_and_in_the_limits() {
    let chain = lwr4();
    let mut data = chain.new_data();
    let target = *forward_kinematics(&chain, &mut data, &Q_STAR).unwrap();
    let samples = sample_manifold(&chain, &target, 20, 1).unwrap();
    assert!(samples.len() >= 10, "only {} samples", samples.len());
    let walk = random_walk(&chain, &target, &Q_STAR, 40, &SelfMotionOptions::default()).unwrap();
    assert!(walk.len() > 30);
    let (sweep, i0) =
        self_motion_sweep(&chain, &target, &Q_STAR, 200, &SelfMotionOptions::default()).unwrap();
    assert!(sweep.len() > 20 && sweep[i0] == Q_STAR.to_vec());
    for q in samples.iter().chain(&walk).chain(&sweep) {
        let (p, r) = on_pose(&chain, &target, q);
        assert!(p <= 1e-9 && r <= 1e-9, "pose error {p:e} m, {r:e} rad");
        assert!(chain.within_limits(q).unwrap());
    }
    // Equal spacing of the sweep: consecutive samples about one step apart (the projection is second order).
    for w in sweep.windows(2) {
        let d: f64 = w[0]
            .iter()
            .zip(&w[1])
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!((d - 0.05).abs() < 0.01, "spacing {d}");
    }
    // Deterministic.
    let walk2 = random_walk(&chain, &target, &Q_STAR, 40, &SelfMotionOptions::default()).unwrap();
    assert_eq!(walk, walk2);
    let reps = farthest_point_representatives(&samples, 5).unwrap();
    assert_eq!(reps.len(), 5);
    assert_eq!(reps, farthest_point_representatives(&samples, 5).unwrap());
    let mut sorted = reps.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(sorted.len(), 5);
}

fn task_from(chain: &Chain, q: &[f64], k: &[f64]) -> StiffnessTask {
    let mut data = chain.new_data();
    let pose = *forward_kinematics(chain, &mut data, q).unwrap();
    let j = TaskSpace::SPATIAL
        .jacobian(compute_jacobian(chain, &mut data, q, JacobianFrame::Tool).unwrap());
    StiffnessTask {
        pose,
        stiffness: cartesian_stiffness(&j, k).unwrap(),
        frame: StiffnessFrame::Tool,
        weights: WeightMatrix::paper_eq17(),
        bounds: JointStiffnessBounds::uniform(chain.dof(), 10.0, 1e4).unwrap(),
    }
}

#[test]
fn paper_search_descends_and_recovers_a_realisable_task() {
    let chain = lwr4();
    let k_star = [800.0, 600.0, 400.0, 300.0, 150.0, 100.0, 50.0];
    let task = task_from(&chain, &Q_STAR, &k_star);
    let scale = task.weights.norm(task.stiffness.matrix()).unwrap();
    // Start on the same branch, 0.3 rad along the self-motion.
    let (sweep, i0) = self_motion_sweep(
        &chain,
        &task.pose,
        &Q_STAR,
        6,
        &SelfMotionOptions::default(),
    )
    .unwrap();
    let start = sweep[(i0 + 6).min(sweep.len() - 1)].clone();
    let mut eval = Evaluator::new(&chain, &task).unwrap();
    let res = local_search_paper(
        &mut eval,
        &start,
        &PaperSearchOptions {
            max_iterations: 300,
            ..Default::default()
        },
    )
    .unwrap();
    println!(
        "B: {} -> {} ({:?} after {} iterations, {} evaluations)",
        res.start_objective / scale,
        res.objective / scale,
        res.stop,
        res.iterations,
        res.evaluations
    );
    assert!(res.objective <= res.start_objective);
    assert!(res.position_error <= 1e-9 && res.rotation_error <= 1e-9);
    assert!(chain.within_limits(&res.q).unwrap());
    assert!(
        res.objective / scale < 1e-3,
        "relative B {:e}",
        res.objective / scale
    );
}

#[test]
fn bad_input() {
    let chain = lwr4();
    let mut data = chain.new_data();
    let mut far = *forward_kinematics(&chain, &mut data, &Q_STAR).unwrap();
    far.translation.vector *= 4.0;
    assert!(matches!(
        sample_manifold(&chain, &far, 3, 0),
        Err(NullspaceError::Unreachable { .. })
    ));
    assert!(sample_manifold(&chain, &far, 0, 0).is_err());
    assert!(farthest_point_representatives(&[vec![0.0; 7]], 0).is_err());
    let task = task_from(&chain, &Q_STAR, &[100.0; 7]);
    let mut eval = Evaluator::new(&chain, &task).unwrap();
    let mut outside = Q_STAR;
    outside[1] = 3.0; // beyond +-120 deg
    assert!(matches!(
        local_search_paper(&mut eval, &outside, &PaperSearchOptions::default()),
        Err(NullspaceError::OutsideLimits { .. })
    ));
    let bad_bounds = StiffnessTask {
        bounds: JointStiffnessBounds::uniform(6, 1.0, 10.0).unwrap(),
        ..task.clone()
    };
    assert!(Evaluator::new(&chain, &bad_bounds).is_err());
    let _ = CartesianStiffness::diagonal(&[1.0; 6]).unwrap();
}

#[test]
fn parallel_search_is_identical_for_any_thread_count() {
    let chain = lwr4();
    let task = task_from(
        &chain,
        &Q_STAR,
        &[800.0, 600.0, 400.0, 300.0, 150.0, 100.0, 50.0],
    );
    let samples = sample_manifold(&chain, &task.pose, 12, 3).unwrap();
    let reps: Vec<Vec<f64>> = farthest_point_representatives(&samples, 4)
        .unwrap()
        .iter()
        .map(|&i| samples[i].clone())
        .collect();
    let opts = SearchMethod::Paper(PaperSearchOptions {
        max_iterations: 20,
        ..Default::default()
    });
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| vsa_nullspace::search_from(&chain, &task, &reps, &opts).unwrap())
    };
    let one = run(1);
    let two = run(2);
    assert_eq!(one, two);
    for r in &one {
        assert!(r.objective <= r.start_objective);
        assert!(r.position_error <= 1e-9 && r.rotation_error <= 1e-9);
    }
    assert!(vsa_nullspace::search_from(&chain, &task, &[], &opts).is_err());
}

#[test]
fn analytic_gradient_matches_finite_differences() {
    use vsa_kinematics::{IkOptions, RankTolerance, SvdWorkspace, project_to_pose};
    for (chain, q0) in [
        (lwr4(), Q_STAR.to_vec()),
        (
            Chain::from_urdf_file(
                concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../fixtures/robots/lwr4_on_base.urdf"
                ),
                None,
                "lwr_flange",
            )
            .unwrap(),
            vec![0.2, -0.1, 0.4, 0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2],
        ),
    ] {
        let n = chain.dof();
        let mut data = chain.new_data();
        let pose = *forward_kinematics(&chain, &mut data, &q0).unwrap();
        let task = StiffnessTask {
            pose,
            stiffness: CartesianStiffness::diagonal(&[1500.0, 900.0, 700.0, 40.0, 60.0, 30.0])
                .unwrap(),
            frame: StiffnessFrame::Tool,
            weights: WeightMatrix::paper_eq17(),
            bounds: JointStiffnessBounds::uniform(n, 10.0, 1e4).unwrap(),
        };
        let mut eval = Evaluator::new(&chain, &task).unwrap();
        let mut grad = vec![0.0; n];
        let b0 = eval.objective_and_gradient(&q0, &mut grad).unwrap();
        // Directional derivative along each nullspace basis vector, by central differences of B on the
        // manifold (projected), warm-started from the optimum at q0.
        let j = TaskSpace::SPATIAL.jacobian(
            compute_jacobian(&chain, &mut data, &q0, JacobianFrame::WorldAligned).unwrap(),
        );
        let mut svd = SvdWorkspace::new(6, n);
        svd.decompose(&j).unwrap();
        let nb = svd.nullspace(RankTolerance::Default);
        let h = 1e-5;
        for c in 0..nb.ncols() {
            let mut vals = [0.0; 2];
            for (s, sign) in [1.0, -1.0].iter().enumerate() {
                let mut q: Vec<f64> = (0..n).map(|i| q0[i] + sign * h * nb[(i, c)]).collect();
                project_to_pose(
                    &chain,
                    &mut data,
                    &task.pose,
                    &mut q,
                    &IkOptions::projection(),
                )
                .unwrap();
                eval.objective(&q0).unwrap();
                vals[s] = eval.objective(&q).unwrap();
            }
            let fd = (vals[0] - vals[1]) / (2.0 * h);
            let an: f64 = (0..n).map(|i| grad[i] * nb[(i, c)]).sum();
            assert!(
                (fd - an).abs() < 1e-5 * b0.max(1.0),
                "{}: direction {c}: analytic {an} vs FD {fd}",
                chain.name()
            );
        }
    }
}

#[test]
fn analytic_search_reaches_the_paper_search_quality() {
    use vsa_nullspace::local_search_analytic;
    let chain = lwr4();
    let k_star = [800.0, 600.0, 400.0, 300.0, 150.0, 100.0, 50.0];
    let task = task_from(&chain, &Q_STAR, &k_star);
    let scale = task.weights.norm(task.stiffness.matrix()).unwrap();
    let (sweep, i0) = self_motion_sweep(
        &chain,
        &task.pose,
        &Q_STAR,
        6,
        &SelfMotionOptions::default(),
    )
    .unwrap();
    let start = sweep[(i0 + 6).min(sweep.len() - 1)].clone();
    let mut eval = Evaluator::new(&chain, &task).unwrap();
    let paper = local_search_paper(
        &mut eval,
        &start,
        &PaperSearchOptions {
            max_iterations: 300,
            ..Default::default()
        },
    )
    .unwrap();
    let analytic = local_search_analytic(
        &mut eval,
        &start,
        &AnalyticSearchOptions {
            max_iterations: 300,
            ..Default::default()
        },
    )
    .unwrap();
    println!(
        "paper: B {:e} in {} evaluations; analytic: B {:e} in {} evaluations",
        paper.objective / scale,
        paper.evaluations,
        analytic.objective / scale,
        analytic.evaluations
    );
    assert!(analytic.objective <= analytic.start_objective);
    assert!(analytic.position_error <= 1e-9 && analytic.rotation_error <= 1e-9);
    assert!(chain.within_limits(&analytic.q).unwrap());
    assert!(
        analytic.objective / scale < 1e-3,
        "relative B {:e}",
        analytic.objective / scale
    );
}

#[test]
fn tracking_follows_a_moving_pose() {
    use vsa_nullspace::track;
    let chain = lwr4();
    let base = task_from(
        &chain,
        &Q_STAR,
        &[800.0, 600.0, 400.0, 300.0, 150.0, 100.0, 50.0],
    );
    // A sequence of poses moving 2 mm per step along x.
    let tasks: Vec<StiffnessTask> = (0..10)
        .map(|i| {
            let mut t = base.clone();
            t.pose.translation.vector.x += 0.002 * i as f64;
            t
        })
        .collect();
    let mut eval = Evaluator::new(&chain, &tasks[0]).unwrap();
    let mut q = Q_STAR.to_vec();
    for t in &tasks {
        eval.set_task(t).unwrap();
        let r = track(&mut eval, &q, 5).unwrap();
        let (p, rot) = on_pose(&chain, &t.pose, &r.q);
        assert!(p <= 1e-9 && rot <= 1e-9, "pose error {p:e} {rot:e}");
        assert!(r.objective <= r.start_objective);
        assert!(chain.within_limits(&r.q).unwrap());
        q = r.q;
    }
}

fn lwr4_on_base() -> Chain {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4_on_base.urdf"
    );
    Chain::from_urdf_file(path, None, "lwr_flange").unwrap()
}

#[test]
fn optimize_bad_input_gives_clear_errors() {
    use vsa_nullspace::{OptimizeOptions, optimize};
    let chain = lwr4();
    let task = task_from(&chain, &Q_STAR, &[100.0; 7]);
    // N = 0.
    let e = optimize(
        &chain,
        &task,
        &OptimizeOptions {
            representatives: 0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("representatives"), "{e}");
    // Unreachable pose: the error carries the IK residual.
    let mut far = task.clone();
    far.pose.translation.vector *= 4.0;
    match optimize(&chain, &far, &OptimizeOptions::default()) {
        Err(NullspaceError::Unreachable { position_error, .. }) => {
            assert!(position_error > 0.1 && position_error.is_finite())
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
    // A start outside the joint limits.
    let mut outside = Q_STAR.to_vec();
    outside[3] = -2.5;
    let e = optimize(
        &chain,
        &task,
        &OptimizeOptions {
            q0: Some(outside),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(e, NullspaceError::OutsideLimits { ref joint, .. } if joint == chain.joint_names()[3])
    );
    // A start of the wrong length.
    assert!(
        optimize(
            &chain,
            &task,
            &OptimizeOptions {
                q0: Some(vec![0.0; 6]),
                ..Default::default()
            },
        )
        .is_err()
    );
    // Non-SPD and non-symmetric targets are rejected when the task is built.
    let mut m = nalgebra::DMatrix::<f64>::identity(6, 6) * 100.0;
    m[(2, 2)] = -1.0;
    assert!(CartesianStiffness::new(m.clone()).is_err());
    m[(2, 2)] = 100.0;
    m[(0, 1)] = 5.0;
    assert!(CartesianStiffness::new(m).is_err());
}

/// A start of the user's own that the projection cannot bring onto the pose is dropped, not fatal: the
/// search runs from its own samples (the same result as without it) and says so; one that reaches the pose
/// is used.
#[test]
fn a_start_that_does_not_reach_the_pose_is_dropped_and_said() {
    use vsa_nullspace::{OptimizeOptions, StartPosture, optimize};
    let chain = lwr4();
    let task = task_from(&chain, &Q_STAR, &[100.0; 7]);
    let opts = |q0: Option<Vec<f64>>| OptimizeOptions {
        representatives: 6,
        q0,
        ..Default::default()
    };
    let plain = optimize(&chain, &task, &opts(None)).unwrap();
    assert_eq!(plain.start, StartPosture::NotGiven);
    assert_eq!(plain.start.warning("q0"), None);
    let far = vec![2.0, 1.0, 2.0, -0.1, 2.0, 1.0, 2.0];
    let dropped = optimize(&chain, &task, &opts(Some(far))).unwrap();
    let StartPosture::NotReached { position_error, .. } = dropped.start else {
        panic!("{:?}", dropped.start);
    };
    assert!(position_error > 1e-3, "{position_error}");
    assert!(
        dropped
            .start
            .warning("--q0")
            .unwrap()
            .starts_with("--q0: the projection")
    );
    assert_eq!(dropped.best.q, plain.best.q);
    assert_eq!(dropped.representatives, plain.representatives);
    let used = optimize(&chain, &task, &opts(Some(Q_STAR.to_vec()))).unwrap();
    assert_eq!(used.start, StartPosture::Used);
    assert_ne!(used.representatives, plain.representatives);
}

#[test]
fn optimize_returns_feasible_descending_deterministic_results() {
    use vsa_nullspace::{OptimizeOptions, optimize};
    for chain in [lwr4(), lwr4_on_base()] {
        let task = random_task(&chain, 3).unwrap();
        for method in [SearchMethod::paper(), SearchMethod::default()] {
            let opts = OptimizeOptions {
                representatives: 8,
                method,
                seed: 5,
                ..Default::default()
            };
            let run = |threads| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap()
                    .install(|| optimize(&chain, &task, &opts).unwrap())
            };
            let r1 = run(1);
            let r2 = run(2);
            assert_eq!(r1.best.q, r2.best.q);
            assert_eq!(r1.best.objective, r2.best.objective);
            assert_eq!(r1.representatives, r2.representatives);
            assert_eq!(r1.representatives.len(), 8);
            for s in &r1.searches {
                let (p, rot) = on_pose(&chain, &task.pose, &s.q);
                assert!(p <= 1e-9 && rot <= 1e-9, "pose error {p:e} m {rot:e} rad");
                assert!(s.position_error <= 1e-9 && s.rotation_error <= 1e-9);
                assert!(chain.within_limits(&s.q).unwrap());
                assert!(
                    s.objective <= s.start_objective,
                    "{} > {}",
                    s.objective,
                    s.start_objective
                );
            }
            let min = r1
                .searches
                .iter()
                .map(|s| s.objective)
                .fold(f64::INFINITY, f64::min);
            assert_eq!(r1.best.objective, min);
            assert!(
                (r1.solution.objective - r1.best.objective).abs() <= 1e-9 * min.max(1.0)
                    || r1.solution.objective >= r1.best.objective
            );
            assert!(r1.solution.errors.is_some());
            // The reported stiffness reproduces the reported objective.
            let mut eval = Evaluator::new(&chain, &task).unwrap();
            let full = eval.solve_full(&r1.best.q).unwrap();
            assert!(full.objective <= r1.best.objective * (1.0 + 1e-9) + 1e-9);
        }
    }
}

/// The quality criterion on random tasks: the analytic search reaches at least the paper's search
/// quality (median of B_analytic / B_paper <= 1) from the same representatives, for the 7-DoF and 10-DoF
/// fixtures. The screened default is reported too (printed), it trades a little quality for speed.
#[test]
fn analytic_method_is_at_least_as_good_as_the_paper_method_on_random_tasks() {
    use vsa_nullspace::{OptimizeOptions, optimize};
    for chain in [lwr4(), lwr4_on_base()] {
        let mut ratios = Vec::new();
        let mut screened = Vec::new();
        for seed in 0..8 {
            let task = random_task(&chain, seed).unwrap();
            let paper = optimize(&chain, &task, &OptimizeOptions::paper(10)).unwrap();
            // The same representatives as the paper's procedure (samples uniform in every joint, all N).
            let analytic = optimize(
                &chain,
                &task,
                &OptimizeOptions {
                    method: SearchMethod::default(),
                    ..OptimizeOptions::paper(10)
                },
            )
            .unwrap();
            let fast = optimize(&chain, &task, &OptimizeOptions::screened(10)).unwrap();
            ratios.push(analytic.best.objective / paper.best.objective);
            screened.push(fast.best.objective / paper.best.objective);
        }
        ratios.sort_by(f64::total_cmp);
        screened.sort_by(f64::total_cmp);
        let median = 0.5 * (ratios[3] + ratios[4]);
        println!(
            "{} DoF: B_analytic / B_paper median {median:.4} (min {:.4}, max {:.4}); screened default median {:.4}",
            chain.dof(),
            ratios[0],
            ratios[7],
            0.5 * (screened[3] + screened[4])
        );
        // "No worse" up to the accuracy both searches stop at: where they find the same minimum the two values
        // differ in the ninth digit (inner KKT tolerance and the outer stopping rules), so 1e-6 relative.
        assert!(
            median <= 1.0 + 1e-6,
            "{} DoF: median ratio {median}",
            chain.dof()
        );
    }
}

#[test]
fn experiment_api_profiles_and_representative_study() {
    use vsa_nullspace::bench_support::{
        best_versus_representatives, local_minima, objective_along,
    };
    let chain = lwr4();
    let task = random_task(&chain, 1).unwrap();
    let samples = sample_manifold(&chain, &task.pose, 1, 0).unwrap();
    let (sweep, _) = self_motion_sweep(
        &chain,
        &task.pose,
        &samples[0],
        20,
        &SelfMotionOptions::default(),
    )
    .unwrap();
    let profile = objective_along(&chain, &task, &sweep).unwrap();
    assert_eq!(profile.len(), sweep.len());
    let mut eval = Evaluator::new(&chain, &task).unwrap();
    for (q, b) in sweep.iter().zip(&profile) {
        eval.reset_warm_start();
        assert_eq!(eval.objective(q).unwrap(), *b);
    }
    assert_eq!(local_minima(&[3.0, 1.0, 2.0, 0.5, 0.7]), vec![1, 3]);
    assert_eq!(local_minima(&[1.0, 2.0, 3.0]), vec![0]);
    assert!(local_minima(&[1.0]).is_empty());
    let ns = [1, 2, 4, 8];
    let study =
        best_versus_representatives(&chain, &task, &ns, 16, &SearchMethod::default(), 0).unwrap();
    assert_eq!(study.iter().map(|x| x.0).collect::<Vec<_>>(), ns);
    for w in study.windows(2) {
        assert!(
            w[1].1 <= w[0].1,
            "best B must not increase with N: {study:?}"
        );
    }
    assert!(
        best_versus_representatives(&chain, &task, &[0, 3], 16, &SearchMethod::default(), 0,)
            .is_err()
    );
}

/// More representatives never give a worse answer when the representative sets are nested (the same pool of
/// samples, farthest-point order): the finalists of a smaller N are among those of a larger one. The
/// confidence report counts the converged searches and how many reached the best.
#[test]
fn best_objective_is_monotone_in_nested_representatives() {
    use vsa_nullspace::{OptimizeOptions, optimize};
    for (chain, seed) in [(lwr4_on_base(), 1), (lwr4_on_base(), 4), (lwr4(), 2)] {
        let task = random_task(&chain, seed).unwrap();
        let mut last = f64::INFINITY;
        let mut converged = 0;
        for n in [2, 6, 12, 24] {
            let r = optimize(
                &chain,
                &task,
                &OptimizeOptions {
                    representatives: n,
                    samples: 48,
                    ..Default::default()
                },
            )
            .unwrap();
            let c = r.confidence;
            assert!(
                r.best.objective <= last,
                "{} DoF, task {seed}, N = {n}: {} > {last}",
                chain.dof(),
                r.best.objective
            );
            assert!(c.best_hits >= 1 && c.best_hits <= c.converged_searches);
            assert!(c.distinct_optima >= 1 && c.distinct_optima <= c.converged_searches);
            assert!(c.converged_searches >= converged && c.converged_searches <= n);
            last = r.best.objective;
            converged = c.converged_searches;
        }
        // Fewer finalists per prefix: fewer converged searches.
        let few = optimize(
            &chain,
            &task,
            &OptimizeOptions {
                representatives: 24,
                samples: 48,
                finalists: 1,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(few.confidence.converged_searches < converged);
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 24, ..Default::default() })]
    /// The envelope-theorem gradient of B equals central differences of B in every joint direction, over
    /// random postures (inside the limits, away from the stretched-arm singularity) and random targets.
    #[test]
    fn analytic_gradient_matches_finite_differences_proptest(
        seed in 0u64..10_000,
        raw in proptest::collection::vec(-1.0f64..1.0, 10),
        ten in proptest::bool::ANY,
    ) {
        let chain = if ten { lwr4_on_base() } else { lwr4() };
        let n = chain.dof();
        let task = random_task(&chain, seed).unwrap();
        let q: Vec<f64> = (0..n)
            .map(|i| {
                let (l, u) = (chain.lower_limits()[i].max(-3.0), chain.upper_limits()[i].min(3.0));
                let x = 0.5 * (l + u) + 0.45 * (u - l) * raw[i];
                if x.abs() < 0.3 { x + 0.3f64.copysign(x) } else { x }
            })
            .collect();
        let mut eval = Evaluator::new(&chain, &task).unwrap();
        let mut grad = vec![0.0; n];
        let b0 = eval.objective_and_gradient(&q, &mut grad).unwrap();
        let k0 = eval.last_stiffness().to_vec();
        let gnorm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
        let h = 1e-6;
        for l in 0..n {
            let mut vals = [0.0; 2];
            for (s, sign) in [1.0, -1.0].iter().enumerate() {
                let mut qs = q.clone();
                qs[l] += sign * h;
                eval.set_warm_stiffness(&k0).unwrap();
                vals[s] = eval.objective(&qs).unwrap();
            }
            let fd = (vals[0] - vals[1]) / (2.0 * h);
            proptest::prop_assert!(
                (fd - grad[l]).abs() <= 1e-4 * gnorm + 1e-7 * b0,
                "{} DoF, joint {l}: analytic {} vs FD {fd} (|g| {gnorm}, B {b0})",
                n,
                grad[l]
            );
        }
    }
}
