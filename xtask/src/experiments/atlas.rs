//! Beyond the paper, Fig. 9: the stiffness atlas, the best achievable relative B over a grid of tool
//! positions for the 7-DoF arm and the 10-DoF system.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use vsa_nullspace::{NullspaceError, OptimizeOptions, optimize};

use crate::experiment::{Context, Experiment, Mode, Value, bar, upper_median, val};
use crate::plot::{self, Heatmap};
use crate::scenario::{self, Scenario};

/// The experiment's name.
pub const NAME: &str = "atlas";

/// One robot's map.
pub struct Map {
    dof: usize,
    /// Offset of the grid from the arm's mount (m).
    offset: (f64, f64),
    /// Best relative B per grid cell `[row (y)][col (x)]` (NaN: unreachable).
    best: Vec<Vec<f64>>,
    /// Worst relative eigenvalue error per cell.
    worst: Vec<Vec<f64>>,
    /// Wall time of this map (s).
    seconds: f64,
}

/// What the atlas computes.
pub struct AtlasData {
    /// Grid coordinates relative to the mount (m), the same for x and y.
    axis: Vec<f64>,
    representatives: usize,
    maps: Vec<Map>,
}

/// The experiment.
pub struct Atlas;

impl Map {
    fn reachable(&self) -> Vec<f64> {
        self.best
            .iter()
            .flatten()
            .copied()
            .filter(|v| v.is_finite())
            .collect()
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

fn map(sc: &Scenario, z: f64, offset: (f64, f64), axis: &[f64], reps: usize) -> Result<Map> {
    let g = axis.len();
    let pb = bar((g * g) as u64, &format!("atlas: {} DoF", sc.chain.dof()));
    let t = Instant::now();
    let mut best = vec![vec![f64::NAN; g]; g];
    let mut worst = vec![vec![f64::NAN; g]; g];
    let s = sc.scale()?;
    let opts = OptimizeOptions {
        representatives: reps,
        seed: sc.seed,
        ..OptimizeOptions::default()
    };
    for (r, &y) in axis.iter().enumerate() {
        for (c, &x) in axis.iter().enumerate() {
            let mut task = sc.task.clone();
            task.pose.translation.vector = nalgebra::Vector3::new(x + offset.0, y + offset.1, z);
            match optimize(&sc.chain, &task, &opts) {
                Ok(res) => {
                    best[r][c] = res.best.objective / s;
                    if let Some(e) = res.solution.errors {
                        worst[r][c] = e.rel_t.max(e.rel_r);
                    }
                }
                Err(NullspaceError::Unreachable { .. }) => {}
                Err(e) => return Err(e.into()),
            }
            pb.inc(1);
        }
    }
    pb.finish_and_clear();
    Ok(Map {
        dof: sc.chain.dof(),
        offset,
        best,
        worst,
        seconds: t.elapsed().as_secs_f64(),
    })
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
        let maps = vec![
            map(&sc7, 0.45, (0.0, 0.0), &axis, reps)?,
            map(&sc10, 0.85, (0.2, 0.0), &axis, reps)?,
        ];
        Ok(AtlasData {
            axis,
            representatives: reps,
            maps,
        })
    }

    fn write_data(d: &AtlasData, out: &Path) -> Result<Vec<PathBuf>> {
        let mut files = Vec::new();
        for m in &d.maps {
            let mut csv = String::from("x,y,relative_B,worst_relative_eigenvalue_error\n");
            for (r, &y) in d.axis.iter().enumerate() {
                for (c, &x) in d.axis.iter().enumerate() {
                    let (px, py) = (x + m.offset.0, y + m.offset.1);
                    let _ = writeln!(csv, "{px},{py},{},{}", m.best[r][c], m.worst[r][c]);
                }
            }
            let path = out.join(format!("fig9_atlas_{}dof.csv", m.dof));
            std::fs::write(&path, csv)?;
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
            let map = Heatmap {
                title: format!("Fig. 9, {dof} DoF: best relative B (white: unreachable)"),
                x: &x,
                y: &y,
                values: &m.best,
                range: (0.0, hi),
                axes: ("tool x (m)", "tool y (m)"),
                bar_label: "best B / ||K_CD||_G (1)",
            };
            files.extend(plot::write_heatmap(
                out,
                &format!("fig9_atlas_{dof}dof"),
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
                format!(
                    "{} DoF: {} of {} grid points reachable, median relative B {:.4}, {:.1} s",
                    m.dof,
                    m.reachable().len(),
                    g * g,
                    upper_median(&m.reachable()),
                    m.seconds
                )
            })
            .collect();
        format!(
            "## Beyond the paper: Fig. 9, the stiffness atlas\n\n\
             The best achievable relative B over a {g} x {g} grid of tool positions (x, y in [-0.7, 0.7] m relative \
             to the arm's mount, at the height and orientation of the Table I scenario, same desired stiffness), N = \
             {} representatives per point, for the 7-DoF arm and the 10-DoF system (same colour scale, 0 .. \
             {:.3}). {}. This is the map a designer wants (\"where can this robot give me this stiffness?\"), \
             affordable because one optimisation takes milliseconds.\n\n\
             ![Fig. 9, 7 DoF](fig9_atlas_7dof.png)\n\n![Fig. 9, 10 DoF](fig9_atlas_10dof.png)\n\n",
            d.representatives,
            d.hi(),
            summary.join("; ")
        )
    }

    fn values(d: &AtlasData) -> Vec<Value> {
        d.maps
            .iter()
            .map(|m| {
                let name = format!("dof{}.atlas_median_relative_B", m.dof);
                val(name, upper_median(&m.reachable()), "")
            })
            .collect()
    }
}
