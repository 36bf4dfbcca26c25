//! Best bounded joint stiffness against an independent implementation: scipy's trust-region least squares
//! from 60 starts (fixtures/reference/stiffness_scipy.json, made by generate_stiffness_scipy.py) on the 6-DoF
//! and 7-DoF fixtures with Pinocchio's tool-frame Jacobians.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::DMatrix;
use serde::Deserialize;
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, SolveOptions, StiffnessSolver, WeightMatrix,
};

#[derive(Deserialize)]
struct Case {
    robot: String,
    jacobian: Vec<Vec<f64>>,
    target: Vec<Vec<f64>>,
    k: Vec<f64>,
    objective: f64,
}

#[derive(Deserialize)]
struct Reference {
    weights: Vec<Vec<f64>>,
    k_min: f64,
    k_max: f64,
    cases: Vec<Case>,
}

fn matrix(rows: &[Vec<f64>]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), rows[0].len(), |r, c| rows[r][c])
}

#[test]
fn optimum_matches_scipy() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/reference/stiffness_scipy.json"
    );
    let reference: Reference =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let g = WeightMatrix::new(matrix(&reference.weights)).unwrap();
    let mut solver = StiffnessSolver::new();
    for (i, case) in reference.cases.iter().enumerate() {
        let j = matrix(&case.jacobian);
        let n = j.ncols();
        let target = CartesianStiffness::new(matrix(&case.target)).unwrap();
        let bounds = JointStiffnessBounds::uniform(n, reference.k_min, reference.k_max).unwrap();
        let sol = solver
            .solve(&j, &target, &g, &bounds, &SolveOptions::default())
            .unwrap();
        // Never worse than the independent optimum, and (unique optimum) the same stiffness.
        let rel = (sol.objective - case.objective) / case.objective;
        assert!(
            rel < 1e-9,
            "case {i} ({}): ours {} vs scipy {}",
            case.robot,
            sol.objective,
            case.objective
        );
        if rel > -1e-6 {
            for (a, b) in sol.k.iter().zip(&case.k) {
                assert!(
                    (a - b).abs() <= 1e-5 * b,
                    "case {i} ({}): k = {:?} vs scipy {:?}",
                    case.robot,
                    sol.k,
                    case.k
                );
            }
        } else {
            println!(
                "case {i} ({}): ours {} better than scipy {}",
                case.robot, sol.objective, case.objective
            );
        }
    }
}
