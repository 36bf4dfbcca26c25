//! Continuation inside a block: every point is also searched from the converged postures of its nearest
//! neighbours in the block (a forward sweep over earlier points, then a backward sweep over later ones),
//! so a better local minimum found at one point spreads to the points around it.

use vsa_kinematics::{Chain, Pose};
use vsa_nullspace::{Confidence, Evaluator, SearchMethod, StiffnessTask, search_from};

use crate::own::{Candidate, PointState, converged};
use crate::point::{Origin, PointOutcome, PointSolution};

/// One point of a computation: its task (with the tool pose), `||K_CD||_G` and its group (continuation never
/// crosses groups).
#[derive(Debug, Clone)]
pub(crate) struct Item {
    pub task: StiffnessTask,
    pub scale: f64,
    pub group: usize,
}

/// Distance between two tool poses for the choice of neighbours: position distance (m) plus rotation angle
/// (rad) times 1 m.
fn distance(a: &Pose, b: &Pose) -> f64 {
    let dp = (a.translation.vector - b.translation.vector).norm();
    let dr = (a.rotation.inverse() * b.rotation).angle();
    dp + dr
}

/// The relative objective of a state (infinite without a posture).
fn relative(state: &PointState, item: &Item) -> f64 {
    state
        .best
        .as_ref()
        .map_or(f64::INFINITY, |c| c.objective / item.scale)
}

/// The `count` nearest of `among` to point `j` (ties by index).
pub(crate) fn nearest(items: &[Item], j: usize, among: &[usize], count: usize) -> Vec<usize> {
    let mut d: Vec<(f64, usize)> = among
        .iter()
        .map(|&i| (distance(&items[j].task.pose, &items[i].task.pose), i))
        .collect();
    d.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    d.into_iter().take(count).map(|(_, i)| i).collect()
}

/// A neighbour is tried when its relative objective is below the point's own by more than this (relative):
/// well under the 1e-6 to which an atlas of a translation-invariant system is flat, well above rounding.
pub(crate) const IMPROVEMENT: f64 = 1e-7;

/// Searches point `j` from the best posture of point `n` when that is better (relative, by more than
/// [`IMPROVEMENT`]) than `j`'s own; keeps the result if it lowers `j`'s `B`. A start that cannot be
/// projected onto `j`'s pose is skipped.
fn try_neighbour(
    chain: &Chain,
    items: &[Item],
    states: &mut [PointState],
    (j, n): (usize, usize),
    method: &SearchMethod,
) {
    let (rel_n, rel_j) = (
        relative(&states[n], &items[n]),
        relative(&states[j], &items[j]),
    );
    if rel_n >= rel_j * (1.0 - IMPROVEMENT) {
        return;
    }
    let Some((start, k)) = states[n].best.as_ref().map(|c| (c.q.clone(), c.k.clone())) else {
        return;
    };
    let Some(r) = neighbour_search(chain, &items[j].task, (&start, &k), method) else {
        return;
    };
    let r = &r;
    let s = &mut states[j];
    if converged(r) {
        s.converged.push(r.objective);
    }
    if s.best.as_ref().is_none_or(|c| r.objective < c.objective) {
        s.best = Some(Candidate::from_search(
            r,
            Origin::Neighbour {
                offset: n as isize - j as isize,
            },
        ));
    }
}

/// The search of a point from a neighbour's converged posture and stiffness `(q, k)`: the analytic search
/// with its inner stiffness solve warm-started from `k` (the neighbour's branch of the inner problem, a few
/// centimetres away; [`outcome`] gives the final best the global solve), or `method` from `q` as
/// [`search_from`] runs it.
fn neighbour_search(
    chain: &Chain,
    task: &StiffnessTask,
    (q, k): (&[f64], &[f64]),
    method: &SearchMethod,
) -> Option<vsa_nullspace::LocalSearchResult> {
    if let SearchMethod::Analytic(o) = method {
        let mut eval = Evaluator::new(chain, task).ok()?;
        eval.set_warm_stiffness(k).ok()?;
        let opts = vsa_nullspace::AnalyticSearchOptions {
            stiffness_start: vsa_nullspace::StiffnessStart::Warm,
            ..*o
        };
        return vsa_nullspace::local_search_analytic(&mut eval, q, &opts).ok();
    }
    search_from(chain, task, &[q.to_vec()], method).ok()?.pop()
}

/// The forward and the backward sweep over one block (`states[i]` belongs to `items[i]`), each point trying its `neighbours` nearest earlier (then later) points.
pub(crate) fn sweep(
    chain: &Chain,
    items: &[Item],
    states: &mut [PointState],
    neighbours: usize,
    method: &SearchMethod,
) {
    let len = items.len();
    for j in 0..len {
        let earlier: Vec<usize> = (0..j).filter(|&i| states[i].best.is_some()).collect();
        for n in nearest(items, j, &earlier, neighbours) {
            try_neighbour(chain, items, states, (j, n), method);
        }
    }
    for j in (0..len).rev() {
        let later: Vec<usize> = (j + 1..len).filter(|&i| states[i].best.is_some()).collect();
        for n in nearest(items, j, &later, neighbours) {
            try_neighbour(chain, items, states, (j, n), method);
        }
    }
}

/// Distinct values (groups more than [`Confidence::TOLERANCE`] relative apart) and the range of `values`.
fn minima_and_range(values: &mut [f64]) -> (usize, f64) {
    values.sort_by(f64::total_cmp);
    let same = |a: f64, c: f64| (c - a).abs() <= Confidence::TOLERANCE * a.abs().max(c.abs());
    let distinct =
        values.windows(2).filter(|w| !same(w[0], w[1])).count() + usize::from(!values.is_empty());
    let range = match (values.first(), values.last()) {
        (Some(a), Some(b)) => b - a,
        _ => 0.0,
    };
    (distinct, range)
}

/// The outcome of a point from its final state. A posture that came from a neighbour gets the final global
/// inner solve that [`vsa_nullspace::optimize`] gives its own best (the better stiffness is kept).
pub(crate) fn outcome(chain: &Chain, item: &Item, state: PointState) -> PointOutcome {
    let Some(mut best) = state.best else {
        return PointOutcome::Unreachable(state.unreached);
    };
    if matches!(best.origin, Origin::Neighbour { .. })
        && let Ok(sol) = Evaluator::new(chain, &item.task).and_then(|mut e| e.solve_full(&best.q))
        && sol.objective < best.objective
    {
        best.objective = sol.objective;
        best.k = sol.k;
        best.errors = sol.errors;
    }
    let mut values = state.converged;
    let converged_searches = values.len();
    values.push(best.objective);
    let (minima, range) = minima_and_range(&mut values);
    PointOutcome::Reachable(PointSolution {
        relative_objective: best.objective / item.scale,
        objective: best.objective,
        q: best.q,
        k: best.k,
        errors: best.errors,
        position_error: best.position_error,
        rotation_error: best.rotation_error,
        minima,
        spread: range / item.scale,
        converged_searches,
        origin: best.origin,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minima_group_close_values() {
        let mut v = vec![1.0, 2.0, 1.0 + 1e-6, 2.0 * (1.0 + 1e-5), 3.0];
        let (m, r) = minima_and_range(&mut v);
        assert_eq!(m, 3);
        assert!((r - 2.0).abs() < 1e-12);
        assert_eq!(minima_and_range(&mut []), (0, 0.0));
    }
}
