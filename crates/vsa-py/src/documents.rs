//! `stiffness` and `optimize`: the `vsa stiffness` / `vsa optimize` computations, returning their documents
//! (`results.rs`).

use pyo3::prelude::*;
use vsa_io::{OptimizeDocument, OptimizeRun, StiffnessDocument, StiffnessRun};
use vsa_nullspace::StiffnessTask;

use crate::convert::floats;
use crate::error::{to_py, vsa_err, warn};
use crate::keywords::{limit_policy, natural, natural_opt, search_method};
use crate::results::{OptimizeResult, StiffnessResult};
use crate::robot::Robot;
use crate::task::Task;
use crate::threads::with_threads;

/// A joint vector given by the user (`what` names it): one finite value per joint, a plausible magnitude,
/// inside the joint limits unless `policy` allows it (as the `vsa` command checks `--q`). Allowed values
/// outside the limits and degree-like values become Python `UserWarning`s.
pub(crate) fn joint_vector(
    robot: &Robot,
    v: &Bound<'_, PyAny>,
    what: &str,
    policy: vsa_io::LimitPolicy,
) -> PyResult<Vec<f64>> {
    let f = floats(v, what, 1)?;
    let q = f.slice()?.to_vec();
    let allow = "pass allow_outside_limits=True to stiffness or optimize";
    let input = if what == "q0" {
        vsa_io::Input::Q0
    } else {
        vsa_io::Input::Q
    };
    let warnings =
        vsa_io::check_joint_values(&robot.chain, &q, input, policy).map_err(|e| match e {
            vsa_io::IoError::OutsideLimits { input, message } => {
                crate::error::vsa_err(format!("{input}{message}; {allow} to use it anyway"))
            }
            e => to_py(e),
        })?;
    for w in warnings {
        warn(v.py(), &w.to_string())?;
    }
    Ok(q)
}

/// [`joint_vector`] for the start posture `q0` of a search: outside the limits (if allowed) it is clamped
/// into them, with a warning, since the searches run inside them (as `vsa optimize --q0`).
pub(crate) fn start_vector(
    robot: &Robot,
    v: &Bound<'_, PyAny>,
    policy: vsa_io::LimitPolicy,
) -> PyResult<Vec<f64>> {
    let mut q0 = joint_vector(robot, v, "q0", policy)?;
    if let Some(w) = vsa_io::clamp_start(&robot.chain, &mut q0) {
        warn(v.py(), &w.to_string())?;
    }
    Ok(q0)
}

/// Best joint stiffness of `robot` at posture `q` for `task` (as `vsa stiffness`): the Jacobian in the
/// task's frame, its task-space rows, eq. (12) within the task's bounds. `starts` (`None`: automatic) and
/// `seed` drive the multi-start search of redundant arms. `q` outside the joint limits is refused unless
/// `allow_outside_limits` (then a `UserWarning`), as by `vsa stiffness --allow-outside-limits`.
#[pyfunction]
#[pyo3(signature = (robot, q, task, starts=None, seed=0, *, allow_outside_limits=false))]
pub fn stiffness(
    robot: &Bound<'_, Robot>,
    q: &Bound<'_, PyAny>,
    task: &Bound<'_, Task>,
    starts: Option<i128>,
    seed: i128,
    allow_outside_limits: bool,
) -> PyResult<StiffnessResult> {
    let starts = starts.map(|s| natural(s, "starts")).transpose()?;
    let seed = crate::keywords::seed(seed)?;
    let (r, t) = (robot.get(), task.get());
    let q = joint_vector(r, q, "q", limit_policy(allow_outside_limits))?;
    let resolved = t.resolve(robot.py(), &r.chain)?;
    let run = StiffnessRun {
        starts: starts.unwrap_or(0),
        seed,
    };
    let doc = robot
        .py()
        .detach(|| StiffnessDocument::compute(&r.chain, &q, &resolved, run))
        .map_err(to_py)?;
    Ok(StiffnessResult {
        doc,
        task_text: t.text.clone(),
    })
}

