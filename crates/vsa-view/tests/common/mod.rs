//! Shared inputs of the tests: the LWR4 fixture with the task of `fixtures/tasks/lwr4_paper_like.toml`
//! (pose, eq. 9 stiffness, eq. 17 weights, bounds) built in code, and a small posture search.
#![allow(dead_code)]

use vsa_kinematics::{Chain, pose_from_xyz_rpy, rotation_from_rpy};
use vsa_nullspace::{OptimizeOptions, OptimizeResult, StiffnessFrame, StiffnessTask, optimize};
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};

pub type TestResult = Result<(), Box<dyn std::error::Error>>;

pub fn robot(file: &str, tip: &str) -> Result<Chain, Box<dyn std::error::Error>> {
    let urdf = format!(
        "{}/../../fixtures/robots/{file}",
        env!("CARGO_MANIFEST_DIR")
    );
    Ok(Chain::from_urdf_file(urdf, None, tip)?)
}

pub fn lwr4() -> Result<Chain, Box<dyn std::error::Error>> {
    robot("lwr4.urdf", "lwr_flange")
}

/// The task of `fixtures/tasks/lwr4_paper_like.toml`.
pub fn paper_like_task(
    chain: &Chain,
    frame: StiffnessFrame,
) -> Result<StiffnessTask, Box<dyn std::error::Error>> {
    let d = std::f64::consts::PI / 180.0;
    let pose = pose_from_xyz_rpy([0.45, 0.1, 0.55], [180.0 * d, 0.0, 0.0]);
    let axes = rotation_from_rpy([0.0, 0.0, 30.0 * d]);
    Ok(StiffnessTask {
        pose,
        stiffness: CartesianStiffness::from_principal_axes(
            &axes,
            [500.0, 1500.0, 3000.0],
            [20.0, 60.0, 150.0],
        )?,
        frame,
        weights: WeightMatrix::paper_eq17(),
        bounds: JointStiffnessBounds::uniform(chain.dof(), 10.0, 1e4)?,
    })
}

/// A posture search with 6 representatives (what `vsa optimize --representatives 6` runs).
pub fn search(
    chain: &Chain,
    task: &StiffnessTask,
) -> Result<OptimizeResult, Box<dyn std::error::Error>> {
    let opts = OptimizeOptions {
        representatives: 6,
        screen_iterations: 5,
        ..OptimizeOptions::default()
    };
    Ok(optimize(chain, task, &opts)?)
}

/// `|a - b| <= tol * max(1, |a|, |b|)`.
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * 1f64.max(a.abs()).max(b.abs())
}
