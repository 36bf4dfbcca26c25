//! What a local search returns.

/// Why a local search stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SearchStop {
    /// The step length fell below `min_step` without further decrease.
    StepTooSmall,
    /// The iteration cap was reached.
    MaxIterations,
    /// The robot has no self-motion (n <= 6).
    NoNullspace,
    /// The projected gradient vanished (relative to `B`), or `B` decreased by less than `1e-5 B` over the last
    /// 10 iterations (analytic search).
    Converged,
}

/// The result of a local search.
#[derive(Debug, Clone, PartialEq)]
pub struct LocalSearchResult {
    /// The posture found (on the pose, within the limits).
    pub q: Vec<f64>,
    /// The best joint stiffness there.
    pub k: Vec<f64>,
    /// `B(q)` at the start.
    pub start_objective: f64,
    /// `B(q)` at the end (never above the start).
    pub objective: f64,
    /// Position error of the pose (m).
    pub position_error: f64,
    /// Rotation error of the pose (rad).
    pub rotation_error: f64,
    /// Iterations.
    pub iterations: usize,
    /// `B` evaluations.
    pub evaluations: usize,
    /// Why it stopped.
    pub stop: SearchStop,
    /// The error vector of eq. (11) at the returned posture and stiffness (`None` if it could not be formed,
    /// e.g. a stiffness that is singular in some direction).
    pub errors: Option<vsa_stiffness::ErrorVector>,
}
