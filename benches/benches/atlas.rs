//! Atlas benchmarks (see docs/PERFORMANCE.md and docs/SCALING.md): a 4 x 4 slice of tool positions with
//! N = 10 representatives per point and continuation, on the 7-DoF arm and the 10-DoF system, with 1 and 2
//! threads; the throughput is in points per second. Short runs: `cargo bench -p vsa-benches --bench atlas --
//! --warm-up-time 1 --measurement-time 3`.
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Rotation3;
use vsa_atlas::{AtlasOptions, Grid, GridAxis, ToolPoint, atlas};
use vsa_kinematics::{Chain, pose_from_xyz_rpy, rotation_from_rpy};
use vsa_nullspace::{StiffnessFrame, StiffnessTask};
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};

fn robot(name: &str) -> Chain {
    let path = format!(
        "{}/../fixtures/robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    Chain::from_urdf_file(path, None, "lwr_flange").unwrap()
}

/// The Table I task (fixtures/scenarios) at `position`.
fn task(chain: &Chain, position: [f64; 3]) -> StiffnessTask {
    let d = |v: [f64; 3]| v.map(f64::to_radians);
    let axes = rotation_from_rpy(d([20.0, -30.0, 45.0]));
    StiffnessTask {
        pose: pose_from_xyz_rpy(position, d([180.0, 0.0, 30.0])),
        stiffness: CartesianStiffness::from_principal_axes(
            &Rotation3::from_matrix_unchecked(*axes.matrix()),
            [2.0, 5.0, 10.0],
            [2.0, 5.0, 10.0],
        )
        .unwrap(),
        frame: StiffnessFrame::Tool,
        weights: WeightMatrix::paper_eq17(),
        bounds: JointStiffnessBounds::uniform(chain.dof(), 0.01, 100.0).unwrap(),
    }
}

fn slice(x: (f64, f64), z: f64) -> Vec<ToolPoint> {
    Grid {
        x: GridAxis::new("x", x.0, x.1, 4).unwrap(),
        y: GridAxis::new("y", -0.3, 0.3, 4).unwrap(),
        z: GridAxis::fixed(z),
    }
    .points()
    .unwrap()
}

fn atlas_slice(c: &mut Criterion) {
    let mut g = c.benchmark_group("atlas_4x4_N10");
    g.sample_size(10).measurement_time(Duration::from_secs(3));
    for (label, name, x, z, mount) in [
        ("n7", "lwr4", (0.3, 0.6), 0.45, [0.45, 0.15, 0.45]),
        ("n10", "lwr4_on_base", (0.5, 0.8), 0.85, [0.65, 0.15, 0.85]),
    ] {
        let chain = robot(name);
        let t = task(&chain, mount);
        let points = slice(x, z);
        let opts = AtlasOptions::default();
        g.throughput(Throughput::Elements(points.len() as u64));
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            g.bench_function(format!("{label}_{threads}threads"), |b| {
                b.iter(|| pool.install(|| black_box(atlas(&chain, &t, &points, &opts).unwrap())))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, atlas_slice);
criterion_main!(benches);
