//! `Task`: a task file (docs/TASKS.md) read by the same parser as the `vsa` command, or built from arrays.
//!
//! A task built from arrays is written as task-file text (a `toml::Table`) and parsed like a file, so both
//! constructors share one set of rules and messages, and pickling is the text.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use toml::{Table, Value};
use vsa_io::TaskFile;

use crate::convert::{floats, matrix};
use crate::error::{to_py, vsa_err};

/// A desired Cartesian stiffness (and optionally a tool pose) with weights and joint stiffness bounds.
///
/// From a task file (`Task.from_toml`, `Task.from_toml_string`: unknown keys are errors) or from arrays
/// (`Task(...)`). The stiffness is in N/m and Nm/rad, in the tool frame unless `frame="world"` (world axes at
/// the tool point). Tasks can be pickled.
#[pyclass(module = "vsa_stiffness", frozen)]
pub struct Task {
    pub(crate) file: TaskFile,
    pub(crate) text: String,
}

/// A parser message about the task-file text written for `Task(...)`, in terms of its arguments:
/// "what (in `key = value`)" becomes "argument = value: what" (`[weights] preset` and `matrix` are the
/// argument `weights`).
fn built_message(what: &str) -> String {
    let Some((what, line)) = what.rsplit_once(" (in `") else {
        return what.to_string();
    };
    let line = line.trim_end_matches(')').trim_end_matches('`');
    match line.split_once(" = ") {
        Some((key, value)) => {
            let argument = match key {
                "preset" | "matrix" => "weights",
                other => other,
            };
            format!("{argument} = {value}: {what}")
        }
        None => what.to_string(),
    }
}

impl Task {
    /// The task resolved against `chain` (as `vsa` resolves it), with the note of an automatic task space
    /// as a `UserWarning` (the command prints it on stderr).
    pub(crate) fn resolve(
        &self,
        py: Python<'_>,
        chain: &vsa_kinematics::Chain,
    ) -> PyResult<vsa_io::Task> {
        let task = self.file.resolve(chain).map_err(to_py)?;
        if let Some(note) = &task.task_space_note {
            crate::error::warn(py, note)?;
        }
        Ok(task)
    }
}

/// The source name of a task built from arrays (`Task(...)`).
const BUILT: &str = "Task()";

impl Task {
    fn parse(py: Python<'_>, text: String, source: &str) -> PyResult<Task> {
        let file = TaskFile::parse(&text, source).map_err(|e| match e {
            // A task built from arrays has no file: the parser's line, column and line text are of text the
            // user never wrote, so only what is wrong is kept.
            vsa_io::IoError::Parse { message, .. } if source == BUILT => {
                let what = message
                    .split_once(": ")
                    .filter(|(at, _)| at.starts_with("line "))
                    .map_or(message.as_str(), |(_, what)| what);
                vsa_err(format!("{BUILT}: {}", built_message(what)))
            }
            other => to_py(other),
        })?;
        // Resolve what can be checked without a robot now, so that a bad task fails where it is made (the
        // joint bounds need the robot's joint names: they are checked by `stiffness` and `optimize`).
        let m = file.desired().map_err(to_py)?.dim();
        file.weights(m).map_err(to_py)?;
        if file.pose.is_some() {
            file.pose().map_err(to_py)?;
        }
        file.check_bounds().map_err(to_py)?;
        // The warnings `vsa` prints for a task file (a rotation that looks like radians, ...).
        for w in file.warnings() {
            crate::error::warn(py, &w)?;
        }
        Ok(Task { file, text })
    }
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|r| Value::Array((0..m.ncols()).map(|c| Value::Float(m[(r, c)])).collect()))
            .collect(),
    )
}

fn floats_value(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|x| Value::Float(*x)).collect())
}

/// The `[stiffness]` table from the constructor's arguments.
fn stiffness_table(
    stiffness: Option<&Bound<'_, PyAny>>,
    axes_rpy_deg: Option<&Bound<'_, PyAny>>,
    translational: Option<&Bound<'_, PyAny>>,
    rotational: Option<&Bound<'_, PyAny>>,
) -> PyResult<Table> {
    let mut t = Table::new();
    if let Some(k) = stiffness {
        if translational.is_some() || rotational.is_some() || axes_rpy_deg.is_some() {
            return Err(vsa_err(
                "give either stiffness (a matrix) or translational/rotational eigenvalues with axes_rpy_deg, not both",
            ));
        }
        t.insert("matrix".into(), rows(&matrix(k, "stiffness", None, None)?));
    }
    if let Some(a) = axes_rpy_deg {
        let a = floats(a, "axes_rpy_deg", 1)?;
        if a.shape()[0] != 3 {
            return Err(vsa_err(format!(
                "axes_rpy_deg has {} values but 3 are needed (roll, pitch, yaw in degrees)",
                a.shape()[0]
            )));
        }
        t.insert("axes_rpy_deg".into(), floats_value(a.slice()?));
    }
    for (key, v) in [("translational", translational), ("rotational", rotational)] {
        if let Some(v) = v {
            t.insert(key.into(), floats_value(floats(v, key, 1)?.slice()?));
        }
    }
    Ok(t)
}

