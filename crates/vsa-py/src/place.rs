//! `place`: mount placement of `vsa-atlas` (as `vsa place`): where to put the robot's base so that a path of
//! waypoints gets its stiffness. The result keeps the `vsa-io` document the CLI prints.

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use vsa_atlas::{BasePlacement, Placement};
use vsa_io::{AtlasRun, PlaceDocument, WaypointsFile};
use vsa_nullspace::StiffnessTask;

use crate::convert::{array2_out, floats, vector_out};
use crate::documents::json_loads;
use crate::error::{to_py, vsa_err};
use crate::robot::Robot;
use crate::task::Task;
use crate::threads::with_threads;

/// The result of `place`: every candidate placement and the best one.
///
/// `placements` (R, 3): x (m), y (m), yaw (rad) of the base in the world, in the order given; `reached`
/// (R,) waypoints reached from each; `worst`, `mean` (R,) the largest and the mean relative objective over
/// the waypoints (NaN unless every waypoint is reached); `relative_objective` (R, W) per waypoint (NaN:
/// unreachable); `best` the index of the best placement (every waypoint reached, smallest worst, then
/// smallest mean); `q`, `k` (W, n) the postures and joint stiffnesses of the waypoints at the best
/// placement. `to_dict()` equals `vsa place --json` (`elapsed_s` aside).
#[pyclass(module = "vsa_stiffness", frozen)]
pub struct PlacementResult {
    placement: Placement,
    doc: PlaceDocument,
    dof: usize,
}

fn opt(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

#[pymethods]
impl PlacementResult {
    /// Index of the best placement.
    #[getter]
    fn best(&self) -> usize {
        self.placement.best
    }

    /// The best placement (x m, y m, yaw rad).
    #[getter]
    fn best_placement<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let p = self.placement.best().placement;
        vector_out(py, &[p.x, p.y, p.yaw])
    }

    /// Every candidate (R, 3): x, y (m), yaw (rad).
    #[getter]
    fn placements<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let c = &self.placement.candidates;
        let data = c
            .iter()
            .flat_map(|c| [c.placement.x, c.placement.y, c.placement.yaw]);
        array2_out(py, c.len(), 3, data.collect())
    }

    /// Waypoints reached from each candidate (R,).
    #[getter]
    fn reached<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self
            .placement
            .candidates
            .iter()
            .map(|c| c.reached as i64)
            .collect();
        PyArray1::from_vec(py, v)
    }

    /// Worst relative objective of each candidate (R,), NaN unless every waypoint is reached.
    #[getter]
    fn worst<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = self
            .placement
            .candidates
            .iter()
            .map(|c| opt(c.worst))
            .collect();
        PyArray1::from_vec(py, v)
    }

    /// Mean relative objective of each candidate (R,), NaN unless every waypoint is reached.
    #[getter]
    fn mean<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = self
            .placement
            .candidates
            .iter()
            .map(|c| opt(c.mean))
            .collect();
        PyArray1::from_vec(py, v)
    }

    /// Relative objective of every waypoint at every candidate (R, W), NaN where unreachable.
    #[getter]
    fn relative_objective<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let c = &self.placement.candidates;
        let w = c.first().map_or(0, |c| c.waypoints.len());
        let data = c
            .iter()
            .flat_map(|c| c.waypoints.iter().map(|o| opt(o.relative_objective())));
        array2_out(py, c.len(), w, data.collect())
    }

    /// Postures of the waypoints at the best placement (W, n).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.per_waypoint(py, |s| &s.q)
    }

    /// Joint stiffnesses of the waypoints at the best placement (W, n).
    #[getter]
    fn k<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.per_waypoint(py, |s| &s.k)
    }

    /// The document of `vsa place --json` as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let text = vsa_io::to_json(&self.doc).map_err(to_py)?;
        Ok(json_loads(py, &text)?.cast_into::<PyDict>()?)
    }

    fn __repr__(&self) -> String {
        let b = self.placement.best();
        format!(
            "PlacementResult({} candidates, best x = {}, y = {}, yaw = {} rad, worst {:.6}, mean {:.6})",
            self.placement.candidates.len(),
            b.placement.x,
            b.placement.y,
            b.placement.yaw,
            opt(b.worst),
            opt(b.mean)
        )
    }
}

