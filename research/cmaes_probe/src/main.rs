//! CMA-ES over the joint space of the 13-DoF chain (`humanoid13`, tip `r_lwr_flange`) on the ten seeded tasks
//! of the quality test, against their best known `B`.
//!
//! A trial point `x` (joint values scaled to [0, 1] by the limits) is clamped to the limits and projected onto
//! the task's pose (the same IK projection as the searches use); its fitness is `B` there (a cold local inner
//! stiffness solve) times `1 + LAM d^2`, with `d` the scaled distance the projection moved it, so that the
//! population stays near the self-motion manifold. `RUNS` independent CMA-ES runs per task start from the
//! first farthest-point representatives, each with `MAXEV` evaluations; the best point found is then polished
//! by the default analytic search. Prints the ratio to the best known `B` per task and run.

use std::time::Instant;

use cmaes::{CMAESOptions, DVector};
use rayon::prelude::*;
use vsa_kinematics::{Chain, IkOptions, project_to_pose};
use vsa_nullspace::bench_support::{best_known_values, random_task};
use vsa_nullspace::{
    Evaluator, OptimizeOptions, SearchMethod, StiffnessTask, representatives, search_from,
};
use vsa_stiffness::SolveMethod;

fn env<T: std::str::FromStr>(key: &str, default: T) -> T {
    std::env::var(key)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// Settings of one CMA-ES run.
#[derive(Clone, Copy)]
struct Settings {
    sigma0: f64,
    population: usize,
    evaluations: usize,
    lambda: f64,
}

/// One CMA-ES run from `start`; returns the polished best `B` and the evaluations spent.
fn run(chain: &Chain, task: &StiffnessTask, start: &[f64], seed: u64, s: Settings) -> (f64, usize) {
    let n = chain.dof();
    let (lo, hi) = (chain.lower_limits().to_vec(), chain.upper_limits().to_vec());
    let mut eval = Evaluator::new(chain, task).expect("task fits");
    eval.set_cold_solve_method(SolveMethod::Local);
    let mut data = chain.new_data();
    let ik = IkOptions::projection();
    let mut best = (f64::INFINITY, start.to_vec());
    let mut count = 0usize;
    let mut fitness = |x: &DVector<f64>| -> f64 {
        count += 1;
        let raw: Vec<f64> = (0..n).map(|i| lo[i] + (hi[i] - lo[i]) * x[i]).collect();
        let mut q = raw.clone();
        if chain.clamp_to_limits(&mut q).is_err()
            || project_to_pose(chain, &mut data, &task.pose, &mut q, &ik).is_err()
            || chain.clamp_to_limits(&mut q).is_err()
            || project_to_pose(chain, &mut data, &task.pose, &mut q, &ik).is_err()
        {
            return 1e12;
        }
        eval.reset_warm_start();
        let Ok(b) = eval.objective(&q) else {
            return 1e12;
        };
        if b < best.0 {
            best = (b, q.clone());
        }
        let d2: f64 = (0..n)
            .map(|i| ((raw[i] - q[i]) / (hi[i] - lo[i])).powi(2))
            .sum();
        b * (1.0 + s.lambda * d2)
    };
    let x0: Vec<f64> = (0..n)
        .map(|i| (start[i] - lo[i]) / (hi[i] - lo[i]))
        .collect();
    let mut options = CMAESOptions::new(x0, s.sigma0)
        .max_function_evals(s.evaluations)
        .seed(seed)
        .tol_fun_hist(1e-6);
    if s.population > 0 {
        options = options.population_size(s.population);
    }
    let mut state = options.build(&mut fitness).expect("valid CMA-ES options");
    let _ = state.run();
    drop(state);
    let polished = search_from(chain, task, &[best.1.clone()], &SearchMethod::default())
        .expect("polish")[0]
        .objective;
    (polished.min(best.0), count)
}

fn main() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let urdf = "fixtures/robots/humanoid13.urdf";
    let chain =
        Chain::from_urdf_file(format!("{root}/{urdf}"), None, "r_lwr_flange").expect("urdf");
    let text =
        std::fs::read_to_string(format!("{root}/fixtures/reference/posture_best_known.json"))
            .expect("reference file");
    let known = best_known_values(&text, urdf);
    assert_eq!(known.len(), 10, "best known values of {urdf}");
    let s = Settings {
        sigma0: env("SIGMA0", 0.3),
        population: env("POP", 0),
        evaluations: env("MAXEV", 3000),
        lambda: env("LAM", 10.0),
    };
    let runs: usize = env("RUNS", 2);
    let tasks: String = env("TASKS", "0,1,2,3,4,5,6,7,8,9".to_string());
    let mut within = 0;
    for seed in tasks
        .split(',')
        .map(|x| x.parse::<u64>().expect("task number"))
    {
        let task = random_task(&chain, seed).expect("task");
        let b = known[seed as usize];
        let t = Instant::now();
        let options = OptimizeOptions {
            representatives: runs,
            ..OptimizeOptions::default()
        };
        let starts = representatives(&chain, &task, &options)
            .expect("representatives")
            .0;
        let results: Vec<(f64, usize)> = (0..runs)
            .into_par_iter()
            .map(|r| run(&chain, &task, &starts[r], seed * 31 + r as u64, s))
            .collect();
        let ms = t.elapsed().as_secs_f64() * 1e3;
        let best = results.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
        within += usize::from(best <= 1.01 * b);
        let per_run: Vec<String> = results.iter().map(|r| format!("{:.3}", r.0 / b)).collect();
        let evals: usize = results.iter().map(|r| r.1).sum();
        println!(
            "task {seed}: CMA-ES {:.4} of the best known (runs: {}), {evals} evaluations, {ms:.0} ms",
            best / b,
            per_run.join(" ")
        );
    }
    println!("within 1 %: {within}");
}
