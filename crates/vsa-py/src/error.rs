//! The package's one exception type.

use pyo3::PyErr;
use pyo3::exceptions::PyValueError;

pyo3::create_exception!(
    vsa_stiffness,
    VsaError,
    PyValueError,
    "Bad input or a failure traceable to the input (a shape, a non-finite value, a stiffness that is not \
     symmetric positive definite, an unreachable pose, a missing file). The message is the one line the \
     `vsa` command prints for the same input."
);

/// A `VsaError` with `msg` (one line).
pub fn vsa_err(msg: impl Into<String>) -> PyErr {
    VsaError::new_err(msg.into().replace('\n', " "))
}

/// Maps any library error to a `VsaError` with its message.
pub fn to_py<E: std::fmt::Display>(e: E) -> PyErr {
    vsa_err(e.to_string())
}
