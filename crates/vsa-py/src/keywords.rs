//! The keyword-only arguments of `optimize` (`threads=`, `patience=`, `allow_outside_limits=`), read from
//! its `**options` so that unknown or misspelt keywords are refused instead of ignored.

use pyo3::prelude::*;
use pyo3::types::PyDict;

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

/// The keywords `optimize` accepts in `**options`.
const KNOWN: [&str; 3] = ["threads", "patience", "allow_outside_limits"];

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

/// `(threads, patience, the policy of allow_outside_limits)` from the keyword arguments of `optimize`; an
/// unknown keyword is an error naming it and the known ones.
pub(crate) fn optimize_keywords(
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<(Option<usize>, Option<usize>, vsa_io::LimitPolicy)> {
    let (mut threads, mut patience, mut allow) = (None, None, false);
    for (key, v) in options.into_iter().flat_map(|d| d.iter()) {
        let key: String = key.extract()?;
        match key.as_str() {
            "threads" => threads = count(&v, &key)?,
            "patience" => patience = count(&v, &key)?,
            "allow_outside_limits" => {
                allow = v.extract::<bool>().map_err(|_| {
                    vsa_err(format!(
                        "optimize: allow_outside_limits must be True or False, got {v}"
                    ))
                })?;
            }
            _ => {
                return Err(vsa_err(format!(
                    "optimize(): unknown argument '{key}' (keyword arguments: {})",
                    KNOWN.join(", ")
                )));
            }
        }
    }
    Ok((threads, patience, limit_policy(allow)))
}

/// The policy of an `allow_outside_limits` argument.
pub(crate) fn limit_policy(allow_outside_limits: bool) -> vsa_io::LimitPolicy {
    if allow_outside_limits {
        vsa_io::LimitPolicy::Allow
    } else {
        vsa_io::LimitPolicy::Refuse
    }
}
