//! Reachability first: a cheap IK probe of every point of a block, so that a pose clearly out of reach is
//! declared unreachable after a few IK attempts instead of the whole manifold sampling of its search (which
//! gives up only after ten attempts per sample wanted: 200 for `N = 10`, about four times the cost of a
//! reachable pose).

use rayon::prelude::*;
use vsa_kinematics::{Chain, IkOptions, KinematicsError, Pose, solve_ik};
use vsa_nullspace::{NullspaceError, OptimizeOptions, sample_manifold_in};

use crate::continuation::{Item, nearest};
use crate::point::Unreached;

/// How a point is found unreachable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reachability {
    /// Only by its own search: a pose is unreachable when the manifold sampling of
    /// [`vsa_nullspace::optimize`] finds no IK solution (ten attempts per sample wanted).
    Search,
    /// Every point of a block is first probed with [`vsa_nullspace::sample_manifold_in`] for one sample (at
    /// most ten IK attempts from the search's seeded random postures). A point whose probe fails with a
    /// position residual of at least `residual` (m) is then tried by IK from the probe postures of the
    /// [`SEEDS`] nearest probed-reachable points of its block (none when its neighbours are out of reach
    /// too; with [`crate::Continuation::Off`] a block is one point, so the residual alone decides); if that
    /// fails as well, it is unreachable without a search. Every other point runs its search, so a pose near
    /// the edge of the workspace (a small residual) gets the whole sampling.
    Probe {
        /// Smallest position residual (m) of a failed probe that allows the early verdict.
        residual: f64,
    },
}

impl Default for Reachability {
    /// [`Reachability::Probe`] with a residual of 1 cm.
    fn default() -> Self {
        Reachability::Probe { residual: 0.01 }
    }
}

/// Reached neighbours whose probe postures seed the IK of a point whose own probe failed.
pub const SEEDS: usize = 3;

/// IK options of the probe seeded from a neighbour: those of the manifold sampling (60 iterations).
fn seeded_ik() -> IkOptions {
    IkOptions {
        max_iterations: 60,
        ..IkOptions::default()
    }
}

/// What the probe of a point found.
#[derive(Debug, Clone)]
enum Probe {
    /// An IK solution of the pose within the limits.
    Reached(Vec<f64>),
    /// No attempt converged.
    Missed(Unreached),
}

/// The probe of one point (errors other than reachability are left to the point's search, which reports
/// them with the point's index).
fn probe(chain: &Chain, pose: &Pose, options: &OptimizeOptions) -> Option<Probe> {
    match sample_manifold_in(chain, pose, 1, options.seed, options.sample_space) {
        Ok(mut s) => s.pop().map(Probe::Reached),
        Err(NullspaceError::Unreachable {
            tries,
            position_error,
            rotation_error,
        }) => Some(Probe::Missed(Unreached {
            tries,
            position_error,
            rotation_error,
        })),
        Err(_) => None,
    }
}

/// IK of `pose` from each seed in turn: `None` if one converges, else the residual of the last.
fn seeded(chain: &Chain, pose: &Pose, seeds: &[&[f64]], mut miss: Unreached) -> Option<Unreached> {
    let mut data = chain.new_data();
    let opts = seeded_ik();
    for seed in seeds {
        let mut q = seed.to_vec();
        miss.tries += 1;
        match solve_ik(chain, &mut data, pose, &mut q, &opts) {
            Err(KinematicsError::IkFailed {
                position_error,
                rotation_error,
                ..
            }) => {
                miss.position_error = position_error;
                miss.rotation_error = rotation_error;
            }
            _ => return None,
        }
    }
    Some(miss)
}

/// The early verdicts of a block: `Some` for a point found unreachable without a search (its residual), `None`
/// for a point that runs its search.
pub(crate) fn early_unreachable(
    chain: &Chain,
    items: &[Item],
    options: &OptimizeOptions,
    reachability: Reachability,
) -> Vec<Option<Unreached>> {
    let Reachability::Probe { residual } = reachability else {
        return vec![None; items.len()];
    };
    let probes: Vec<Option<Probe>> = items
        .par_iter()
        .map(|it| probe(chain, &it.task.pose, options))
        .collect();
    let reached: Vec<usize> = (0..items.len())
        .filter(|&i| matches!(probes[i], Some(Probe::Reached(_))))
        .collect();
    (0..items.len())
        .into_par_iter()
        .map(|j| {
            let Some(Probe::Missed(miss)) = probes[j] else {
                return None;
            };
            if miss.position_error.is_nan() || miss.position_error < residual {
                return None;
            }
            let seeds: Vec<&[f64]> = nearest(items, j, &reached, SEEDS)
                .into_iter()
                .filter_map(|n| match &probes[n] {
                    Some(Probe::Reached(q)) => Some(q.as_slice()),
                    _ => None,
                })
                .collect();
            seeded(chain, &items[j].task.pose, &seeds, miss)
        })
        .collect()
}
