//! The full posture + stiffness optimisation: sample the manifold, pick representatives, run a local search
//! from each in parallel, keep the best.

use rayon::prelude::*;
use vsa_kinematics::Chain;
use vsa_stiffness::{SolveMethod, StiffnessSolution};

use crate::error::{NullspaceError, Result};
use crate::evaluator::Evaluator;
use crate::progress::{ProgressHook, Tracker};
use crate::report::LocalSearchResult;
use crate::sampling::{farthest_point_representatives, sample_manifold};
use crate::task::StiffnessTask;

mod confidence;
mod method;

pub use confidence::Confidence;
pub use method::SearchMethod;

/// Options of [`optimize`], with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeOptions {
    /// Number of representatives `N` (local searches), default 20. Must be at least 1.
    pub representatives: usize,
    /// Samples of the manifold the representatives are chosen from; 0 (default) means `2 N`.
    pub samples: usize,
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
    /// representative is searched to convergence with the global inner solve, as in the paper). Default 5.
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
    /// representatives, global inner solve everywhere (no screening).
    pub fn paper(representatives: usize) -> Self {
        OptimizeOptions {
            representatives,
            method: SearchMethod::paper(),
            screen_iterations: 0,
            ..OptimizeOptions::default()
        }
    }
}

impl Default for OptimizeOptions {
    fn default() -> Self {
        OptimizeOptions {
            representatives: 20,
            samples: 0,
            method: SearchMethod::default(),
            seed: 0,
            q0: None,
            screen_iterations: 5,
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

/// Samples and representatives of [`optimize`]: `(representatives, number of samples)`. The samples are
/// `options.q0` (projected onto the pose) if given, then [`sample_manifold`] with `options.seed`; the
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
    let mut samples = Vec::with_capacity(want + 1);
    if let Some(q0) = &options.q0 {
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
        samples.push(q);
    }
    samples.extend(sample_manifold(chain, &task.pose, want, options.seed)?);
    let idx = farthest_point_representatives(&samples, options.representatives)?;
    let count = samples.len();
    Ok((idx.into_iter().map(|i| samples[i].clone()).collect(), count))
}

/// The finalists of [`OptimizeOptions::finalists`]: representative `i` is one if it is among the `f(m)` best
/// screened values (ties by index) of the first `m` representatives for some `m`. Returns them in
/// representative order.
fn nested_finalists(screened: &[f64], per_prefix: usize) -> Vec<usize> {
    let mut order: Vec<usize> = Vec::with_capacity(screened.len());
    let mut chosen = vec![false; screened.len()];
    for m in 0..screened.len() {
        let at = order.partition_point(|&j| screened[j].total_cmp(&screened[m]).is_le());
        order.insert(at, m);
        let f = if per_prefix == 0 {
            ((m + 1) / 10).max(4)
        } else {
            per_prefix
        };
        for &j in order.iter().take(f) {
            chosen[j] = true;
        }
    }
    (0..screened.len()).filter(|&i| chosen[i]).collect()
}

/// Screening: a few cheap iterations from every representative, then the nested finalists to convergence.
/// Returns one search per representative (the finalists' with the whole path from the representative) and
/// the finalists.
fn screened_searches(
    chain: &Chain,
    task: &StiffnessTask,
    reps: &[Vec<f64>],
    options: &OptimizeOptions,
    tracker: &Tracker<'_>,
) -> Result<(Vec<LocalSearchResult>, Vec<usize>)> {
    let screen = options.method.capped(options.screen_iterations);
    let local = SolveMethod::Local;
    let mut screened = search_with(chain, task, reps, &screen, local, tracker)?;
    let values: Vec<f64> = screened.iter().map(|r| r.objective).collect();
    let order = nested_finalists(&values, options.finalists);
    tracker.set_total(reps.len() + order.len());
    let starts: Vec<Vec<f64>> = order.iter().map(|&i| screened[i].q.clone()).collect();
    let global = SolveMethod::Global;
    let finals = search_with(chain, task, &starts, &options.method, global, tracker)?;
    for (&i, mut r) in order.iter().zip(finals) {
        // Report the whole path from the representative.
        r.start_objective = screened[i].start_objective;
        r.iterations += screened[i].iterations;
        r.evaluations += screened[i].evaluations;
        screened[i] = r;
    }
    Ok((screened, order))
}

/// The full problem of section IV: sample the self-motion manifold of `task.pose` (IK from seeded random
/// configurations), reduce the samples to `N` representatives by farthest-point sampling, run the local search
/// from each in parallel and keep the best (lowest `B`, ties by representative order). With screening (the
/// default, see [`OptimizeOptions::screen_iterations`]) all representatives get a few cheap iterations and
/// the best `finalists` continue to convergence. The best posture gets a final global inner solve with the
/// error vector.
pub fn optimize(
    chain: &Chain,
    task: &StiffnessTask,
    options: &OptimizeOptions,
) -> Result<OptimizeResult> {
    let (reps, samples) = representatives(chain, task, options)?;
    let tracker = Tracker::new(&options.progress, 2 * reps.len());
    let (mut searches, converged) = if options.screen_iterations == 0 {
        tracker.set_total(reps.len());
        let (m, cold) = (&options.method, SolveMethod::Global);
        let all = search_with(chain, task, &reps, m, cold, &tracker)?;
        let n = all.len();
        (all, (0..n).collect())
    } else {
        screened_searches(chain, task, &reps, options, &tracker)?
    };
    tracker.finish();
    let mut finals: Vec<f64> = converged.iter().map(|&i| searches[i].objective).collect();
    let confidence = Confidence::of(&mut finals);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finalists_of_a_prefix_are_finalists_of_the_whole() {
        // A deterministic scramble of values with ties.
        let values: Vec<f64> = (0..120u64).map(|i| ((i * 7919 + 13) % 37) as f64).collect();
        for per in [0, 1, 3] {
            let all = nested_finalists(&values, per);
            for m in [1, 5, 17, 40, 119] {
                let part = nested_finalists(&values[..m], per);
                assert!(part.iter().all(|i| all.contains(i)), "m = {m}, per = {per}");
            }
            // The best value is always a finalist, and the set is sorted.
            let best = (0..values.len())
                .min_by(|&a, &b| values[a].total_cmp(&values[b]))
                .unwrap_or(0);
            assert!(all.contains(&best));
            assert!(all.windows(2).all(|w| w[0] < w[1]));
        }
        // More finalists per prefix, more finalists.
        assert!(nested_finalists(&values, 1).len() < nested_finalists(&values, 3).len());
        assert_eq!(nested_finalists(&values[..3], 0), vec![0, 1, 2]);
    }
}
