//! The nested finalists of the screened search: which representatives continue to convergence, so that the
//! finalists of a prefix of the representatives are among those of the whole.

use vsa_kinematics::Chain;
use vsa_stiffness::SolveMethod;

use super::{OptimizeOptions, search_with};
use crate::error::Result;
use crate::progress::Tracker;
use crate::report::LocalSearchResult;
use crate::task::StiffnessTask;

/// The finalists of [`OptimizeOptions::finalists`]: representative `i` is one if it is among the `f(m)` best
/// screened values (ties by index) of the first `m` representatives for some `m`. Returns them in
/// representative order.
pub(super) fn nested_finalists(screened: &[f64], per_prefix: usize) -> Vec<usize> {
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
pub(super) fn screened_searches(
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