/// The keyword arguments of `Task(...)` besides `stiffness`.
const TASK_OPTIONS: [&str; 11] = [
    "pose",
    "translational",
    "rotational",
    "axes_rpy_deg",
    "frame",
    "task_space",
    "weights",
    "k_min",
    "k_max",
    "bounds",
    "rigid",
];

fn text_arg(v: &Bound<'_, PyAny>, what: &str) -> PyResult<String> {
    v.extract::<String>()
        .map_err(|_| vsa_err(format!("{what} must be a string")))
}

/// A name or a list of names.
fn names_arg(v: &Bound<'_, PyAny>, what: &str) -> PyResult<Value> {
    if let Ok(name) = v.extract::<String>() {
        return Ok(Value::String(name));
    }
    let names: Vec<String> = v
        .extract()
        .map_err(|_| vsa_err(format!("{what} must be a name or a list of names")))?;
    Ok(Value::Array(names.into_iter().map(Value::String).collect()))
}

/// `[pose]` from a (4, 4) homogeneous transform (position and unit quaternion).
fn pose_table(p: &Bound<'_, PyAny>) -> PyResult<Table> {
    let p = crate::convert::pose(p, "pose")?;
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(&p.rotation);
    let mut t = Table::new();
    let v = p.translation.vector;
    t.insert("position".into(), floats_value(&[v.x, v.y, v.z]));
    t.insert(
        "quaternion_wxyz".into(),
        floats_value(&[q.w, q.i, q.j, q.k]),
    );
    Ok(t)
}

type Opt<'a, 'py> = dyn Fn(&str) -> PyResult<Option<Bound<'py, PyAny>>> + 'a;

/// `[joints]`: `k_min`, `k_max` (numbers), `bounds` ({name: (k_min, k_max)}), `rigid` (names).
fn joints_table(opt: &Opt<'_, '_>) -> PyResult<Table> {
    let mut j = Table::new();
    for key in ["k_min", "k_max"] {
        if let Some(v) = opt(key)? {
            // k_max may be infinite (no upper limit); NaN and non-numbers are refused here.
            let f = crate::convert::floats_any(&v, key)?;
            let x = match (f.shape(), f.slice()?) {
                ([], [x]) if !x.is_nan() => *x,
                _ => return Err(vsa_err(format!("{key} must be a number"))),
            };
            j.insert(key.into(), Value::Float(x));
        }
    }
    if let Some(r) = opt("rigid")? {
        let names: Vec<String> = r
            .extract()
            .map_err(|_| vsa_err("rigid must be a list of joint names"))?;
        j.insert(
            "rigid".into(),
            Value::Array(names.into_iter().map(Value::String).collect()),
        );
    }
    if let Some(b) = opt("bounds")? {
        let b = b
            .cast::<PyDict>()
            .map_err(|_| vsa_err("bounds must be a dict {joint name: (k_min, k_max)}"))?;
        let mut t = Table::new();
        for (name, pair) in b.iter() {
            let name: String = name
                .extract()
                .map_err(|_| vsa_err("bounds: keys must be joint names"))?;
            let v = floats(&pair, &format!("bounds['{name}']"), 1)?;
            if v.shape()[0] != 2 {
                return Err(vsa_err(format!("bounds['{name}'] must be (k_min, k_max)")));
            }
            t.insert(name, floats_value(v.slice()?));
        }
        j.insert("bounds".into(), Value::Table(t));
    }
    Ok(j)
}

