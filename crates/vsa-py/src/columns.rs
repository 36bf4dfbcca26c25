//! A table of named numpy columns with one row per point (the atlas result): built row by row from the
//! library's result, read as numpy arrays, written to and read back from a dict of arrays (pickling), and
//! concatenated (the parts of a split computation).

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyAttributeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;

use crate::error::vsa_err;

/// The element type of a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    /// `float64`.
    F64,
    /// `int64`.
    I64,
    /// `bool`.
    Bool,
}

/// A column's name, type and the shape of one row (`0` stands for the joint count n).
pub type Spec = &'static [(&'static str, Column, &'static [usize])];

#[derive(Debug, Clone, PartialEq)]
enum Data {
    F(Vec<f64>),
    I(Vec<i64>),
    B(Vec<bool>),
}

/// The table.
#[derive(Debug, Clone)]
pub struct Columns {
    spec: Spec,
    n: usize,
    data: Vec<Data>,
    joint_names: Vec<String>,
    scale: f64,
}

impl Columns {
    /// An empty table for a chain of `n` joints, with room for `rows` rows.
    pub fn new(spec: Spec, n: usize, rows: usize) -> Columns {
        let data = spec
            .iter()
            .map(|(_, kind, dims)| {
                let cap = rows * row_len(dims, n);
                match kind {
                    Column::F64 => Data::F(Vec::with_capacity(cap)),
                    Column::I64 => Data::I(Vec::with_capacity(cap)),
                    Column::Bool => Data::B(Vec::with_capacity(cap)),
                }
            })
            .collect();
        Columns {
            spec,
            n,
            data,
            joint_names: Vec::new(),
            scale: f64::NAN,
        }
    }

    fn index(&self, name: &str) -> Option<usize> {
        self.spec.iter().position(|(k, _, _)| *k == name)
    }

    /// Appends `values` to float column `name` (a name not in the spec is a programming error and ignored).
    pub fn f(&mut self, name: &str, values: &[f64]) {
        if let Some(Data::F(v)) = self.index(name).map(|i| &mut self.data[i]) {
            v.extend_from_slice(values);
        }
    }

    /// Appends `value` to integer column `name`.
    pub fn i(&mut self, name: &str, value: i64) {
        if let Some(Data::I(v)) = self.index(name).map(|i| &mut self.data[i]) {
            v.push(value);
        }
    }

    /// Appends `value` to boolean column `name`.
    pub fn b(&mut self, name: &str, value: bool) {
        if let Some(Data::B(v)) = self.index(name).map(|i| &mut self.data[i]) {
            v.push(value);
        }
    }

    /// Appends one row of NaN to each float column of `names`.
    pub fn nan_rows(&mut self, names: &[&str]) {
        for name in names {
            if let Some(i) = self.index(name) {
                let len = row_len(self.spec[i].2, self.n);
                self.f(name, &vec![f64::NAN; len]);
            }
        }
    }

    /// Sets the joint names and the scale.
    pub fn set_meta(&mut self, joint_names: Vec<String>, scale: f64) {
        self.joint_names = joint_names;
        self.scale = scale;
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        let len = match &self.data[0] {
            Data::F(v) => v.len(),
            Data::I(v) => v.len(),
            Data::B(v) => v.len(),
        };
        len / row_len(self.spec[0].2, self.n).max(1)
    }

    /// The scale.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The joint names.
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// Rows where boolean column `name` is true.
    pub fn count_true(&self, name: &str) -> usize {
        match self.index(name).map(|i| &self.data[i]) {
            Some(Data::B(v)) => v.iter().filter(|x| **x).count(),
            _ => 0,
        }
    }

    fn shape(&self, i: usize) -> Vec<usize> {
        let mut s = vec![self.rows()];
        s.extend(
            self.spec[i]
                .2
                .iter()
                .map(|&d| if d == 0 { self.n } else { d }),
        );
        s
    }

    fn array<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyAny>> {
        let shape = IxDyn(&self.shape(i));
        let bad = |e: numpy::ndarray::ShapeError| vsa_err(format!("internal: column shape: {e}"));
        Ok(match &self.data[i] {
            Data::F(v) => ArrayD::from_shape_vec(shape, v.clone())
                .map_err(bad)?
                .into_pyarray(py)
                .into_any(),
            Data::I(v) => ArrayD::from_shape_vec(shape, v.clone())
                .map_err(bad)?
                .into_pyarray(py)
                .into_any(),
            Data::B(v) => ArrayD::from_shape_vec(shape, v.clone())
                .map_err(bad)?
                .into_pyarray(py)
                .into_any(),
        })
    }

