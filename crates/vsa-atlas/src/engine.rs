//! The computation shared by the atlas and the placement study: fixed blocks of consecutive points in
//! parallel (rayon), each point's own search (itself parallel over its representatives), then the
//! continuation sweeps inside the block.

use std::ops::Range;

use rayon::prelude::*;
use vsa_kinematics::Chain;
use vsa_nullspace::{NullspaceError, OptimizeOptions};

use crate::continuation::{Item, outcome, sweep};
use crate::own::{PointState, own_search};
use crate::point::PointOutcome;
use crate::reach::{Reachability, early_unreachable};

/// What [`run`] needs of the atlas options: the search at each point, the continuation, the reachability.
pub(crate) type Options<'a> = (&'a OptimizeOptions, Continuation, Reachability);

/// How the points of a computation help each other.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Continuation {
    /// Every point is searched from its own representatives only: a point's result depends only on the
    /// point, the task and the options (and so is the same for any split of the points).
    Off,
    /// The points are cut into blocks of `size` consecutive points (block `b` holds the points
    /// `b size .. (b + 1) size` of the input, or of a group of it: a placement study's waypoint); inside a
    /// block, after every point's own search, each point is searched again from the best postures of its
    /// `neighbours` nearest earlier points (in input order), then of its `neighbours` nearest later ones,
    /// when their relative objective is better than its own. A point's result depends only on the points of
    /// its block, so it is the same for any thread count and for any split of the input into consecutive
    /// parts whose lengths are multiples of `size` ([`crate::shard`]).
    Blocks {
        /// Points per block (at least 1).
        size: usize,
        /// Neighbours tried per sweep (0: none).
        neighbours: usize,
    },
}

impl Default for Continuation {
    /// Blocks of 64 points, 3 neighbours ([`Continuation::blocks`]).
    fn default() -> Self {
        Continuation::blocks(64)
    }
}

impl Continuation {
    /// Blocks of `size` points with 3 neighbours per sweep (the three grid neighbours of a point of a
    /// regular 3-D grid that come before it, or after it, in grid order).
    pub fn blocks(size: usize) -> Self {
        Continuation::Blocks {
            size,
            neighbours: 3,
        }
    }

    /// The block size: the granularity at which the input can be split without changing any result (1 for
    /// [`Continuation::Off`]).
    pub fn block(&self) -> usize {
        match self {
            Continuation::Off => 1,
            Continuation::Blocks { size, .. } => *size,
        }
    }
}

/// Observes the progress of a computation (a progress bar); called from worker threads.
pub trait Progress: Sync {
    /// `points` more points have finished their own search.
    fn advance(&self, points: usize);
}

impl Progress for () {
    fn advance(&self, _points: usize) {}
}

/// The blocks of `items`: runs of one group cut every `size` points from the run's start.
fn blocks(items: &[Item], size: usize) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=items.len() {
        if i == items.len() || items[i].group != items[start].group || i - start == size {
            out.push(start..i);
            start = i;
        }
    }
    out
}

/// One block: the reachability probes, the own searches of the points not found unreachable by them (in
/// parallel), then the sweeps.
fn solve_block(
    chain: &Chain,
    items: &[Item],
    range: Range<usize>,
    options: Options<'_>,
    progress: &dyn Progress,
) -> Result<Vec<PointOutcome>, (usize, NullspaceError)> {
    let (optimize, continuation, reachability) = options;
    let part = &items[range.clone()];
    let early = early_unreachable(chain, part, optimize, reachability);
    let states: Vec<Result<PointState, NullspaceError>> = part
        .par_iter()
        .zip(early)
        .map(|(item, early)| {
            let s = match early {
                Some(unreached) => Ok(PointState::unreachable(unreached)),
                None => own_search(chain, &item.task, optimize),
            };
            progress.advance(1);
            s
        })
        .collect();
    let mut ok = Vec::with_capacity(states.len());
    for (i, s) in states.into_iter().enumerate() {
        ok.push(s.map_err(|e| (range.start + i, e))?);
    }
    if let Continuation::Blocks { neighbours, .. } = continuation {
        sweep(chain, part, &mut ok, neighbours, &optimize.method);
    }
    Ok(part
        .iter()
        .zip(ok)
        .map(|(item, s)| outcome(chain, item, s))
        .collect())
}

/// Every item's outcome, in input order. The first failing item (in input order) is the error, with its
/// index.
pub(crate) fn run(
    chain: &Chain,
    items: &[Item],
    options: Options<'_>,
    progress: &dyn Progress,
) -> Result<Vec<PointOutcome>, (usize, NullspaceError)> {
    let size = options.1.block().max(1);
    let parts: Vec<Result<Vec<PointOutcome>, (usize, NullspaceError)>> = blocks(items, size)
        .into_par_iter()
        .map(|r| solve_block(chain, items, r, options, progress))
        .collect();
    let mut out = Vec::with_capacity(items.len());
    for p in parts {
        out.extend(p?);
    }
    Ok(out)
}
