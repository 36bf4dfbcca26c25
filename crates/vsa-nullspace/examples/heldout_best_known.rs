//! Writes `fixtures/quality/heldout_best_known_<system>.csv`: the best known `B` of the held-out tasks
//! `vsa_nullspace::heldout::heldout_task(chain, system, 0..30)`, from long runs: the exhaustive search
//! (`OptimizeOptions::exhaustive(N)`, every representative searched to convergence with the global inner
//! solve, N = 2000 unless `--representatives` says otherwise) with each of the sampling seeds
//! `heldout::REFERENCE_SEEDS`; the best known value is their minimum, the spread `(max - min) / min`.
//! Tasks already in the file are kept (a stopped run continues where it stopped).
//!
//! Run with `nice -n 19 cargo run --release -p vsa-nullspace --features bench-support --example
//! heldout_best_known -- [--representatives N] [system..]` (systems: `lwr4`, `lwr4_on_base`,
//! `panda_on_base`, `humanoid13`; default all four).

use std::fmt::Write as _;
use std::time::Instant;

use vsa_kinematics::Chain;
use vsa_nullspace::heldout::{REFERENCE_SEEDS, TASKS, heldout_task, kind_of, systems};
use vsa_nullspace::{OptimizeOptions, optimize};

const HEADER: &str =
    "task,kind,weights,best_known,spread,representatives,b_seed1000,b_seed1001,b_seed1002,seconds";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut n = 2000;
    if let Some(at) = args.iter().position(|a| a == "--representatives") {
        n = args
            .get(at + 1)
            .ok_or("--representatives needs a number")?
            .parse()?;
        args.drain(at..at + 2);
    }
    for system in systems() {
        if !args.is_empty() && !args.iter().any(|a| a == system.name) {
            continue;
        }
        let chain = Chain::from_urdf_file(format!("{root}/{}", system.urdf), None, system.tip)?;
        let path = format!(
            "{root}/fixtures/quality/heldout_best_known_{}.csv",
            system.name
        );
        let before = std::fs::read_to_string(&path).unwrap_or_default();
        let mut out = format!("{HEADER}\n");
        let mut done = Vec::new();
        for line in before.lines().skip(1).filter(|l| !l.trim().is_empty()) {
            done.push(line.split(',').next().unwrap_or("").parse::<usize>()?);
            let _ = writeln!(out, "{line}");
        }
        for index in (0..TASKS).filter(|i| !done.contains(i)) {
            let task = heldout_task(&chain, &system, index)?;
            let t = Instant::now();
            let mut values = Vec::new();
            for seed in REFERENCE_SEEDS {
                let options = OptimizeOptions {
                    seed,
                    ..OptimizeOptions::exhaustive(n)
                };
                values.push(optimize(&chain, &task, &options)?.best.objective);
            }
            let secs = t.elapsed().as_secs_f64();
            let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let (kind, weights) = kind_of(index);
            let _ = writeln!(
                out,
                "{index},{},{},{lo:?},{:.3e},{n},{:?},{:?},{:?},{secs:.1}",
                kind.name(),
                weights.name(),
                (hi - lo) / lo,
                values[0],
                values[1],
                values[2]
            );
            eprintln!(
                "{} task {index}: best {lo:.6}, spread {:.2e}, {secs:.1} s",
                system.name,
                (hi - lo) / lo
            );
            std::fs::write(&path, &out)?;
        }
    }
    Ok(())
}
