//! Beyond the paper: a comparison of methods on seeded random tasks. At a fixed posture the diagonal of
//! eq. (2), the unconstrained linear solve of eq. (12) and the bounded optimum; with the posture free the
//! paper's finite-difference search and the analytic search with and without screening.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use vsa_kinematics::{Chain, JacobianFrame, TaskSpace, compute_jacobian};
use vsa_nullspace::bench_support::random_task;
use vsa_nullspace::{OptimizeOptions, StiffnessTask, optimize, sample_manifold};
use vsa_stiffness::{SolveOptions, StiffnessSolver, cartesian_stiffness, diagonal_baseline};

use crate::experiment::{Context, Experiment, Value, bar, upper_median, val};
use crate::scenario::scale;

/// The experiment's name.
pub const NAME: &str = "methods";

/// The robots compared: (fixture, tip link).
const ROBOTS: [(&str, &str); 3] = [
    ("ur5", "ur_tool"),
    ("lwr4", "lwr_flange"),
    ("lwr4_on_base", "lwr_flange"),
];

/// One method on one robot: relative B and wall time per task.
pub struct MethodRow {
    label: String,
    b: Vec<f64>,
    time: Vec<f64>,
}

/// What the comparison computes.
pub struct MethodsData {
    tasks: usize,
    /// Per robot (fixture name), its methods in the order first run.
    robots: Vec<(&'static str, Vec<MethodRow>)>,
}

/// The experiment.
pub struct Methods;

/// Collects (method, B, time) results per method label.
#[derive(Default)]
struct Rows(Vec<MethodRow>);

impl Rows {
    fn push(&mut self, label: &str, b: f64, time: f64) {
        match self.0.iter_mut().find(|r| r.label == label) {
            Some(r) => {
                r.b.push(b);
                r.time.push(time);
            }
            None => self.0.push(MethodRow {
                label: label.to_string(),
                b: vec![b],
                time: vec![time],
            }),
        }
    }

    /// Times `f` and records its relative B under `label`.
    fn timed(&mut self, label: &str, f: impl FnOnce() -> Result<f64>) -> Result<()> {
        let t = Instant::now();
        let b = f()?;
        self.push(label, b, t.elapsed().as_secs_f64());
        Ok(())
    }
}

/// The fixed-posture methods at an IK solution of the task's pose.
fn fixed_posture(chain: &Chain, task: &StiffnessTask, seed: u64, rows: &mut Rows) -> Result<()> {
    let s = scale(task)?;
    let q = sample_manifold(chain, &task.pose, 1, seed)?.remove(0);
    let mut data = chain.new_data();
    let j =
        TaskSpace::SPATIAL.jacobian(compute_jacobian(chain, &mut data, &q, JacobianFrame::Tool)?);
    let error = |k: &[f64]| -> Result<f64> {
        let diff = cartesian_stiffness(&j, k)?.matrix() - task.stiffness.matrix();
        Ok(task.weights.norm(&diff)?)
    };
    rows.timed("fixed posture: diag(J^T K J), clamped", || {
        let kd: Vec<f64> = diagonal_baseline(&j, &task.stiffness)?
            .iter()
            .enumerate()
            .map(|(i, k)| k.clamp(task.bounds.k_min()[i], task.bounds.k_max()[i]))
            .collect();
        Ok(error(&kd)? / s)
    })?;
    if chain.dof() == 6 {
        let t = Instant::now();
        let ku = vsa_stiffness::unconstrained_linear(&j, &task.stiffness, &task.weights)?;
        let el = t.elapsed().as_secs_f64();
        // Negative springs are not realisable: NaN.
        let bu = if ku.iter().all(|k| *k > 0.0) {
            error(&ku)? / s
        } else {
            f64::NAN
        };
        rows.push(
            "fixed posture: unconstrained A^-1 b (NaN: negative k)",
            bu,
            el,
        );
    }
    rows.timed("fixed posture: bounded optimum", || {
        let sol = StiffnessSolver::new().solve(
            &j,
            &task.stiffness,
            &task.weights,
            &task.bounds,
            &SolveOptions::default(),
        )?;
        Ok(sol.objective / s)
    })
}

/// The posture searches from `n_reps` representatives (redundant robots only).
fn posture_search(
    chain: &Chain,
    task: &StiffnessTask,
    n_reps: usize,
    rows: &mut Rows,
) -> Result<()> {
    let s = scale(task)?;
    let analytic = OptimizeOptions {
        representatives: n_reps,
        ..OptimizeOptions::default()
    };
    let unscreened = OptimizeOptions {
        screen_iterations: 0,
        ..analytic.clone()
    };
    for (label, opts) in [
        (
            format!("posture search: paper's FD, N = {n_reps}"),
            OptimizeOptions::paper(n_reps),
        ),
        (format!("posture search: analytic, N = {n_reps}"), analytic),
        (
            format!("posture search: analytic without screening, N = {n_reps}"),
            unscreened,
        ),
    ] {
        rows.timed(&label, || {
            Ok(optimize(chain, task, &opts)?.best.objective / s)
        })?;
    }
    Ok(())
}

impl Experiment for Methods {
    type Data = MethodsData;

