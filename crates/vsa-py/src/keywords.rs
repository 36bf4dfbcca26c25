//! The values of integer and flag arguments: Python's integers checked into the library's types, so that a
//! negative or too large count is a `VsaError` naming the argument (a wrong type is the binding's
//! `TypeError`).

use pyo3::prelude::*;

use crate::error::vsa_err;

/// A seed argument as the library's `u64`: Python's arbitrary integers are taken as `i128` so that a negative
/// or too large seed is a `VsaError` naming it (an unsigned argument would raise `OverflowError`).
pub(crate) fn seed(v: i128) -> PyResult<u64> {
    u64::try_from(v).map_err(|_| {
        vsa_err(format!(
            "seed must be an integer from 0 to 2**64 - 1, got {v}"
        ))
    })
}

/// A count argument `name` (representatives, starts, block, threads) as `usize`, taken as `i128` like
/// [`seed`]: a negative or too large value is a `VsaError` naming it.
pub(crate) fn natural(v: i128, name: &str) -> PyResult<usize> {
    usize::try_from(v).map_err(|_| {
        let what = if v < 0 {
            "a non-negative integer"
        } else {
            "at most 2**64 - 1"
        };
        vsa_err(format!("{name} must be {what}, got {v}"))
    })
}

/// An optional count argument (`threads=None`), as [`natural`].
pub(crate) fn natural_opt(v: Option<i128>, name: &str) -> PyResult<Option<usize>> {
    v.map(|v| natural(v, name)).transpose()
}

/// The posture search named `name` as the CLI spells it (`analytic`, `exhaustive`, `paper`).
pub(crate) fn search_method(name: &str) -> PyResult<vsa_io::names::SearchMethodName> {
    serde_json::from_value(serde_json::Value::String(name.into())).map_err(|_| {
        vsa_err(format!(
            "method '{name}' is not one of analytic, exhaustive, paper"
        ))
    })
}
