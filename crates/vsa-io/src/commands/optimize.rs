//! `optimize`: the one optimize run (start posture checked, search, document) that `vsa optimize`, a batch
//! line, `vsa view`'s search and the Python package all go through.

use std::time::Instant;

use vsa_kinematics::Chain;
use vsa_nullspace::{OptimizeOptions, OptimizeResult, ProgressHook, StiffnessTask};

use crate::error::Result;
use crate::input::{Input, InputWarning};
use crate::joint_values::{LimitPolicy, check_joint_values, clamp_start};
use crate::optimize::{OptimizeDocument, OptimizeRun, search_error};
use crate::resolve::Task;
use crate::spatial::SpatialCommand;
use crate::threads::with_threads;

/// `optimize`: the posture and joint stiffness for the task's pose.
#[derive(Clone)]
pub struct OptimizeRequest {
    /// The task, with its pose (spatial).
    pub task: Task,
    /// The search: start posture, representatives, method, seed, patience.
    pub run: OptimizeRun,
    /// Whether `run.q0` may lie outside the joint limits (it is then clamped into them).
    pub limits: LimitPolicy,
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// Told how many local searches are done (the result is the same with any hook).
    pub progress: ProgressHook,
}

impl OptimizeRequest {
    /// The request of `run` on `task` without a progress hook.
    pub fn new(task: Task, run: OptimizeRun, limits: LimitPolicy, threads: Option<usize>) -> Self {
        OptimizeRequest {
            task,
            run,
            limits,
            threads,
            progress: ProgressHook::default(),
        }
    }
}

/// The result of an optimize run: the document, and the search and the task it ran on (for a scene).
#[derive(Debug, Clone)]
pub struct Optimized {
    /// The document.
    pub document: OptimizeDocument,
    /// The search's result (every representative's search).
    pub result: OptimizeResult,
    /// The search's task (the task at its pose).
    pub task: StiffnessTask,
    /// What to tell the user about `q0` (clamped into the limits, looks like degrees).
    pub warnings: Vec<InputWarning>,
}

/// Runs `optimize`.
pub fn optimize(chain: &Chain, request: &OptimizeRequest) -> Result<Optimized> {
    run(chain, request, SpatialCommand::Optimize)
}

/// The optimize run, with the command that needs it named in a task that is not spatial (`optimize` or
/// `view`).
pub(crate) fn run(
    chain: &Chain,
    request: &OptimizeRequest,
    command: SpatialCommand,
) -> Result<Optimized> {
    let task = request.task.spatial(command)?;
    let mut run = request.run.clone();
    let mut warnings = Vec::new();
    if let Some(q0) = run.q0.as_mut() {
        warnings.extend(check_joint_values(chain, q0, Input::Q0, request.limits)?);
        warnings.extend(clamp_start(chain, q0));
    }
    let options = OptimizeOptions {
        progress: request.progress.clone(),
        ..OptimizeDocument::options(&run)?
    };
    let start = Instant::now();
    let result = with_threads(request.threads, || {
        vsa_nullspace::optimize(chain, &task, &options)
            .map_err(|e| search_error(e, &request.task, &task.pose))
    })?;
    let elapsed = start.elapsed().as_secs_f64();
    let document = OptimizeDocument::new(chain, &request.task, &run, &result, elapsed);
    Ok(Optimized {
        document,
        result,
        task,
        warnings,
    })
}
