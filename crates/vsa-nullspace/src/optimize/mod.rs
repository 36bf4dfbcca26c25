//! The full posture + stiffness optimisation: sample the manifold, pick representatives, run a local search
//! from each in parallel, keep the best.

use rayon::prelude::*;
use vsa_kinematics::Chain;
use vsa_stiffness::{SolveMethod, StiffnessSolution};

use crate::error::{NullspaceError, Result};
use crate::evaluator::Evaluator;
use crate::planar_base::SampleSpace;
use crate::progress::{ProgressHook, Tracker};
use crate::report::LocalSearchResult;
use crate::sampling::{farthest_point_representatives, sample_manifold_in};
use crate::task::StiffnessTask;

mod adaptive;
mod confidence;
mod finalists;
mod method;

use finalists::{nested_finalists, screened_searches};

pub use confidence::{Confidence, StopReason};
pub use method::SearchMethod;

/// When [`optimize`] stops adding representatives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stopping {
    /// Search all `N` representatives (the paper's procedure).
    All,
    /// Representatives in batches of `batch` (each batch screened, then the new nested finalists to
    /// convergence); stop when the best `B` improved by less than [`Confidence::STALL`] (relative) over
    /// the last `patience` batches, or when `N` representatives were searched (the cap). The stopping rule
    /// looks only at the batches so far, so with the same samples a larger cap searches a superset.
    Stall {
        /// Representatives per batch (at least 1).
        batch: usize,
        /// Batches without improvement before stopping (at least 1).
        patience: usize,
        /// Stop also after a batch when at least this many converged searches (from independent starts)
        /// ended within [`Confidence::SAME_OPTIMUM`] of the best `B` ([`StopReason::Confirmed`]); 0 never.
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

/// Options of [`optimize`], with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeOptions {
    /// Number of representatives `N` (local searches), default 400: all of them with [`Stopping::All`], the
    /// cap with [`Stopping::Stall`]. Must be at least 1.
    pub representatives: usize,
    /// Samples of the manifold the representatives are chosen from; 0 (default) means `2 N` with
    /// [`Stopping::All`] and `2 batch` more per batch with [`Stopping::Stall`]. A fixed number makes the
    /// representatives of a smaller `N` a prefix of those of a larger one.
    pub samples: usize,
    /// Where the samples start from (default [`SampleSpace::Joints`]; [`SampleSpace::Arm`] samples the arm's
    /// space of a chain on a planar base).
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
    /// 9 of 10 tasks (sampling seed 1, independent of the reference runs) at about 15 times the time of the
    /// default search (docs/PERFORMANCE.md).
    pub fn exhaustive(representatives: usize) -> Self {
        OptimizeOptions {
            representatives,
            screen_iterations: 0,
            stopping: Stopping::All,
            ..OptimizeOptions::default()
        }
    }

    /// The screened search of `N` representatives without a stopping rule (the default before the adaptive
    /// search: 5 screening iterations, samples uniform in every joint).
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

/// The result of [`optimize`].
#[derive(Debug, Clone)]
pub struct OptimizeResult {
    /// How sure the result is.
    pub confidence: Confidence,
    /// The best local search (posture, stiffness, `B`, pose error, iterations, why it stopped).
    pub best: LocalSearchResult,
    /// The full stiffness solution at the best posture (global inner solve, with the error vector of eq. 11).
    /// Its objective equals `best.objective` (the better of the two is kept in `best`).
    pub solution: StiffnessSolution,
    /// Index of the best search in `searches`.
    pub best_index: usize,
    /// One local search per representative, in representative order.
    pub searches: Vec<LocalSearchResult>,
    /// The representatives (postures on the pose within the limits).
    pub representatives: Vec<Vec<f64>>,
    /// Manifold samples drawn (the representatives were chosen among them).
    pub samples: usize,
}

/// Runs `method` from every start in parallel (rayon, one [`Evaluator`] per worker) and returns the results in
/// the order of `starts`. Each search is independent (it starts with a fresh global inner solve), so the
/// results are identical for any thread count.
pub fn search_from(
    chain: &Chain,
    task: &StiffnessTask,
    starts: &[Vec<f64>],
    method: &SearchMethod,
) -> Result<Vec<LocalSearchResult>> {
    let none = ProgressHook::default();
    search_with(
        chain,
        task,
        starts,
        method,
        SolveMethod::Global,
        &Tracker::new(&none, starts.len()),
    )
}

/// [`search_from`] with `cold` as the inner solve at each start, ticking `tracker` after each search.
fn search_with(
    chain: &Chain,
    task: &StiffnessTask,
    starts: &[Vec<f64>],
    method: &SearchMethod,
    cold: SolveMethod,
    tracker: &Tracker<'_>,
) -> Result<Vec<LocalSearchResult>> {
    if starts.is_empty() {
        return Err(NullspaceError::InvalidOption {
            name: "number of representatives",
            value: 0.0,
            reason: "need at least one start",
        });
    }
    // Validate once so that workers cannot fail on construction.
    task.check(chain)?;
    starts
        .par_iter()
        .map_init(
            || {
                Evaluator::new(chain, task).map(|mut e| {
                    e.set_cold_solve_method(cold);
                    e
                })
            },
            |eval, q0| {
                let r = match eval {
                    Ok(e) => method.run(e, q0),
                    Err(err) => Err(err.clone()),
                };
                tracker.tick();
                r
            },
        )
        .collect()
}

/// `options.q0` projected onto the pose, if given (checked against the chain and the limits).
fn start_sample(
    chain: &Chain,
    task: &StiffnessTask,
    options: &OptimizeOptions,
) -> Result<Vec<Vec<f64>>> {
    let Some(q0) = &options.q0 else {
        return Ok(Vec::new());
    };
    if q0.len() != chain.dof() {
        return Err(NullspaceError::Kinematics(
            vsa_kinematics::KinematicsError::DimensionMismatch {
                what: "q0",
                expected: chain.dof(),
                got: q0.len(),
            },
        ));
    }
    let mut data = chain.new_data();
    let projection = options.method.projection();
    let q = crate::search::start_on_pose(chain, &mut data, &task.pose, q0, projection)?;
    Ok(vec![q])
}

/// Samples and representatives of [`optimize`] with [`Stopping::All`]: `(representatives, number of samples)`. The samples are
/// `options.q0` (projected onto the pose) if given, then [`sample_manifold_in`] with `options.seed` and
/// `options.sample_space`; the
/// representatives are their farthest-point reduction, so those of a smaller `N` (same seed and samples)
/// are a prefix of those of a larger one.
pub fn representatives(
    chain: &Chain,
    task: &StiffnessTask,
    options: &OptimizeOptions,
) -> Result<(Vec<Vec<f64>>, usize)> {
    if options.representatives == 0 {
        return Err(NullspaceError::InvalidOption {
            name: "representatives",
            value: 0.0,
            reason: "need at least one representative",
        });
    }
    let want = if options.samples == 0 {
        2 * options.representatives
    } else {
        options.samples.max(options.representatives)
    };
    let mut samples = start_sample(chain, task, options)?;
    let space = options.sample_space;
    samples.extend(sample_manifold_in(
        chain,
        &task.pose,
        want,
        options.seed,
        space,
    )?);
    let idx = farthest_point_representatives(&samples, options.representatives)?;
    let count = samples.len();
    Ok((idx.into_iter().map(|i| samples[i].clone()).collect(), count))
}

/// What the searches of [`optimize`] ran, before the best is picked.
struct Searched {
    representatives: Vec<Vec<f64>>,
    searches: Vec<LocalSearchResult>,
    converged: Vec<usize>,
    samples: usize,
    stop: StopReason,
}

/// [`optimize`] with [`Stopping::All`]: every representative screened (or searched to convergence without
/// screening), the nested finalists to convergence.
fn search_all(
    chain: &Chain,
    task: &StiffnessTask,
    options: &OptimizeOptions,
    tracker: &Tracker<'_>,
) -> Result<Searched> {
    let (reps, samples) = representatives(chain, task, options)?;
    tracker.set_total(2 * reps.len());
    let (searches, converged) = if options.screen_iterations == 0 {
        tracker.set_total(reps.len());
        let (m, cold) = (&options.method, SolveMethod::Global);
        let all = search_with(chain, task, &reps, m, cold, tracker)?;
        let n = all.len();
        (all, (0..n).collect())
    } else {
        screened_searches(chain, task, &reps, options, tracker)?
    };
    Ok(Searched {
        representatives: reps,
        searches,
        converged,
        samples,
        stop: StopReason::Cap,
    })
}

/// The full problem of section IV: sample the self-motion manifold of `task.pose` (IK from seeded random
/// postures, in the arm's space for a chain on a planar base), reduce the samples to representatives by
/// farthest-point sampling, run the local search from each in parallel and keep the best (lowest `B`, ties
/// by representative order). With screening (the default, see [`OptimizeOptions::screen_iterations`]) all
/// representatives get a few cheap iterations and the nested finalists continue to convergence. By default
/// ([`Stopping::Stall`]) representatives come in batches until the best stops improving or the cap `N` is
/// reached; the [`Confidence`] says which. The best posture gets a final global inner solve with the error
/// vector.
pub fn optimize(
    chain: &Chain,
    task: &StiffnessTask,
    options: &OptimizeOptions,
) -> Result<OptimizeResult> {
    if options.representatives == 0 {
        return Err(NullspaceError::InvalidOption {
            name: "representatives",
            value: 0.0,
            reason: "need at least one representative",
        });
    }
    let cap = options.representatives;
    let tracker = Tracker::new(&options.progress, cap + (cap / 10).max(4).min(cap));
    let run = match options.stopping {
        Stopping::All => search_all(chain, task, options, &tracker)?,
        Stopping::Stall {
            batch,
            patience,
            hits,
        } => {
            if batch == 0 || patience == 0 {
                return Err(NullspaceError::InvalidOption {
                    name: "stopping (batch, patience)",
                    value: batch.min(patience) as f64,
                    reason: "batch and patience must be at least 1",
                });
            }
            let r = adaptive::adaptive(chain, task, options, (batch, patience, hits), &tracker)?;
            Searched {
                representatives: r.representatives,
                searches: r.searches,
                converged: r.converged,
                samples: r.samples,
                stop: r.stop,
            }
        }
    };
    tracker.finish();
    let Searched {
        representatives: reps,
        mut searches,
        converged,
        samples,
        stop,
    } = run;
    let mut finals: Vec<f64> = converged.iter().map(|&i| searches[i].objective).collect();
    let confidence = Confidence::of(&mut finals, stop, reps.len());
    let (best_index, _) =
        searches
            .iter()
            .enumerate()
            .fold((0usize, f64::INFINITY), |acc, (i, r)| {
                if r.objective < acc.1 {
                    (i, r.objective)
                } else {
                    acc
                }
            });
    let mut best = searches[best_index].clone();
    let mut eval = Evaluator::new(chain, task)?;
    let solution = eval.solve_full(&best.q)?;
    if solution.objective < best.objective {
        best.objective = solution.objective;
        best.k = solution.k.clone();
        best.errors = solution.errors;
        searches[best_index] = best.clone();
    }
    Ok(OptimizeResult {
        confidence,
        best,
        solution,
        best_index,
        searches,
        representatives: reps,
        samples,
    })
}
