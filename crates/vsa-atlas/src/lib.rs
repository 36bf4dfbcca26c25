#![doc = include_str!("../README.md")]
//!
//! One file per algorithm: `atlas.rs` ([`atlas`], [`AtlasOptions`], [`Atlas`]), `place.rs` ([`place`],
//! [`BasePlacement`], [`Placement`]), `own.rs` (a point's own search), `continuation.rs` (the sweeps inside
//! a block), `engine.rs` (the blocks in parallel, [`Continuation`], [`Progress`]), `grid.rs` ([`Grid`],
//! [`GridAxis`], [`shard`]), `point.rs` (what goes in and comes out of a point), `reach.rs` ([`Reachability`]: the early verdict on
//! poses out of reach).

mod atlas;
mod continuation;
mod engine;
mod error;
mod grid;
mod own;
mod place;
mod point;
mod reach;

pub use atlas::{Atlas, AtlasEntry, AtlasOptions, atlas, atlas_with_progress};
pub use engine::{Continuation, Progress};
pub use error::{AtlasError, Result};
pub use grid::{Grid, GridAxis, MAX_GRID_POINTS, shard};
pub use place::{BasePlacement, Placement, PlacementCandidate, place, place_with_progress};
pub use point::{Origin, PointOutcome, PointSolution, ToolPoint, Unreached};
pub use reach::{Reachability, SEEDS};
