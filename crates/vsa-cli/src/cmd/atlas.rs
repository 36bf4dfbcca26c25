//! `vsa atlas`: the stiffness atlas over a grid or a list of tool positions, one CSV row per point.

use std::path::{Path, PathBuf};
use std::time::Instant;

use vsa_atlas::{Atlas, AtlasEntry, Continuation, Progress, atlas_with_progress, shard};
use vsa_io::{AtlasDocument, AtlasRun, Header, ShardDocument, TaskFile, atlas_csv};
use vsa_kinematics::Chain;
use vsa_nullspace::StiffnessTask;

use crate::args::ChainArgs;
use crate::cmd::optimize::with_threads;
use crate::cmd::stiffness::load_task;
use crate::error::{CliError, CliResult, input};
use crate::text::{count, print_json};

/// Arguments of `vsa atlas`.
#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("points").required(true).args(["grid", "positions"])))]
pub struct AtlasArgs {
    #[command(flatten)]
    chain: ChainArgs,
    /// Task file with [pose] (its orientation is the tool's at every point; its position is not used) and
    /// [stiffness] (TOML, docs/TASKS.md).
    #[arg(long)]
    task: PathBuf,
    /// A regular grid of tool positions "x0:x1:nx,y0:y1:ny,z0:z1:nz" (m; an axis may be one value), x fastest.
    #[arg(long, allow_hyphen_values = true)]
    grid: Option<String>,
    /// A CSV of tool positions, one row x,y,z (m) or x,y,z,roll_deg,pitch_deg,yaw_deg.
    #[arg(long)]
    positions: Option<PathBuf>,
    /// Representatives N of the self-motion manifold per point.
    #[arg(long, default_value_t = 10)]
    representatives: usize,
    /// Seed of the manifold sampling (the same at every point).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Points per continuation block: each point is also searched from the best postures of its nearest
    /// neighbours in its block of consecutive points (1: no continuation). Shards split at whole blocks.
    #[arg(long, default_value_t = 64)]
    block: usize,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Compute only shard i of m (i from 1 to m): the shards' tables, concatenated in order, are the whole
    /// atlas (only shard 1 writes the header).
    #[arg(long, default_value = "1/1")]
    shard: String,
    /// The table: one row per point (.csv).
    #[arg(long, default_value = "atlas.csv")]
    out: PathBuf,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
}

/// `i/m` with 1 <= i <= m, as the 0-based index and the count.
pub fn parse_shard(text: &str) -> CliResult<(usize, usize)> {
    let bad = |why: &str| CliError::Input(format!("--shard {text}: {why}"));
    let (i, m) = text
        .split_once('/')
        .ok_or_else(|| bad("give i/m, shard i of m (from 1)"))?;
    let i: usize = i
        .trim()
        .parse()
        .map_err(|_| bad("i is not a whole number"))?;
    let m: usize = m
        .trim()
        .parse()
        .map_err(|_| bad("m is not a whole number"))?;
    if m == 0 || i == 0 || i > m {
        return Err(bad(&format!(
            "shard {i} of {m} does not exist (shards are 1 to m, m >= 1)"
        )));
    }
    Ok((i - 1, m))
}

/// The library's task for an atlas: the task file's stiffness and its pose's orientation.
pub fn atlas_task(chain: &Chain, file: &TaskFile) -> CliResult<StiffnessTask> {
    let task = file.resolve(chain)?;
    if task.space.dim() != 6 {
        return Err(CliError::Input(format!(
            "{}: the atlas needs a spatial (6 x 6) task; task_space has dimension {}",
            task.source,
            task.space.dim()
        )));
    }
    Ok(StiffnessTask {
        pose: file.pose()?,
        stiffness: task.desired,
        frame: task.frame.stiffness_frame(),
        weights: task.weights,
        bounds: task.bounds,
    })
}

/// A progress bar with an ETA on stderr (only on a terminal).
pub struct Bar(pub indicatif::ProgressBar);

impl Bar {
    /// A bar over `len` points when stderr is a terminal and `quiet` is not set.
    pub fn on_terminal(len: usize, what: &str, quiet: bool) -> Option<Bar> {
        if quiet || !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            return None;
        }
        let pb = indicatif::ProgressBar::new(len as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{msg} {wide_bar} {pos}/{len} points, {per_sec}, ETA {eta}",
        ) {
            pb.set_style(style);
        }
        pb.set_message(what.to_string());
        Some(Bar(pb))
    }
}

impl Progress for Bar {
    fn advance(&self, points: usize) {
        self.0.inc(points as u64);
    }
}

/// Writes `text` to `path` through a temporary file beside it, renamed at the end: an error never leaves a
/// partial file.
pub fn write_whole(path: &Path, text: &[u8]) -> CliResult<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.partial-{}", std::process::id()));
    let result = std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, path));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(CliError::Input(format!(
            "cannot write {}: {e}",
            path.display()
        )));
    }
    Ok(())
}

