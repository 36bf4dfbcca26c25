//! `vsa info`: what a URDF holds, to find the chain: the link tree, the movable joints (type, axis, limits,
//! mimic relation), the candidate tips, and with `--tip` the chain's joints in order.

use std::path::PathBuf;

use vsa_io::commands::{InfoRequest, info};
use vsa_kinematics::UrdfModel;

use crate::error::{CliResult, input};
use crate::text::print_json;

/// Arguments of `vsa info`.
#[derive(clap::Args, Debug)]
pub struct InfoArgs {
    /// URDF file of the robot.
    #[arg(long)]
    urdf: PathBuf,
    /// Base link of the chain (default: the URDF's root link).
    #[arg(long)]
    base: Option<String>,
    /// Tip link: also list the chain's joints from the base to it.
    #[arg(long)]
    tip: Option<String>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

fn limits(lower: Option<f64>, upper: Option<f64>) -> String {
    match (lower, upper) {
        (Some(l), Some(u)) => format!("[{l}, {u}]"),
        _ => "unbounded".into(),
    }
}

/// Runs `vsa info`.
pub fn run(a: &InfoArgs) -> CliResult<()> {
    let model = UrdfModel::from_urdf_file(&a.urdf).map_err(input)?;
    let request = InfoRequest {
        base: a.base.clone(),
        tip: a.tip.clone(),
    };
    let doc = info(&model, &request)?;
    if a.json {
        return print_json(&doc);
    }
    println!(
        "robot {} ({} links, {} movable joints)",
        doc.robot,
        doc.links.len(),
        doc.joints.len()
    );
    println!("link tree (joint to the parent in brackets):");
    for l in &doc.links {
        let via = l
            .joint
            .as_deref()
            .map(|j| format!("  [{j}]"))
            .unwrap_or_default();
        println!("  {}{}{via}", "  ".repeat(l.depth), l.name);
    }
    println!("movable joints:");
    for j in &doc.joints {
        let mimic = j.mimic.as_ref().map_or(String::new(), |m| {
            format!(", mimics {} (x {} + {})", m.joint, m.multiplier, m.offset)
        });
        println!(
            "  {} ({}, axis {:?}, limits {}{mimic}; line {})",
            j.name,
            j.joint_type,
            j.axis,
            limits(j.lower, j.upper),
            j.line
        );
    }
    println!(
        "candidate tips (links without children): {}",
        doc.tips.join(", ")
    );
    match &doc.chain {
        Some(c) => println!(
            "chain {} -> {}: {} DoF: {}",
            c.base,
            c.tip,
            c.dof,
            c.joints.join(", ")
        ),
        None => println!("(give --tip LINK to see a chain's joints)"),
    }
    Ok(())
}
