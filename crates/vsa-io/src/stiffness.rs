//! The `stiffness` document: the best joint stiffness at a fixed posture.

use nalgebra::Matrix6xX;
use serde::{Deserialize, Serialize};
use vsa_kinematics::{Chain, compute_jacobian};
use vsa_stiffness::{
    ErrorVector, SolveOptions, StiffnessError, StiffnessSolution, StiffnessSolver,
};

use crate::error::{IoError, Result};
use crate::names::{AxisDefined, JointBound, SolverMethod, SolverStop, TaskFrame};
use crate::resolve::Task;
use crate::task_space::{direction_names, rank_hint};
use crate::{check_q, matrix_rows, names_of};

/// The error vector of eq. (11) (spatial tasks only).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ErrorsDocument {
    /// Rotation between the translational principal frames (degrees; `null` when undefined).
    pub axis_t_deg: Option<f64>,
    /// Rotation between the rotational principal frames (degrees; `null` when undefined).
    pub axis_r_deg: Option<f64>,
    /// How well `axis_t_deg` is defined.
    pub axis_t_defined: AxisDefined,
    /// How well `axis_r_deg` is defined.
    pub axis_r_defined: AxisDefined,
    /// Mean relative error of the translational eigenvalues (fraction).
    pub rel_t: f64,
    /// Mean relative error of the rotational eigenvalues (fraction).
    pub rel_r: f64,
    /// Largest absolute coupling entry of the obtained stiffness.
    pub coupling: f64,
}

impl From<&ErrorVector> for ErrorsDocument {
    fn from(e: &ErrorVector) -> Self {
        ErrorsDocument {
            axis_t_deg: e.axis_t.angle_deg,
            axis_r_deg: e.axis_r.angle_deg,
            axis_t_defined: e.axis_t.definition.into(),
            axis_r_defined: e.axis_r.definition.into(),
            rel_t: e.rel_t,
            rel_r: e.rel_r,
            coupling: e.coupling,
        }
    }
}

/// Most starts of the stiffness solve a run accepts: beyond it the number is probably a mistake (10 000
/// starts take about 0.4 s; 10^8 take an hour and 8 GB).
pub const MAX_STARTS: usize = 1_000_000;

/// Checks that a number of starts given by a user is at most [`MAX_STARTS`].
pub fn check_starts(starts: usize) -> Result<()> {
    if starts > MAX_STARTS {
        return Err(IoError::Argument {
            input: crate::Input::Starts,
            message: format!(
                " = {starts}: more than {MAX_STARTS} starts of the stiffness solve is probably a mistake \
                 (10 000 take about 0.4 s)"
            ),
        });
    }
    Ok(())
}

/// Options of [`StiffnessDocument::compute`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StiffnessRun {
    /// Starts of the global search (0 = automatic).
    pub starts: usize,
    /// Seed of the random starts.
    pub seed: u64,
}

/// Best joint stiffness at a posture (`vsa stiffness --json`); [`crate::from_json`] reads it back.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StiffnessDocument {
    /// The posture (rad or m).
    pub q: Vec<f64>,
    /// Joint stiffnesses; `null` for rigid joints (`+inf` here).
    #[serde(
        serialize_with = "crate::json::null_for_infinite",
        deserialize_with = "crate::json::infinite_for_null"
    )]
    pub k: Vec<f64>,
    /// The chain's joints, in order.
    pub joint_names: Vec<String>,
    /// `||K_C - K_CD||_G`.
    pub objective: f64,
    /// The obtained stiffness (m x m) in the task frame.
    pub cartesian_stiffness: Vec<Vec<f64>>,
    /// Eq. (11) for spatial tasks, else `null`.
    pub errors: Option<ErrorsDocument>,
    /// The algorithm used.
    pub method: SolverMethod,
    /// Which bound each joint sits on.
    pub active_bounds: Vec<JointBound>,
    /// Starts of the solver.
    pub starts: usize,
    /// Iterations (summed over starts).
    pub iterations: usize,
    /// Why the final solve stopped.
    pub stopped_because: SolverStop,
    /// Relative projected gradient at the solution.
    pub kkt_residual: f64,
    /// The frame of the stiffness.
    pub frame: TaskFrame,
    /// The task-space directions (rows and columns of the stiffness).
    pub task_space: Vec<String>,
}

impl StiffnessDocument {
    /// The document of `solution`, found for `task` at posture `q` of `chain`.
    pub fn new(chain: &Chain, q: &[f64], task: &Task, solution: &StiffnessSolution) -> Self {
        let c = &solution.cartesian;
        StiffnessDocument {
            q: q.to_vec(),
            k: solution.k.clone(),
            joint_names: names_of(chain),
            objective: solution.objective,
            cartesian_stiffness: matrix_rows(c.nrows(), c.ncols(), |r, k| c[(r, k)]),
            errors: solution.errors.as_ref().map(ErrorsDocument::from),
            method: solution.method.into(),
            active_bounds: solution.bounds.iter().map(|&b| b.into()).collect(),
            starts: solution.starts,
            iterations: solution.iterations,
            stopped_because: solution.stop.into(),
            kkt_residual: solution.kkt_residual,
            frame: task.frame,
            task_space: direction_names(&task.space),
        }
    }

    /// Solves `task` at `q` (the Jacobian in the task's frame, its task-space rows) and builds the document.
    pub fn compute(chain: &Chain, q: &[f64], task: &Task, run: StiffnessRun) -> Result<Self> {
        check_q(chain, q, crate::Input::Q)?;
        check_starts(run.starts)?;
        let mut data = chain.new_data();
        let j6 = compute_jacobian(chain, &mut data, q, task.frame.jacobian_frame())?;
        let j = task.space.jacobian(j6);
        let opts = SolveOptions {
            starts: run.starts,
            seed: run.seed,
            ..Default::default()
        };
        let sol = StiffnessSolver::new()
            .solve(&j, &task.desired, &task.weights, &task.bounds, &opts)
            .map_err(|e| with_rank_hint(e, j6, task))?;
        Ok(Self::new(chain, q, task, &sol))
    }
}

/// A rank failure of the solver with the task space that fits appended ([`rank_hint`]).
fn with_rank_hint(e: StiffnessError, j6: &Matrix6xX<f64>, task: &Task) -> IoError {
    let rank_failure = matches!(
        e,
        StiffnessError::RankDeficient { .. } | StiffnessError::TooFewCompliantJoints { .. }
    );
    match rank_hint(j6, &task.space).filter(|_| rank_failure) {
        Some(hint) => IoError::Robot {
            file: task.source.clone(),
            message: format!("{e}; {hint}"),
        },
        None => e.into(),
    }
}
