//! `best_joint_stiffness`: the library-level solve of eq. (12) on a task Jacobian.

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, SolveOptions, StiffnessSolution, StiffnessSolver,
    WeightMatrix,
};

use crate::convert::{floats_any, matrix, matrix_out, vector_out};
use crate::error::{to_py, vsa_err};

/// The best bounded joint stiffness for a desired Cartesian stiffness, and how good it is.
///
/// `k` (n,) in N/m (prismatic) or Nm/rad (revolute), `+inf` for rigid joints; `objective` is the weighted
/// Frobenius norm `||K_C(k) - K_CD||_G`; `cartesian_stiffness` (m, m) is `K_C(k)` in the frame of the
/// desired stiffness; `errors` is the error vector of eq. (11) as a dict (angles in degrees, relative
/// errors as fractions), or `None` for m < 6.
#[pyclass(module = "vsa_stiffness", frozen)]
pub struct BestStiffness {
    solution: StiffnessSolution,
}

#[pymethods]
impl BestStiffness {
    /// Joint stiffnesses (n,).
    #[getter]
    fn k<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, &self.solution.k)
    }

    /// `||K_C(k) - K_CD||_G`.
    #[getter]
    fn objective(&self) -> f64 {
        self.solution.objective
    }

    /// The obtained Cartesian stiffness `K_C(k)` (m, m).
    #[getter]
    fn cartesian_stiffness<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        matrix_out(py, &self.solution.cartesian)
    }

    /// Per joint: "free", "k_min", "k_max" or "rigid".
    #[getter]
    fn active_bounds(&self) -> Vec<&'static str> {
        self.solution
            .bounds
            .iter()
            .map(|&b| vsa_io::names::JointBound::from(b).name())
            .collect()
    }

    /// The error vector of eq. (11) (6 x 6 tasks) with the keys of the `errors` of `vsa stiffness --json`,
    /// else `None`.
    #[getter]
    fn errors<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(e) = &self.solution.errors else {
            return Ok(None);
        };
        Ok(Some(crate::results::errors_dict(
            py,
            &vsa_io::ErrorsDocument::from(e),
        )?))
    }

    /// Starts of the global search that were run (1 for the direct methods).
    #[getter]
    fn starts(&self) -> usize {
        self.solution.starts
    }

    /// Iterations of the stiffness-space solver.
    #[getter]
    fn iterations(&self) -> usize {
        self.solution.iterations
    }

    fn __repr__(&self) -> String {
        format!(
            "BestStiffness(objective={:.6}, k={:?})",
            self.solution.objective, self.solution.k
        )
    }
}

/// Per-joint bounds from a scalar or an (n,) array (`+inf` allowed for `k_max`).
fn bound_values(obj: &Bound<'_, PyAny>, what: &str, n: usize) -> PyResult<Vec<f64>> {
    let f = floats_any(obj, what)?;
    let v = f.slice()?;
    match f.shape() {
        [] => Ok(vec![v[0]; n]),
        [len] if *len == n => Ok(v.to_vec()),
        s => Err(vsa_err(format!(
            "{what} must be a number or an array of {n} values (one per joint), got shape {s:?}"
        ))),
    }
}

/// Best joint stiffness (eq. 12) for a task Jacobian `J` (m, n) and a desired stiffness `K_desired` (m, m,
/// symmetric positive definite) in the same frame, within `k_min <= k <= k_max` (numbers or (n,) arrays;
/// `k_max` may be `inf`). `weights`: `None` for eq. (17) (m = 6) or uniform (m < 6), or an (m, m) array of
/// positive weights. `starts` (`None`: automatic, as 0 is) and `seed` drive the multi-start search of
/// redundant arms.
#[pyfunction]
#[pyo3(signature = (jacobian, k_desired, k_min, k_max, weights=None, starts=None, seed=0))]
pub fn best_joint_stiffness(
    jacobian: &Bound<'_, PyAny>,
    k_desired: &Bound<'_, PyAny>,
    k_min: &Bound<'_, PyAny>,
    k_max: &Bound<'_, PyAny>,
    weights: Option<&Bound<'_, PyAny>>,
    starts: Option<i128>,
    seed: i128,
) -> PyResult<BestStiffness> {
    let starts = starts.map_or(Ok(0), |s| crate::keywords::natural(s, "starts"))?;
    vsa_io::check_starts(starts).map_err(crate::error::to_py)?;
    let seed = crate::keywords::seed(seed)?;
    let j = matrix(jacobian, "jacobian", None, None)?;
    let (m, n) = j.shape();
    if m == 0 || m > 6 || n == 0 {
        return Err(vsa_err(format!(
            "jacobian must have 1 to 6 rows and at least one column, got shape ({m}, {n})"
        )));
    }
    let target = matrix(k_desired, "k_desired", Some(m), Some(m))?;
    let target = CartesianStiffness::new(target).map_err(|e| vsa_err(format!("k_desired: {e}")))?;
    let g = match weights {
        None if m == 6 => WeightMatrix::paper_eq17(),
        None => WeightMatrix::uniform(m),
        Some(w) => WeightMatrix::new(matrix(w, "weights", Some(m), Some(m))?)
            .map_err(|e| vsa_err(format!("weights: {e}")))?,
    };
    let lo = bound_values(k_min, "k_min", n)?;
    let hi = bound_values(k_max, "k_max", n)?;
    let bounds = JointStiffnessBounds::new(lo, hi).map_err(to_py)?;
    let opts = SolveOptions {
        starts,
        seed,
        ..Default::default()
    };
    let solution = jacobian
        .py()
        .detach(|| StiffnessSolver::new().solve(&j, &target, &g, &bounds, &opts))
        .map_err(to_py)?;
    Ok(BestStiffness { solution })
}
