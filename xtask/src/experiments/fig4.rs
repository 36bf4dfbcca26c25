//! Fig. 4: the best B versus the number of representatives N for the 10-DoF system, median and spread over
//! the scenario's task and seeded random tasks.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Result;
use vsa_nullspace::SearchMethod;
use vsa_nullspace::bench_support::{best_versus_representatives, random_task};

use crate::experiment::{Context, Experiment, Value, bar, val};
use crate::plot::{self, Chart, Kind, Scale, Series};
use crate::scenario;

/// The experiment's name.
pub const NAME: &str = "fig4";

/// What Fig. 4 computes.
pub struct Fig4Data {
    file: String,
    /// The numbers of representatives.
    ns: Vec<usize>,
    /// Per task, best B(N) / best B(max N) for each N of `ns`.
    curves: Vec<Vec<f64>>,
    /// Manifold samples the representatives are drawn from.
    samples: usize,
}

/// Median, min and max over the tasks, per N: (N, value).
struct Spread {
    med: Vec<(f64, f64)>,
    lo: Vec<(f64, f64)>,
    hi: Vec<(f64, f64)>,
}

/// The experiment.
pub struct Fig4;

impl Fig4Data {
    fn max_n(&self) -> usize {
        *self.ns.iter().max().unwrap_or(&1)
    }

    fn column(&self, k: usize) -> Vec<f64> {
        self.curves.iter().map(|c| c[k]).collect()
    }

    fn spread(&self) -> Spread {
        let mut s = Spread {
            med: Vec::new(),
            lo: Vec::new(),
            hi: Vec::new(),
        };
        for (k, &n) in self.ns.iter().enumerate() {
            let mut col = self.column(k);
            col.sort_by(f64::total_cmp);
            let m = if col.len() % 2 == 1 {
                col[col.len() / 2]
            } else {
                0.5 * (col[col.len() / 2 - 1] + col[col.len() / 2])
            };
            s.med.push((n as f64, m));
            s.lo.push((n as f64, col[0]));
            s.hi.push((n as f64, col[col.len() - 1]));
        }
        s
    }

    /// Smallest N whose median is within 1 % of the best, and smallest N with every task within 5 %.
    fn thresholds(&self) -> (f64, f64) {
        let s = self.spread();
        let first = |v: &[(f64, f64)], limit: f64| {
            v.iter()
                .find(|p| p.1 <= limit)
                .map(|p| p.0)
                .unwrap_or(f64::NAN)
        };
        (first(&s.med, 1.01), first(&s.hi, 1.05))
    }
}

impl Experiment for Fig4 {
    type Data = Fig4Data;

    fn compute(ctx: &Context<'_>) -> Result<Fig4Data> {
        let sc = scenario::load(ctx.root, "lwr4_on_base_10dof", ctx.mode)?;
        let chain = &sc.chain;
        let ns: Vec<usize> = ctx.mode.pick(
            vec![1, 2, 3, 5, 10, 20, 50, 100, 200],
            vec![1, 2, 5, 10, 20],
        );
        let mut tasks = vec![sc.task.clone()];
        for s in 1..ctx.mode.pick(6, 2) {
            tasks.push(random_task(chain, s as u64)?);
        }
        let max_n = *ns.iter().max().unwrap_or(&1);
        let pb = bar(tasks.len() as u64, "fig4: tasks");
        let mut curves = Vec::new();
        for t in &tasks {
            let r = best_versus_representatives(
                chain,
                t,
                &ns,
                2 * max_n,
                &SearchMethod::default(),
                sc.seed,
            )?;
            let best = r.last().map(|x| x.1).unwrap_or(f64::NAN);
            curves.push(r.iter().map(|(_, b)| b / best).collect());
            pb.inc(1);
        }
        pb.finish_and_clear();
        Ok(Fig4Data {
            file: sc.file,
            ns,
            curves,
            samples: 2 * max_n,
        })
    }

    fn write_data(d: &Fig4Data, out: &Path) -> Result<Vec<PathBuf>> {
        let mut csv = String::from("N");
        for i in 0..d.curves.len() {
            let _ = write!(csv, ",task{i}");
        }
        csv.push('\n');
        for (k, &n) in d.ns.iter().enumerate() {
            let col: Vec<String> = d.column(k).iter().map(|v| v.to_string()).collect();
            let _ = writeln!(csv, "{n},{}", col.join(","));
        }
        let path = out.join("fig4.csv");
        std::fs::write(&path, csv)?;
        Ok(vec![path])
    }

    fn plot(d: &Fig4Data, out: &Path) -> Result<Vec<PathBuf>> {
        let s = d.spread();
        let chart = Chart {
            title: format!(
                "Fig. 4: best B vs number of representatives (10 DoF, {} tasks)",
                d.curves.len()
            ),
            x_label: "representatives N (1, log scale)".into(),
            y_label: format!("best B with N / best B with {} (1)", d.max_n()),
            series: vec![
                Series::new("median over the tasks", s.med.clone(), Kind::Line, 0),
                Series::new("", s.med, Kind::Markers, 0),
                Series::new("best task (min)", s.lo, Kind::Dashed, 2),
                Series::new("worst task (max)", s.hi, Kind::Dashed, 1),
            ],
            x_scale: Scale::Log,
            ..Chart::default()
        };
        plot::write(out, "fig4", &chart)
    }

    fn prose(d: &Fig4Data) -> String {
        let s = d.spread();
        let (n_med, n_all) = d.thresholds();
        let mut table = String::from("| N | median | worst |\n|---|---|---|\n");
        for ((n, m), (_, h)) in s.med.iter().zip(&s.hi) {
            let _ = writeln!(table, "| {n} | {m:.4} | {h:.4} |");
        }
        format!(
            "## Fig. 4: best B versus the number of representatives (10 DoF)\n\n\
             {} tasks on the 10-DoF system (the scenario of `{}` and seeded random tasks), {} manifold samples \
             reduced by farthest-point sampling, the analytic search from each representative; the value for N is \
             the best of the first N searches, relative to the best of all {}.\n\n{table}\n\
             The paper says 10-100 representatives suffice. We find the median within 1 % of the best from \
             N = {n_med} and every task within 5 % from N = {n_all}.\n\n![Fig. 4](fig4.png)\n\n",
            d.curves.len(),
            d.file,
            d.samples,
            d.max_n()
        )
    }

    fn values(d: &Fig4Data) -> Vec<Value> {
        let s = d.spread();
        let at_10 = s
            .med
            .iter()
            .find(|p| p.0 == 10.0)
            .map(|p| p.1)
            .unwrap_or(f64::NAN);
        vec![
            val("median_at_10", at_10, ""),
            val("n_median_within_1pct", d.thresholds().0, ""),
        ]
    }
}
