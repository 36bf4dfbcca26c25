//! Kinematics benchmarks: FK, FK + Jacobian, dJ/dq, IK, SVD nullspace (see docs/PERFORMANCE.md).
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use vsa_benches::specialised::{Matrix6x7, lwr4_fk_jacobian};
use vsa_kinematics::{
    Chain, IkOptions, JacobianFrame, RankTolerance, SvdWorkspace, TaskSpace, compute_jacobian,
    compute_jacobian_derivative, forward_kinematics, solve_ik,
};

fn robot(name: &str, tip: &str) -> Chain {
    let path = format!(
        "{}/../fixtures/robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    Chain::from_urdf_file(path, None, tip).unwrap()
}

const Q7: [f64; 7] = [0.3, -0.7, 1.1, -1.3, 0.4, 0.9, -0.2];

fn fk_jacobian(c: &mut Criterion) {
    let mut g = c.benchmark_group("fk_jacobian");
    for (name, tip) in [("lwr4", "lwr_flange"), ("panda", "panda_flange")] {
        let chain = robot(name, tip);
        let mut data = chain.new_data();
        let q = if name == "panda" {
            [0.3, -0.7, 1.1, -1.3, 0.4, 0.9, -0.2]
        } else {
            Q7
        };
        g.bench_function(format!("{name}_fk"), |b| {
            b.iter(|| {
                forward_kinematics(&chain, &mut data, black_box(&q))
                    .unwrap()
                    .translation
                    .x
            })
        });
        for (label, frame) in [
            ("world_aligned", JacobianFrame::WorldAligned),
            ("tool", JacobianFrame::Tool),
        ] {
            g.bench_function(format!("{name}_fk_jacobian_{label}"), |b| {
                b.iter(|| {
                    compute_jacobian(&chain, &mut data, black_box(&q), frame).unwrap()[(0, 0)]
                })
            });
        }
        g.bench_function(format!("{name}_fk_jacobian_djdq"), |b| {
            b.iter(|| {
                compute_jacobian_derivative(
                    &chain,
                    &mut data,
                    black_box(&q),
                    JacobianFrame::WorldAligned,
                )
                .unwrap();
                data.dj_dq_tensor()[(0, 1)]
            })
        });
    }
    let mut js = Matrix6x7::zeros();
    g.bench_function("lwr4_fk_jacobian_specialised", |b| {
        b.iter(|| lwr4_fk_jacobian(black_box(&Q7), &mut js).0.x)
    });
    g.finish();
}

fn ik(c: &mut Criterion) {
    let mut g = c.benchmark_group("ik");
    for (name, tip) in [("lwr4", "lwr_flange"), ("panda", "panda_flange")] {
        let chain = robot(name, tip);
        let mut data = chain.new_data();
        let target = *forward_kinematics(&chain, &mut data, &Q7).unwrap();
        let seed: Vec<f64> = Q7
            .iter()
            .enumerate()
            .map(|(i, x)| x + 0.05 * (i as f64 - 3.0) / 3.0)
            .collect();
        let opts = IkOptions::default();
        g.bench_function(format!("{name}_nearby_seed"), |b| {
            b.iter(|| {
                let mut q = seed.clone();
                solve_ik(&chain, &mut data, black_box(&target), &mut q, &opts).unwrap();
                q[0]
            })
        });
        let far: Vec<f64> = Q7
            .iter()
            .enumerate()
            .map(|(i, x)| x + 0.3 * (i as f64 - 3.0) / 3.0)
            .collect();
        g.bench_function(format!("{name}_seed_0.3rad"), |b| {
            b.iter(|| {
                let mut q = far.clone();
                solve_ik(&chain, &mut data, black_box(&target), &mut q, &opts).unwrap();
                q[0]
            })
        });
    }
    g.finish();
}

fn svd(c: &mut Criterion) {
    let chain = robot("lwr4", "lwr_flange");
    let mut data = chain.new_data();
    let j = compute_jacobian(&chain, &mut data, &Q7, JacobianFrame::WorldAligned).unwrap();
    let jt = TaskSpace::SPATIAL.jacobian(j);
    let mut ws = SvdWorkspace::new(6, 7);
    let mut nb = nalgebra::DMatrix::zeros(7, 1);
    c.bench_function("svd/lwr4_nullspace_6x7", |b| {
        b.iter(|| {
            ws.decompose(black_box(&jt)).unwrap();
            ws.nullspace_into(RankTolerance::Default, &mut nb);
            nb[(0, 0)]
        })
    });
}

criterion_group!(benches, fk_jacobian, ik, svd);
criterion_main!(benches);
