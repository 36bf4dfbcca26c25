//! The result document of the Table I identification (`fixtures/identify/table1_identify.json`), written by
//! the search in `research/table1_identify` (which includes this file) and read by the reproduction's
//! `identify` section.

use serde::{Deserialize, Serialize};

/// The physical scenario, in the units of the scenario files (degrees at the edge).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ScenarioDoc {
    /// Tool position of the 7-DoF arm (m, base frame).
    pub position: [f64; 3],
    /// Tool orientation (roll-pitch-yaw, deg).
    pub tool_rpy_deg: [f64; 3],
    /// Principal frame of `K_CD` in the tool frame (roll-pitch-yaw, deg).
    pub axes_rpy_deg: [f64; 3],
    /// Eigenvalues of both parts (N/m, Nm/rad).
    pub eigenvalues: [f64; 3],
    /// Joint stiffness bounds.
    pub k_min: f64,
    /// Joint stiffness bounds.
    pub k_max: f64,
    /// Arm mount distance from the platform's yaw axis (m).
    pub mount_offset: f64,
}

/// One system's confirmed result.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SystemDoc {
    /// Table I's row: axis errors (deg, null if undefined), eigenvalue errors (%), coupling.
    pub row: [Option<f64>; 5],
    /// The map's objective relative to `||K_CD||_G`.
    pub relative_objective: f64,
    /// Posture (rad; m for prismatic joints).
    pub q: Vec<f64>,
    /// Joint stiffness.
    pub k: Vec<f64>,
}

/// A confirmed scenario.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Candidate {
    /// Distance to the paper's Table I (RMS of the normalised entry errors), at the confirming effort.
    pub distance: f64,
    /// Search distance (see `distance::search_distance`) the search saw at its lower effort.
    pub search_distance: f64,
    /// Distance evaluations of the Nelder-Mead run that found it.
    pub evaluations: u64,
    /// Verdict: "reproduced", "close" or "not reproduced".
    pub verdict: String,
    /// The ten normalised entry errors (7 DoF row first).
    pub entry_errors: [f64; 10],
    /// Box coordinates.
    pub x: Vec<f64>,
    /// The scenario.
    pub scenario: ScenarioDoc,
    /// 7-DoF result.
    pub dof7: SystemDoc,
    /// 10-DoF result.
    pub dof10: SystemDoc,
}

/// One map's result.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MapResult {
    /// Map name.
    pub map: String,
    /// What it is.
    pub description: String,
    /// The best distinct scenarios, by distance.
    pub best: Vec<Candidate>,
    /// Around the best: per coordinate, the largest search distance after moving it by +-0.02 of its range
    /// (the best's own search distance is `best[0].search_distance`).
    pub sensitivity: Vec<f64>,
}

/// Our default scenario (fixtures/scenarios/lwr4_7dof.toml and lwr4_on_base_10dof.toml) for every map.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DefaultRow {
    /// Map name.
    pub map: String,
    /// Distance to the paper's Table I.
    pub distance: f64,
    /// 7-DoF row.
    pub dof7: [Option<f64>; 5],
    /// 10-DoF row.
    pub dof10: [Option<f64>; 5],
}

/// The whole document.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Document {
    /// What made it.
    pub generated_by: String,
    /// The paper's Table I (rows 7, 10 DoF).
    pub paper: [[f64; 5]; 2],
    /// Search settings.
    pub screen: usize,
    /// Search settings.
    pub starts: usize,
    /// Search settings.
    pub iterations: u64,
    /// Search settings.
    pub seed: u64,
    /// Representatives (exact map) or samples (other maps) in the search, 7 and 10 DoF.
    pub search_effort: [usize; 2],
    /// The same when confirming.
    pub confirm_effort: [usize; 2],
    /// Wall time of the whole identification (s).
    pub elapsed_s: f64,
    /// Per map.
    pub maps: Vec<MapResult>,
    /// Our default scenario through every map.
    pub default_scenario: Vec<DefaultRow>,
}
