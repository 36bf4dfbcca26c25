//! What unpickling a result needs: the checks of a document read back from its JSON (a pickle may be stale or
//! edited), and, for `view`, the search of an unpickled `optimize` result run again and checked against it.

use pyo3::prelude::*;
use vsa_io::{OptimizeDocument, StiffnessDocument};

use crate::documents::{OptimizeResult, stiffness_task};
use crate::error::{to_py, vsa_err};
use crate::robot::Robot;
use crate::task::Task;
use crate::threads::with_threads;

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

/// The search of an unpickled `optimize` result, run again from its own options (deterministic for any
/// thread count). Errors unless it ends at the document's posture and objective to the last bit: a result
/// computed by another version of the package (or on another machine) would otherwise show other postures.
pub(crate) fn rerun_search(
    py: Python<'_>,
    r: &Robot,
    t: &Task,
    task: &vsa_io::Task,
    res: &OptimizeResult,
    threads: Option<usize>,
) -> PyResult<vsa_nullspace::OptimizeResult> {
    let ns_task = stiffness_task(task, t.file.pose().map_err(to_py)?);
    let options = OptimizeDocument::options(&res.run);
    let search = py
        .detach(|| {
            with_threads(threads, || {
                vsa_nullspace::optimize(&r.chain, &ns_task, &options).map_err(|e| e.to_string())
            })
        })
        .map_err(vsa_err)?;
    if search.best.q != res.doc.q || search.best.objective != res.doc.objective {
        return Err(vsa_err(format!(
            "view: this OptimizeResult was unpickled, and its search, run again for the view, ends elsewhere \
             (B = {} against {}): the result was computed by another version of vsa_stiffness or on another \
             machine; run optimize again",
            search.best.objective, res.doc.objective
        )));
    }
    Ok(search)
}
