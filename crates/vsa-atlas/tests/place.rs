//! Mount placement: the same computation as the atlas in base coordinates, the best placement minimises the
//! worst waypoint, bad input.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use vsa_atlas::{
    AtlasError, AtlasOptions, BasePlacement, Continuation, GridAxis, ToolPoint, atlas, place,
};
use vsa_nullspace::{OptimizeOptions, StiffnessFrame, StiffnessTask};

fn options(continuation: Continuation) -> AtlasOptions {
    AtlasOptions {
        optimize: OptimizeOptions {
            representatives: 5,
            ..OptimizeOptions::default()
        },
        continuation,
        ..AtlasOptions::default()
    }
}

/// Two waypoints in front of the 7-DoF arm (base coordinates of the unmoved base).
fn waypoints(chain: &vsa_kinematics::Chain) -> Vec<StiffnessTask> {
    vec![
        common::task(chain, [0.45, 0.15, 0.45]),
        common::task(chain, [0.40, -0.10, 0.50]),
    ]
}

#[test]
fn each_placement_is_the_atlas_of_the_waypoints_in_base_coordinates() {
    let chain = common::lwr4();
    let opts = options(Continuation::Off);
    let mut base_tasks = waypoints(&chain);
    // A world-frame stiffness: turned with the base.
    base_tasks[1].frame = StiffnessFrame::World;
    let moved = BasePlacement {
        x: 0.3,
        y: -0.2,
        yaw: 0.7,
    };
    // The same waypoints in the world, seen from a base at `moved`.
    let world: Vec<StiffnessTask> = base_tasks
        .iter()
        .map(|t| StiffnessTask {
            pose: moved.transform() * t.pose,
            stiffness: match t.frame {
                StiffnessFrame::World => t
                    .stiffness
                    .rotated(&moved.transform().rotation.inverse())
                    .unwrap(),
                _ => t.stiffness.clone(),
            },
            ..t.clone()
        })
        .collect();
    let region = [
        BasePlacement {
            x: 0.0,
            y: 0.0,
            yaw: 0.0,
        },
        moved,
    ];
    let p = place(&chain, &world, &region, &opts).unwrap();
    for (w, t) in base_tasks.iter().enumerate() {
        let pos = t.pose.translation.vector;
        let a = atlas(&chain, t, &[ToolPoint::from([pos.x, pos.y, pos.z])], &opts).unwrap();
        let want = a.entries[0].outcome.relative_objective().unwrap();
        let got = p.candidates[1].waypoints[w].relative_objective().unwrap();
        assert!(
            (got - want).abs() <= 1e-6 * want,
            "waypoint {w}: {got} vs {want}"
        );
    }
}

#[test]
fn the_best_placement_minimises_the_worst_waypoint_and_is_deterministic() {
    let chain = common::lwr4();
    let region = BasePlacement::grid(
        GridAxis::new("x", -0.1, 0.1, 2).unwrap(),
        GridAxis::new("y", -0.1, 0.1, 2).unwrap(),
        GridAxis::new("yaw", 0.0, 0.5, 2).unwrap(),
    )
    .unwrap();
    assert_eq!(region.len(), 8);
    assert_eq!(region[1].x, 0.1);
    assert_eq!(region[4].yaw, 0.5);
    let opts = options(Continuation::default());
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| place(&chain, &waypoints(&chain), &region, &opts).unwrap())
    };
    let p = run(2);
    assert_eq!(p, run(1));
    let best = p.best();
    let worst = best.worst.unwrap();
    for c in &p.candidates {
        assert_eq!(c.waypoints.len(), 2);
        if let (Some(w), Some(m)) = (c.worst, c.mean) {
            assert!(worst <= w);
            assert!(m <= w);
            let rel: Vec<f64> = c
                .waypoints
                .iter()
                .map(|o| o.relative_objective().unwrap())
                .collect();
            assert_eq!(w, rel[0].max(rel[1]));
        }
    }
    assert_eq!(best.reached, 2);
    // Continuation changes results across placements (same waypoint).
    let off = place(
        &chain,
        &waypoints(&chain),
        &region,
        &options(Continuation::Off),
    )
    .unwrap();
    assert_ne!(off, p);
}

#[test]
fn bad_input_and_no_reachable_placement() {
    let chain = common::lwr4();
    let opts = options(Continuation::Off);
    let here = [BasePlacement {
        x: 0.0,
        y: 0.0,
        yaw: 0.0,
    }];
    let far = [BasePlacement {
        x: 10.0,
        y: 0.0,
        yaw: 0.0,
    }];
    let none = place(&chain, &waypoints(&chain), &far, &opts).unwrap_err();
    assert!(
        matches!(
            none,
            AtlasError::NoReachablePlacement {
                placements: 1,
                waypoints: 2,
                best_reached: 0
            }
        ),
        "{none}"
    );
    assert!(none.to_string().contains("no placement reaches"));
    let e = place(&chain, &[], &here, &opts).unwrap_err();
    assert!(e.to_string().contains("waypoints"), "{e}");
    let e = place(&chain, &waypoints(&chain), &[], &opts).unwrap_err();
    assert!(e.to_string().contains("placements"), "{e}");
    let nan = [BasePlacement {
        x: 0.0,
        y: 0.0,
        yaw: f64::NAN,
    }];
    let e = place(&chain, &waypoints(&chain), &nan, &opts).unwrap_err();
    assert!(
        e.to_string().contains("placement 0") && e.to_string().contains("yaw"),
        "{e}"
    );
    assert!(
        BasePlacement::grid(
            GridAxis::fixed(0.0),
            GridAxis::fixed(0.0),
            GridAxis {
                start: 0.0,
                end: 1.0,
                count: 0
            }
        )
        .is_err()
    );
}
