//! `vsa finger`: the planar 2-DoF finger of the paper's section III.A.

use vsa_io::FingerDocument;

use crate::error::{CliResult, input};
use crate::text::{fmt_row, print_json};

/// Arguments of `vsa finger`.
#[derive(clap::Args, Debug)]
pub struct FingerArgs {
    /// Length of link 1 (m).
    #[arg(long, allow_hyphen_values = true)]
    l1: f64,
    /// Length of link 2 (m).
    #[arg(long, allow_hyphen_values = true)]
    l2: f64,
    /// Joint 1 angle (rad).
    #[arg(long, allow_hyphen_values = true)]
    q1: f64,
    /// Joint 2 angle (rad).
    #[arg(long, allow_hyphen_values = true)]
    q2: f64,
    /// Joint 1 stiffness (Nm/rad).
    #[arg(long, allow_hyphen_values = true)]
    k1: f64,
    /// Joint 2 stiffness (Nm/rad).
    #[arg(long, allow_hyphen_values = true)]
    k2: f64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Runs `vsa finger`.
pub fn run(a: &FingerArgs) -> CliResult<()> {
    let f = vsa_stiffness::finger_stiffness(a.l1, a.l2, a.q1, a.q2, a.k1, a.k2).map_err(input)?;
    let doc = FingerDocument::from(&f);
    if a.json {
        return print_json(&doc);
    }
    println!(
        "eigenvalues (N/m): {:.6} {:.6}",
        doc.eigenvalues[0], doc.eigenvalues[1]
    );
    println!(
        "principal angle of the smaller eigenvalue: {:.4} deg from base x",
        doc.theta_deg
    );
    println!("lambda_2 / lambda_1 = {:.6}", doc.ratio);
    for row in &doc.cartesian_stiffness {
        println!("  {}", fmt_row(row));
    }
    Ok(())
}
