//! Stiffness-solver benchmarks (see docs/PERFORMANCE.md).
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{DMatrix, Rotation3, Unit, Vector3};
use vsa_kinematics::{Chain, JacobianFrame, TaskSpace, compute_jacobian};
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, SolveMethod, SolveOptions, StiffnessSolver,
    WarmStart, WeightMatrix, cartesian_stiffness,
};

fn robot(name: &str, tip: &str) -> Chain {
    let path = format!(
        "{}/../fixtures/robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    Chain::from_urdf_file(path, None, tip).unwrap()
}

fn jacobian(chain: &Chain, q: &[f64]) -> DMatrix<f64> {
    let mut data = chain.new_data();
    TaskSpace::SPATIAL.jacobian(compute_jacobian(chain, &mut data, q, JacobianFrame::Tool).unwrap())
}

fn target() -> CartesianStiffness {
    let p = Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8)), 0.7);
    CartesianStiffness::from_principal_axes(&p, [500.0, 1500.0, 3000.0], [20.0, 60.0, 150.0])
        .unwrap()
}

fn stiffness(c: &mut Criterion) {
    let g = WeightMatrix::paper_eq17();
    let tgt = target();
    let mut solver = StiffnessSolver::new();
    let mut out = solver
        .solve(
            &jacobian(&robot("ur5", "ur_tool"), &[0.3, -1.2, 1.4, -0.8, 1.2, 0.4]),
            &tgt,
            &g,
            &JointStiffnessBounds::uniform(6, 10.0, 1e4).unwrap(),
            &SolveOptions::default(),
        )
        .unwrap();

    // n = 6: exact bounded linear solve.
    let ur5 = jacobian(&robot("ur5", "ur_tool"), &[0.3, -1.2, 1.4, -0.8, 1.2, 0.4]);
    let b6 = JointStiffnessBounds::uniform(6, 10.0, 1e4).unwrap();
    let lean = SolveOptions {
        error_vector: false,
        ..SolveOptions::default()
    };
    for (label, opts) in [
        ("n6_exact_bounded", lean),
        (
            "n6_exact_bounded_with_error_vector",
            SolveOptions::default(),
        ),
    ] {
        c.bench_function(&format!("stiffness/{label}"), |b| {
            b.iter(|| {
                solver
                    .solve_into(black_box(&ur5), &tgt, &g, &b6, &opts, &mut out)
                    .unwrap();
                out.objective
            })
        });
    }

    let q7 = [0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];
    let q10 = [0.2, -0.1, 0.4, 0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];
    for (name, q) in [("n7", &q7[..]), ("n10", &q10[..])] {
        let chain = if name == "n7" {
            robot("lwr4", "lwr_flange")
        } else {
            robot("lwr4_on_base", "lwr_flange")
        };
        let n = chain.dof();
        let j = jacobian(&chain, q);
        let bounds = JointStiffnessBounds::uniform(n, 10.0, 1e4).unwrap();
        let local = SolveOptions {
            method: SolveMethod::Local,
            error_vector: false,
            ..SolveOptions::default()
        };
        c.bench_function(
            &format!("stiffness/{name}_local_from_compliance_fit"),
            |b| {
                b.iter(|| {
                    solver
                        .solve_into(black_box(&j), &tgt, &g, &bounds, &local, &mut out)
                        .unwrap();
                    out.objective
                })
            },
        );
        let global = SolveOptions {
            error_vector: false,
            ..SolveOptions::default()
        };
        c.bench_function(&format!("stiffness/{name}_global"), |b| {
            b.iter(|| {
                solver
                    .solve_into(black_box(&j), &tgt, &g, &bounds, &global, &mut out)
                    .unwrap();
                out.objective
            })
        });
        // Warm re-solve after a 0.05 rad posture step (what the nullspace search does).
        solver
            .solve_into(&j, &tgt, &g, &bounds, &global, &mut out)
            .unwrap();
        let k0 = out.k.clone();
        let q2: Vec<f64> = q
            .iter()
            .enumerate()
            .map(|(i, x)| x + if i % 2 == 0 { 0.05 } else { -0.05 })
            .collect();
        let j2 = jacobian(&chain, &q2);
        c.bench_function(&format!("stiffness/{name}_warm_after_0.05rad_step"), |b| {
            b.iter(|| {
                solver
                    .solve_warm_into(
                        black_box(&j2),
                        &tgt,
                        &g,
                        &bounds,
                        WarmStart {
                            k0: &k0,
                            options: &global,
                        },
                        &mut out,
                    )
                    .unwrap();
                out.objective
            })
        });
    }
    // One K_C(k) evaluation (eq. 4) through the public allocating API, for reference.
    let j = jacobian(&robot("lwr4", "lwr_flange"), &q7);
    c.bench_function("stiffness/eq4_cartesian_stiffness_n7_alloc", |b| {
        b.iter(|| {
            cartesian_stiffness(
                black_box(&j),
                &[300.0, 200.0, 150.0, 100.0, 50.0, 40.0, 30.0],
            )
            .unwrap()
        })
    });
}

criterion_group!(benches, stiffness);
criterion_main!(benches);
