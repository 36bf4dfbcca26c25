//! The full posture + stiffness optimisation (sample the manifold, pick representatives, local search from each
//! in parallel, keep the best) and the experiment API of the reproduction suite.

use rayon::prelude::*;
use vsa_kinematics::{Chain, IkOptions, Pose, solve_ik};
use vsa_stiffness::{SolveMethod, StiffnessSolution};

use crate::error::{NullspaceError, Result};
use crate::manifold::{farthest_point_representatives, uniform};
use crate::search::{
    LocalSearchOptions, LocalSearchResult, local_search_analytic, local_search_paper,
};
use crate::task::{Evaluator, StiffnessTask};

/// Which local posture search to run from each representative.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SearchMethod {
    /// The paper's finite-difference gradient along the nullspace basis ([`local_search_paper`]).
    Paper,
    /// The exact envelope-theorem gradient with Barzilai-Borwein steps ([`local_search_analytic`], default).
    #[default]
    Analytic,
}

impl SearchMethod {
    /// The method's name as used on the command line and in reports (`paper`, `analytic`).
    pub fn name(self) -> &'static str {
        match self {
            SearchMethod::Paper => "paper",
            SearchMethod::Analytic => "analytic",
        }
    }
}

/// Runs one local search with `method`.
pub fn local_search<'a>(
    method: SearchMethod,
    eval: &mut Evaluator<'a>,
    q0: &[f64],
    options: &LocalSearchOptions,
) -> Result<LocalSearchResult> {
    match method {
        SearchMethod::Paper => local_search_paper(eval, q0, options),
        SearchMethod::Analytic => local_search_analytic(eval, q0, options),
    }
}

/// Options of [`optimize`], with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeOptions {
    /// Number of representatives `N` (local searches), default 20. Must be at least 1.
    pub representatives: usize,
    /// Samples of the manifold the representatives are chosen from; 0 (default) means `2 N`.
    pub samples: usize,
    /// The local search (default [`SearchMethod::Analytic`]).
    pub method: SearchMethod,
    /// Seed of the manifold sampling (default 0); the result is a deterministic function of the inputs and
    /// the seed, for any thread count.
    pub seed: u64,
    /// Options of each local search.
    pub search: LocalSearchOptions,
    /// An optional posture to start from as well (projected onto the pose; it is the first representative).
    pub q0: Option<Vec<f64>>,
    /// Screening: every representative first gets this many search iterations with a cheap inner stiffness
    /// solve (one local solve from the compliance fit instead of the multi-start global one); only the
    /// `finalists` best continue to convergence with the global inner solve. 0 disables screening (every
    /// representative is searched to convergence with the global inner solve, as in the paper). Default 5.
    pub screen_iterations: usize,
    /// Representatives that continue after screening; 0 (default) means `max(4, N / 10)` (capped at `N`).
    pub finalists: usize,
}

impl OptimizeOptions {
    /// The paper's procedure (section IV.C): finite-difference search to convergence from every one of `N`
    /// representatives, global inner solve everywhere (no screening).
    pub fn paper(representatives: usize) -> Self {
        OptimizeOptions {
            representatives,
            method: SearchMethod::Paper,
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
            method: SearchMethod::Analytic,
            seed: 0,
            search: LocalSearchOptions::default(),
            q0: None,
            screen_iterations: 5,
            finalists: 0,
        }
    }
}

