//! How rare the best basins of the 13-DoF quality tasks are: per task, the analytic search to convergence
//! (global inner solve, no screening) from each of `N` farthest-point representatives, and how many of those
//! searches end within 1 % of the best known `B` (`fixtures/reference/posture_best_known.json`), with their
//! rank after 10 (or `S`) iterations of the same search from every representative (a stand-in for the
//! default's screening, which runs 10 iterations with the cheaper local inner solve on representatives from a
//! growing pool). A basin that one search in several hundred reaches cannot be found reliably by any
//! multi-start budget of a few dozen full searches.
//!
//! Run with `cargo run --release -p vsa-nullspace --features bench-support --example basin_rarity -- [N]
//! [chain] [first step] [S]` (default 400 representatives, `humanoid13`, the search's default first step of 0.1
//! rad; about 15 s on two cores).

use vsa_kinematics::Chain;
use vsa_nullspace::bench_support::{best_known_values, random_task};
use vsa_nullspace::{OptimizeOptions, SearchMethod, representatives, search_from};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let mut args = std::env::args().skip(1);
    let n: usize = match args.next() {
        None => 400,
        Some(s) => s
            .parse()
            .map_err(|_| format!("N = {s}: not a number of representatives"))?,
    };
    let name = args.next().unwrap_or_else(|| "humanoid13".into());
    let first_step: Option<f64> = match args.next() {
        None => None,
        Some(s) => Some(
            s.parse()
                .map_err(|_| format!("first step = {s}: not a number (rad)"))?,
        ),
    };
    let tip = if name == "humanoid13" {
        "r_lwr_flange"
    } else {
        "lwr_flange"
    };
    let urdf = format!("fixtures/robots/{name}.urdf");
    let chain = Chain::from_urdf_file(format!("{root}/{urdf}"), None, tip)?;
    let text =
        std::fs::read_to_string(format!("{root}/fixtures/reference/posture_best_known.json"))?;
    let known = best_known_values(&text, &urdf);
    if known.is_empty() {
        return Err(format!("posture_best_known.json has no best known values for {urdf}").into());
    }
    let mut method = SearchMethod::default();
    if let (SearchMethod::Analytic(o), Some(step)) = (&mut method, first_step) {
        o.initial_step = step;
    }
    let screen_iterations: usize = match args.next() {
        None => 10,
        Some(s) => s
            .parse()
            .map_err(|_| format!("screening iterations = {s}: not a number"))?,
    };
    let screen = match method {
        SearchMethod::Analytic(mut o) => {
            o.max_iterations = screen_iterations;
            SearchMethod::Analytic(o)
        }
        other => other,
    };
    let step = match method {
        SearchMethod::Analytic(o) => o.initial_step,
        SearchMethod::Paper(o) => o.initial_step,
    };
    println!(
        "{name}: {n} representatives per task, full analytic search from each (first step {step} rad)"
    );
    for (seed, b) in known.iter().enumerate() {
        let task = random_task(&chain, seed as u64)?;
        let options = OptimizeOptions {
            representatives: n,
            ..OptimizeOptions::default()
        };
        let (reps, _) = representatives(&chain, &task, &options)?;
        let full = search_from(&chain, &task, &reps, &method)?;
        let screened = search_from(&chain, &task, &reps, &screen)?;
        let mut order: Vec<usize> = (0..reps.len()).collect();
        order.sort_by(|&i, &j| screened[i].objective.total_cmp(&screened[j].objective));
        let hits: Vec<String> = (0..reps.len())
            .filter(|&i| full[i].objective <= 1.01 * b)
            .map(|i| {
                let rank = order.iter().position(|&j| j == i).unwrap_or(0) + 1;
                format!("#{i} (screened rank {rank})")
            })
            .collect();
        let mut ratios: Vec<f64> = full.iter().map(|r| r.objective / b).collect();
        ratios.sort_by(f64::total_cmp);
        println!(
            "  task {seed}: {} of {} searches within 1 % of the best known: [{}]; best {:.4}, 10 % quantile {:.3}, median {:.3}",
            hits.len(),
            reps.len(),
            hits.join(", "),
            ratios[0],
            ratios[ratios.len() / 10],
            ratios[ratios.len() / 2]
        );
    }
    Ok(())
}