    fn compute(ctx: &Context<'_>) -> Result<MethodsData> {
        let tasks = ctx.mode.pick(10, 3);
        let n_reps = ctx.mode.pick(50, 10);
        let pb = bar(3 * tasks as u64, "methods: tasks");
        let mut robots = Vec::new();
        for (name, tip) in ROBOTS {
            let urdf = ctx.root.join(format!("fixtures/robots/{name}.urdf"));
            let chain = Chain::from_urdf_file(urdf, None, tip)?;
            let mut rows = Rows::default();
            for seed in 0..tasks as u64 {
                let task = random_task(&chain, seed)?;
                fixed_posture(&chain, &task, seed, &mut rows)?;
                if chain.dof() > 6 {
                    posture_search(&chain, &task, n_reps, &mut rows)?;
                }
                pb.inc(1);
            }
            robots.push((name, rows.0));
        }
        pb.finish_and_clear();
        Ok(MethodsData { tasks, robots })
    }

    fn write_data(d: &MethodsData, out: &Path) -> Result<Vec<PathBuf>> {
        let mut csv = String::from("robot,task,method,relative_B,time_s\n");
        for (name, rows) in &d.robots {
            for r in rows {
                for (i, (b, t)) in r.b.iter().zip(&r.time).enumerate() {
                    let _ = writeln!(csv, "{name},{i},{},{b},{t}", r.label);
                }
            }
        }
        let path = out.join("methods.csv");
        std::fs::write(&path, csv)?;
        Ok(vec![path])
    }

    fn plot(_: &MethodsData, _: &Path) -> Result<Vec<PathBuf>> {
        Ok(Vec::new())
    }

    fn prose(d: &MethodsData) -> String {
        let mut table = String::from(
            "| robot | method | median B / ||K_CD||_G | median time |\n|---|---|---|---|\n",
        );
        for (name, rows) in &d.robots {
            for r in rows {
                let nan = r.b.iter().filter(|x| x.is_nan()).count();
                let extra = if nan > 0 {
                    format!(" ({nan} of {} not realisable)", r.b.len())
                } else {
                    String::new()
                };
                let _ = writeln!(
                    table,
                    "| {name} | {} | {:.4}{extra} | {:.2e} s |",
                    r.label,
                    upper_median(&r.b),
                    upper_median(&r.time)
                );
            }
        }
        format!(
            "## Beyond the paper: comparison of methods\n\n\
             {} seeded random tasks per robot (`bench_support::random_task`: random pose, random principal axes, \
             eigenvalues 300-3000 N/m and 20-200 Nm/rad, G of eq. 17, bounds [10, 1e4]). At a fixed posture (an IK \
             solution): the diagonal of eq. (2) that existing drivers command, the unconstrained linear solve of \
             eq. (12) (n = m only; it often asks for negative springs), and the bounded optimum. With the posture \
             free: the paper's finite-difference search to convergence from every representative, and the analytic \
             search with screening (the default, fastest) and without, from the same number of representatives. \
             Screening trades a little quality in some tasks for a several-fold speedup; without it the analytic \
             search is at least as good as the paper's.\n\n{table}\n",
            d.tasks
        )
    }

    fn values(d: &MethodsData) -> Vec<Value> {
        let mut values = Vec::new();
        for (name, rows) in &d.robots {
            for r in rows {
                if r.label.starts_with("posture search: analytic,") {
                    let v = upper_median(&r.b);
                    values.push(val(format!("{name}.analytic_median_relative_B"), v, ""));
                }
                if r.label.starts_with("posture search: paper") {
                    values.push(val(
                        format!("{name}.paper_median_relative_B"),
                        upper_median(&r.b),
                        "",
                    ));
                }
            }
        }
        values
    }
}
