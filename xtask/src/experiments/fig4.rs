//! Fig. 4: the best B versus the number of representatives N for the 10-DoF system (the paper's procedure:
//! a finite-difference search to convergence from every representative), relative to the best known optimum
//! of each task (`fixtures/reference/posture_best_known.json`), median and spread over seeded random tasks;
//! and what the default search reaches on the same tasks and what it costs.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context as _, Result};
use vsa_nullspace::bench_support::{best_versus_representatives, random_task};
use vsa_nullspace::{OptimizeOptions, SearchMethod, optimize};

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
    /// Per task, best B(N) / best known B for each N of `ns`.
    curves: Vec<Vec<f64>>,
    /// Manifold samples the representatives are drawn from.
    samples: usize,
    /// Per task, the default search's B / best known B.
    default_ratios: Vec<f64>,
    /// Mean wall time of the default search per task (s, all threads).
    default_time_s: f64,
}

/// The best known B of `random_task(chain, 0..10)` on the 10-DoF fixture.
fn best_known(root: &Path) -> Result<Vec<f64>> {
    let path = root.join("fixtures/reference/posture_best_known.json");
    let text =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let doc: serde_json::Value = serde_json::from_str(&text)?;
    let chains = doc["chains"]
        .as_array()
        .context("posture_best_known.json: no chains")?;
    let ten = chains
        .iter()
        .find(|c| c["urdf"] == "fixtures/robots/lwr4_on_base.urdf")
        .context("posture_best_known.json: no entry for lwr4_on_base.urdf")?;
    let values = ten["best_known"]
        .as_array()
        .context("best_known is not a list")?;
    values
        .iter()
        .map(|v| v.as_f64().context("best_known: not a number"))
        .collect()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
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
            s.med.push((n as f64, median(col.clone())));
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
        let known = best_known(ctx.root)?;
        let count = ctx.mode.pick(6, 2).min(known.len());
        let max_n = *ns.iter().max().unwrap_or(&1);
        let pb = bar(count as u64, "fig4: tasks");
        let (mut curves, mut default_ratios, mut time) = (Vec::new(), Vec::new(), 0.0);
        for (s, best) in known.iter().take(count).enumerate() {
            let t = random_task(chain, s as u64)?;
            let r = best_versus_representatives(
                chain,
                &t,
                &ns,
                2 * max_n,
                &SearchMethod::paper(),
                sc.seed,
            )?;
            curves.push(r.iter().map(|(_, b)| b / best).collect());
            let start = std::time::Instant::now();
            let d = optimize(chain, &t, &OptimizeOptions::default())?;
            time += start.elapsed().as_secs_f64();
            default_ratios.push(d.best.objective / best);
            pb.inc(1);
        }
        pb.finish_and_clear();
        Ok(Fig4Data {
            file: sc.file,
            ns,
            curves,
            samples: 2 * max_n,
            default_ratios,
            default_time_s: time / count.max(1) as f64,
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
            y_label: "best B with N / best known B (1)".into(),
            series: vec![
                Series::new("median over the tasks", s.med.clone(), Kind::Line, 0),
                Series::new("", s.med, Kind::Markers, 0),
                Series::new("best task (min)", s.lo, Kind::Dashed, 2),
                Series::new("worst task (max)", s.hi, Kind::Dashed, 1),
                Series::new(
                    "default search (median)",
                    vec![
                        (1.0, median(d.default_ratios.clone())),
                        (d.max_n() as f64, median(d.default_ratios.clone())),
                    ],
                    Kind::Dashed,
                    3,
                ),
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
        let hits = d.default_ratios.iter().filter(|&&r| r <= 1.01).count();
        let worst = d.default_ratios.iter().copied().fold(0.0, f64::max);
        format!(
            "## Fig. 4: best B versus the number of representatives (10 DoF)\n\n\
             {} seeded random tasks on the 10-DoF system of `{}`, {} manifold samples reduced by farthest-point \
             sampling, the paper's procedure (finite-difference search to convergence from every representative); \
             the value for N is the best of the first N searches, relative to the best known optimum of the task \
             (`fixtures/reference/posture_best_known.json`: the best of long runs with 2000 representatives).\n\n\
             {table}\n\
             The paper says 10-100 representatives suffice. The paper's procedure has the median within 1 % of \
             the best known optimum from N = {n_med} and every task within 5 % from N = {n_all}. The default \
             search (adaptive batches of 50 representatives until two batches in a row do not improve the best or \
             three converged searches agree on it, cap 400) is within \
             1 % on {hits} of the {} tasks (worst {worst:.4}) in {:.0} ms per task.\n\n![Fig. 4](fig4.png)\n\n",
            d.curves.len(),
            d.file,
            d.samples,
            d.default_ratios.len(),
            1e3 * d.default_time_s,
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
        let hits = d.default_ratios.iter().filter(|&&r| r <= 1.01).count();
        vec![
            val("median_at_10", at_10, ""),
            val("n_median_within_1pct", d.thresholds().0, ""),
            val(
                "default_share_within_1pct",
                hits as f64 / d.default_ratios.len().max(1) as f64,
                "",
            ),
            val(
                "default_worst_ratio",
                d.default_ratios.iter().copied().fold(0.0, f64::max),
                "",
            ),
            val("default_time", d.default_time_s, "s"),
        ]
    }
}
