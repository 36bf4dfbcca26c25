//! `vsa fk`: tool pose and 6 x n Jacobian at a configuration.

use vsa_io::commands::{FkRequest, fk};
use vsa_io::names::{FkFrame, wire_name};

use crate::args::{ChainArgs, PostureArgs};
use crate::error::CliResult;
use crate::text::{fmt_row, present, print_rows};

/// Arguments of `vsa fk`.
#[derive(clap::Args, Debug)]
pub struct FkArgs {
    #[command(flatten)]
    chain: ChainArgs,
    #[command(flatten)]
    posture: PostureArgs,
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
    let (q, limits) = a.posture.parse()?;
    let request = FkRequest {
        q,
        limits,
        frame: a.frame,
    };
    let Some(doc) = present(fk(&chain, &request)?, a.json)? else {
        return Ok(());
    };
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
