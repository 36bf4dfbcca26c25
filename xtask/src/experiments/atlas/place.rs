//! The placement study of Fig. 9: where to mount the robot so that a path of waypoints gets its stiffness.

use std::fmt::Write as _;
use std::time::Instant;

use anyhow::Result;
use nalgebra::Vector3;
use vsa_atlas::{AtlasOptions, BasePlacement, GridAxis, place};
use vsa_nullspace::StiffnessTask;

use crate::scenario::Scenario;

/// One system's placement study.
pub struct PlaceStudy {
    /// Degrees of freedom.
    pub dof: usize,
    /// The waypoints (world, m).
    pub waypoints: Vec<[f64; 3]>,
    /// Candidate base x (m).
    pub xs: Vec<f64>,
    /// Candidate base y (m).
    pub ys: Vec<f64>,
    /// Candidate yaws (deg).
    pub yaws: Vec<f64>,
    /// Per `(y, x)` cell: the best worst relative B over the yaws (NaN: no yaw reaches every waypoint).
    pub worst: Vec<Vec<f64>>,
    /// The best placement `(x, y, yaw_deg)`, its worst and its mean relative B.
    pub best: ([f64; 3], f64, f64),
    /// Candidates that reach every waypoint.
    pub feasible: usize,
    /// Relative range of the worst value over the feasible candidates.
    pub worst_range: f64,
    /// Wall time (s).
    pub seconds: f64,
}

/// The path: `count` waypoints on a straight line in world coordinates, from `from` to `to`, with the
/// scenario's orientation and desired stiffness.
fn path(sc: &Scenario, from: [f64; 3], to: [f64; 3], count: usize) -> Vec<StiffnessTask> {
    (0..count)
        .map(|i| {
            let t = i as f64 / (count - 1).max(1) as f64;
            let p = Vector3::from(from) * (1.0 - t) + Vector3::from(to) * t;
            let mut task = sc.task.clone();
            task.pose.translation.vector = p;
            task
        })
        .collect()
}

/// The study on `sc`: the waypoints of [`path`] and a region of `n x n` base positions in `[-r, r]^2` m with
/// the yaws `yaws` (deg).
pub fn study(
    sc: &Scenario,
    line: ([f64; 3], [f64; 3], usize),
    (r, n, yaws): (f64, usize, &[f64]),
    options: &AtlasOptions,
) -> Result<PlaceStudy> {
    let waypoints = path(sc, line.0, line.1, line.2);
    let axis = GridAxis::new("x", -r, r, n)?;
    let yaw = GridAxis::new(
        "yaw",
        yaws[0].to_radians(),
        yaws[yaws.len() - 1].to_radians(),
        yaws.len(),
    )?;
    let region = BasePlacement::grid(axis, axis, yaw)?;
    let t = Instant::now();
    let placement = place(&sc.chain, &waypoints, &region, options)?;
    let seconds = t.elapsed().as_secs_f64();
    let mut worst = vec![vec![f64::NAN; n]; n];
    let mut feasible = Vec::new();
    for (i, c) in placement.candidates.iter().enumerate() {
        let (ix, iy) = (i % n, (i / n) % n);
        if let Some(w) = c.worst {
            feasible.push(w);
            if worst[iy][ix].is_nan() || w < worst[iy][ix] {
                worst[iy][ix] = w;
            }
        }
    }
    let lo = feasible.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = feasible.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let b = placement.best();
    Ok(PlaceStudy {
        dof: sc.chain.dof(),
        waypoints: waypoints
            .iter()
            .map(|w| w.pose.translation.vector.into())
            .collect(),
        xs: axis.values(),
        ys: axis.values(),
        yaws: yaw.values().iter().map(|v| v.to_degrees()).collect(),
        worst,
        best: (
            [b.placement.x, b.placement.y, b.placement.yaw.to_degrees()],
            b.worst.unwrap_or(f64::NAN),
            b.mean.unwrap_or(f64::NAN),
        ),
        feasible: feasible.len(),
        worst_range: (hi - lo) / lo,
        seconds,
    })
}

impl PlaceStudy {
    /// The CSV of the study: one row per `(x, y)` cell with the best worst value over the yaws.
    pub fn csv(&self) -> String {
        let mut csv = String::from("base_x,base_y,best_worst_relative_B_over_yaw\n");
        for (r, &y) in self.ys.iter().enumerate() {
            for (c, &x) in self.xs.iter().enumerate() {
                let _ = writeln!(csv, "{x},{y},{}", self.worst[r][c]);
            }
        }
        csv
    }

    /// One sentence for the report.
    pub fn sentence(&self) -> String {
        let ([x, y, yaw], w, m) = self.best;
        format!(
            "{} DoF: {} waypoints, {} of {} candidate placements reach all of them, best at x = {x:.2} m, \
             y = {y:.2} m, yaw = {yaw:.0} deg with worst relative B {w:.4} (mean {m:.4}); the worst values of the \
             feasible placements span {:.2e} (relative); {:.1} s",
            self.dof,
            self.waypoints.len(),
            self.feasible,
            self.xs.len() * self.ys.len() * self.yaws.len(),
            self.worst_range,
            self.seconds
        )
    }
}
