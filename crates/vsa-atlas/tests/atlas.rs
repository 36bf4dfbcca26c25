//! The atlas: determinism for any thread count and block-aligned split, flatness where the robot is
//! translation invariant, nested representatives, bad input.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use vsa_atlas::{
    AtlasError, AtlasOptions, Continuation, Grid, GridAxis, Origin, PointOutcome, Reachability,
    SEEDS, ToolPoint, atlas, shard,
};
use vsa_nullspace::OptimizeOptions;
use vsa_nullspace::bench_support::random_task;

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// A 3 x 3 grid in front of the 7-DoF arm, at the height of the Table I scenario.
fn grid7() -> Vec<ToolPoint> {
    Grid {
        x: GridAxis::new("x", 0.3, 0.6, 3).unwrap(),
        y: GridAxis::new("y", -0.2, 0.4, 3).unwrap(),
        z: GridAxis::fixed(0.45),
    }
    .points()
    .unwrap()
}

fn options(continuation: Continuation) -> AtlasOptions {
    AtlasOptions {
        optimize: OptimizeOptions {
            representatives: 6,
            ..AtlasOptions::default().optimize
        },
        continuation,
        ..AtlasOptions::default()
    }
}

/// Outcomes as bits, so that equality is bit for bit.
fn bits(outcomes: &[PointOutcome]) -> Vec<String> {
    outcomes
        .iter()
        .map(|o| match o {
            PointOutcome::Reachable(s) => format!(
                "{:x} {:?} {:?} {} {:x} {:?}",
                s.objective.to_bits(),
                s.q.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                s.k.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                s.minima,
                s.spread.to_bits(),
                s.origin
            ),
            PointOutcome::Unreachable(u) => format!("{u:?}"),
        })
        .collect()
}

#[test]
fn results_are_identical_for_any_thread_count_and_block_aligned_split() {
    let chain = common::lwr4();
    let task = common::task(&chain, [0.45, 0.15, 0.45]);
    let points = grid7();
    let blocks = Continuation::Blocks {
        size: 4,
        neighbours: 3,
    };
    for continuation in [blocks, Continuation::Off] {
        let opts = options(continuation);
        let run = |pts: &[ToolPoint], threads: usize| {
            let a = pool(threads).install(|| atlas(&chain, &task, pts, &opts).unwrap());
            a.entries.into_iter().map(|e| e.outcome).collect::<Vec<_>>()
        };
        let one = bits(&run(&points, 1));
        assert_eq!(
            one,
            bits(&run(&points, 2)),
            "{continuation:?}: 1 vs 2 threads"
        );
        for count in [2, 3] {
            let mut parts = Vec::new();
            for i in 0..count {
                let r = shard(points.len(), continuation.block(), i, count).unwrap();
                parts.extend(run(&points[r], 2));
            }
            assert_eq!(one, bits(&parts), "{continuation:?}: {count} shards");
        }
    }
    // Without continuation any split works; with it, the block is what a point depends on.
    let off = options(Continuation::Off);
    let whole = atlas(&chain, &task, &points, &off).unwrap();
    let tail = atlas(&chain, &task, &points[5..], &off).unwrap();
    assert_eq!(whole.entries[5..], tail.entries[..]);
}

#[test]
fn continuation_makes_the_10_dof_atlas_flat_over_the_base_range() {
    // The base moves +-5 m in x and y: the best B cannot depend on the tool position inside that range.
    let chain = common::lwr4_on_base();
    let task = common::task(&chain, [0.65, 0.15, 0.85]);
    let points = Grid {
        x: GridAxis::new("x", -3.0, 3.0, 4).unwrap(),
        y: GridAxis::new("y", -3.0, 3.0, 4).unwrap(),
        z: GridAxis::fixed(0.85),
    }
    .points()
    .unwrap();
    let range = |continuation| {
        let a = atlas(&chain, &task, &points, &options(continuation)).unwrap();
        let rel: Vec<f64> = a
            .entries
            .iter()
            .map(|e| e.outcome.relative_objective().unwrap())
            .collect();
        let lo = rel.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = rel.iter().copied().fold(0.0, f64::max);
        let from_neighbours = a
            .entries
            .iter()
            .filter(|e| {
                matches!(
                    e.outcome.solution().unwrap().origin,
                    Origin::Neighbour { .. }
                )
            })
            .count();
        ((hi - lo) / lo, from_neighbours)
    };
    let (flat, helped) = range(Continuation::default());
    assert!(flat <= 1e-6, "continuation: relative range {flat:e}");
    assert!(helped > 0);
    // Without continuation, N = 6 finds different local minima at different points; no neighbours help.
    let (rough, none) = range(Continuation::Off);
    assert!(
        rough > 1e-2,
        "without continuation: relative range {rough:e}"
    );
    assert_eq!(none, 0);
    // No neighbours: the same as without continuation.
    let (zero, _) = range(Continuation::Blocks {
        size: 64,
        neighbours: 0,
    });
    assert_eq!(zero, rough);
}

