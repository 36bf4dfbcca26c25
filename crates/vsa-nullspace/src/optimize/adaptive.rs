//! The adaptive search of [`super::optimize`]: representatives in batches from a growing pool of manifold
//! samples (farthest-point order continued over the pool), each batch screened, the nested finalists of the
//! whole prefix searched to convergence, until the best `B` stalls or the cap is reached.

use vsa_kinematics::Chain;
use vsa_stiffness::SolveMethod;

use super::confidence::{Confidence, StopReason};
use super::{OptimizeOptions, nested_finalists, search_with, start_sample};
use crate::error::Result;
use crate::progress::Tracker;
use crate::report::LocalSearchResult;
use crate::sampling::Sampler;
use crate::task::StiffnessTask;

/// Farthest-point representatives over a pool that grows batch by batch.
struct Pool<'c> {
    sampler: Sampler<'c>,
    /// Samples drawn per batch (0: the whole pool was drawn at the start).
    per_batch: usize,
    pool: Vec<Vec<f64>>,
    /// Squared distance of every pool sample to the nearest chosen one.
    nearest: Vec<f64>,
}

fn dist2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum()
}

impl Pool<'_> {
    fn add(&mut self, samples: Vec<Vec<f64>>, chosen: &[Vec<f64>]) {
        for s in samples {
            let d = chosen
                .iter()
                .map(|c| dist2(c, &s))
                .fold(f64::INFINITY, f64::min);
            self.nearest.push(d);
            self.pool.push(s);
        }
    }

    /// Up to `count` more representatives, appended to `chosen` (the first one is the pool's first sample).
    fn next_batch(&mut self, count: usize, chosen: &mut Vec<Vec<f64>>) -> Result<()> {
        if self.per_batch > 0 {
            let more = self.sampler.more(self.per_batch)?;
            self.add(more, chosen);
        }
        for _ in 0..count {
            let (best, d) =
                self.nearest
                    .iter()
                    .enumerate()
                    .fold(
                        (0usize, -1.0f64),
                        |acc, (i, &d)| if d > acc.1 { (i, d) } else { acc },
                    );
            if d <= 0.0 {
                break;
            }
            let q = self.pool[best].clone();
            for (n, s) in self.nearest.iter_mut().zip(&self.pool) {
                *n = n.min(dist2(s, &q));
            }
            chosen.push(q);
        }
        Ok(())
    }
}

/// What the adaptive search ran.
pub(crate) struct AdaptiveRun {
    pub(crate) representatives: Vec<Vec<f64>>,
    pub(crate) searches: Vec<LocalSearchResult>,
    pub(crate) converged: Vec<usize>,
    /// The screened value of every representative (the ranking of the finalists).
    screened: Vec<f64>,
    pub(crate) samples: usize,
    pub(crate) stop: StopReason,
}

/// The adaptive search with batches of `batch` representatives, stopping when the best `B` improved by less
/// than [`Confidence::STALL`] (relative) over the last `patience` batches, or at
/// `options.representatives`.
pub(crate) fn adaptive(
    chain: &Chain,
    task: &StiffnessTask,
    options: &OptimizeOptions,
    (batch, patience, hits): (usize, usize, usize),
    tracker: &Tracker<'_>,
) -> Result<AdaptiveRun> {
    let cap = options.representatives;
    let mut sampler = Sampler::new(chain, &task.pose, options.seed, options.sample_space);
    let mut pool = start_sample(chain, task, options)?;
    let per_batch = if options.samples == 0 {
        2 * batch
    } else {
        pool.extend(sampler.more(options.samples.max(cap))?);
        0
    };
    let nearest = vec![f64::INFINITY; pool.len()];
    let mut pool = Pool {
        sampler,
        per_batch,
        pool,
        nearest,
    };
    let screen = options.method.capped(options.screen_iterations);
    let mut run = AdaptiveRun {
        representatives: Vec::new(),
        searches: Vec::new(),
        converged: Vec::new(),
        screened: Vec::new(),
        samples: 0,
        stop: StopReason::Cap,
    };
    let mut history: Vec<f64> = Vec::new();
    while run.representatives.len() < cap {
        let start = run.representatives.len();
        pool.next_batch(batch.min(cap - start), &mut run.representatives)?;
        let new = &run.representatives[start..];
        if new.is_empty() {
            break;
        }
        if options.screen_iterations == 0 {
            let full = search_with(
                chain,
                task,
                new,
                &options.method,
                SolveMethod::Global,
                tracker,
            )?;
            run.converged.extend(start..start + full.len());
            run.searches.extend(full);
        } else {
            let screened = search_with(chain, task, new, &screen, SolveMethod::Local, tracker)?;
            run.screened.extend(screened.iter().map(|r| r.objective));
            run.searches.extend(screened);
            finish_finalists(chain, task, options, &mut run, tracker)?;
        }
        let best = run
            .searches
            .iter()
            .map(|r| r.objective)
            .fold(f64::INFINITY, f64::min);
        history.push(best);
        if hits > 0 && best_hits(&run, best) >= hits {
            run.stop = StopReason::Confirmed;
            break;
        }
        let k = history.len();
        if k > patience && best >= history[k - 1 - patience] * (1.0 - Confidence::STALL) {
            run.stop = StopReason::Stalled;
            break;
        }
    }
    run.samples = pool.pool.len();
    Ok(run)
}

/// Converged searches of `run` that ended within [`Confidence::SAME_OPTIMUM`] of `best`.
fn best_hits(run: &AdaptiveRun, best: f64) -> usize {
    run.converged
        .iter()
        .filter(|&&i| Confidence::same_optimum(best, run.searches[i].objective))
        .count()
}

/// Runs the finalists of the current prefix that have not run yet to convergence (global inner solve).
fn finish_finalists(
    chain: &Chain,
    task: &StiffnessTask,
    options: &OptimizeOptions,
    run: &mut AdaptiveRun,
    tracker: &Tracker<'_>,
) -> Result<()> {
    let todo: Vec<usize> = nested_finalists(&run.screened, options.finalists)
        .into_iter()
        .filter(|i| !run.converged.contains(i))
        .collect();
    let starts: Vec<Vec<f64>> = todo.iter().map(|&i| run.searches[i].q.clone()).collect();
    if starts.is_empty() {
        return Ok(());
    }
    let global = SolveMethod::Global;
    let finals = search_with(chain, task, &starts, &options.method, global, tracker)?;
    for (&i, mut r) in todo.iter().zip(finals) {
        let s = &run.searches[i];
        // Report the whole path from the representative.
        r.start_objective = s.start_objective;
        r.iterations += s.iterations;
        r.evaluations += s.evaluations;
        run.searches[i] = r;
    }
    run.converged.extend(todo);
    run.converged.sort_unstable();
    Ok(())
}
