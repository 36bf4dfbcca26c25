//! Quality of the global mode: on random tasks for the 7-DoF and 10-DoF fixtures the default global solve
//! (automatic number of starts: 10 for n = 7, 16 for n = 10) must match the best of 24 starts (same machinery, more random starts) on >= 99 % of cases.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::{Rotation3, Unit, Vector3};
use vsa_kinematics::{Chain, JacobianFrame, TaskSpace, compute_jacobian};
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, SolveOptions, StiffnessSolver, WeightMatrix,
};

fn robot(name: &str) -> Chain {
    let path = format!(
        "{}/../../fixtures/robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    Chain::from_urdf_file(path, None, "lwr_flange").unwrap()
}

/// Deterministic pseudo-random numbers in [0, 1) (the test must replay exactly).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn run(name: &str, cases: usize, seed: u64) -> (usize, usize, f64) {
    let chain = robot(name);
    let n = chain.dof();
    let mut data = chain.new_data();
    let mut rng = Lcg(seed);
    let g = WeightMatrix::paper_eq17();
    let bounds = JointStiffnessBounds::uniform(n, 10.0, 1e4).unwrap();
    let mut solver = StiffnessSolver::new();
    let (mut matched, mut total, mut worst) = (0, 0, 1.0f64);
    for _ in 0..cases {
        let q: Vec<f64> = chain
            .lower_limits()
            .iter()
            .zip(chain.upper_limits())
            .map(|(l, h)| {
                let (l, h) = (l.max(-2.5), h.min(2.5));
                l + (h - l) * (0.1 + 0.8 * rng.next())
            })
            .collect();
        let jt = TaskSpace::SPATIAL
            .jacobian(compute_jacobian(&chain, &mut data, &q, JacobianFrame::Tool).unwrap());
        let axis = Vector3::new(rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5);
        let p = Rotation3::from_axis_angle(&Unit::new_normalize(axis), 6.0 * rng.next());
        let lt = [
            200.0 + 800.0 * rng.next(),
            1000.0 + 1000.0 * rng.next(),
            2000.0 + 2000.0 * rng.next(),
        ];
        let lr = [
            10.0 + 40.0 * rng.next(),
            50.0 + 50.0 * rng.next(),
            100.0 + 100.0 * rng.next(),
        ];
        let target = CartesianStiffness::from_principal_axes(&p, lt, lr).unwrap();
        let Ok(default) = solver.solve(&jt, &target, &g, &bounds, &SolveOptions::default()) else {
            continue;
        };
        let best24 = solver
            .solve(
                &jt,
                &target,
                &g,
                &bounds,
                &SolveOptions {
                    starts: 24,
                    seed: 99,
                    ..SolveOptions::default()
                },
            )
            .unwrap();
        total += 1;
        let ratio = default.objective / best24.objective.min(default.objective);
        worst = worst.max(ratio);
        if ratio <= 1.0 + 1e-6 {
            matched += 1;
        }
    }
    (matched, total, worst)
}

#[test]
fn global_mode_matches_the_best_of_24_starts() {
    for (name, seed) in [("lwr4", 7u64), ("lwr4_on_base", 10u64)] {
        let (matched, total, worst) = run(name, 150, seed);
        println!(
            "{name}: default global matched the best of 24 starts on {matched}/{total}; worst ratio {worst:.4}"
        );
        assert!(total >= 140, "{name}: only {total} valid cases");
        assert!(
            matched as f64 >= 0.99 * total as f64,
            "{name}: matched {matched}/{total}, worst ratio {worst}"
        );
    }
}
