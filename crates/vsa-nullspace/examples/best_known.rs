//! Writes `fixtures/reference/posture_best_known.json`: the best known `B` of the seeded random tasks
//! `bench_support::random_task(chain, 0..10)` on the 10-DoF (`lwr4_on_base`) and 13-DoF (`humanoid13`)
//! fixtures, the reference of the global-quality test and of Fig. 4. Each value is the best of long runs:
//! 2000 representatives, 200 nested finalists per prefix, every representative screened, samples uniform in
//! every joint and in the arm's space, plus the default search.
//!
//! Run with `cargo run --release -p vsa-nullspace --features bench-support --example best_known`
//! (about 10 minutes on two cores).

use std::fmt::Write as _;

use vsa_kinematics::Chain;
use vsa_nullspace::bench_support::random_task;
use vsa_nullspace::{OptimizeOptions, SampleSpace, Stopping, optimize};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let mut out = String::from(
        "{\n  \"provenance\": \"cargo run --release -p vsa-nullspace --features bench-support --example best_known: per task the best B of optimize with 2000 representatives, finalists 200, Stopping::All, SampleSpace::Joints and SampleSpace::Arm, and of the default options\",\n  \"chains\": [\n",
    );
    let chains = [
        ("lwr4_on_base", "lwr_flange"),
        ("humanoid13", "r_lwr_flange"),
    ];
    for (c, (name, tip)) in chains.iter().enumerate() {
        let chain =
            Chain::from_urdf_file(format!("{root}/fixtures/robots/{name}.urdf"), None, tip)?;
        let mut values = Vec::new();
        for seed in 0..10u64 {
            let task = random_task(&chain, seed)?;
            let mut best = optimize(&chain, &task, &OptimizeOptions::default())?
                .best
                .objective;
            for space in [SampleSpace::Joints, SampleSpace::Arm] {
                let long = OptimizeOptions {
                    representatives: 2000,
                    finalists: 200,
                    stopping: Stopping::All,
                    sample_space: space,
                    ..OptimizeOptions::default()
                };
                best = best.min(optimize(&chain, &task, &long)?.best.objective);
            }
            eprintln!("{name} task {seed}: {best}");
            values.push(format!("{best:?}"));
        }
        let _ = writeln!(
            out,
            "    {{\"urdf\": \"fixtures/robots/{name}.urdf\", \"tip\": \"{tip}\", \"tasks\": \"random_task(chain, 0..10)\", \"best_known\": [{}]}}{}",
            values.join(", "),
            if c + 1 < chains.len() { "," } else { "" }
        );
    }
    out.push_str("  ]\n}\n");
    std::fs::write(
        format!("{root}/fixtures/reference/posture_best_known.json"),
        out,
    )?;
    Ok(())
}
