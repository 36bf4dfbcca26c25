//! Fig. 3: B along the 1-D self-motion of the 7-DoF arm, its local minima and where local descent from each
//! ends.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Result;
use vsa_nullspace::bench_support::{local_minima, objective_along};
use vsa_nullspace::{
    SearchMethod, SelfMotionOptions, sample_manifold, search_from, self_motion_sweep,
};

use crate::experiment::{Context, Experiment, Value, bar, val};
use crate::plot::{self, Chart, Kind, Series};
use crate::scenario::{self, Scenario};

/// The experiment's name.
pub const NAME: &str = "fig3";

/// What Fig. 3 computes.
pub struct Fig3Data {
    sc: Scenario,
    /// Arc length between samples (rad).
    step: f64,
    /// Number of postures of the sweep.
    samples: usize,
    /// B at each sample (joint stiffness optimised).
    b: Vec<f64>,
    /// ||K_CD||_G.
    scale: f64,
    /// Sample indices of the local minima of `b`.
    minima: Vec<usize>,
    /// B after local descent (posture free) from each minimum.
    descended: Vec<f64>,
}

/// The experiment.
pub struct Fig3;

impl Fig3Data {
    fn arc(&self, i: usize) -> f64 {
        i as f64 * self.step
    }

    fn range(&self) -> (f64, f64) {
        self.b
            .iter()
            .fold((f64::INFINITY, 0.0f64), |a, &v| (a.0.min(v), a.1.max(v)))
    }
}

impl Experiment for Fig3 {
    type Data = Fig3Data;

    fn compute(ctx: &Context<'_>) -> Result<Fig3Data> {
        let sc = scenario::load(ctx.root, "lwr4_7dof", ctx.mode)?;
        let (chain, task) = (&sc.chain, &sc.task);
        let start = sample_manifold(chain, &task.pose, 1, sc.seed)?;
        let step = ctx.mode.pick(0.01, 0.04);
        let opts = SelfMotionOptions {
            step,
            ..SelfMotionOptions::default()
        };
        let (sweep, _) = self_motion_sweep(chain, &task.pose, &start[0], 5000, &opts)?;
        let pb = bar(1, "fig3: B along the sweep");
        let b = objective_along(chain, task, &sweep)?;
        pb.finish_and_clear();
        let minima = local_minima(&b);
        // Local descent from every local minimum of the sampled profile (posture free again).
        let starts: Vec<Vec<f64>> = minima.iter().map(|&i| sweep[i].clone()).collect();
        let descended = if starts.is_empty() {
            Vec::new()
        } else {
            search_from(chain, task, &starts, &SearchMethod::default())?
                .iter()
                .map(|d| d.objective)
                .collect()
        };
        Ok(Fig3Data {
            scale: sc.scale()?,
            sc,
            step,
            samples: sweep.len(),
            b,
            minima,
            descended,
        })
    }

    fn write_data(d: &Fig3Data, out: &Path) -> Result<Vec<PathBuf>> {
        let mut csv = String::from("arc_length_rad,B,B_relative\n");
        for (i, v) in d.b.iter().enumerate() {
            let _ = writeln!(csv, "{},{v},{}", d.arc(i), v / d.scale);
        }
        let path = out.join("fig3_sweep.csv");
        std::fs::write(&path, csv)?;
        Ok(vec![path])
    }

    fn plot(d: &Fig3Data, out: &Path) -> Result<Vec<PathBuf>> {
        let s = d.scale;
        let profile =
            d.b.iter()
                .enumerate()
                .map(|(i, v)| (d.arc(i), v / s))
                .collect();
        let marks = d.minima.iter().map(|&i| (d.arc(i), d.b[i] / s)).collect();
        let reached = (d.minima.iter().zip(&d.descended))
            .map(|(&i, b)| (d.arc(i), b / s))
            .collect();
        let chart = Chart {
            title: "Fig. 3: B along the self-motion of the 7-DoF arm".into(),
            x_label: "arc length along the self-motion (rad)".into(),
            y_label: "B / ||K_CD||_G (1)".into(),
            series: vec![
                Series::new("B (joint stiffness optimised)", profile, Kind::Line, 0),
                Series::new("local minima of the profile", marks, Kind::Markers, 1),
                Series::new(
                    "after local descent (posture free)",
                    reached,
                    Kind::Markers,
                    2,
                ),
            ],
            ..Chart::default()
        };
        plot::write(out, "fig3", &chart)
    }

    fn prose(d: &Fig3Data) -> String {
        let s = d.scale;
        let (bmin, bmax) = d.range();
        let mut list = String::new();
        for (&i, b) in d.minima.iter().zip(&d.descended) {
            let _ = write!(list, "{:.3} -> {:.3}; ", d.b[i] / s, b / s);
        }
        format!(
            "## Fig. 3: B along the self-motion of the 7-DoF arm\n\n\
             Scenario {} (`{}`): the 1-D self-motion manifold through an IK solution of the pose, sampled every {} \
             rad of joint-space arc length ({} samples), B with the best bounded joint stiffness at each posture \
             (relative to ||K_CD||_G). B ranges over {:.3} .. {:.3}; the profile has **{} local minima**, so a \
             local search can end in a worse one, as the paper found. Local descent from each (relative B before \
             -> after): {list}\n\n![Fig. 3](fig3.png)\n\n",
            d.sc.name,
            d.sc.file,
            d.step,
            d.samples,
            bmin / s,
            bmax / s,
            d.minima.len()
        )
    }

    fn values(d: &Fig3Data) -> Vec<Value> {
        let (bmin, bmax) = d.range();
        vec![
            val("sweep_samples", d.samples as f64, ""),
            val("local_minima", d.minima.len() as f64, ""),
            val("best_relative_B", bmin / d.scale, ""),
            val("worst_relative_B", bmax / d.scale, ""),
        ]
    }
}
