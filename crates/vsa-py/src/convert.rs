//! Arguments in (any array-like of floats, checked here) and numpy arrays out.
//!
//! The binding's own type extraction would raise `TypeError` for a list of ints or a non-contiguous view;
//! the users of this package pass all of those. So every array argument goes through [`floats`]: a
//! C-contiguous `float64` numpy array is read in place (no copy), anything else is converted once with
//! `numpy.require(x, float64, ["C", "A", "E"])` (C order, aligned, a base-class array), and a failure of that conversion, a wrong shape or a
//! non-finite entry becomes a `VsaError` naming the argument (a `TypeError` where numpy's failure is one: an
//! object that is neither a number nor a sequence).

use nalgebra::DMatrix;
use numpy::ndarray::{Array2, Array3};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;

use crate::error::vsa_err;
use vsa_kinematics::Pose;

/// A float64 array read from an array-like argument: shape and a C-order slice.
pub struct Floats<'py> {
    array: PyReadonlyArrayDyn<'py, f64>,
}

impl Floats<'_> {
    /// The entries in C order.
    pub fn slice(&self) -> PyResult<&[f64]> {
        self.array.as_slice().map_err(|e| {
            vsa_err(format!(
                "internal: array not contiguous after conversion: {e}"
            ))
        })
    }

    /// The shape.
    pub fn shape(&self) -> &[usize] {
        self.array.shape()
    }
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// `out`-style argument `what` checked: a C-contiguous, aligned, writeable float64 array of exactly `shape`.
pub fn output_array3<'py>(
    out: &Bound<'py, PyAny>,
    what: &str,
    shape: [usize; 3],
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let wanted = shape_text(&shape);
    let array = out.cast::<PyArray3<f64>>().map_err(|_| {
        vsa_err(format!(
            "{what} must be a float64 numpy array of shape {wanted}"
        ))
    })?;
    if array.shape() != shape {
        return Err(vsa_err(format!(
            "{what} has shape {} but the result needs {wanted}",
            shape_text(array.shape())
        )));
    }
    if !usable(array) {
        return Err(vsa_err(format!(
            "{what} must be C-contiguous and aligned (numpy.empty({wanted}), order 'C')"
        )));
    }
    Ok(array.clone())
}

/// C-contiguous with aligned float64 data: what a slice can be taken of.
fn usable<D: numpy::ndarray::Dimension>(a: &Bound<'_, numpy::PyArray<f64, D>>) -> bool {
    a.is_c_contiguous() && (a.data() as usize).is_multiple_of(std::mem::align_of::<f64>())
}

/// The error of an argument numpy cannot read as floats: a `TypeError` where numpy's is one (an object that
/// is not a number or a sequence), else a `VsaError` (numbers that do not parse, ragged rows).
fn not_numbers(py: Python<'_>, e: &PyErr, what: &str) -> PyErr {
    let message = format!("{what} is not an array of numbers ({e})");
    if e.is_instance_of::<PyTypeError>(py) {
        PyTypeError::new_err(message)
    } else {
        vsa_err(message)
    }
}

/// Reads `obj` as a float64 array of any shape (entries may be infinite or NaN); `what` names it in errors.
pub fn floats_any<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<Floats<'py>> {
    let array = match obj.cast::<PyArrayDyn<f64>>() {
        Ok(a) if usable(a) => a.clone(),
        _ => {
            // A base-class, C-contiguous, aligned float64 array (a copy only where needed).
            static REQUIRE: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
            let f = REQUIRE.import(obj.py(), "numpy", "require")?;
            let converted = f
                .call1((obj, "float64", ["C", "A", "E"]))
                .map_err(|e| not_numbers(obj.py(), &e, what))?;
            converted
                .cast_into::<PyArrayDyn<f64>>()
                .map_err(|e| vsa_err(format!("{what} is not an array of numbers ({e})")))?
        }
    };
    let array = array
        .try_readonly()
        .map_err(|e| vsa_err(format!("{what} cannot be read: {e}")))?;
    Ok(Floats { array })
}

/// Reads `obj` as a float64 array with `ndim` dimensions; `what` names it in errors. Checks finiteness.
pub fn floats<'py>(obj: &Bound<'py, PyAny>, what: &str, ndim: usize) -> PyResult<Floats<'py>> {
    let f = floats_any(obj, what)?;
    if f.shape().len() != ndim {
        let expected = match ndim {
            0 => "a number".to_string(),
            1 => "a 1-D array".to_string(),
            d => format!("a {d}-D array"),
        };
        return Err(vsa_err(format!(
            "{what} must be {expected}, got shape {}",
            shape_text(f.shape())
        )));
    }
    if let Some(i) = f.slice()?.iter().position(|x| !x.is_finite()) {
        let v = f.slice()?[i];
        let shape = f.shape().to_vec();
        let index = unravel(i, &shape);
        return Err(vsa_err(format!(
            "{what}{index} is {v}, not a finite number"
        )));
    }
    Ok(f)
}

