//! `table1_rows.json`: every row of our Table I with what is needed to recompute it from the URDF alone
//! (robot, base, tip, posture, joint stiffness and its bounds, the target tool pose, the frame of the
//! matrices, the desired and the obtained stiffness, the weights of the norm, and the errors with the keys of
//! `vsa stiffness --json`). `scripts/recompute_table1.py` recomputes every row with numpy alone.

use std::path::{Path, PathBuf};

use anyhow::Result;
use serde::Serialize;
use vsa_io::ErrorsDocument;
use vsa_nullspace::StiffnessFrame;

use super::ScenarioRun;

/// One row of Table I.
#[derive(Debug, Serialize)]
pub struct Row {
    /// "7 DoF" or "10 DoF".
    pub system: String,
    /// The posture search.
    pub method: String,
    /// The scenario file.
    pub scenario: String,
    /// The robot's URDF (relative to the repository root).
    pub robot: String,
    /// The base link (`null`: the URDF's root).
    pub base: Option<String>,
    /// The tip link.
    pub tip: String,
    /// The posture (rad; m for prismatic joints).
    pub q: Vec<f64>,
    /// The joint stiffness.
    pub k: Vec<f64>,
    /// The lower bounds of the joint stiffness.
    pub k_min: Vec<f64>,
    /// The upper bounds of the joint stiffness.
    pub k_max: Vec<f64>,
    /// The desired tool pose in the base frame.
    pub pose: PoseDoc,
    /// The frame of the two matrices and of the errors: "tool" or "world" (base axes at the tool point).
    pub frame: &'static str,
    /// Desired stiffness (6 x 6, rows), translation first.
    pub desired_stiffness: Vec<Vec<f64>>,
    /// Obtained stiffness `(J diag(1/k) J^T)^-1` (6 x 6, rows).
    pub obtained_stiffness: Vec<Vec<f64>>,
    /// The weights G of the norm `||A||_G = sqrt(sum g_ij a_ij^2)` (6 x 6, rows): B = ||K_C - K_CD||_G.
    pub weights: Vec<Vec<f64>>,
    /// Eq. (11), as `vsa stiffness --json` prints it.
    pub errors: ErrorsDocument,
}

/// A tool pose: position and rotation matrix (columns: the tool axes in base coordinates).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct PoseDoc {
    /// Position of the tool origin (m).
    pub position: [f64; 3],
    /// Rotation matrix (rows).
    pub rotation: [[f64; 3]; 3],
}

fn rows_of(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}

/// Writes `table1_rows.json` into `out`.
pub fn write(runs: &[(&'static str, ScenarioRun)], out: &Path) -> Result<PathBuf> {
    let mut rows = Vec::new();
    for (label, r) in runs {
        let sc = r.scenario();
        let pose = &sc.task.pose;
        let rot = pose.rotation.matrix();
        let pose = PoseDoc {
            position: pose.translation.vector.into(),
            rotation: std::array::from_fn(|i| std::array::from_fn(|j| rot[(i, j)])),
        };
        for (method, res, e, _) in r.methods() {
            rows.push(Row {
                system: label.to_string(),
                method: method.to_string(),
                scenario: sc.file.clone(),
                robot: sc.robot.clone(),
                base: None,
                tip: sc.tip.clone(),
                q: res.best.q.clone(),
                k: res.solution.k.clone(),
                k_min: sc.task.bounds.k_min().to_vec(),
                k_max: sc.task.bounds.k_max().to_vec(),
                pose,
                frame: match sc.task.frame {
                    StiffnessFrame::Tool => "tool",
                    StiffnessFrame::World => "world",
                },
                desired_stiffness: rows_of(sc.task.stiffness.matrix()),
                obtained_stiffness: rows_of(&res.solution.cartesian),
                weights: rows_of(sc.task.weights.matrix()),
                errors: ErrorsDocument::from(e),
            });
        }
    }
    let path = out.join("table1_rows.json");
    std::fs::write(&path, serde_json::to_string_pretty(&rows)? + "\n")?;
    Ok(path)
}