    /// Column `name` as a numpy array (rows first), or `AttributeError`.
    pub fn get<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        match self.index(name) {
            Some(i) => self.array(py, i),
            None => Err(PyAttributeError::new_err(format!(
                "result has no attribute '{name}'"
            ))),
        }
    }

    /// Every column, `scale` and `joint_names`.
    pub fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (i, (name, _, _)) in self.spec.iter().enumerate() {
            d.set_item(*name, self.array(py, i)?)?;
        }
        d.set_item("scale", self.scale)?;
        d.set_item("joint_names", self.joint_names.clone())?;
        Ok(d)
    }

    /// A table from the dict of [`Columns::to_dict`]; every column must be there with the right shape.
    pub fn from_dict(spec: Spec, d: &Bound<'_, PyDict>) -> PyResult<Columns> {
        let item = |key: &str| -> PyResult<Bound<'_, PyAny>> {
            d.get_item(key)?
                .ok_or_else(|| vsa_err(format!("from_dict: the key '{key}' is missing")))
        };
        let joint_names: Vec<String> = item("joint_names")?
            .extract()
            .map_err(|_| vsa_err("from_dict: joint_names must be a list of names"))?;
        let scale: f64 = item("scale")?
            .extract()
            .map_err(|_| vsa_err("from_dict: scale must be a number"))?;
        let mut c = Columns::new(spec, joint_names.len(), 0);
        c.set_meta(joint_names, scale);
        let mut rows = None;
        for (i, (name, kind, dims)) in spec.iter().enumerate() {
            let v = item(name)?;
            let (shape, data) = match kind {
                Column::F64 => read::<f64>(&v, name, "float64").map(|(s, x)| (s, Data::F(x)))?,
                Column::I64 => read::<i64>(&v, name, "int64").map(|(s, x)| (s, Data::I(x)))?,
                Column::Bool => read::<bool>(&v, name, "bool").map(|(s, x)| (s, Data::B(x)))?,
            };
            let r = *rows.get_or_insert(shape.first().copied().unwrap_or(0));
            let mut want = vec![r];
            want.extend(dims.iter().map(|&x| if x == 0 { c.n } else { x }));
            if shape != want {
                return Err(vsa_err(format!(
                    "from_dict: {name} has shape {shape:?}, expected {want:?}"
                )));
            }
            c.data[i] = data;
        }
        Ok(c)
    }

    /// The rows of `parts` in order; they must have the same joints and scale.
    pub fn concatenate(parts: &[&Columns]) -> PyResult<Columns> {
        let Some(first) = parts.first() else {
            return Err(vsa_err("concatenate: no parts given"));
        };
        let mut out = (*first).clone();
        for (k, p) in parts.iter().enumerate().skip(1) {
            if p.joint_names != first.joint_names || p.scale.to_bits() != first.scale.to_bits() {
                return Err(vsa_err(format!(
                    "concatenate: part {k} is for another robot or task (joints or ||K_CD||_G differ from part 0)"
                )));
            }
            for (dst, src) in out.data.iter_mut().zip(&p.data) {
                match (dst, src) {
                    (Data::F(a), Data::F(b)) => a.extend_from_slice(b),
                    (Data::I(a), Data::I(b)) => a.extend_from_slice(b),
                    (Data::B(a), Data::B(b)) => a.extend_from_slice(b),
                    _ => return Err(vsa_err("concatenate: parts of different kinds")),
                }
            }
        }
        Ok(out)
    }
}

fn row_len(dims: &[usize], n: usize) -> usize {
    dims.iter().map(|&d| if d == 0 { n } else { d }).product()
}

/// `numpy.asarray(v, dtype, order="C")` read as shape and values.
fn read<T: numpy::Element + Copy>(
    v: &Bound<'_, PyAny>,
    name: &str,
    dtype: &str,
) -> PyResult<(Vec<usize>, Vec<T>)> {
    static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    let f = ASARRAY.import(v.py(), "numpy", "asarray")?;
    let bad = |e: String| {
        vsa_err(format!(
            "from_dict: {name} is not an array of {dtype} ({e})"
        ))
    };
    let a = f
        .call1((v, dtype, "C"))
        .map_err(|e| bad(e.to_string()))?
        .cast_into::<PyArrayDyn<T>>()
        .map_err(|e| bad(e.to_string()))?;
    let r = a.try_readonly().map_err(|e| bad(e.to_string()))?;
    let data = r.as_slice().map_err(|e| bad(e.to_string()))?.to_vec();
    Ok((r.shape().to_vec(), data))
}
