//! `atlas` and `place`: the searches over many tool poses or base placements, their summary documents and
//! their tables.

use std::time::Instant;

use vsa_atlas::{AtlasEntry, BasePlacement, Continuation, Placement, Progress, ToolPoint, shard};
use vsa_kinematics::Chain;
use vsa_nullspace::StiffnessTask;

use crate::atlas::{AtlasDocument, AtlasRun, Header, ShardDocument, atlas_csv};
use crate::error::{IoError, Result};
use crate::input::Input;
use crate::place::{PlaceDocument, place_csv};
use crate::resolve::Task;
use crate::spatial::SpatialCommand;
use crate::threads::with_threads;

/// Which part of an atlas to compute: shard `index` (from 0) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, from 0.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Default for Shard {
    /// The whole atlas.
    fn default() -> Self {
        Shard { index: 0, count: 1 }
    }
}

impl Shard {
    /// `i/m` with 1 <= i <= m (shard i of m, from 1).
    pub fn parse(text: &str) -> Result<Shard> {
        let bad = |why: &str| IoError::Argument {
            input: Input::Shard,
            message: format!(" {text}: {why}"),
        };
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
        Ok(Shard {
            index: i - 1,
            count: m,
        })
    }
}

/// `atlas`: the best posture search at every tool point (the task's orientation where a point has none).
#[derive(Debug, Clone)]
pub struct AtlasRequest {
    /// The task, with its pose (spatial; the position is not used).
    pub task: Task,
    /// The tool points of the whole atlas.
    pub points: Vec<ToolPoint>,
    /// Representatives and seed per point.
    pub run: AtlasRun,
    /// Points per continuation block (1: no continuation).
    pub block: usize,
    /// The part to compute.
    pub shard: Shard,
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// The name of the table the front end writes, for the document.
    pub out: String,
}

/// The result of `atlas`: the summary, the table (CSV, with its header in the first shard) and the entries.
#[derive(Debug, Clone)]
pub struct Atlased {
    /// The summary.
    pub document: AtlasDocument,
    /// The table, one row per point.
    pub table: String,
    /// The points of the shard, in order.
    pub entries: Vec<AtlasEntry>,
}

/// The continuation of `block` points per block.
fn continuation(block: usize) -> Result<Continuation> {
    match block {
        0 => Err(IoError::Argument {
            input: Input::Block,
            message: " must be at least 1".into(),
        }),
        1 => Ok(Continuation::Off),
        size => Ok(Continuation::blocks(size)),
    }
}

/// Runs `atlas`, telling `progress` of every point done.
pub fn atlas(chain: &Chain, request: &AtlasRequest, progress: &dyn Progress) -> Result<Atlased> {
    let r = request;
    r.run.check()?;
    let task = r.task.spatial(SpatialCommand::Atlas)?;
    let options = vsa_atlas::AtlasOptions {
        continuation: continuation(r.block)?,
        ..r.run.options()
    };
    let range = shard(
        r.points.len(),
        options.continuation.block(),
        r.shard.index,
        r.shard.count,
    )?;
    let first = range.start;
    let part = &r.points[range];
    let start = Instant::now();
    // An empty shard (more shards than blocks) gives an empty table: a job array never fails on it.
    let (entries, scale) = if part.is_empty() {
        (Vec::new(), task.weights.norm(task.stiffness.matrix())?)
    } else {
        let map = with_threads(r.threads, || {
            Ok(vsa_atlas::atlas_with_progress(
                chain, &task, part, &options, progress,
            )?)
        })?;
        (map.entries, map.scale)
    };
    let elapsed = start.elapsed().as_secs_f64();
    let header = if r.shard.index == 0 {
        Header::Write
    } else {
        Header::Omit
    };
    let table = atlas_csv(&entries, first, &crate::names_of(chain), header);
    let shard_doc = ShardDocument {
        index: r.shard.index + 1,
        count: r.shard.count,
        first,
        points: part.len(),
        total: r.points.len(),
    };
    let document = AtlasDocument::new(&entries, shard_doc, scale, &r.run, (r.out.clone(), elapsed));
    Ok(Atlased {
        document,
        table,
        entries,
    })
}

/// `place`: the base placement of a region that gives every waypoint its stiffness best.
#[derive(Debug, Clone)]
pub struct PlaceRequest {
    /// The waypoints (world coordinates), as [`crate::WaypointsFile::resolve`] gives them.
    pub waypoints: Vec<StiffnessTask>,
    /// The candidate placements.
    pub region: Vec<BasePlacement>,
    /// Representatives and seed per waypoint and placement.
    pub run: AtlasRun,
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
}

/// The result of `place`: the document, the table of candidates (CSV) and the placement.
#[derive(Debug, Clone)]
pub struct Placed {
    /// The document.
    pub document: PlaceDocument,
    /// One row per candidate placement.
    pub table: String,
    /// Every candidate's outcome.
    pub placement: Placement,
}

/// Runs `place`, telling `progress` of every waypoint searched.
pub fn place(chain: &Chain, request: &PlaceRequest, progress: &dyn Progress) -> Result<Placed> {
    let r = request;
    r.run.check()?;
    let options = r.run.options();
    let start = Instant::now();
    let placement = with_threads(r.threads, || {
        Ok(vsa_atlas::place_with_progress(
            chain,
            &r.waypoints,
            &r.region,
            &options,
            progress,
        )?)
    })?;
    let document = PlaceDocument::new(chain, &placement, &r.run, start.elapsed().as_secs_f64());
    Ok(Placed {
        table: place_csv(&placement),
        document,
        placement,
    })
}
