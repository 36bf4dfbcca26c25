//! Fig. 5: B along a random walk through the 4-D nullspace of the 10-DoF system, with the joint stiffness
//! optimised at each posture and with a local posture search from every few postures of the walk.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Result;
use vsa_nullspace::bench_support::objective_along;
use vsa_nullspace::{SearchMethod, SelfMotionOptions, random_walk, sample_manifold, search_from};

use crate::experiment::{Context, Experiment, Value, bar, val};
use crate::plot::{self, Chart, Kind, Series};
use crate::scenario;

/// The experiment's name.
pub const NAME: &str = "fig5";

/// Step of the walk (rad).
const STEP: f64 = 0.05;

/// What Fig. 5 computes.
pub struct Fig5Data {
    file: String,
    /// B at each posture of the walk (joint stiffness optimised).
    b: Vec<f64>,
    /// The walk indices a posture search started from, every `every`th.
    idx: Vec<usize>,
    every: usize,
    /// B after the posture search from each of `idx`.
    searched: Vec<f64>,
    /// ||K_CD||_G.
    scale: f64,
}

/// The experiment.
pub struct Fig5;

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    v.fold((f64::INFINITY, 0.0f64), |a, v| (a.0.min(v), a.1.max(v)))
}

impl Fig5Data {
    fn walk_range(&self) -> (f64, f64) {
        let (a, b) = range(self.b.iter().copied());
        (a / self.scale, b / self.scale)
    }

    fn searched_range(&self) -> (f64, f64) {
        range(self.searched.iter().map(|v| v / self.scale))
    }
}

impl Experiment for Fig5 {
    type Data = Fig5Data;

    fn compute(ctx: &Context<'_>) -> Result<Fig5Data> {
        let sc = scenario::load(ctx.root, "lwr4_on_base_10dof", ctx.mode)?;
        let (chain, task) = (&sc.chain, &sc.task);
        let q0 = sample_manifold(chain, &task.pose, 1, sc.seed)?;
        let opts = SelfMotionOptions {
            step: STEP,
            seed: sc.seed,
            ..SelfMotionOptions::default()
        };
        let walk = random_walk(chain, &task.pose, &q0[0], ctx.mode.pick(300, 40), &opts)?;
        let pb = bar(2, "fig5: walk");
        let b = objective_along(chain, task, &walk)?;
        pb.inc(1);
        let every = ctx.mode.pick(5, 4);
        let idx: Vec<usize> = (0..walk.len()).step_by(every).collect();
        let starts: Vec<Vec<f64>> = idx.iter().map(|&i| walk[i].clone()).collect();
        let searched = search_from(chain, task, &starts, &SearchMethod::default())?;
        pb.finish_and_clear();
        Ok(Fig5Data {
            scale: sc.scale()?,
            file: sc.file,
            b,
            idx,
            every,
            searched: searched.iter().map(|r| r.objective).collect(),
        })
    }

    fn write_data(d: &Fig5Data, out: &Path) -> Result<Vec<PathBuf>> {
        let mut csv = String::from("step,B_stiffness_only,B_after_posture_search\n");
        let mut k = 0;
        for (i, v) in d.b.iter().enumerate() {
            let after = if k < d.idx.len() && d.idx[k] == i {
                k += 1;
                d.searched[k - 1].to_string()
            } else {
                String::new()
            };
            let _ = writeln!(csv, "{i},{v},{after}");
        }
        let path = out.join("fig5.csv");
        std::fs::write(&path, csv)?;
        Ok(vec![path])
    }

    fn plot(d: &Fig5Data, out: &Path) -> Result<Vec<PathBuf>> {
        let s = d.scale;
        let walk =
            d.b.iter()
                .enumerate()
                .map(|(i, v)| (i as f64, v / s))
                .collect();
        let searched = (d.idx.iter().zip(&d.searched))
            .map(|(&i, b)| (i as f64, b / s))
            .collect();
        let chart = Chart {
            title: "Fig. 5: B along a random walk through the 10-DoF nullspace".into(),
            x_label: "walk step (steps of 0.05 rad)".into(),
            y_label: "B / ||K_CD||_G (1)".into(),
            series: vec![
                Series::new(
                    "joint stiffness optimised at the walk posture",
                    walk,
                    Kind::Line,
                    0,
                ),
                Series::new(
                    "plus local posture search from there",
                    searched,
                    Kind::Markers,
                    1,
                ),
            ],
            ..Chart::default()
        };
        plot::write(out, "fig5", &chart)
    }

    fn prose(d: &Fig5Data) -> String {
        let (bmin, bmax) = d.walk_range();
        let (amin, amax) = d.searched_range();
        format!(
            "## Fig. 5: B along a random walk through the 10-DoF nullspace\n\n\
             {} steps of {STEP} rad along random nullspace directions (projected back onto the pose), from an IK \
             solution of `{}`. With the joint stiffness optimised at each posture, relative B varies over \
             {bmin:.3} .. {bmax:.3}; a local posture search from every {}th posture reaches {amin:.3} .. \
             {amax:.3}: the nullspace matters much, and local searches end in different minima.\n\n\
             ![Fig. 5](fig5.png)\n\n",
            d.b.len() - 1,
            d.file,
            d.every,
        )
    }

    fn values(d: &Fig5Data) -> Vec<Value> {
        let (bmin, bmax) = d.walk_range();
        vec![
            val("walk_min_relative_B", bmin, ""),
            val("walk_max_relative_B", bmax, ""),
            val("searched_min_relative_B", d.searched_range().0, ""),
        ]
    }
}
