//! The package's one exception type, and its warnings (`UserWarning`).

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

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

/// Emits `message` as a Python `UserWarning` (at the caller's line).
pub(crate) fn warn(py: Python<'_>, message: &str) -> PyResult<()> {
    let text = std::ffi::CString::new(message.replace('\0', " "))
        .map_err(|e| vsa_err(format!("warning text: {e}")))?;
    let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
    PyErr::warn(py, &category, &text, 1)
}

/// A library error in the words of Python: an input's name is the keyword's, and a value outside the joint
/// limits says which keyword allows it (the `vsa` command names its flags instead).
pub(crate) fn io_err(e: vsa_io::IoError) -> PyErr {
    match e {
        vsa_io::IoError::OutsideLimits { input, message } => vsa_err(format!(
            "{input}{message}; pass allow_outside_limits=True to stiffness or optimize to use it anyway"
        )),
        other => to_py(other),
    }
}

/// Emits the warnings about a command's inputs as `UserWarning`s, in order.
pub(crate) fn warn_inputs(py: Python<'_>, warnings: &[vsa_io::InputWarning]) -> PyResult<()> {
    warnings.iter().try_for_each(|w| warn(py, &w.to_string()))
}
