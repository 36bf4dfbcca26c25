//! The checks of a result document read back from its JSON when a result is unpickled (a pickle may be stale
//! or edited). (`view` runs the search of an unpickled `optimize` result again and checks it: `view.rs`.)

use pyo3::prelude::*;
use vsa_io::{OptimizeDocument, StiffnessDocument};

use crate::error::vsa_err;

/// An error naming the result type and what does not fit.
fn unfit(kind: &str, what: String) -> PyErr {
    vsa_err(format!(
        "{kind}: the pickled document does not fit together: {what}"
    ))
}

/// `q`, `k`, `joint_names` and `active_bounds` have one entry per joint, the stiffness is `m x m`.
fn check_common(
    kind: &str,
    lengths: [(&str, usize); 4],
    stiffness: &[Vec<f64>],
    m: usize,
) -> PyResult<()> {
    let n = lengths[0].1;
    if let Some((name, len)) = lengths.iter().find(|(_, len)| *len != n) {
        return Err(unfit(kind, format!("{name} has {len} entries, q has {n}")));
    }
    if stiffness.len() != m || stiffness.iter().any(|row| row.len() != m) {
        return Err(unfit(kind, format!("cartesian_stiffness is not {m} x {m}")));
    }
    Ok(())
}

/// Checks a `StiffnessDocument` read back from a pickle.
pub(crate) fn check_stiffness_document(d: &StiffnessDocument) -> PyResult<()> {
    let lengths = [
        ("q", d.q.len()),
        ("k", d.k.len()),
        ("joint_names", d.joint_names.len()),
        ("active_bounds", d.active_bounds.len()),
    ];
    check_common(
        "StiffnessResult",
        lengths,
        &d.cartesian_stiffness,
        d.task_space.len(),
    )
}

/// Checks an `OptimizeDocument` read back from a pickle.
pub(crate) fn check_optimize_document(d: &OptimizeDocument) -> PyResult<()> {
    let lengths = [
        ("q", d.q.len()),
        ("k", d.k.len()),
        ("joint_names", d.joint_names.len()),
        ("active_bounds", d.active_bounds.len()),
    ];
    check_common("OptimizeResult", lengths, &d.cartesian_stiffness, 6)
}
