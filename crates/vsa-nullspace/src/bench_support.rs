//! Helpers of the reproduction suite and the benchmarks (enabled by the `bench-support` feature; not part of
//! the stable API): the seeded random task set, `B` along a path, local minima of a sampled profile and the
//! best `B` versus the number of representatives (Fig. 3-5 of the reproduction).

use nalgebra::{Quaternion, Rotation3, UnitQuaternion};
use rayon::prelude::*;
use vsa_kinematics::Chain;
use vsa_kinematics::random::SplitMix64;
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};

use crate::error::{NullspaceError, Result};
use crate::evaluator::Evaluator;
use crate::optimize::{OptimizeOptions, SearchMethod, representatives, search_from};
use crate::task::{StiffnessFrame, StiffnessTask};

/// A seeded random task on `chain`, the benchmark set of the tests, benches and the method comparison: the
/// pose of a uniform random configuration inside the limits (capped at +-pi, joints 2 and 4 of the chain
/// kept 0.3 rad away from zero so that the pose is not at a stretched-arm singularity of a 7-DoF arm),
/// desired principal axes uniformly random (a random unit quaternion), translational eigenvalues
/// log-uniform in [300, 3000] N/m and rotational ones in [20, 200] Nm/rad, tool frame, the weights of
/// eq. (17) and bounds [10, 1e4] for every joint.
pub fn random_task(chain: &Chain, seed: u64) -> Result<StiffnessTask> {
    let mut rng = SplitMix64::new(seed ^ 0x7A5C_0000_0000_0017);
    let q: Vec<f64> = chain
        .lower_limits()
        .iter()
        .zip(chain.upper_limits())
        .enumerate()
        .map(|(i, (l, h))| {
            let (l, h) = (l.max(-std::f64::consts::PI), h.min(std::f64::consts::PI));
            let x = l + (h - l) * rng.uniform();
            if (i == 1 || i == 3) && x.abs() < 0.3 {
                if x < 0.0 {
                    (x - 0.3).max(l)
                } else {
                    (x + 0.3).min(h)
                }
            } else {
                x
            }
        })
        .collect();
    let mut data = chain.new_data();
    let pose = *vsa_kinematics::forward_kinematics(chain, &mut data, &q)?;
    let g: Vec<f64> = (0..4).map(|_| rng.normal()).collect();
    let axes: Rotation3<f64> =
        UnitQuaternion::from_quaternion(Quaternion::new(g[0], g[1], g[2], g[3]))
            .to_rotation_matrix();
    let mut logu = |lo: f64, hi: f64| (lo.ln() + (hi.ln() - lo.ln()) * rng.uniform()).exp();
    let lt = [
        logu(300.0, 3000.0),
        logu(300.0, 3000.0),
        logu(300.0, 3000.0),
    ];
    let lr = [logu(20.0, 200.0), logu(20.0, 200.0), logu(20.0, 200.0)];
    Ok(StiffnessTask {
        pose,
        stiffness: CartesianStiffness::from_principal_axes(&axes, lt, lr)?,
        frame: StiffnessFrame::Tool,
        weights: WeightMatrix::paper_eq17(),
        bounds: JointStiffnessBounds::uniform(chain.dof(), 10.0, 1e4)?,
    })
}

/// `B(q)` (best bounded joint stiffness, global inner solve, posture fixed) at every posture of `path`, in
/// parallel; for the profiles along a self-motion sweep or a random walk (Fig. 3 and Fig. 5).
pub fn objective_along(chain: &Chain, task: &StiffnessTask, path: &[Vec<f64>]) -> Result<Vec<f64>> {
    task.check(chain)?;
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
    method: &SearchMethod,
    seed: u64,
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
        method: *method,
        seed,
        q0: None,
        ..OptimizeOptions::default()
    };
    let (reps, _) = representatives(chain, task, &opts)?;
    let searches = search_from(chain, task, &reps, method)?;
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

/// The best known `B` per task stored for the fixture `urdf` (as written there, e.g.
/// `fixtures/robots/lwr4_on_base.urdf`) in `text`, the contents of `fixtures/reference/posture_best_known.json`
/// (written by the `best_known` example); empty if the file has no entry for it.
pub fn best_known_values(text: &str, urdf: &str) -> Vec<f64> {
    let Some(at) = text.find(&format!("\"urdf\": \"{urdf}\"")) else {
        return Vec::new();
    };
    let list = &text[at..];
    let key = "\"best_known\": [";
    let Some(open) = list.find(key).map(|i| i + key.len()) else {
        return Vec::new();
    };
    let close = open + list[open..].find(']').unwrap_or(0);
    list[open..close]
        .split(',')
        .filter_map(|x| x.trim().parse().ok())
        .collect()
}
