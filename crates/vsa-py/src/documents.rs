//! `stiffness` and `optimize`: the `vsa stiffness` / `vsa optimize` computations, returning their documents.
//!
//! Each result keeps the typed document of `vsa-io` (the struct the CLI serialises); `.to_dict()` parses the
//! same JSON text the CLI prints, so it equals `json.loads(vsa ... --json)` key for key and number for
//! number. Attributes: `q`, `k` and `cartesian_stiffness` as numpy arrays (`k` is `+inf` for rigid joints,
//! `null` in the JSON), every other key of the document as its JSON value.

use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyAttributeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple};
use serde::Serialize;
use vsa_io::{OptimizeDocument, OptimizeRun, StiffnessDocument, StiffnessRun};
use vsa_nullspace::StiffnessTask;

use crate::convert::{array2_out, floats, vector_out};
use crate::error::{to_py, vsa_err, warn};
use crate::keywords::natural;
use crate::robot::Robot;
use crate::task::Task;
use crate::threads::with_threads;

/// `json.loads(text)`.
pub fn json_loads<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    static LOADS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    LOADS.import(py, "json", "loads")?.call1((text,))
}

fn to_dict<'py, T: Serialize>(py: Python<'py>, doc: &T) -> PyResult<Bound<'py, PyDict>> {
    let text = vsa_io::to_json(doc).map_err(to_py)?;
    Ok(json_loads(py, &text)?.cast_into::<PyDict>()?)
}

/// One key of the document as its JSON value, or `AttributeError`.
fn field<'py, T: Serialize>(py: Python<'py>, doc: &T, name: &str) -> PyResult<Bound<'py, PyAny>> {
    let d = to_dict(py, doc)?;
    d.get_item(name)?
        .ok_or_else(|| PyAttributeError::new_err(format!("result has no attribute '{name}'")))
}

/// `dir()` of a result: the names of its class and every key of its document (the attributes
/// `__getattr__` serves).
fn dir_of<T: Serialize>(slf: &Bound<'_, PyAny>, doc: &T) -> PyResult<Vec<String>> {
    let mut names: Vec<String> = slf.get_type().as_any().dir()?.extract()?;
    for key in to_dict(slf.py(), doc)?.keys() {
        names.push(key.extract()?);
    }
    names.sort();
    names.dedup();
    Ok(names)
}

fn rows_out<'py>(py: Python<'py>, rows: &[Vec<f64>]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let r = rows.len();
    let c = rows.first().map_or(0, Vec::len);
    array2_out(py, r, c, rows.concat())
}

/// The posture search named `name` as the CLI spells it (`analytic`, `exhaustive`, `paper`).
pub(crate) fn search_method(name: &str) -> PyResult<vsa_io::names::SearchMethodName> {
    serde_json::from_value(serde_json::Value::String(name.into())).map_err(|_| {
        vsa_err(format!(
            "method '{name}' is not one of analytic, exhaustive, paper"
        ))
    })
}

/// The best joint stiffness at a fixed posture (the document of `vsa stiffness --json`). It pickles, every
/// number exact.
#[pyclass(module = "vsa_stiffness", frozen)]
pub struct StiffnessResult {
    pub(crate) doc: StiffnessDocument,
    /// The task-file text of the task it was computed for (`view` checks it).
    pub(crate) task_text: String,
}

#[pymethods]
impl StiffnessResult {
    /// The posture (n,), rad or m.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, &self.doc.q)
    }
    /// Joint stiffnesses (n,), N/m or Nm/rad; `+inf` for rigid joints.
    #[getter]
    fn k<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, &self.doc.k)
    }
    /// `||K_C - K_CD||_G`.
    #[getter]
    fn objective(&self) -> f64 {
        self.doc.objective
    }
    /// The obtained stiffness (m, m) in the task frame.
    #[getter]
    fn cartesian_stiffness<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows_out(py, &self.doc.cartesian_stiffness)
    }
    /// The document as a dict: the keys and numbers of `vsa stiffness --json`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        to_dict(py, &self.doc)
    }
    /// Pickle support: the document's JSON (numbers exact) and the task text.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let me = slf.get();
        let json = vsa_io::to_json_line(&me.doc).map_err(to_py)?;
        let args = (json, me.task_text.clone()).into_pyobject(slf.py())?;
        Ok((slf.get_type().getattr("_from_state")?, args))
    }
    /// Rebuilds a result from the state `__reduce__` wrote.
    #[staticmethod]
    fn _from_state(json: &str, task_text: String) -> PyResult<Self> {
        let doc = vsa_io::from_json(json).map_err(to_py)?;
        crate::pickle::check_stiffness_document(&doc)?;
        Ok(StiffnessResult { doc, task_text })
    }
    /// Any other key of the document (`errors`, `method`, `active_bounds`, `joint_names`, ...).
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        field(py, &self.doc, name)
    }
    fn __dir__(slf: &Bound<'_, Self>) -> PyResult<Vec<String>> {
        dir_of(slf.as_any(), &slf.get().doc)
    }
    fn __repr__(&self) -> String {
        format!(
            "StiffnessResult(objective={:.6}, k={:?})",
            self.doc.objective, self.doc.k
        )
    }
}

