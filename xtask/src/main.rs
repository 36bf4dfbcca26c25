//! Project tasks (the cargo-xtask pattern). `cargo xtask reproduce` regenerates the paper's results.
//!
//! The alias in `.cargo/config.toml` runs this binary in release mode from the workspace root.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::{Parser, Subcommand};

mod check;
mod experiment;
mod experiments;
mod plot;
mod report_html;
mod reproduce;
mod scenario;
mod test_cmd;

#[derive(Parser)]
#[command(name = "xtask", about = "vsa-stiffness project tasks")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Regenerate the paper's figures and Table I (what exists so far) with a report beside the paper's numbers.
    Reproduce(reproduce::Options),
    /// Every test, Rust and Python: cargo test --workspace, then the Python package's pytest suite.
    Test(test_cmd::Options),
}

fn project_root() -> Result<PathBuf> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    match here.parent() {
        Some(p) => Ok(p.to_path_buf()),
        None => bail!("cannot find the workspace root above {}", here.display()),
    }
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    let root = project_root()?;
    std::env::set_current_dir(&root)?;
    match cli.command {
        Command::Reproduce(opts) => reproduce::run(&root, &opts),
        Command::Test(opts) => test_cmd::run_all(&root, &opts),
    }
}
