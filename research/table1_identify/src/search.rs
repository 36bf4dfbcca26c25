//! The global search over the scenario space: a seeded random screening of the unit box, then Nelder-Mead
//! (argmin) from the best screened points, in parallel (rayon), keeping the best distinct results.

use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::Result;
use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;

use super::distance::entry_errors;
use super::evaluate::{Effort, Outcome, Systems, run};
use super::maps::StiffnessMap;
use super::space::{DIM, decode};
use vsa_kinematics::random::SplitMix64;

/// What the search minimises: the root mean square of `ln(1 + e)` over the normalised entry errors `e`.
/// Near the paper (small `e`) it orders scenarios like [`super::distance::distance`]; far away it keeps one huge entry (a
/// coupling of 300 against 0.58) from flattening the landscape of the other nine.
pub fn search_distance(ours: &[[f64; 5]; 2]) -> f64 {
    let e = entry_errors(ours);
    (e.iter().map(|x| x.ln_1p().powi(2)).sum::<f64>() / e.len() as f64).sqrt()
}

/// Distance given to a scenario that cannot be evaluated (a pose out of reach, a singular posture).
const FAILED: f64 = 1e9;

/// Options of one search.
#[derive(Debug, Clone, Copy)]
pub struct SearchOptions {
    /// Random scenarios screened.
    pub screen: usize,
    /// Nelder-Mead runs, started from the best screened scenarios.
    pub starts: usize,
    /// Iteration cap of each Nelder-Mead run.
    pub iterations: u64,
    /// Edge of the initial simplex in box coordinates.
    pub simplex: f64,
    /// Posture-search effort inside the search.
    pub effort: Effort,
    /// Seed of the screening.
    pub seed: u64,
}

/// A scenario the search found.
#[derive(Debug, Clone)]
pub struct Found {
    /// Box coordinates (clamped into the box).
    pub x: Vec<f64>,
    /// Its search distance to the paper's Table I (at the search's effort).
    pub distance: f64,
    /// Distance evaluations the run took.
    pub evaluations: u64,
}

/// The objective of the search: the distance at box point `x`, plus a penalty outside the box.
pub struct Objective<'a> {
    /// Both robots.
    pub systems: &'a Systems,
    /// The stiffness map.
    pub map: StiffnessMap,
    /// Posture-search effort.
    pub effort: Effort,
    /// Evaluations so far (shared by the copies that a Nelder-Mead run takes).
    pub evaluations: &'a AtomicU64,
}

impl Objective<'_> {
    /// The outcome at box point `x` (clamped).
    pub fn outcome(&self, x: &[f64]) -> Result<Outcome> {
        run(self.systems, &decode(x), self.map, &self.effort)
    }

    /// The search distance ([`search_distance`]) at `x` with the penalty `10 |x - clamp(x)|^2` outside the
    /// box.
    pub fn value(&self, x: &[f64]) -> f64 {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        let outside: f64 = x.iter().map(|v| (v - v.clamp(0.0, 1.0)).powi(2)).sum();
        let d = match self.outcome(x) {
            Ok(o) => search_distance(&[o.dof7.row, o.dof10.row]),
            Err(_) => FAILED,
        };
        d + 10.0 * outside
    }
}

impl CostFunction for Objective<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> std::result::Result<f64, Error> {
        Ok(self.value(x))
    }
}

/// The screening, then Nelder-Mead from the `starts` best; results sorted by distance.
pub fn search(systems: &Systems, map: StiffnessMap, opts: &SearchOptions) -> Result<Vec<Found>> {
    let screening = AtomicU64::new(0);
    let objective = Objective {
        systems,
        map,
        effort: opts.effort,
        evaluations: &screening,
    };
    let points: Vec<Vec<f64>> = (0..opts.screen)
        .map(|i| {
            let mut rng =
                SplitMix64::new(opts.seed ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
            (0..DIM).map(|_| rng.uniform()).collect()
        })
        .collect();
    let mut screened: Vec<(f64, Vec<f64>)> = points
        .into_par_iter()
        .map(|x| (objective.value(&x), x))
        .collect();
    screened.sort_by(|a, b| a.0.total_cmp(&b.0));
    let runs: Vec<Result<Found>> = screened
        .into_iter()
        .take(opts.starts)
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|(_, x)| refine(&objective, x, opts))
        .collect();
    let mut found = runs.into_iter().collect::<Result<Vec<_>>>()?;
    found.sort_by(|a, b| a.distance.total_cmp(&b.distance));
    Ok(found)
}

/// One Nelder-Mead run from `x0` (simplex: `x0` and `x0 + simplex e_i`, stepping inwards at the box edge).
fn refine(objective: &Objective<'_>, x0: Vec<f64>, opts: &SearchOptions) -> Result<Found> {
    let mut simplex = vec![x0.clone()];
    for i in 0..DIM {
        let mut v = x0.clone();
        v[i] += if v[i] + opts.simplex <= 1.0 {
            opts.simplex
        } else {
            -opts.simplex
        };
        simplex.push(v);
    }
    let solver = NelderMead::new(simplex).with_sd_tolerance(1e-4)?;
    let evaluations = AtomicU64::new(0);
    let res = Executor::new(
        Objective {
            systems: objective.systems,
            map: objective.map,
            effort: objective.effort,
            evaluations: &evaluations,
        },
        solver,
    )
    .configure(|s| s.max_iters(opts.iterations))
    .run()?;
    let state = res.state();
    let x: Vec<f64> = state
        .get_best_param()
        .cloned()
        .unwrap_or(x0)
        .iter()
        .map(|v| v.clamp(0.0, 1.0))
        .collect();
    Ok(Found {
        distance: state.get_best_cost(),
        evaluations: evaluations.load(Ordering::Relaxed),
        x,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A few evaluations on the real fixtures: the distance is finite where the pose is reachable, a
    /// Nelder-Mead run never ends above its start, and the same inputs give the same distance.
    #[test]
    fn a_small_search_improves_on_its_start_and_is_deterministic() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let systems = Systems::load(&root).expect("fixtures load");
        let effort = Effort {
            dof7: 4,
            dof10: 6,
            seed: 1,
        };
        let count = AtomicU64::new(0);
        let objective = Objective {
            systems: &systems,
            map: StiffnessMap::PseudoinverseReported,
            effort,
            evaluations: &count,
        };
        let x0 = vec![0.5; DIM];
        let d0 = objective.value(&x0);
        assert!(d0.is_finite() && d0 < FAILED, "{d0}");
        assert_eq!(d0, objective.value(&x0));
        let opts = SearchOptions {
            screen: 0,
            starts: 1,
            iterations: 4,
            simplex: 0.15,
            effort,
            seed: 1,
        };
        let f = refine(&objective, x0, &opts).expect("runs");
        assert!(f.distance <= d0, "{} > {d0}", f.distance);
        assert!(f.evaluations > DIM as u64);
    }
}

#[cfg(test)]
mod distance_tests {
    use super::*;

    #[test]
    fn the_paper_is_at_search_distance_zero() {
        assert_eq!(search_distance(&crate::distance::PAPER), 0.0);
    }
}
