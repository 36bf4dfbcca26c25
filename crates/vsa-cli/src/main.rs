//! # vsa
//!
//! The command a robotics researcher or variable-stiffness-actuator designer runs on their own robot:
//! "what Cartesian stiffness can this arm give me here?". Readable tables by default, stable JSON with
//! `--json` (the documents of `vsa-io`). Bad input exits with code 2 and one line on stderr naming the file,
//! field or value; internal failures exit with 1. See `docs/CLI.md`.
//!
//! One module per subcommand in `cmd/`: `fk`, `stiffness`, `optimize`, `analyze`, `finger`, `info`, `view`,
//! `atlas`, `place` and `batch`. Each parses its options into the request of its command and presents the
//! document that `vsa_io::commands` returns; `vsa batch` parses each line into the same requests.

mod args;
mod cmd;
mod common;
mod error;
mod progress;
mod text;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::error::{CliError, CliResult};

const AFTER_HELP: &str = "\
Example (a 7-DoF arm: the best posture and joint stiffness for a pose and a desired stiffness):
  vsa info --urdf fixtures/robots/lwr4.urdf
  vsa optimize --urdf fixtures/robots/lwr4.urdf --tip lwr_flange \\
      --task fixtures/tasks/lwr4_paper_like.toml --representatives 20

Every command: docs/CLI.md. Task files (pose, desired stiffness, weights, joint bounds): docs/TASKS.md.";

#[derive(Parser)]
#[command(
    name = "vsa",
    version,
    about = "Cartesian stiffness of robots with passively compliant, uncoupled joints",
    after_help = AFTER_HELP
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Tool pose and 6 x n Jacobian at a configuration.
    ///
    /// Example: vsa fk --urdf robot.urdf --tip tool0 --q 0,-1.2,1.4,0,0.5,0 --frame tool
    Fk(cmd::fk::FkArgs),
    /// Best joint stiffness at a fixed posture for the task's desired stiffness.
    ///
    /// Example: vsa stiffness --urdf robot.urdf --tip tool0 --q 0,-1.2,1.4,0,0.5,0 --task task.toml
    Stiffness(cmd::stiffness::StiffnessArgs),
    /// Posture and joint stiffness for the task's pose (nullspace search over representatives).
    ///
    /// Example: vsa optimize --urdf robot.urdf --tip tool0 --task task.toml --representatives 50
    Optimize(cmd::optimize::OptimizeArgs),
    /// JSON lines of tasks on stdin, JSON lines of results on stdout (input order, parallel inside).
    ///
    /// Each line is an object {"id", "command": optimize|stiffness|fk, "urdf", "base", "tip", "task" or
    /// "task_toml", "q", "q0", "representatives", "method", "seed", "starts", "frame",
    /// "allow_outside_limits"}; each output line is {"line", "id", "ok", "result", "warnings"} or {"line",
    /// "id", "ok": false, "error"}. Exit code 2 if any line failed.
    ///
    /// Example: cat tasks.jsonl | vsa batch > results.jsonl
    Batch(cmd::batch::BatchArgs),
    /// The planar 2-DoF finger of the paper's section III.A.
    ///
    /// Example: vsa finger --l1 1 --l2 1 --q1 0.3 --q2 1.1 --k1 2 --k2 5
    Finger(cmd::finger::FingerArgs),
    /// DoF, stiffness DoF, local rank of the stiffness map, singular values, limits and warnings.
    ///
    /// Example: vsa analyze --urdf robot.urdf --tip tool0 --q 0,-1.2,1.4,0,0.5,0
    Analyze(cmd::analyze::AnalyzeArgs),
    /// One self-contained HTML page: the robot and the desired and obtained stiffness in 3-D, at --q or at
    /// the best posture of the search (with sliders over its local optima).
    ///
    /// Example: vsa view --urdf robot.urdf --tip tool0 --task task.toml --out view.html
    View(cmd::view::ViewArgs),
    /// What a URDF holds: the link tree, the movable joints (type, axis, limits, mimic), the candidate tips,
    /// and with --tip the chain's joints in order.
    ///
    /// Example: vsa info --urdf robot.urdf --tip tool0
    Info(cmd::info::InfoArgs),
    /// The stiffness atlas: the best posture search at every point of a grid or a list of tool positions,
    /// one CSV row per point (reachable, B / ||K_CD||_G, the errors of eq. 11, minima, q, k); --shard i/m
    /// splits it over processes.
    ///
    /// Example: vsa atlas --urdf robot.urdf --tip tool0 --task task.toml --grid "0.3:0.7:20,-0.4:0.4:20,0.2:0.6:5"
    Atlas(cmd::atlas::AtlasArgs),
    /// Mount placement: the base placement (x, y, yaw) of a region that gives every waypoint of a path its
    /// stiffness best (smallest worst B / ||K_CD||_G, the mean beside it).
    ///
    /// Example: vsa place --urdf robot.urdf --tip tool0 --tasks waypoints.toml --region "-0.5:0.5:5,-0.5:0.5:5,-90:90:7"
    Place(cmd::place::PlaceArgs),
}

fn run(cli: &Cli) -> CliResult<()> {
    match &cli.command {
        Command::Fk(a) => cmd::fk::run(a),
        Command::Stiffness(a) => cmd::stiffness::run(a),
        Command::Optimize(a) => cmd::optimize::run(a),
        Command::Finger(a) => cmd::finger::run(a),
        Command::Analyze(a) => cmd::analyze::run(a),
        Command::View(a) => cmd::view::run(a),
        Command::Info(a) => cmd::info::run(a),
        Command::Atlas(a) => cmd::atlas::run(a),
        Command::Place(a) => cmd::place::run(a),
        Command::Batch(a) => {
            if cmd::batch::run(a)? {
                Ok(())
            } else {
                Err(CliError::Input(
                    "some batch lines failed (see their error records)".into(),
                ))
            }
        }
    }
}

/// A reader that went away (`vsa info ... | head`) makes the standard library's printing panic with "Broken
/// pipe"; that is not an error of ours: stop quietly with status 0, as if the output had been read.
fn quiet_on_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.contains("Broken pipe") {
            std::process::exit(0);
        }
        default(info);
    }));
}

fn main() -> ExitCode {
    quiet_on_broken_pipe();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Input(msg)) => {
            eprintln!("vsa: {}", msg.replace('\n', " "));
            ExitCode::from(2)
        }
        Err(CliError::Internal(msg)) => {
            eprintln!("vsa: internal error: {}", msg.replace('\n', " "));
            ExitCode::from(1)
        }
    }
}