/// The continuation of `--block`.
fn continuation(block: usize) -> CliResult<Continuation> {
    match block {
        0 => Err(CliError::Input("--block must be at least 1".into())),
        1 => Ok(Continuation::Off),
        size => Ok(Continuation::blocks(size)),
    }
}

fn points(a: &AtlasArgs) -> CliResult<Vec<vsa_atlas::ToolPoint>> {
    match (&a.grid, &a.positions) {
        (Some(g), None) => Ok(vsa_io::parse_grid(g)?.points().map_err(input)?),
        (None, Some(p)) => {
            let file = p.display().to_string();
            let text = std::fs::read_to_string(p)
                .map_err(|e| CliError::Input(format!("cannot read {file}: {e}")))?;
            Ok(vsa_io::parse_positions(&text, &file)?)
        }
        _ => Err(CliError::Input("give either --grid or --positions".into())),
    }
}

fn print_summary(doc: &AtlasDocument) {
    let s = &doc.shard;
    println!(
        "atlas: {} of {} reachable (shard {}/{}: points {}..{} of {}), {}, {:.1} s ({:.0} points/s)",
        doc.reachable,
        count(s.points, "point", "points"),
        s.index,
        s.count,
        s.first,
        s.first + s.points,
        s.total,
        count(doc.representatives, "representative", "representatives"),
        doc.elapsed_s,
        doc.poses_per_s
    );
    if let (Some(lo), Some(med), Some(hi)) = (
        doc.min_relative_objective,
        doc.median_relative_objective,
        doc.max_relative_objective,
    ) {
        println!("relative objective B / ||K_CD||_G: min {lo:.6}, median {med:.6}, max {hi:.6}");
    }
    println!(
        "{} points found more than one local minimum (columns minima, spread); table: {}",
        doc.uncertain_points, doc.out
    );
}

/// Runs `vsa atlas`.
pub fn run(a: &AtlasArgs) -> CliResult<()> {
    let (index, count) = parse_shard(&a.shard)?;
    check_format(&a.out)?;
    if a.representatives == 0 {
        return Err(CliError::Input(
            "--representatives must be at least 1".into(),
        ));
    }
    let chain = a.chain.load()?;
    let task = atlas_task(&chain, &load_task(&a.task)?)?;
    let all = points(a)?;
    let run = AtlasRun {
        representatives: a.representatives,
        seed: a.seed,
    };
    run.check()?;
    let options = vsa_atlas::AtlasOptions {
        continuation: continuation(a.block)?,
        ..run.options()
    };
    let range = shard(all.len(), options.continuation.block(), index, count).map_err(input)?;
    let first = range.start;
    let part = &all[range];
    let bar = Bar::on_terminal(part.len(), "atlas", false);
    let start = Instant::now();
    // An empty shard (more shards than blocks) writes an empty table: a job array never fails on it.
    let result: CliResult<Option<Atlas>> = with_threads(a.threads, || {
        let progress: &dyn Progress = match &bar {
            Some(b) => b,
            None => &(),
        };
        if part.is_empty() {
            return Ok(None);
        }
        let map = atlas_with_progress(&chain, &task, part, &options, progress).map_err(input)?;
        Ok(Some(map))
    });
    if let Some(b) = &bar {
        b.0.finish_and_clear();
    }
    let (entries, scale) = match result? {
        Some(m) => (m.entries, m.scale),
        None => (
            Vec::new(),
            task.weights.norm(task.stiffness.matrix()).map_err(input)?,
        ),
    };
    let elapsed = start.elapsed().as_secs_f64();
    let names: Vec<String> = chain.joint_names().iter().map(|s| s.to_string()).collect();
    let header = if index == 0 {
        Header::Write
    } else {
        Header::Omit
    };
    write_out(&a.out, &entries, first, &names, header)?;
    let shard_doc = ShardDocument {
        index: index + 1,
        count,
        first,
        points: part.len(),
        total: all.len(),
    };
    let out = a.out.display().to_string();
    let doc = AtlasDocument::new(&entries, shard_doc, scale, &run, (out, elapsed));
    if a.json {
        return print_json(&doc);
    }
    print_summary(&doc);
    Ok(())
}

/// Errors for an `--out` whose extension is not a table format this build writes.
pub(crate) fn check_format(path: &Path) -> CliResult<()> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("csv") | None => Ok(()),
        Some(other) => Err(CliError::Input(format!(
            "--out {}: unknown table format '.{other}' (use .csv)",
            path.display()
        ))),
    }
}

fn write_out(
    path: &Path,
    entries: &[AtlasEntry],
    first: usize,
    names: &[String],
    header: Header,
) -> CliResult<()> {
    write_whole(path, atlas_csv(entries, first, names, header).as_bytes())
}
