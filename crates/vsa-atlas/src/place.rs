//! Mount placement: where to put the robot's base so that a whole path of waypoints gets its stiffness.

use nalgebra::{Rotation3, Translation3, Vector3};
use vsa_kinematics::{Chain, Pose};
use vsa_nullspace::{StiffnessFrame, StiffnessTask};

use crate::atlas::{AtlasOptions, scale_of};
use crate::continuation::Item;
use crate::engine::{self, Progress};
use crate::error::{AtlasError, Result};
use crate::grid::GridAxis;
use crate::point::PointOutcome;

/// A placement of the robot's base on the floor: the base frame is the world frame moved by `(x, y, 0)`
/// and turned by `yaw` about the world z axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasePlacement {
    /// Base origin x in the world (m).
    pub x: f64,
    /// Base origin y in the world (m).
    pub y: f64,
    /// Base rotation about the world z axis (rad).
    pub yaw: f64,
}

impl BasePlacement {
    /// The base pose in the world (`world_T_base`).
    pub fn transform(&self) -> Pose {
        Pose::from_parts(
            Translation3::new(self.x, self.y, 0.0),
            Rotation3::from_axis_angle(&Vector3::z_axis(), self.yaw),
        )
    }

    /// The placements of a regular grid, `x` fastest, then `y`, then `yaw` (`index = ix + nx (iy + ny
    /// iyaw)`).
    pub fn grid(x: GridAxis, y: GridAxis, yaw: GridAxis) -> Result<Vec<BasePlacement>> {
        for (axis, a) in [("x", &x), ("y", &y), ("yaw", &yaw)] {
            GridAxis::new(axis, a.start, a.end, a.count)?;
        }
        let count = x.count.saturating_mul(y.count).saturating_mul(yaw.count);
        crate::grid::check_size("region", count)?;
        let mut out = Vec::with_capacity(count);
        for &t in &yaw.values() {
            for &b in &y.values() {
                for &a in &x.values() {
                    out.push(BasePlacement { x: a, y: b, yaw: t });
                }
            }
        }
        Ok(out)
    }

    fn check(&self, index: usize) -> Result<()> {
        for (field, value) in [("x", self.x), ("y", self.y), ("yaw", self.yaw)] {
            if !value.is_finite() {
                return Err(AtlasError::NonFinite {
                    what: "placement",
                    index,
                    field,
                    value,
                });
            }
        }
        Ok(())
    }

    /// A waypoint (pose and stiffness in world coordinates) as the task of the robot at this placement: the
    /// pose in base coordinates, a world-frame stiffness turned into base axes (a tool-frame one is
    /// unchanged; the weights are kept as they are).
    pub fn task_in_base(&self, waypoint: &StiffnessTask) -> Result<StiffnessTask> {
        let base = self.transform();
        let stiffness = match waypoint.frame {
            StiffnessFrame::Tool => waypoint.stiffness.clone(),
            StiffnessFrame::World => waypoint.stiffness.rotated(&base.rotation)?,
        };
        Ok(StiffnessTask {
            pose: base.inverse() * waypoint.pose,
            stiffness,
            ..waypoint.clone()
        })
    }
}

/// One candidate placement and what every waypoint gets there.
#[derive(Debug, Clone, PartialEq)]
pub struct PlacementCandidate {
    /// The placement.
    pub placement: BasePlacement,
    /// One outcome per waypoint, in waypoint order (poses in base coordinates).
    pub waypoints: Vec<PointOutcome>,
    /// Waypoints reached.
    pub reached: usize,
    /// The largest relative objective `B / ||K_CD||_G` over the waypoints (`None` unless every waypoint is
    /// reached).
    pub worst: Option<f64>,
    /// The mean relative objective over the waypoints (`None` unless every waypoint is reached).
    pub mean: Option<f64>,
}