impl PlacementResult {
    fn per_waypoint<'py>(
        &self,
        py: Python<'py>,
        f: impl Fn(&vsa_atlas::PointSolution) -> &Vec<f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let w = &self.placement.best().waypoints;
        let mut data = Vec::with_capacity(w.len() * self.dof);
        for o in w {
            match o.solution() {
                Some(s) => data.extend_from_slice(f(s)),
                None => data.extend(std::iter::repeat_n(f64::NAN, self.dof)),
            }
        }
        array2_out(py, w.len(), self.dof, data)
    }
}

/// The waypoints: a waypoints file (path) or a list of `Task`s with poses (world coordinates).
fn waypoints(r: &Robot, obj: &Bound<'_, PyAny>) -> PyResult<Vec<StiffnessTask>> {
    if let Ok(path) = obj.extract::<std::path::PathBuf>() {
        let file = WaypointsFile::load(&path).map_err(to_py)?;
        return file.resolve(&r.chain).map_err(to_py);
    }
    let list = obj
        .cast::<PyList>()
        .map(|l| l.to_tuple())
        .or_else(|_| obj.cast::<PyTuple>().cloned());
    let items = list.map_err(|_| {
        vsa_err("waypoints must be a waypoints file (path) or a list of Task objects with poses")
    })?;
    let mut out = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let t = item.cast::<Task>().map_err(|_| {
            vsa_err(format!(
                "waypoints[{i}] is not a Task (give Task objects with a pose)"
            ))
        })?;
        let task = crate::atlas::atlas_task(r, t.get(), "placement")
            .map_err(|e| vsa_err(format!("waypoints[{i}]: {e}")))?;
        out.push(task);
    }
    if out.is_empty() {
        return Err(vsa_err("waypoints is empty: give at least one"));
    }
    Ok(out)
}

/// Candidate placements from an (R, 2) (x, y) or (R, 3) (x, y, yaw rad) array.
fn region(obj: &Bound<'_, PyAny>) -> PyResult<Vec<BasePlacement>> {
    let f = floats(obj, "region", 2)?;
    let cols = f.shape()[1];
    if cols != 2 && cols != 3 {
        return Err(vsa_err(format!(
            "region must have shape (R, 2) (x, y in m) or (R, 3) (x, y in m, yaw in rad), got {:?}",
            f.shape()
        )));
    }
    let out: Vec<BasePlacement> = f
        .slice()?
        .chunks_exact(cols)
        .map(|r| BasePlacement {
            x: r[0],
            y: r[1],
            yaw: if cols == 3 { r[2] } else { 0.0 },
        })
        .collect();
    if out.is_empty() {
        return Err(vsa_err("region has no placement (R = 0)"));
    }
    Ok(out)
}

/// Mount placement (as `vsa place`): for every candidate base placement of `region` ((R, 2) x, y in m or
/// (R, 3) with yaw in rad, on the floor of the world), the best relative objective of every waypoint
/// (`waypoints`: a waypoints file as `vsa place --tasks`, or a list of `Task`s whose poses and stiffnesses
/// are in world coordinates), and the placement that minimises the worst waypoint. `representatives` and
/// `seed` as in `atlas`, on `threads` threads (the result does not depend on it). Raises `VsaError` when
/// no placement reaches every waypoint.
#[pyfunction]
#[pyo3(signature = (robot, waypoints, region, representatives=10, seed=0, threads=None))]
pub fn place(
    robot: &Bound<'_, Robot>,
    waypoints: &Bound<'_, PyAny>,
    region: &Bound<'_, PyAny>,
    representatives: usize,
    seed: u64,
    threads: Option<usize>,
) -> PyResult<PlacementResult> {
    let r = robot.get();
    let tasks = self::waypoints(r, waypoints)?;
    let candidates = self::region(region)?;
    if representatives == 0 {
        return Err(vsa_err("representatives must be at least 1"));
    }
    let run = AtlasRun {
        representatives,
        seed,
    };
    let options = run.options();
    let (placement, elapsed) = robot
        .py()
        .detach(|| {
            with_threads(threads, || {
                let start = std::time::Instant::now();
                let p = vsa_atlas::place(&r.chain, &tasks, &candidates, &options)
                    .map_err(|e| e.to_string())?;
                Ok((p, start.elapsed().as_secs_f64()))
            })
        })
        .map_err(vsa_err)?;
    let doc = PlaceDocument::new(&r.chain, &placement, &run, elapsed);
    Ok(PlacementResult {
        placement,
        doc,
        dof: r.chain.dof(),
    })
}
