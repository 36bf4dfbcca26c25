//! How rare the best basin of one held-out task is: the analytic search to convergence from each of `N`
//! farthest-point representatives (`OptimizeOptions::exhaustive(N)`, sampling seed `S`), and how many of those
//! searches end within 1 % of the best known `B` (`fixtures/quality/heldout_best_known_<system>.csv`), with
//! the representative indices that do.
//!
//! Run with `cargo run --release -p vsa-nullspace --features bench-support --example heldout_rarity --
//! <system> <task> [N] [S]` (default N = 400, S = 0).

use vsa_kinematics::Chain;
use vsa_nullspace::heldout::{heldout_task, parse_best_known, systems};
use vsa_nullspace::{OptimizeOptions, optimize};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args
        .first()
        .ok_or("usage: heldout_rarity <system> <task> [N] [S]")?;
    let index: usize = args.get(1).ok_or("no task index")?.parse()?;
    let n: usize = args.get(2).map_or(Ok(400), |s| s.parse())?;
    let seed: u64 = args.get(3).map_or(Ok(0), |s| s.parse())?;
    let system = systems()
        .into_iter()
        .find(|s| s.name == name.as_str())
        .ok_or(format!("no held-out system '{name}'"))?;
    let chain = Chain::from_urdf_file(format!("{root}/{}", system.urdf), None, system.tip)?;
    let text = std::fs::read_to_string(format!(
        "{root}/fixtures/quality/heldout_best_known_{}.csv",
        system.name
    ))?;
    let best = parse_best_known(&text)?
        .into_iter()
        .find(|r| r.task == index)
        .ok_or(format!("no best known value for task {index}"))?
        .best_known;
    let task = heldout_task(&chain, &system, index)?;
    let options = OptimizeOptions {
        seed,
        ..OptimizeOptions::exhaustive(n)
    };
    let r = optimize(&chain, &task, &options)?;
    let hits: Vec<usize> = (0..r.searches.len())
        .filter(|&i| r.searches[i].objective <= 1.01 * best)
        .collect();
    println!(
        "{name} task {index}, N = {n}, seed {seed}: best {:.6} (best known {best:.6}), {} of {} searches within 1 %: {hits:?}; {:?}",
        r.best.objective,
        hits.len(),
        r.searches.len(),
        r.confidence
    );
    Ok(())
}
