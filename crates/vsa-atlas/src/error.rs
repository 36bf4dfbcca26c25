//! The crate's one error type.

use thiserror::Error;

/// Everything that can go wrong in `vsa-atlas`. Every variant names what was wrong (the point's index, the
/// option, the value).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AtlasError {
    /// No tool points, no waypoints or no candidate placements.
    #[error("{what} is empty: give at least one")]
    Empty {
        /// What is empty (`tool points`, `waypoints`, `placements`).
        what: &'static str,
    },
    /// A coordinate that is NaN or infinite.
    #[error("{what} {index} has a non-finite {field}: {value}")]
    NonFinite {
        /// What the index counts (`tool point`, `waypoint`, `placement`).
        what: &'static str,
        /// Its index in the input (from 0).
        index: usize,
        /// The field (`x`, `y`, `z`, `rotation`, `yaw`).
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// An option out of range.
    #[error("invalid option {name} = {value}: {reason}")]
    InvalidOption {
        /// Option name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The valid range.
        reason: &'static str,
    },
    /// A grid with more points than [`crate::MAX_GRID_POINTS`]: probably a mistake (each point is a posture
    /// search of milliseconds, and the list alone would take gigabytes).
    #[error(
        "{what}: {count} points is more than {max}, probably a mistake (each point is a search of milliseconds)"
    )]
    TooLarge {
        /// The grid (`grid`, `region`).
        what: &'static str,
        /// Its points (saturated at `usize::MAX`).
        count: usize,
        /// The most accepted.
        max: usize,
    },
    /// A grid axis that holds no value or a non-finite end.
    #[error("grid axis {axis}: {reason}")]
    InvalidGrid {
        /// The axis (`x`, `y`, `z`, `yaw`).
        axis: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A shard that does not exist (`index >= count` or `count = 0`).
    #[error(
        "shard {index}/{count} does not exist: shards are numbered 0 to count - 1 (count >= 1)"
    )]
    InvalidShard {
        /// The shard asked for.
        index: usize,
        /// The number of shards.
        count: usize,
    },
    /// No candidate placement reaches every waypoint.
    #[error(
        "no placement reaches every waypoint: of {placements} candidate placements, the best reaches {best_reached} of {waypoints} waypoints"
    )]
    NoReachablePlacement {
        /// Candidate placements tried.
        placements: usize,
        /// Waypoints of the path.
        waypoints: usize,
        /// Most waypoints reached by one placement.
        best_reached: usize,
    },
    /// The posture search failed at one point for a reason other than reachability.
    #[error("{what} {index}: {source}")]
    Point {
        /// What the index counts (`tool point`, `waypoint 2 at placement`).
        what: String,
        /// Its index.
        index: usize,
        /// The search's error.
        source: vsa_nullspace::NullspaceError,
    },
    /// The task or the options do not fit the chain.
    #[error(transparent)]
    Nullspace(#[from] vsa_nullspace::NullspaceError),
    /// The desired stiffness cannot be used (rotation, norm).
    #[error(transparent)]
    Stiffness(#[from] vsa_stiffness::StiffnessError),
}

/// Shorthand for `Result<T, AtlasError>`.
pub type Result<T> = std::result::Result<T, AtlasError>;
