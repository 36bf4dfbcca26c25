//! `vsa analyze`: DoF, stiffness DoF, local rank of the stiffness map, singular values, limits, warnings.

use vsa_io::commands::{AnalyzeRequest, analyze};
use vsa_io::task_space::{TaskSpaceSpec, preset_names};

use crate::args::{ChainArgs, LimitArgs, parse_list};
use crate::error::{CliError, CliResult};
use crate::text::{fmt_row, present};

/// Arguments of `vsa analyze`.
#[derive(clap::Args, Debug)]
pub struct AnalyzeArgs {
    #[command(flatten)]
    chain: ChainArgs,
    /// Joint values (default: the middle of each joint's range).
    #[arg(long, allow_hyphen_values = true)]
    q: Option<String>,
    #[command(flatten)]
    limits: LimitArgs,
    /// Joint stiffnesses for the local rank (default: 100 for every joint).
    #[arg(long, allow_hyphen_values = true)]
    k: Option<String>,
    /// Task space: a preset or directions such as vy,vz,wx (see docs/TASKS.md).
    #[arg(long, default_value = "spatial", long_help = task_space_help())]
    task_space: String,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

fn task_space_help() -> String {
    format!(
        "Task space: a preset ({}) or twist directions separated by commas, in the order vx,vy,vz,wx,wy,wz (for example vy,vz,wx).",
        preset_names()
    )
}

/// Runs `vsa analyze`.
pub fn run(a: &AnalyzeArgs) -> CliResult<()> {
    let chain = a.chain.load()?;
    let n = chain.dof();
    let space = TaskSpaceSpec::from_arg(&a.task_space)
        .task_space()
        .map_err(|e| CliError::Input(format!("--task-space {}: {e}", a.task_space)))?;
    let request = AnalyzeRequest {
        q: a.q.as_deref().map(|s| parse_list("q", s)).transpose()?,
        limits: a.limits.policy(),
        k: a.k.as_deref().map(|s| parse_list("k", s)).transpose()?,
        space,
    };
    let Some(doc) = present(analyze(&chain, &request)?, a.json)? else {
        return Ok(());
    };
    println!(
        "{}: {n} joints, task dimension {} ({})",
        chain.name(),
        doc.task_dim,
        doc.task_space.join(" ")
    );
    println!(
        "stiffness DoF 2n - m = {} for {} parameters (at most {} reachable: tr(C_TR) = 0 for revolute/prismatic joints)",
        doc.stiffness_dof, doc.parameters, doc.max_rank
    );
    match doc.local_rank {
        Some(r) => println!("local rank of the stiffness map here: {r}"),
        None => println!("local rank of the stiffness map here: not defined"),
    }
    println!(
        "Jacobian singular values: {}",
        fmt_row(&doc.jacobian_singular_values)
    );
    println!("manipulability: {:.6}", doc.manipulability);
    for w in &doc.warnings {
        println!("warning: {w}");
    }
    Ok(())
}