/// The result of [`place`].
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    /// Every candidate, in the order of the region.
    pub candidates: Vec<PlacementCandidate>,
    /// Index of the best candidate: every waypoint reached and the smallest worst relative objective (ties:
    /// the smaller mean, then the first).
    pub best: usize,
}

impl Placement {
    /// The best candidate.
    pub fn best(&self) -> &PlacementCandidate {
        &self.candidates[self.best]
    }
}

fn candidate(placement: BasePlacement, waypoints: Vec<PointOutcome>) -> PlacementCandidate {
    let rel: Vec<f64> = waypoints
        .iter()
        .filter_map(PointOutcome::relative_objective)
        .collect();
    let all = rel.len() == waypoints.len();
    PlacementCandidate {
        placement,
        reached: rel.len(),
        worst: all.then(|| rel.iter().copied().fold(f64::NEG_INFINITY, f64::max)),
        mean: all.then(|| rel.iter().sum::<f64>() / rel.len() as f64),
        waypoints,
    }
}

/// Mount placement: for every candidate base placement of `region`, the best relative objective of every
/// waypoint (the atlas computation on the waypoint's pose in base coordinates, with continuation across
/// the placements of the same waypoint), and the placement that minimises the worst waypoint (the mean is
/// reported beside it). Deterministic for any thread count.
///
/// Errors for no waypoint or placement, a non-finite placement, a waypoint that does not fit the chain,
/// invalid options, and [`AtlasError::NoReachablePlacement`] when no placement reaches every waypoint.
pub fn place(
    chain: &Chain,
    waypoints: &[StiffnessTask],
    region: &[BasePlacement],
    options: &AtlasOptions,
) -> Result<Placement> {
    place_with_progress(chain, waypoints, region, options, &())
}

/// [`place`], reporting to `progress` as (waypoint, placement) pairs finish their own search.
pub fn place_with_progress(
    chain: &Chain,
    waypoints: &[StiffnessTask],
    region: &[BasePlacement],
    options: &AtlasOptions,
    progress: &dyn Progress,
) -> Result<Placement> {
    if waypoints.is_empty() {
        return Err(AtlasError::Empty { what: "waypoints" });
    }
    if region.is_empty() {
        return Err(AtlasError::Empty { what: "placements" });
    }
    for (i, p) in region.iter().enumerate() {
        p.check(i)?;
    }
    options.check()?;
    let mut items = Vec::with_capacity(waypoints.len() * region.len());
    for (w, wp) in waypoints.iter().enumerate() {
        wp.check(chain)?;
        for p in region {
            let task = p.task_in_base(wp)?;
            let scale = scale_of(&task)?;
            items.push(Item {
                task,
                scale,
                group: w,
            });
        }
    }
    let outcomes =
        engine::run(chain, &items, options.parts(), progress).map_err(|(i, source)| {
            AtlasError::Point {
                what: format!("waypoint {} at placement", i / region.len()),
                index: i % region.len(),
                source,
            }
        })?;
    let mut per: Vec<Vec<PointOutcome>> = vec![Vec::with_capacity(waypoints.len()); region.len()];
    for (i, o) in outcomes.into_iter().enumerate() {
        per[i % region.len()].push(o);
    }
    let candidates: Vec<PlacementCandidate> = region
        .iter()
        .zip(per)
        .map(|(p, w)| candidate(*p, w))
        .collect();
    let best = candidates
        .iter()
        .enumerate()
        .filter_map(|(i, c)| Some((i, c.worst?, c.mean?)))
        .min_by(|a, b| {
            a.1.total_cmp(&b.1)
                .then(a.2.total_cmp(&b.2))
                .then(a.0.cmp(&b.0))
        })
        .map(|(i, ..)| i)
        .ok_or(AtlasError::NoReachablePlacement {
            placements: region.len(),
            waypoints: waypoints.len(),
            best_reached: candidates.iter().map(|c| c.reached).max().unwrap_or(0),
        })?;
    Ok(Placement { candidates, best })
}
