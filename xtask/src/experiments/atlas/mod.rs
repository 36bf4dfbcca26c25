//! Beyond the paper, Fig. 9: the stiffness atlas as a set of slices at several heights (the best relative B
//! over a 3-D grid of tool positions, with continuation) and the mount placement study for a path of
//! waypoints, for the 7-DoF arm and the 10-DoF system.

mod place;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use vsa_atlas::{AtlasOptions, Grid, GridAxis, atlas};
use vsa_nullspace::OptimizeOptions;

use crate::experiment::{Context, Experiment, Mode, Published, Value, upper_median, val};
use crate::plot::{self, Heatmap};
use crate::scenario::{self, Scenario};
use place::PlaceStudy;

/// The experiment's name.
pub const NAME: &str = "atlas";

/// One height of a robot's atlas.
pub struct Slice {
    /// Tool height (m).
    z: f64,
    /// Best relative B per grid cell `[row (y)][col (x)]` (NaN: unreachable).
    best: Vec<Vec<f64>>,
    /// Distinct local minima found per cell (0: unreachable).
    minima: Vec<Vec<usize>>,
}

/// One robot's atlas.
pub struct Map {
    dof: usize,
    /// Offset of the grid from the arm's mount (m).
    offset: (f64, f64),
    slices: Vec<Slice>,
    /// Wall time of the whole 3-D atlas (s).
    seconds: f64,
}

/// What the experiment computes.
pub struct AtlasData {
    /// Grid coordinates relative to the mount (m), the same for x and y.
    axis: Vec<f64>,
    representatives: usize,
    maps: Vec<Map>,
    places: Vec<PlaceStudy>,
}

/// What the atlas publishes for the conclusions: the median relative `B` over the reachable grid, per system
/// (`None`: that system's map was not computed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evidence {
    /// The 7-DoF arm.
    pub dof7_median_relative_b: Option<f64>,
    /// The 10-DoF system.
    pub dof10_median_relative_b: Option<f64>,
}

/// The experiment.
pub struct Atlas;

impl Map {
    fn reachable(&self) -> Vec<f64> {
        self.slices
            .iter()
            .flat_map(|s| s.best.iter().flatten())
            .copied()
            .filter(|v| v.is_finite())
            .collect()
    }

    /// The largest relative range `(max - min) / min` of one slice's reachable values.
    fn flatness(&self) -> f64 {
        self.slices
            .iter()
            .map(|s| {
                let v: Vec<f64> = s
                    .best
                    .iter()
                    .flatten()
                    .copied()
                    .filter(|v| v.is_finite())
                    .collect();
                let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                if v.is_empty() { 0.0 } else { (hi - lo) / lo }
            })
            .fold(0.0, f64::max)
    }

    fn uncertain(&self) -> usize {
        self.slices
            .iter()
            .flat_map(|s| s.minima.iter().flatten())
            .filter(|&&m| m > 1)
            .count()
    }
}

impl AtlasData {
    /// The upper end of the shared colour scale.
    fn hi(&self) -> f64 {
        self.maps
            .iter()
            .flat_map(|m| m.reachable())
            .fold(0.0f64, f64::max)
    }
}

/// The search at every point: all `reps` representatives, screened (the search these slices were pinned
/// with; the batched default search with its stopping rule stops after one batch at this N).
fn options(sc: &Scenario, reps: usize) -> AtlasOptions {
    AtlasOptions {
        optimize: OptimizeOptions {
            seed: sc.seed,
            ..OptimizeOptions::screened(reps)
        },
        ..AtlasOptions::default()
    }
}

/// The 3-D atlas of `sc` over the grid `axis + offset` in x and y and the heights `zs`.
fn map(sc: &Scenario, zs: &[f64], offset: (f64, f64), axis: &[f64], reps: usize) -> Result<Map> {
    let g = axis.len();
    let span = |o: f64, name| GridAxis::new(name, axis[0] + o, axis[g - 1] + o, g);
    let grid = Grid {
        x: span(offset.0, "x")?,
        y: span(offset.1, "y")?,
        z: GridAxis::new("z", zs[0], zs[zs.len() - 1], zs.len())?,
    };
    let t = Instant::now();
    let a = atlas(&sc.chain, &sc.task, &grid.points()?, &options(sc, reps))?;
    let seconds = t.elapsed().as_secs_f64();
    let slices = grid
        .z
        .values()
        .iter()
        .enumerate()
        .map(|(k, &z)| {
            let cell = |r: usize, c: usize| &a.entries[c + g * (r + g * k)].outcome;
            Slice {
                z,
                best: (0..g)
                    .map(|r| {
                        (0..g)
                            .map(|c| cell(r, c).relative_objective().unwrap_or(f64::NAN))
                            .collect()
                    })
                    .collect(),
                minima: (0..g)
                    .map(|r| {
                        (0..g)
                            .map(|c| cell(r, c).solution().map_or(0, |s| s.minima))
                            .collect()
                    })
                    .collect(),
            }
        })
        .collect();
    Ok(Map {
        dof: sc.chain.dof(),
        offset,
        slices,
        seconds,
    })
}