#[pymethods]
impl Task {
    /// A task from arrays. `stiffness`: the desired (m, m) matrix (symmetric positive definite), or
    /// `translational` / `rotational` eigenvalues with principal axes `axes_rpy_deg` (URDF roll-pitch-yaw,
    /// degrees); `pose`: the desired (4, 4) tool pose (needed by `optimize`); `frame`: `"tool"` or
    /// `"world"`; `task_space`: a preset name (`"spatial"`, `"planar-xy"`, ...) or a list of directions
    /// (`["vx", "vy", "wz"]`); `weights`: `None` (eq. (17) for 6 x 6, else uniform), `"paper"`,
    /// `"uniform"` or an (m, m) array; joint stiffness bounds `k_min`, `k_max` for every joint, per-joint
    /// `bounds={"joint": (k_min, k_max)}` and `rigid` joint names.
    #[new]
    #[pyo3(signature = (stiffness=None, **options))]
    fn new(
        py: Python<'_>,
        stiffness: Option<&Bound<'_, PyAny>>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Task> {
        let opt = |key: &str| -> PyResult<Option<Bound<'_, PyAny>>> {
            match options {
                Some(d) => Ok(d.get_item(key)?.filter(|v| !v.is_none())),
                None => Ok(None),
            }
        };
        if let Some(d) = options {
            for key in d.keys() {
                let key: String = key.extract()?;
                if !TASK_OPTIONS.contains(&key.as_str()) {
                    return Err(vsa_err(format!(
                        "Task(): unknown argument '{key}' (known: stiffness, {})",
                        TASK_OPTIONS.join(", ")
                    )));
                }
            }
        }
        let mut doc = Table::new();
        if let Some(p) = opt("pose")? {
            doc.insert("pose".into(), Value::Table(pose_table(&p)?));
        }
        let mut s = stiffness_table(
            stiffness,
            opt("axes_rpy_deg")?.as_ref(),
            opt("translational")?.as_ref(),
            opt("rotational")?.as_ref(),
        )?;
        if let Some(f) = opt("frame")? {
            s.insert("frame".into(), Value::String(text_arg(&f, "frame")?));
        }
        if let Some(ts) = opt("task_space")? {
            s.insert("task_space".into(), names_arg(&ts, "task_space")?);
        }
        doc.insert("stiffness".into(), Value::Table(s));
        if let Some(w) = opt("weights")? {
            let mut t = Table::new();
            match w.extract::<String>() {
                Ok(name) => t.insert("preset".into(), Value::String(name)),
                Err(_) => t.insert("matrix".into(), rows(&matrix(&w, "weights", None, None)?)),
            };
            doc.insert("weights".into(), Value::Table(t));
        }
        doc.insert("joints".into(), Value::Table(joints_table(&opt)?));
        let text = toml::to_string(&doc)
            .map_err(|e| vsa_err(format!("internal: cannot write the task: {e}")))?;
        Task::parse(py, text, BUILT)
    }

    /// Reads a task file (TOML, docs/TASKS.md).
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Task> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(&path)
            .map_err(|e| vsa_err(format!("cannot read task file {file}: {e}")))?;
        Task::parse(py, text, &file)
    }

    /// Parses task-file text; `source` names it in messages.
    #[staticmethod]
    #[pyo3(signature = (text, source="<string>"))]
    fn from_toml_string(py: Python<'_>, text: String, source: &str) -> PyResult<Task> {
        Task::parse(py, text, source)
    }

    /// The task as task-file text (what a pickle carries).
    fn to_toml(&self) -> &str {
        &self.text
    }

    /// Where the task came from (file name, `<string>`, or `Task()` for a task built from arrays).
    #[getter]
    fn source(&self) -> &str {
        &self.file.source
    }

    /// Pickle support: the task is rebuilt from its text.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let me = slf.get();
        let ctor = slf.get_type().getattr("from_toml_string")?;
        let args = PyTuple::new(slf.py(), [me.text.as_str(), me.file.source.as_str()])?;
        Ok((ctor, args))
    }

    /// Where it came from and what it asks: the stiffness's size and frame, whether a pose is given, the
    /// joint stiffness bounds (a per-joint bound or a rigid joint is counted, not listed).
    fn __repr__(&self) -> String {
        let f = &self.file;
        let m = f.desired().map_or(0, |k| k.dim());
        let frame = vsa_io::names::wire_name(&f.stiffness.frame);
        let pose = if f.pose.is_some() {
            "pose given"
        } else {
            "no pose"
        };
        let mut s = format!(
            "Task(source='{}', {m} x {m} stiffness in the {frame} frame, {pose}, k in [{}, {}]",
            f.source, f.joints.k_min, f.joints.k_max
        );
        if !f.joints.bounds.is_empty() {
            s += &format!(", {} per-joint bounds", f.joints.bounds.len());
        }
        if !f.joints.rigid.is_empty() {
            s += &format!(", {} rigid", f.joints.rigid.len());
        }
        s + ")"
    }
}
