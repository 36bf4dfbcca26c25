//! The keyword-only arguments of `optimize` (`threads=`, `patience=`), read from its `**options` so that
//! unknown or misspelt keywords are refused instead of ignored.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::vsa_err;

/// The keywords `optimize` accepts in `**options`.
const KNOWN: [&str; 2] = ["threads", "patience"];

/// A non-negative integer keyword (`None` passes as absent).
fn count(v: &Bound<'_, PyAny>, key: &str) -> PyResult<Option<usize>> {
    if v.is_none() {
        return Ok(None);
    }
    v.extract::<usize>().map(Some).map_err(|_| {
        vsa_err(format!(
            "optimize: {key} must be a non-negative integer, got {v}"
        ))
    })
}

/// `(threads, patience)` from the keyword arguments of `optimize`; an unknown keyword is an error naming
/// it and the known ones.
pub(crate) fn threads_and_patience(
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<(Option<usize>, Option<usize>)> {
    let (mut threads, mut patience) = (None, None);
    for (key, v) in options.into_iter().flat_map(|d| d.iter()) {
        let key: String = key.extract()?;
        match key.as_str() {
            "threads" => threads = count(&v, &key)?,
            "patience" => patience = count(&v, &key)?,
            _ => {
                return Err(vsa_err(format!(
                    "optimize(): unknown argument '{key}' (keyword arguments: {})",
                    KNOWN.join(", ")
                )));
            }
        }
    }
    Ok((threads, patience))
}