/// The file stem of a slice: the first height (the scenario's) without a suffix.
fn stem(dof: usize, k: usize, z: f64) -> String {
    if k == 0 {
        format!("fig9_atlas_{dof}dof")
    } else {
        format!("fig9_atlas_{dof}dof_z{:.0}cm", 100.0 * z)
    }
}

impl Experiment for Atlas {
    type Data = AtlasData;

    fn compute(ctx: &Context<'_>) -> Result<AtlasData> {
        // Only the pose, desired stiffness and seed of the scenarios are used.
        let sc7 = scenario::load(ctx.root, "lwr4_7dof", Mode::Quick)?;
        let sc10 = scenario::load(ctx.root, "lwr4_on_base_10dof", Mode::Quick)?;
        let g = ctx.mode.pick(13, 5);
        let axis: Vec<f64> = (0..g)
            .map(|i| -0.7 + 1.4 * i as f64 / (g - 1) as f64)
            .collect();
        let reps = ctx.mode.pick(10, 5);
        // Heights: the scenario's first, then 20 cm lower (and, in the full run, 20 cm higher).
        let heights = |z: f64| ctx.mode.pick(vec![z, z - 0.2, z + 0.2], vec![z, z - 0.2]);
        let maps = vec![
            map(&sc7, &heights(0.45), (0.0, 0.0), &axis, reps)?,
            map(&sc10, &heights(0.85), (0.2, 0.0), &axis, reps)?,
        ];
        // A straight path of waypoints in front of the arm's mount; candidate bases within +-0.3 m.
        let n = ctx.mode.pick(5, 3);
        let yaws: Vec<f64> = ctx.mode.pick(vec![-30.0, 0.0, 30.0], vec![0.0]);
        let wp = ctx.mode.pick(5, 3);
        let places = vec![
            place::study(
                &sc7,
                ([0.45, -0.25, 0.45], [0.45, 0.25, 0.45], wp),
                (0.3, n, &yaws),
                &options(&sc7, reps),
            )?,
            place::study(
                &sc10,
                ([0.65, -0.25, 0.85], [0.65, 0.25, 0.85], wp),
                (0.3, n, &yaws),
                &options(&sc10, reps),
            )?,
        ];
        Ok(AtlasData {
            axis,
            representatives: reps,
            maps,
            places,
        })
    }

    fn write_data(d: &AtlasData, out: &Path) -> Result<Vec<PathBuf>> {
        let mut files = Vec::new();
        for m in &d.maps {
            let mut csv = String::from("x,y,z,relative_B,minima\n");
            for s in &m.slices {
                for (r, &y) in d.axis.iter().enumerate() {
                    for (c, &x) in d.axis.iter().enumerate() {
                        let (px, py) = (x + m.offset.0, y + m.offset.1);
                        let _ =
                            writeln!(csv, "{px},{py},{},{},{}", s.z, s.best[r][c], s.minima[r][c]);
                    }
                }
            }
            let path = out.join(format!("fig9_atlas_{}dof.csv", m.dof));
            std::fs::write(&path, csv)?;
            files.push(path);
        }
        for p in &d.places {
            let path = out.join(format!("fig9_place_{}dof.csv", p.dof));
            std::fs::write(&path, p.csv())?;
            files.push(path);
        }
        Ok(files)
    }

    fn plot(d: &AtlasData, out: &Path) -> Result<Vec<PathBuf>> {
        let hi = d.hi();
        let mut files = Vec::new();
        for m in &d.maps {
            let dof = m.dof;
            // Axes in the frame of the CSV: the grid plus the mount's offset.
            let x: Vec<f64> = d.axis.iter().map(|v| v + m.offset.0).collect();
            let y: Vec<f64> = d.axis.iter().map(|v| v + m.offset.1).collect();
            for (k, s) in m.slices.iter().enumerate() {
                let map = Heatmap {
                    title: format!(
                        "Fig. 9, {dof} DoF, tool at z = {:.2} m: best relative B (white: unreachable)",
                        s.z
                    ),
                    x: &x,
                    y: &y,
                    values: &s.best,
                    range: (0.0, hi),
                    axes: ("tool x (m)", "tool y (m)"),
                    bar_label: "best B / ||K_CD||_G (1)",
                };
                files.extend(plot::write_heatmap(out, &stem(dof, k, s.z), &map)?);
            }
        }
        for p in &d.places {
            let map = Heatmap {
                title: format!(
                    "Fig. 9, {} DoF: worst relative B of the path by base position (best yaw)",
                    p.dof
                ),
                x: &p.xs,
                y: &p.ys,
                values: &p.worst,
                range: (0.0, hi),
                axes: ("base x (m)", "base y (m)"),
                bar_label: "worst B / ||K_CD||_G (1)",
            };
            files.extend(plot::write_heatmap(
                out,
                &format!("fig9_place_{}dof", p.dof),
                &map,
            )?);
        }
        Ok(files)
    }