fn unravel(mut i: usize, shape: &[usize]) -> String {
    let mut idx = vec![0; shape.len()];
    for d in (0..shape.len()).rev() {
        let s = shape[d].max(1);
        idx[d] = i % s;
        i /= s;
    }
    format!(
        "[{}]",
        idx.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// A 2-D float array of the given shape (`None` entries: any size); returned as a column-major matrix.
pub fn matrix(
    obj: &Bound<'_, PyAny>,
    what: &str,
    rows: Option<usize>,
    cols: Option<usize>,
) -> PyResult<DMatrix<f64>> {
    let f = floats(obj, what, 2)?;
    let (r, c) = (f.shape()[0], f.shape()[1]);
    let ok = rows.is_none_or(|x| x == r) && cols.is_none_or(|x| x == c);
    if !ok {
        let dim = |d: Option<usize>| d.map_or("m".to_string(), |x| x.to_string());
        return Err(vsa_err(format!(
            "{what} must have shape ({}, {}), got ({r}, {c})",
            dim(rows),
            dim(cols)
        )));
    }
    Ok(DMatrix::from_row_slice(r, c, f.slice()?))
}

/// A (4, 4) homogeneous transform with an orthonormal, right-handed rotation and bottom row [0, 0, 0, 1].
pub fn pose(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Pose> {
    pose_from_matrix(&matrix(obj, what, Some(4), Some(4))?, what)
}

/// The pose of a (4, 4) matrix, checked as [`pose`] does.
pub fn pose_from_matrix(m: &DMatrix<f64>, what: &str) -> PyResult<Pose> {
    let bottom = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]];
    if bottom != [0.0, 0.0, 0.0, 1.0] {
        return Err(vsa_err(format!(
            "{what} must be a homogeneous transform: bottom row is {bottom:?}, not [0, 0, 0, 1]"
        )));
    }
    let r = m.fixed_view::<3, 3>(0, 0).into_owned();
    let orth = (r.transpose() * r - nalgebra::Matrix3::identity())
        .abs()
        .max();
    let det = r.determinant();
    if orth > 1e-6 || (det - 1.0).abs() > 1e-6 {
        return Err(vsa_err(format!(
            "{what}: the rotation block is not a rotation (|R^T R - I| = {orth:.2e}, det R = {det:.6})"
        )));
    }
    Ok(Pose::from_parts(
        nalgebra::Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]),
        nalgebra::Rotation3::from_matrix_unchecked(r),
    ))
}

/// A new (r, c) numpy array from C-order `data` (no copy: the array owns the vector).
pub fn array2_out(
    py: Python<'_>,
    r: usize,
    c: usize,
    data: Vec<f64>,
) -> PyResult<Bound<'_, PyArray2<f64>>> {
    let a = Array2::from_shape_vec((r, c), data)
        .map_err(|e| vsa_err(format!("internal: output shape: {e}")))?;
    Ok(a.into_pyarray(py))
}

/// A new (a, b, c) numpy array from C-order `data` (no copy).
pub fn array3_out(
    py: Python<'_>,
    shape: [usize; 3],
    data: Vec<f64>,
) -> PyResult<Bound<'_, PyArray3<f64>>> {
    let a = Array3::from_shape_vec(shape, data)
        .map_err(|e| vsa_err(format!("internal: output shape: {e}")))?;
    Ok(a.into_pyarray(py))
}

/// A new 1-D numpy array (copies the slice).
pub fn vector_out<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A (rows, cols) numpy array from a column-major nalgebra matrix.
pub fn matrix_out<'py, R, C, S>(
    py: Python<'py>,
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> PyResult<Bound<'py, PyArray2<f64>>>
where
    R: nalgebra::Dim,
    C: nalgebra::Dim,
    S: nalgebra::RawStorage<f64, R, C>,
{
    let (r, c) = m.shape();
    let mut data = Vec::with_capacity(r * c);
    for i in 0..r {
        for j in 0..c {
            data.push(m[(i, j)]);
        }
    }
    array2_out(py, r, c, data)
}

/// The (4, 4) homogeneous matrix of a pose.
pub fn pose_out<'py>(py: Python<'py>, p: &Pose) -> PyResult<Bound<'py, PyArray2<f64>>> {
    matrix_out(py, &p.to_homogeneous())
}

/// The URDF text of a `str` or of UTF-8 `bytes`; anything else, or bytes that are not UTF-8, is a `VsaError`.
pub(crate) fn urdf_text(xml: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(text) = xml.extract::<String>() {
        return Ok(text);
    }
    if let Ok(bytes) = xml.cast::<pyo3::types::PyBytes>() {
        return String::from_utf8(bytes.as_bytes().to_vec()).map_err(|e| {
            vsa_err(format!(
                "from_urdf_string: the bytes are not UTF-8 text (at byte {})",
                e.utf8_error().valid_up_to()
            ))
        });
    }
    Err(PyTypeError::new_err(format!(
        "from_urdf_string: xml must be the URDF text (str or UTF-8 bytes), got {}",
        xml.get_type().name()?
    )))
}