/// Posture and joint stiffness of `robot` for the pose and stiffness of `task` (as `vsa optimize`): a
/// search over at most `representatives` postures of the self-motion manifold (default 400, as the command)
/// with `method` (`"analytic"`,
/// `"exhaustive"`: every representative to convergence, or `"paper"`), seeded by `seed`, on `threads`
/// threads (`None`: all cores; the result does not depend on it), optionally also from posture `q0`.
/// `patience` (analytic search only; `None`: 2): batches of 50 representatives without improvement of the
/// best before the search stops; more patience never ends worse. Where the result's confidence says one
/// search alone reached the best, `method="exhaustive"` with 1000 representatives finds rare better optima
/// far more often. `q0` outside the joint limits is refused unless `allow_outside_limits` (then it is
/// clamped into them, with a `UserWarning`).
#[pyfunction]
#[pyo3(signature = (
    robot, task, representatives=400, method="analytic", seed=0, q0=None,
    *, threads=None, patience=None, allow_outside_limits=false
))]
#[expect(
    clippy::too_many_arguments,
    reason = "each parameter is a keyword of the Python signature (an options struct cannot be one)"
)]
pub fn optimize(
    robot: &Bound<'_, Robot>,
    task: &Bound<'_, Task>,
    representatives: i128,
    method: &str,
    seed: i128,
    q0: Option<&Bound<'_, PyAny>>,
    threads: Option<i128>,
    patience: Option<i128>,
    allow_outside_limits: bool,
) -> PyResult<OptimizeResult> {
    let representatives = natural(representatives, "representatives")?;
    let seed = crate::keywords::seed(seed)?;
    let (r, t) = (robot.get(), task.get());
    let method = search_method(method)?;
    let threads = natural_opt(threads, "threads")?;
    let patience = natural_opt(patience, "patience")?;
    let allow = limit_policy(allow_outside_limits);
    let q0 = q0.map(|v| start_vector(r, v, allow)).transpose()?;
    let resolved = t.resolve(robot.py(), &r.chain)?;
    if resolved.space.dim() != 6 {
        return Err(to_py(vsa_io::IoError::Robot {
            file: resolved.source.clone(),
            message: format!(
                "optimize needs a spatial (6 x 6) task; task_space has dimension {}",
                resolved.space.dim()
            ),
        }));
    }
    let pose = t.file.pose().map_err(to_py)?;
    let ns_task = stiffness_task(&resolved, pose);
    let run = OptimizeRun {
        q0,
        representatives,
        method,
        seed,
        patience,
    };
    let options = OptimizeDocument::options(&run).map_err(to_py)?;
    // `OptimizeDocument::compute` without dropping the search: the document is built from the same
    // library result, which `view` needs for its sliders.
    let (doc, search) = robot
        .py()
        .detach(|| {
            with_threads(threads, || {
                let start = std::time::Instant::now();
                let search = vsa_nullspace::optimize(&r.chain, &ns_task, &options)
                    .map_err(|e| vsa_io::search_error(e, &resolved, &pose).to_string())?;
                let elapsed = start.elapsed().as_secs_f64();
                let doc = OptimizeDocument::new(&r.chain, &resolved, &run, &search, elapsed);
                Ok((doc, search))
            })
        })
        .map_err(vsa_err)?;
    for w in &doc.warnings {
        warn(robot.py(), w)?;
    }
    Ok(OptimizeResult {
        doc,
        search: Some(search),
        run,
        task_text: t.text.clone(),
    })
}

/// The library's problem for a resolved task at `pose` (as `vsa optimize` and `vsa view` build it).
pub(crate) fn stiffness_task(task: &vsa_io::Task, pose: vsa_kinematics::Pose) -> StiffnessTask {
    StiffnessTask {
        pose,
        stiffness: task.desired.clone(),
        frame: task.frame.stiffness_frame(),
        weights: task.weights.clone(),
        bounds: task.bounds.clone(),
    }
}
