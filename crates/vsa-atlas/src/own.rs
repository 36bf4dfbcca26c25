//! A point's own search: [`vsa_nullspace::optimize`] from its representatives of the self-motion manifold.

use vsa_kinematics::Chain;
use vsa_nullspace::{
    LocalSearchResult, NullspaceError, OptimizeOptions, SearchStop, StiffnessTask, optimize,
};
use vsa_stiffness::ErrorVector;

use crate::point::{Origin, Unreached};

/// The best posture of a point so far.
#[derive(Debug, Clone)]
pub(crate) struct Candidate {
    pub q: Vec<f64>,
    pub k: Vec<f64>,
    pub objective: f64,
    pub errors: Option<ErrorVector>,
    pub position_error: f64,
    pub rotation_error: f64,
    pub origin: Origin,
}

impl Candidate {
    pub(crate) fn from_search(r: &LocalSearchResult, origin: Origin) -> Self {
        Candidate {
            q: r.q.clone(),
            k: r.k.clone(),
            objective: r.objective,
            errors: r.errors,
            position_error: r.position_error,
            rotation_error: r.rotation_error,
            origin,
        }
    }
}

/// What a point knows during the computation: its best posture (or why it has none) and the final `B` of
/// every search of it that converged.
#[derive(Debug, Clone)]
pub(crate) struct PointState {
    pub best: Option<Candidate>,
    pub unreached: Unreached,
    pub converged: Vec<f64>,
}

impl PointState {
    /// A point found unreachable without a search.
    pub(crate) fn unreachable(unreached: Unreached) -> Self {
        PointState {
            best: None,
            unreached,
            converged: Vec::new(),
        }
    }
}

/// Whether a search ended at a local minimum (not at its iteration cap).
pub(crate) fn converged(r: &LocalSearchResult) -> bool {
    !matches!(r.stop, SearchStop::MaxIterations)
}

/// The point's own search. An unreachable pose is a state without a candidate; other failures are errors.
pub(crate) fn own_search(
    chain: &Chain,
    task: &StiffnessTask,
    options: &OptimizeOptions,
) -> Result<PointState, NullspaceError> {
    match optimize(chain, task, options) {
        Ok(res) => Ok(PointState {
            best: Some(Candidate::from_search(&res.best, Origin::Representatives)),
            unreached: Unreached {
                tries: 0,
                position_error: res.best.position_error,
                rotation_error: res.best.rotation_error,
            },
            converged: res
                .searches
                .iter()
                .filter(|r| converged(r))
                .map(|r| r.objective)
                .collect(),
        }),
        Err(NullspaceError::Unreachable {
            tries,
            position_error,
            rotation_error,
        }) => Ok(PointState::unreachable(Unreached {
            tries,
            position_error,
            rotation_error,
        })),
        Err(e) => Err(e),
    }
}
