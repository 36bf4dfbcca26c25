//! `vsa finger`: the planar 2-DoF finger of the paper's section III.A.

use vsa_io::commands::{FingerRequest, finger};

use crate::error::CliResult;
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

impl FingerArgs {
    /// The request of these arguments.
    pub fn request(&self) -> FingerRequest {
        FingerRequest {
            l1: self.l1,
            l2: self.l2,
            q1: self.q1,
            q2: self.q2,
            k1: self.k1,
            k2: self.k2,
        }
    }
}

/// Runs `vsa finger`.
pub fn run(a: &FingerArgs) -> CliResult<()> {
    let doc = finger(&a.request())?;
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