    fn prose(d: &AtlasData) -> String {
        let g = d.axis.len();
        let summary: Vec<String> = d
            .maps
            .iter()
            .map(|m| {
                let zs: Vec<String> = m.slices.iter().map(|s| format!("{:.2}", s.z)).collect();
                format!(
                    "{} DoF (heights {} m): {} of {} points reachable, median relative B {:.4}, {} points with \
                     more than one local minimum among their searches, largest relative range within a slice \
                     {:.1e}, {:.1} s",
                    m.dof,
                    zs.join(", "),
                    m.reachable().len(),
                    g * g * m.slices.len(),
                    upper_median(&m.reachable()),
                    m.uncertain(),
                    m.flatness(),
                    m.seconds
                )
            })
            .collect();
        let mut figs = String::new();
        for m in &d.maps {
            for (k, s) in m.slices.iter().enumerate() {
                let f = stem(m.dof, k, s.z);
                let _ = write!(
                    figs,
                    "![Fig. 9, {} DoF, z = {:.2} m]({f}.png)\n\n",
                    m.dof, s.z
                );
            }
        }
        for p in &d.places {
            let _ = write!(
                figs,
                "![Fig. 9, placement, {} DoF](fig9_place_{}dof.png)\n\n",
                p.dof, p.dof
            );
        }
        let places: Vec<String> = d.places.iter().map(PlaceStudy::sentence).collect();
        format!(
            "## Beyond the paper: Fig. 9, the stiffness atlas and the mount placement\n\n\
             The best achievable relative B over a {g} x {g} grid of tool positions (x, y in [-0.7, 0.7] m relative \
             to the arm's mount) at several heights, at the orientation of the Table I scenario with its desired \
             stiffness, N = {} representatives per point and continuation (each point is searched again from the \
             best postures of its nearest neighbours in its block of 64 points), for the 7-DoF arm and the 10-DoF \
             system (same colour scale, 0 .. {:.3}; `vsa atlas` computes the same). {}. The 10-DoF system sits on \
             an x-y-yaw base with a range of metres, so its best value cannot depend on the tool position inside \
             a slice: the range within a slice measures the search, not the robot.\n\n\
             Mount placement (`vsa place`): a straight path of waypoints 0.5 m long in world coordinates, \
             candidate base positions within +-0.3 m (and yaws), the placement that minimises the worst waypoint. \
             {}. For the 10-DoF system every placement is equivalent (its own base absorbs the move).\n\n{figs}",
            d.representatives,
            d.hi(),
            summary.join("; "),
            places.join("; ")
        )
    }

    fn publish(d: &AtlasData, to: &mut Published) {
        let median = |dof: usize| {
            d.maps
                .iter()
                .find(|m| m.dof == dof)
                .map(|m| upper_median(&m.reachable()))
        };
        to.put(Evidence {
            dof7_median_relative_b: median(7),
            dof10_median_relative_b: median(10),
        });
    }

    fn values(d: &AtlasData) -> Vec<Value> {
        let mut v = Vec::new();
        for m in &d.maps {
            v.push(val(
                format!("dof{}.atlas_median_relative_B", m.dof),
                upper_median(&m.reachable()),
                "",
            ));
            v.push(val(
                format!("dof{}.atlas_slice_relative_range", m.dof),
                m.flatness(),
                "",
            ));
            v.push(val(format!("dof{}.atlas_seconds", m.dof), m.seconds, "s"));
        }
        for p in &d.places {
            v.push(val(
                format!("dof{}.place_best_worst_relative_B", p.dof),
                p.best.1,
                "",
            ));
            v.push(val(
                format!("dof{}.place_best_mean_relative_B", p.dof),
                p.best.2,
                "",
            ));
            v.push(val(
                format!("dof{}.place_worst_relative_range", p.dof),
                p.worst_range,
                "",
            ));
            v.push(val(format!("dof{}.place_seconds", p.dof), p.seconds, "s"));
        }
        v
    }
}
