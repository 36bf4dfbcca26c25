//! The options of [`optimize`](super::optimize): the stopping rule and the presets of the procedures (the
//! default adaptive search, the paper's, the screened and the exhaustive one).

use super::method::SearchMethod;
use crate::planar_base::SampleSpace;
use crate::progress::ProgressHook;

/// When [`optimize`](super::optimize) stops adding representatives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stopping {
    /// Search all `N` representatives (the paper's procedure).
    All,
    /// Representatives in batches of `batch` (each batch screened, then the new nested finalists to
    /// convergence); stop when the best `B` improved by less than [`Confidence::STALL`](super::Confidence::STALL) (relative) over
    /// the last `patience` batches, or when `N` representatives were searched (the cap). The stopping rule
    /// looks only at the batches so far, so with the same samples a larger cap searches a superset.
    Stall {
        /// Representatives per batch (at least 1).
        batch: usize,
        /// Batches without improvement before stopping (at least 1).
        patience: usize,
        /// Stop also after a batch when at least this many converged searches (from independent starts)
        /// ended within [`Confidence::SAME_OPTIMUM`](super::Confidence::SAME_OPTIMUM) of the best `B` ([`StopReason::Confirmed`](super::StopReason::Confirmed)); 0 never.
        hits: usize,
    },
}

impl Default for Stopping {
    /// `Stall { batch: 50, patience: 2, hits: 3 }`.
    fn default() -> Self {
        Stopping::Stall {
            batch: 50,
            patience: 2,
            hits: 3,
        }
    }
}

/// Options of [`optimize`](super::optimize), with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeOptions {
    /// Number of representatives `N` (local searches), default 400: all of them with [`Stopping::All`], the
    /// cap with [`Stopping::Stall`]. Must be at least 1.
    pub representatives: usize,
    /// Samples of the manifold the representatives are chosen from; 0 (default) means `2 N` with
    /// [`Stopping::All`] and `2 batch` more per batch with [`Stopping::Stall`]. A fixed number makes the
    /// representatives of a smaller `N` a prefix of those of a larger one.
    pub samples: usize,
    /// Where the samples start from (default and only supported value [`SampleSpace::Joints`]).
    pub sample_space: SampleSpace,
    /// When to stop adding representatives (default [`Stopping::Stall`] with batches of 50, patience 2, 3
    /// hits).
    pub stopping: Stopping,
    /// The local search and its options (default [`SearchMethod::Analytic`] with default options).
    pub method: SearchMethod,
    /// Seed of the manifold sampling (default 0); the result is a deterministic function of the inputs and
    /// the seed, for any thread count.
    pub seed: u64,
    /// An optional posture to start from as well (projected onto the pose; it is the first representative).
    /// One the projection does not bring onto the pose is left out, and [`super::OptimizeResult::start`]
    /// says so.
    pub q0: Option<Vec<f64>>,
    /// Screening: every representative first gets this many search iterations with a cheap inner stiffness
    /// solve (one local solve from the compliance fit instead of the multi-start global one); only the
    /// `finalists` best continue to convergence with the global inner solve. 0 disables screening (every
    /// representative is searched to convergence with the global inner solve, as in the paper). Default 10.
    pub screen_iterations: usize,
    /// Finalists per prefix: a representative continues after screening if it is among the best
    /// `f(m)` screened values of the first `m` representatives for some `m <= N`, with `f(m)` this value
    /// (capped at `m`) or, for 0 (the default), `max(4, m / 10)`. The finalists of a smaller `N` (with the
    /// same representatives as a prefix) are therefore among those of a larger one, so the best `B` never
    /// gets worse with more representatives.
    pub finalists: usize,
    /// Told `(done, total)` after every local search (default: none); results do not depend on it.
    pub progress: ProgressHook,
}

impl OptimizeOptions {
    /// The paper's procedure (section IV.C): finite-difference search to convergence from every one of `N`
    /// representatives, global inner solve everywhere (no screening), samples uniform in every joint.
    pub fn paper(representatives: usize) -> Self {
        OptimizeOptions {
            representatives,
            method: SearchMethod::paper(),
            screen_iterations: 0,
            sample_space: SampleSpace::Joints,
            stopping: Stopping::All,
            ..OptimizeOptions::default()
        }
    }

    /// The exhaustive search: the analytic search to convergence (global inner solve) from every one of `N`
    /// representatives, without screening or a stopping rule; `N` full searches. The most thorough and the
    /// slowest procedure: on the 13-DoF quality tasks, `N = 1000` came within 1 % of the best known optimum on
    /// 8 and 9 of 10 tasks (sampling seeds 0 and 1) at about 19 times the time of the default search
    /// (docs/PERFORMANCE.md).
    pub fn exhaustive(representatives: usize) -> Self {
        OptimizeOptions {
            representatives,
            screen_iterations: 0,
            stopping: Stopping::All,
            ..OptimizeOptions::default()
        }
    }

    /// The screened search of `N` representatives without a stopping rule (the default before the adaptive
    /// search: 5 screening iterations, samples uniform in every joint). The benchmarks' and the
    /// reproduction's reference; only with the `bench-support` feature (not part of the stable API).
    #[cfg(feature = "bench-support")]
    pub fn screened(representatives: usize) -> Self {
        OptimizeOptions {
            representatives,
            screen_iterations: 5,
            sample_space: SampleSpace::Joints,
            stopping: Stopping::All,
            ..OptimizeOptions::default()
        }
    }
}

impl Default for OptimizeOptions {
    fn default() -> Self {
        OptimizeOptions {
            representatives: 400,
            samples: 0,
            sample_space: SampleSpace::Joints,
            stopping: Stopping::default(),
            method: SearchMethod::default(),
            seed: 0,
            q0: None,
            screen_iterations: 10,
            finalists: 0,
            progress: ProgressHook::default(),
        }
    }
}