/// The result of [`optimize`].
#[derive(Debug, Clone)]
pub struct OptimizeResult {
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

/// The seed of IK attempt `i`: independent streams so that attempts can run in parallel.
fn attempt_seed(seed: u64, i: usize) -> u64 {
    let mut s = seed ^ 0x5A3F_1E55_0000_0042 ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    // Decorrelate neighbouring indices.
    let _ = uniform(&mut s);
    s
}

/// One IK attempt: the converged configuration or the residual (position, rotation).
type Attempt = std::result::Result<Vec<f64>, (f64, f64)>;

/// `count` samples of the self-motion manifold of `target`, drawn in parallel: attempt `i` starts IK from a
/// uniform random configuration inside the joint limits (capped at +-pi) seeded by `(seed, i)`. Attempts run
/// in parallel batches (a third more than the samples still missing) until `count` succeed or `10 count` were made; samples are returned in attempt order,
/// so the result does not depend on the thread count. Errors with the last IK residual if none succeeds.
pub fn sample_manifold_parallel(
    chain: &Chain,
    target: &Pose,
    count: usize,
    seed: u64,
) -> Result<Vec<Vec<f64>>> {
    if count == 0 {
        return Err(NullspaceError::InvalidOption {
            name: "number of samples",
            value: 0.0,
            reason: "must be at least 1",
        });
    }
    // Converging seeds need about 11 steps on the LWR4 (mean over 148 of 200 random seeds, max < 50); failing
    // seeds would otherwise spend the whole budget, so the cap is 60.
    let opts = IkOptions {
        max_iterations: 60,
        ..IkOptions::default()
    };
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(count);
    let mut last = (f64::INFINITY, f64::INFINITY);
    let mut tried = 0;
    while out.len() < count && tried < 10 * count {
        // About 3 in 4 random seeds converge on the fixtures: ask for a third more than still missing.
        let batch = ((count - out.len()) * 4 / 3 + 1).min(10 * count - tried);
        let results: Vec<Result<Attempt>> = (tried..tried + batch)
            .into_par_iter()
            .map_init(
                || chain.new_data(),
                |data, i| {
                    let mut rng = attempt_seed(seed, i);
                    let mut q: Vec<f64> = chain
                        .lower_limits()
                        .iter()
                        .zip(chain.upper_limits())
                        .map(|(l, u)| {
                            let (l, u) =
                                (l.max(-std::f64::consts::PI), u.min(std::f64::consts::PI));
                            l + (u - l) * uniform(&mut rng)
                        })
                        .collect();
                    match solve_ik(chain, data, target, &mut q, &opts) {
                        Ok(_) => Ok(Ok(q)),
                        Err(vsa_kinematics::KinematicsError::IkFailed {
                            position_error,
                            rotation_error,
                            ..
                        }) => Ok(Err((position_error, rotation_error))),
                        Err(e) => Err(e.into()),
                    }
                },
            )
            .collect();
        tried += batch;
        for r in results {
            match r? {
                Ok(q) if out.len() < count => out.push(q),
                Ok(_) => {}
                Err(res) => last = res,
            }
        }
    }
    if out.is_empty() {
        return Err(NullspaceError::Unreachable {
            tries: tried,
            position_error: last.0,
            rotation_error: last.1,
        });
    }
    Ok(out)
}

/// Runs `method` from every start in parallel (rayon, one [`Evaluator`] per worker) and returns the results in
/// the order of `starts`. Each search is independent (it starts with a fresh global inner solve), so the
/// results are identical for any thread count.
pub fn search_from(
    chain: &Chain,
    task: &StiffnessTask,
    starts: &[Vec<f64>],
    method: SearchMethod,
    options: &LocalSearchOptions,
) -> Result<Vec<LocalSearchResult>> {
    search_from_with(chain, task, starts, method, options, SolveMethod::Global)
}

fn search_from_with(
    chain: &Chain,
    task: &StiffnessTask,
    starts: &[Vec<f64>],
    method: SearchMethod,
    options: &LocalSearchOptions,
    cold: SolveMethod,
) -> Result<Vec<LocalSearchResult>> {
    if starts.is_empty() {
        return Err(NullspaceError::InvalidOption {
            name: "number of representatives",
            value: 0.0,
            reason: "need at least one start",
        });
    }
    let options = LocalSearchOptions {
        warm: false,
        ..*options
    };
    // Validate once so that workers cannot fail on construction.
    Evaluator::new(chain, task)?;
    starts
        .par_iter()
        .map_init(
            || {
                Evaluator::new(chain, task).map(|mut e| {
                    e.set_cold_solve_method(cold);
                    e
                })
            },
            |eval, q0| match eval {
                Ok(e) => local_search(method, e, q0, &options),
                Err(err) => Err(err.clone()),
            },
        )
        .collect()
}

/// Samples and representatives of [`optimize`]: `(representatives, number of samples)`.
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
        let q = crate::search::start_on_pose(chain, &mut data, &task.pose, q0, &options.search)?;
        samples.push(q);
    }
    samples.extend(sample_manifold_parallel(
        chain,
        &task.pose,
        want,
        options.seed,
    )?);
    let idx = farthest_point_representatives(&samples, options.representatives)?;
    let count = samples.len();
    Ok((idx.into_iter().map(|i| samples[i].clone()).collect(), count))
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
    let n = reps.len();
    let mut searches = if options.screen_iterations == 0 {
        search_from(chain, task, &reps, options.method, &options.search)?
    } else {
        let screen = LocalSearchOptions {
            max_iterations: options.screen_iterations.min(options.search.max_iterations),
            ..options.search
        };
        let mut screened = search_from_with(
            chain,
            task,
            &reps,
            options.method,
            &screen,
            SolveMethod::Local,
        )?;
        let finalists = if options.finalists == 0 {
            (n / 10).max(4)
        } else {
            options.finalists
        }
        .min(n);
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| {
            screened[a]
                .objective
                .total_cmp(&screened[b].objective)
                .then(a.cmp(&b))
        });
        order.truncate(finalists);
        let starts: Vec<Vec<f64>> = order.iter().map(|&i| screened[i].q.clone()).collect();
        let finals = search_from(chain, task, &starts, options.method, &options.search)?;
        for (&i, mut r) in order.iter().zip(finals) {
            // Report the whole path from the representative.
            r.start_objective = screened[i].start_objective;
            r.iterations += screened[i].iterations;
            r.evaluations += screened[i].evaluations;
            screened[i] = r;
        }
        screened
    };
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
        best,
        solution,
        best_index,
        searches,
        representatives: reps,
        samples,
    })
}

