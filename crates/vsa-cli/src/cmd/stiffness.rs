//! `vsa stiffness`: the best joint stiffness at a fixed posture.

use std::path::PathBuf;

use vsa_io::names::wire_name;
use vsa_io::{StiffnessDocument, StiffnessRun, Task, TaskFile};

use crate::args::{ChainArgs, LimitArgs, joint_values};
use crate::error::CliResult;
use crate::text::{count, print_errors, print_joint_table, print_json, print_rows};

/// Arguments of `vsa stiffness`.
#[derive(clap::Args, Debug)]
pub struct StiffnessArgs {
    #[command(flatten)]
    chain: ChainArgs,
    /// Joint values, comma-separated.
    #[arg(long, allow_hyphen_values = true)]
    q: String,
    #[command(flatten)]
    limits: LimitArgs,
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

/// Loads a task file and prints its warnings on stderr.
pub fn load_task(path: &std::path::Path) -> CliResult<TaskFile> {
    let task = TaskFile::load(path)?;
    for w in task.warnings() {
        eprintln!("vsa: warning: {w}");
    }
    Ok(task)
}

/// Resolves a task file against the chain and prints, on stderr, which task space was chosen when the file
/// names none and the chain spans fewer than six directions.
pub fn resolve_task(file: &TaskFile, chain: &vsa_kinematics::Chain) -> CliResult<Task> {
    let task = file.resolve(chain)?;
    if let Some(note) = &task.task_space_note {
        eprintln!("vsa: note: {note}");
    }
    Ok(task)
}

/// Runs `vsa stiffness`.
pub fn run(a: &StiffnessArgs) -> CliResult<()> {
    let chain = a.chain.load()?;
    let q = joint_values(&chain, &a.q, "q", a.limits)?;
    let task = resolve_task(&load_task(&a.task)?, &chain)?;
    let run = StiffnessRun {
        starts: a.starts,
        seed: a.seed,
    };
    let doc = StiffnessDocument::compute(&chain, &q, &task, run)?;
    if a.json {
        return print_json(&doc);
    }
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