/// Posture and joint stiffness for the task's pose (the document of `vsa optimize --json`). It pickles, every
/// number exact (so `dask` and `multiprocessing` can return it).
#[pyclass(module = "vsa_stiffness", frozen)]
pub struct OptimizeResult {
    pub(crate) doc: OptimizeDocument,
    /// The search itself (every local search, for the sliders of `view`); `None` after unpickling, when
    /// `view` runs the same search again from `run` (deterministic: the same searches).
    pub(crate) search: Option<vsa_nullspace::OptimizeResult>,
    /// The options the search ran with.
    pub(crate) run: OptimizeRun,
    /// The task-file text of the task it was computed for (`view` checks it).
    pub(crate) task_text: String,
}

#[pymethods]
impl OptimizeResult {
    /// The posture found (n,), rad or m.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, &self.doc.q)
    }
    /// Joint stiffnesses there (n,); `+inf` for rigid joints.
    #[getter]
    fn k<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, &self.doc.k)
    }
    /// `B(q) = ||K_C - K_CD||_G`.
    #[getter]
    fn objective(&self) -> f64 {
        self.doc.objective
    }
    /// The obtained stiffness (6, 6) in the task frame.
    #[getter]
    fn cartesian_stiffness<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows_out(py, &self.doc.cartesian_stiffness)
    }
    /// The document as a dict: the keys and numbers of `vsa optimize --json` (`elapsed_s` is this run's).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        to_dict(py, &self.doc)
    }
    /// Pickle support: the document's JSON (numbers exact), the task text and the search's options (the
    /// local searches themselves are not kept: `view` of an unpickled result runs the same search again).
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let me = slf.get();
        let json = vsa_io::to_json_line(&me.doc).map_err(to_py)?;
        let method = vsa_io::names::wire_name(&me.run.method);
        let r = &me.run;
        let args = (
            json,
            me.task_text.clone(),
            r.representatives,
            method,
            r.seed,
            r.q0.clone(),
        );
        Ok((
            slf.get_type().getattr("_from_state")?,
            args.into_pyobject(slf.py())?,
        ))
    }
    /// Rebuilds a result from the state `__reduce__` wrote. The patience the search ran with is the document's
    /// (`patience`); a document of the analytic search written before it had one ran with patience 1, the
    /// default then.
    #[staticmethod]
    fn _from_state(
        json: &str,
        task_text: String,
        representatives: usize,
        method: &str,
        seed: u64,
        q0: Option<Vec<f64>>,
    ) -> PyResult<Self> {
        let method = search_method(method)?;
        let doc: OptimizeDocument = vsa_io::from_json(json).map_err(to_py)?;
        crate::pickle::check_optimize_document(&doc)?;
        let patience = match (method, doc.patience) {
            (vsa_io::names::SearchMethodName::Analytic, None) => Some(1),
            (_, p) => p,
        };
        let run = OptimizeRun {
            q0,
            representatives,
            method,
            seed,
            patience,
        };
        run.check().map_err(to_py)?;
        Ok(OptimizeResult {
            doc,
            search: None,
            run,
            task_text,
        })
    }
    /// Any other key of the document (`errors`, `pose_error`, `representatives`, `elapsed_s`, ...).
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        field(py, &self.doc, name)
    }
    fn __dir__(slf: &Bound<'_, Self>) -> PyResult<Vec<String>> {
        dir_of(slf.as_any(), &slf.get().doc)
    }
    fn __repr__(&self) -> String {
        format!(
            "OptimizeResult(objective={:.6}, q={:?})",
            self.doc.objective, self.doc.q
        )
    }
}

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
    let q = joint_vector(
        r,
        q,
        "q",
        crate::keywords::limit_policy(allow_outside_limits),
    )?;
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
/// threads (default: all cores; the result does not depend on it), optionally also from posture `q0`.
/// `patience` (analytic search only, default 2): batches of 50 representatives without improvement of the
/// best before the search stops; more patience never ends worse. Where the result's confidence says one
/// search alone reached the best, `method="exhaustive"` with 1000 representatives finds rare better optima
/// far more often. `threads` and `patience` are keyword arguments (`options`).
#[pyfunction]
#[pyo3(signature = (robot, task, representatives=400, method="analytic", seed=0, q0=None, **options))]
pub fn optimize(
    robot: &Bound<'_, Robot>,
    task: &Bound<'_, Task>,
    representatives: i128,
    method: &str,
    seed: i128,
    q0: Option<&Bound<'_, PyAny>>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<OptimizeResult> {
    let representatives = natural(representatives, "representatives")?;
    let seed = crate::keywords::seed(seed)?;
    let (r, t) = (robot.get(), task.get());
    let method = search_method(method)?;
    let (threads, patience, allow) = crate::keywords::optimize_keywords(options)?;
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