#[test]
fn more_nested_representatives_never_give_a_worse_point() {
    // The single-pose search with a fixed sample set, and the atlas's own search (batches of 10 from a
    // growing sample pool; N = 20 is two batches).
    let single = |n| OptimizeOptions {
        representatives: n,
        samples: 20,
        ..OptimizeOptions::default()
    };
    let searches: [&dyn Fn(usize) -> OptimizeOptions; 2] = [&single, &AtlasOptions::point_search];
    for (chain, seed) in [(common::lwr4(), 2), (common::lwr4_on_base(), 1)] {
        let task = random_task(&chain, seed).unwrap();
        let p = task.pose.translation.vector;
        let points: Vec<ToolPoint> = [0.0, 0.02, -0.03]
            .iter()
            .map(|d| ToolPoint::from([p.x + d, p.y, p.z]))
            .collect();
        for (s, search) in searches.iter().enumerate() {
            let mut last = vec![f64::INFINITY; points.len()];
            for n in [2, 5, 10, 20] {
                let opts = AtlasOptions {
                    optimize: search(n),
                    continuation: Continuation::Off,
                    ..AtlasOptions::default()
                };
                let a = atlas(&chain, &task, &points, &opts).unwrap();
                for (i, e) in a.entries.iter().enumerate() {
                    let b = e.outcome.solution().map_or(f64::INFINITY, |s| s.objective);
                    assert!(
                        b <= last[i],
                        "{} DoF, search {s}, N = {n}, point {i}: {b} > {}",
                        chain.dof(),
                        last[i]
                    );
                    last[i] = b;
                }
            }
        }
    }
}

#[test]
fn every_point_reports_its_errors_posture_and_residual() {
    let chain = common::lwr4();
    let task = common::task(&chain, [0.45, 0.15, 0.45]);
    let mut points = grid7();
    points.truncate(2);
    // Out of reach: 3 m away.
    points.push(ToolPoint::from([3.0, 0.0, 0.45]));
    // An orientation of its own.
    let turned = vsa_kinematics::rotation_from_rpy([std::f64::consts::PI, 0.0, 1.2]);
    points.push(ToolPoint {
        position: [0.45, 0.15, 0.45],
        rotation: Some(turned),
    });
    let a = atlas(&chain, &task, &points, &options(Continuation::default())).unwrap();
    assert_eq!(a.reachable(), 3);
    for e in [&a.entries[0], &a.entries[1], &a.entries[3]] {
        let s = e.outcome.solution().unwrap();
        assert_eq!((s.q.len(), s.k.len()), (7, 7));
        assert!(s.position_error < 1e-9 && s.rotation_error < 1e-9);
        assert!((s.relative_objective - s.objective / a.scale).abs() < 1e-15);
        assert!(s.errors.is_some() && s.minima >= 1 && s.spread >= 0.0);
        assert!(s.converged_searches >= 1);
    }
    let PointOutcome::Unreachable(u) = a.entries[2].outcome else {
        panic!("3 m away is reachable?");
    };
    assert!(u.tries > 0 && u.position_error > 1.0);
    assert!((a.entries[3].pose.rotation.matrix() - turned.matrix()).norm() < 1e-15);
    assert_ne!(a.entries[3].outcome, a.entries[0].outcome);
}

