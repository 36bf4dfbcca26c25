//! `vsa stiffness`: the best joint stiffness at a fixed posture.

use std::path::PathBuf;

use vsa_io::StiffnessRun;
use vsa_io::commands::{StiffnessRequest, stiffness};
use vsa_io::names::wire_name;

use crate::args::{ChainArgs, PostureArgs};
use crate::error::CliResult;
use crate::text::{count, present, print_errors, print_joint_table, print_rows};

/// Arguments of `vsa stiffness`.
#[derive(clap::Args, Debug)]
pub struct StiffnessArgs {
    #[command(flatten)]
    chain: ChainArgs,
    #[command(flatten)]
    posture: PostureArgs,
    /// Task file (TOML, see docs/TASKS.md).
    #[arg(long)]
    task: PathBuf,
    /// Starts of the global search for redundant robots (0 = automatic).
    #[arg(long, default_value_t = 0)]
    starts: usize,
    /// Seed of the random starts.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Runs `vsa stiffness`.
pub fn run(a: &StiffnessArgs) -> CliResult<()> {
    let chain = a.chain.load()?;
    let task = crate::common::task(&a.task, &chain)?;
    let (q, limits) = a.posture.parse()?;
    let request = StiffnessRequest {
        task,
        q,
        limits,
        run: StiffnessRun {
            starts: a.starts,
            seed: a.seed,
        },
    };
    let Some(doc) = present(stiffness(&chain, &request)?, a.json)? else {
        return Ok(());
    };
    println!(
        "method {} ({}, {}, stopped: {})",
        wire_name(&doc.method),
        count(doc.starts, "start", "starts"),
        count(doc.iterations, "iteration", "iterations"),
        wire_name(&doc.stopped_because)
    );
    println!("objective ||K_C - K_CD||_G = {:.6}", doc.objective);
    print_joint_table(&doc.joint_names, None, &doc.k, &doc.active_bounds);
    print_errors(doc.errors.as_ref());
    println!(
        "obtained Cartesian stiffness ({} frame, rows {}):",
        wire_name(&doc.frame),
        doc.task_space.join(" ")
    );
    print_rows(&doc.cartesian_stiffness);
    Ok(())
}