/// `B(q)` (best bounded joint stiffness, global inner solve, posture fixed) at every posture of `path`, in
/// parallel; for the profiles along a self-motion sweep or a random walk (Fig. 3 and Fig. 5).
pub fn objective_along(chain: &Chain, task: &StiffnessTask, path: &[Vec<f64>]) -> Result<Vec<f64>> {
    Evaluator::new(chain, task)?;
    path.par_iter()
        .map_init(
            || Evaluator::new(chain, task),
            |eval, q| match eval {
                Ok(e) => {
                    e.reset_warm_start();
                    e.objective(q)
                }
                Err(err) => Err(err.clone()),
            },
        )
        .collect()
}

/// Indices of the strict local minima of a sampled profile (interior points below both neighbours; the ends
/// count when below their one neighbour), for marking Fig. 3.
pub fn local_minima(values: &[f64]) -> Vec<usize> {
    let n = values.len();
    (0..n)
        .filter(|&i| {
            let left = i == 0 || values[i] < values[i - 1];
            let right = i + 1 == n || values[i] < values[i + 1];
            n > 1 && left && right
        })
        .collect()
}

/// Best `B` versus the number of representatives (Fig. 4): the representatives of a pool of `samples`
/// manifold samples are taken in farthest-point order, so the first `N` of them are exactly the `N`
/// representatives of that pool; one local search runs from each of the first `max(ns)`, and the value for `N`
/// is the best of the first `N` searches. Returns `(N, best B)` for each requested `N` (in the order given).
pub fn best_versus_representatives(
    chain: &Chain,
    task: &StiffnessTask,
    ns: &[usize],
    samples: usize,
    method: SearchMethod,
    seed: u64,
    options: &LocalSearchOptions,
) -> Result<Vec<(usize, f64)>> {
    let max_n = ns.iter().copied().max().unwrap_or(0);
    if max_n == 0 || ns.contains(&0) {
        return Err(NullspaceError::InvalidOption {
            name: "representatives",
            value: 0.0,
            reason: "every N must be at least 1",
        });
    }
    let opts = OptimizeOptions {
        representatives: max_n,
        samples: samples.max(max_n),
        method,
        seed,
        search: *options,
        q0: None,
        ..OptimizeOptions::default()
    };
    let (reps, _) = representatives(chain, task, &opts)?;
    let searches = search_from(chain, task, &reps, method, options)?;
    Ok(ns
        .iter()
        .map(|&n| {
            let best = searches
                .iter()
                .take(n)
                .map(|r| r.objective)
                .fold(f64::INFINITY, f64::min);
            (n, best)
        })
        .collect())
}
