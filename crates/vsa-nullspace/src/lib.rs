//! # vsa-nullspace
//!
//! The full problem of section IV of the paper (Albu-Schäffer et al., IROS 2004): for a desired tool pose
//! `x_d` and a desired stiffness `K_CD`, find the posture `q` on the self-motion manifold `f(q) = x_d` (within
//! the joint limits) and the joint stiffness that minimise `B(q) = ||K_C^best(q) - K_CD||_G`.
//!
//! - [`StiffnessTask`] and [`Evaluator`]: `B(q)` with the best bounded joint stiffness of `vsa-stiffness`
//!   (global solve on the first call, warm re-solves from the previous stiffness afterwards);
//! - self-motion tools: [`nullspace_step`] (a step along the orthonormal nullspace basis, projected back onto
//!   `f(q) = x_d` within the limits), a seeded [`random_walk`] and the equally spaced [`self_motion_sweep`]
//!   of a 7-DoF arm (1-D self-motion, arc length in joint space);
//! - [`sample_manifold`] (random seeds projected by IK) and [`farthest_point_representatives`];
//! - the paper's local search [`local_search_paper`] (finite-difference gradient along the nullspace basis of
//!   section IV.C, projected steps with backtracking);
//! - [`search_representatives`]: the local search from many representatives in parallel (rayon), with results
//!   identical for any thread count;
//! - [`local_search_analytic`]: the exact gradient of `B` by the envelope theorem
//!   ([`Evaluator::objective_and_gradient`]), tangent-space BFGS with Armijo backtracking;
//! - [`track`]: warm re-optimisation from the previous solution when the pose or target moves a little;
//! - [`optimize`]: the whole problem (manifold samples, `N` farthest-point representatives, a local search
//!   from each in parallel, the best kept, error vector at the end), with either [`SearchMethod`];
//! - the experiment API of the reproduction suite: [`objective_along`] (Fig. 3, 5), [`local_minima`],
//!   [`best_versus_representatives`] (Fig. 4), [`search_from`].

mod error;
mod manifold;
mod optimize;
mod search;
mod task;

pub use error::{NullspaceError, Result};
pub use manifold::{
    SelfMotionOptions, farthest_point_representatives, nullspace_step, random_walk,
    sample_manifold, self_motion_sweep,
};
pub use optimize::{
    OptimizeOptions, OptimizeResult, SearchMethod, best_versus_representatives, local_minima,
    local_search, objective_along, optimize, representatives, sample_manifold_parallel,
    search_from,
};
pub use search::{
    LocalSearchOptions, LocalSearchResult, SearchStop, local_search_analytic, local_search_paper,
    search_representatives, track,
};
pub use task::{Evaluator, StiffnessFrame, StiffnessTask};