#[test]
fn the_probe_finds_poses_far_out_of_reach_with_a_few_ik_attempts() {
    let chain = common::lwr4();
    let task = common::task(&chain, [0.45, 0.15, 0.45]);
    let mut points = grid7();
    points.truncate(3);
    // 3 m and 1.5 m away: far beyond the arm's reach of about 1.1 m.
    points.push(ToolPoint::from([3.0, 0.0, 0.45]));
    points.push(ToolPoint::from([1.5, 0.0, 0.45]));
    let run = |reachability| {
        let opts = AtlasOptions {
            reachability,
            ..options(Continuation::default())
        };
        atlas(&chain, &task, &points, &opts).unwrap().entries
    };
    let (probe, search) = (run(Reachability::default()), run(Reachability::Search));
    // The reachable points do not depend on how the others were found out of reach.
    assert_eq!(probe[..3], search[..3]);
    for i in 3..5 {
        let (PointOutcome::Unreachable(p), PointOutcome::Unreachable(s)) =
            (&probe[i].outcome, &search[i].outcome)
        else {
            panic!("point {i} is out of reach");
        };
        // At most 10 random attempts and one per reached neighbour, against 10 per sample wanted (2 per
        // representative of the first batch).
        assert!(p.tries <= 10 + SEEDS, "point {i}: {} tries", p.tries);
        assert_eq!(s.tries, 10 * 2 * AtlasOptions::BATCH, "point {i}");
        assert!(p.position_error > 0.3 && s.position_error > 0.3);
    }
    // A residual threshold above the miss: every point runs its search.
    assert_eq!(run(Reachability::Probe { residual: 10.0 }), search);
}

#[test]
fn bad_input_is_an_error_naming_what_is_wrong() {
    let chain = common::lwr4();
    let task = common::task(&chain, [0.45, 0.15, 0.45]);
    let opts = AtlasOptions::default();
    let empty = atlas(&chain, &task, &[], &opts).unwrap_err();
    assert!(matches!(empty, AtlasError::Empty { .. }), "{empty}");
    let mut points = grid7();
    points[4].position[1] = f64::NAN;
    let nan = atlas(&chain, &task, &points, &opts).unwrap_err();
    assert!(
        nan.to_string().contains("tool point 4") && nan.to_string().contains('y'),
        "{nan}"
    );
    let zero = AtlasOptions {
        continuation: Continuation::Blocks {
            size: 0,
            neighbours: 1,
        },
        ..AtlasOptions::default()
    };
    assert!(atlas(&chain, &task, &grid7(), &zero).is_err());
    let no_reps = AtlasOptions {
        optimize: OptimizeOptions {
            representatives: 0,
            ..OptimizeOptions::default()
        },
        ..AtlasOptions::default()
    };
    assert!(atlas(&chain, &task, &grid7(), &no_reps).is_err());
    for residual in [f64::NAN, -0.01, f64::INFINITY] {
        let probe = AtlasOptions {
            reachability: Reachability::Probe { residual },
            ..AtlasOptions::default()
        };
        let err = atlas(&chain, &task, &grid7(), &probe)
            .unwrap_err()
            .to_string();
        assert!(err.contains("reachability probe residual"), "{err}");
    }
    let wrong = common::task(&common::lwr4_on_base(), [0.45, 0.15, 0.45]);
    assert!(atlas(&chain, &wrong, &grid7(), &opts).is_err());
    assert!(GridAxis::new("x", 0.0, 1.0, 0).is_err());
    assert!(matches!(
        shard(10, 1, 3, 2),
        Err(AtlasError::InvalidShard { .. })
    ));
}

#[test]
fn progress_counts_every_point_once() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    struct Count(AtomicUsize);
    impl vsa_atlas::Progress for Count {
        fn advance(&self, points: usize) {
            self.0.fetch_add(points, Ordering::Relaxed);
        }
    }
    let chain = common::lwr4();
    let task = common::task(&chain, [0.45, 0.15, 0.45]);
    let count = Count(AtomicUsize::new(0));
    let points = grid7();
    let opts = options(Continuation::Off);
    let a = vsa_atlas::atlas_with_progress(&chain, &task, &points, &opts, &count).unwrap();
    assert_eq!(count.0.load(Ordering::Relaxed), points.len());
    assert_eq!(a, atlas(&chain, &task, &points, &opts).unwrap());
}
