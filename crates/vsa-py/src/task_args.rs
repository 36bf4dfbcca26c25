//! The arguments of `Task(...)`, written as task-file text (a `toml::Table`) so that a task built from
//! arrays is parsed by the same rules and gives the same messages as a task file.
//!
//! A value of the wrong type (a number for `frame`, a dict for `rigid`) is a `TypeError` naming the
//! argument; a value of the right type that the task file refuses is a `VsaError`.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use toml::{Table, Value};

use crate::convert::{floats, matrix};
use crate::error::vsa_err;

/// The keyword arguments of `Task(...)` (`None`: not given, the task file's default).
pub(crate) struct TaskArgs<'py> {
    pub(crate) stiffness: Option<Bound<'py, PyAny>>,
    pub(crate) pose: Option<Bound<'py, PyAny>>,
    pub(crate) translational: Option<Bound<'py, PyAny>>,
    pub(crate) rotational: Option<Bound<'py, PyAny>>,
    pub(crate) axes_rpy_deg: Option<Bound<'py, PyAny>>,
    pub(crate) frame: Option<String>,
    pub(crate) task_space: Option<Bound<'py, PyAny>>,
    pub(crate) weights: Option<Bound<'py, PyAny>>,
    pub(crate) k_min: Option<Bound<'py, PyAny>>,
    pub(crate) k_max: Option<Bound<'py, PyAny>>,
    pub(crate) bounds: Option<Bound<'py, PyDict>>,
    pub(crate) rigid: Option<Vec<String>>,
}

impl TaskArgs<'_> {
    /// The task-file text of these arguments.
    pub(crate) fn text(&self) -> PyResult<String> {
        let mut doc = Table::new();
        if let Some(p) = &self.pose {
            doc.insert("pose".into(), Value::Table(pose_table(p)?));
        }
        let mut s = self.stiffness_table()?;
        if let Some(f) = &self.frame {
            s.insert("frame".into(), Value::String(f.clone()));
        }
        if let Some(ts) = &self.task_space {
            s.insert("task_space".into(), names_arg(ts, "task_space")?);
        }
        doc.insert("stiffness".into(), Value::Table(s));
        if let Some(w) = &self.weights {
            let mut t = Table::new();
            match w.extract::<String>() {
                Ok(name) => t.insert("preset".into(), Value::String(name)),
                Err(_) => t.insert("matrix".into(), rows(&matrix(w, "weights", None, None)?)),
            };
            doc.insert("weights".into(), Value::Table(t));
        }
        doc.insert("joints".into(), Value::Table(self.joints_table()?));
        toml::to_string(&doc).map_err(|e| vsa_err(format!("internal: cannot write the task: {e}")))
    }

    /// The `[stiffness]` table: the matrix, or the eigenvalues with their axes.
    fn stiffness_table(&self) -> PyResult<Table> {
        let mut t = Table::new();
        let eigen = [
            ("translational", &self.translational),
            ("rotational", &self.rotational),
        ];
        if let Some(k) = &self.stiffness {
            if eigen.iter().any(|(_, v)| v.is_some()) || self.axes_rpy_deg.is_some() {
                return Err(vsa_err(
                    "give either stiffness (a matrix) or translational/rotational eigenvalues with axes_rpy_deg, not both",
                ));
            }
            t.insert("matrix".into(), rows(&matrix(k, "stiffness", None, None)?));
        }
        if let Some(a) = &self.axes_rpy_deg {
            let a = floats(a, "axes_rpy_deg", 1)?;
            if a.shape()[0] != 3 {
                return Err(vsa_err(format!(
                    "axes_rpy_deg has {} values but 3 are needed (roll, pitch, yaw in degrees)",
                    a.shape()[0]
                )));
            }
            t.insert("axes_rpy_deg".into(), floats_value(a.slice()?));
        }
        for (key, v) in eigen {
            if let Some(v) = v {
                t.insert(key.into(), floats_value(floats(v, key, 1)?.slice()?));
            }
        }
        Ok(t)
    }

    /// `[joints]`: `k_min`, `k_max` (numbers), `bounds` ({name: (k_min, k_max)}), `rigid` (names).
    fn joints_table(&self) -> PyResult<Table> {
        let mut j = Table::new();
        for (key, v) in [("k_min", &self.k_min), ("k_max", &self.k_max)] {
            if let Some(v) = v {
                // k_max may be infinite (no upper limit); NaN and arrays are refused here.
                let f = crate::convert::floats_any(v, key)?;
                let x = match (f.shape(), f.slice()?) {
                    ([], [x]) if !x.is_nan() => *x,
                    _ => return Err(vsa_err(format!("{key} must be a number"))),
                };
                j.insert(key.into(), Value::Float(x));
            }
        }
        if let Some(names) = &self.rigid {
            j.insert(
                "rigid".into(),
                Value::Array(names.iter().cloned().map(Value::String).collect()),
            );
        }
        if let Some(b) = &self.bounds {
            let mut t = Table::new();
            for (name, pair) in b.iter() {
                let name: String = name.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "bounds: keys must be joint names (strings), got {name}"
                    ))
                })?;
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

/// A name or a list of names; another type is a `TypeError`.
fn names_arg(v: &Bound<'_, PyAny>, what: &str) -> PyResult<Value> {
    if let Ok(name) = v.extract::<String>() {
        return Ok(Value::String(name));
    }
    let names: Vec<String> = v.extract().map_err(|_| {
        PyTypeError::new_err(format!("{what} must be a name or a list of names, got {v}"))
    })?;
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
