//! `vsa fk`: tool pose and 6 x n Jacobian at a configuration.

use vsa_io::commands::{FkRequest, fk};
use vsa_io::names::{FkFrame, wire_name};

use crate::args::{ChainArgs, LimitArgs, parse_list};
use crate::error::{CliResult, print_warnings};
use crate::text::{fmt_row, print_json, print_rows};

/// Arguments of `vsa fk`.
#[derive(clap::Args, Debug)]
pub struct FkArgs {
    #[command(flatten)]
    chain: ChainArgs,
    /// Joint values, comma-separated, rad or m, in the chain's joint order.
    #[arg(long, allow_hyphen_values = true)]
    q: String,
    #[command(flatten)]
    limits: LimitArgs,
    /// Jacobian frame.
    #[arg(long, value_enum, default_value_t = FkFrame::WorldAligned)]
    frame: FkFrame,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Runs `vsa fk`.
pub fn run(a: &FkArgs) -> CliResult<()> {
    let chain = a.chain.load()?;
    let request = FkRequest {
        q: parse_list("q", &a.q)?,
        limits: a.limits.policy(),
        frame: a.frame,
    };
    let done = fk(&chain, &request)?;
    print_warnings(&done.warnings);
    let doc = done.document;
    if a.json {
        return print_json(&doc);
    }
    println!(
        "chain {} ({} joints): {}",
        chain.name(),
        chain.dof(),
        doc.joint_names.join(", ")
    );
    println!("tool position (m): {}", fmt_row(&doc.position));
    println!("tool rotation (columns = tool axes in base coordinates):");
    for row in &doc.rotation {
        println!("  {}", fmt_row(row));
    }
    println!(
        "Jacobian ({} frame, rows vx vy vz wx wy wz):",
        wire_name(&doc.frame)
    );
    print_rows(&doc.jacobian);
    Ok(())
}
