//! `vsa place`: mount placement, the base placement of a region that gives a path of waypoints its
//! stiffness best.

use std::path::PathBuf;
use std::time::Instant;

use vsa_atlas::{Placement, Progress, place_with_progress};
use vsa_io::{AtlasRun, PlaceDocument, WaypointsFile, parse_region, place_csv};

use crate::args::ChainArgs;
use crate::cmd::atlas::{Bar, write_whole};
use crate::cmd::optimize::with_threads;
use crate::error::{CliError, CliResult, input};
use crate::text::{count, print_json};

/// Arguments of `vsa place`.
#[derive(clap::Args, Debug)]
pub struct PlaceArgs {
    #[command(flatten)]
    chain: ChainArgs,
    /// Waypoints file: [stiffness], [weights], [joints] as in a task file and one [[waypoint]] per tool pose
    /// in world coordinates (docs/CLI.md).
    #[arg(long)]
    tasks: PathBuf,
    /// Candidate base placements "x0:x1:nx,y0:y1:ny[,yaw0:yaw1:nyaw]" (m, m, degrees; an axis may be one
    /// value), x fastest.
    #[arg(long, allow_hyphen_values = true)]
    region: String,
    /// Representatives N of the self-motion manifold per waypoint and placement.
    #[arg(long, default_value_t = 10)]
    representatives: usize,
    /// Seed of the manifold sampling.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Also write one CSV row per candidate placement (x, y, yaw_deg, reached, worst, mean, one relative
    /// objective per waypoint).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

fn print_text(doc: &PlaceDocument) {
    let b = &doc.best;
    println!(
        "best of {}: x {:.4} m, y {:.4} m, yaw {:.2} deg: worst B / ||K_CD||_G {:.6}, mean {:.6} ({:.1} s)",
        count(doc.candidates.len(), "placement", "placements"),
        b.x,
        b.y,
        b.yaw_deg,
        b.worst.unwrap_or(f64::NAN),
        b.mean.unwrap_or(f64::NAN),
        doc.elapsed_s
    );
    println!(
        "{:<10} {:>20} {:>8}",
        "waypoint", "B / ||K_CD||_G", "minima"
    );
    for (i, w) in doc.waypoints.iter().enumerate() {
        println!(
            "{:<10} {:>20.6} {:>8}",
            i + 1,
            w.relative_objective.unwrap_or(f64::NAN),
            w.minima
        );
    }
}

/// Runs `vsa place`.
pub fn run(a: &PlaceArgs) -> CliResult<()> {
    if let Some(out) = &a.out {
        crate::cmd::atlas::check_format(out)?;
    }
    if a.representatives == 0 {
        return Err(CliError::Input(
            "--representatives must be at least 1".into(),
        ));
    }
    let chain = a.chain.load()?;
    let waypoints = WaypointsFile::load(&a.tasks)?.resolve(&chain)?;
    let region = parse_region(&a.region)?;
    let run = AtlasRun {
        representatives: a.representatives,
        seed: a.seed,
    };
    run.check()?;
    let options = run.options();
    let bar = Bar::on_terminal(waypoints.len() * region.len(), "placement", false);
    let start = Instant::now();
    let result: CliResult<Placement> = with_threads(a.threads, || {
        let progress: &dyn Progress = match &bar {
            Some(b) => b,
            None => &(),
        };
        place_with_progress(&chain, &waypoints, &region, &options, progress).map_err(input)
    });
    if let Some(b) = &bar {
        b.0.finish_and_clear();
    }
    let placement = result?;
    let doc = PlaceDocument::new(&chain, &placement, &run, start.elapsed().as_secs_f64());
    if let Some(out) = &a.out {
        write_whole(out, place_csv(&placement).as_bytes())?;
    }
    if a.json {
        return print_json(&doc);
    }
    print_text(&doc);
    Ok(())
}
