//! Self-motion manifold tools: nullspace steps with projection, random walks, the 1-D sweep of a 7-DoF arm,
//! sampling by IK and farthest-point representatives.

use nalgebra::DMatrix;
use vsa_kinematics::{
    Chain, IkOptions, JacobianFrame, KinematicsData, Pose, RankTolerance, SvdWorkspace, TaskSpace,
    compute_jacobian, project_to_pose,
};

use crate::error::{NullspaceError, Result};

/// Options of the self-motion tools, with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelfMotionOptions {
    /// Step length in joint space (rad, default 0.05).
    pub step: f64,
    /// Seed of random choices (default 0).
    pub seed: u64,
    /// Options of the projection back onto the pose (default: [`IkOptions::projection`]).
    pub projection: IkOptions,
}

impl Default for SelfMotionOptions {
    fn default() -> Self {
        SelfMotionOptions {
            step: 0.05,
            seed: 0,
            projection: IkOptions::projection(),
        }
    }
}

/// splitmix64 uniform numbers in [0, 1).
pub(crate) fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

/// An orthonormal nullspace basis (n x (n - 6)) of the spatial Jacobian at `q`.
pub(crate) fn nullspace_basis(
    chain: &Chain,
    data: &mut KinematicsData,
    svd: &mut SvdWorkspace,
    q: &[f64],
) -> Result<DMatrix<f64>> {
    let j = compute_jacobian(chain, data, q, JacobianFrame::WorldAligned)?;
    let jt = TaskSpace::SPATIAL.jacobian(j);
    svd.decompose(&jt)?;
    Ok(svd.nullspace(RankTolerance::Relative(1e-9)))
}

/// One step `q + step * N d` along the nullspace direction `d` (coordinates in the orthonormal basis `N` at
/// `q`, normalised), projected back onto `f(q) = target` within the joint limits. Returns the new
/// configuration; `q` is unchanged on error.
pub fn nullspace_step(
    chain: &Chain,
    target: &Pose,
    q: &[f64],
    direction: &[f64],
    options: &SelfMotionOptions,
) -> Result<Vec<f64>> {
    let mut data = chain.new_data();
    let mut svd = SvdWorkspace::new(6, chain.dof());
    let n = nullspace_basis(chain, &mut data, &mut svd, q)?;
    if direction.len() != n.ncols() {
        return Err(NullspaceError::InvalidOption {
            name: "direction (one entry per nullspace dimension)",
            value: direction.len() as f64,
            reason: "length must equal n - 6 at this posture",
        });
    }
    let norm = direction.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !(norm > 0.0 && norm.is_finite()) {
        return Err(NullspaceError::InvalidOption {
            name: "direction",
            value: norm,
            reason: "must be a non-zero finite vector",
        });
    }
    let mut qn: Vec<f64> = q.to_vec();
    for (i, x) in qn.iter_mut().enumerate() {
        for (c, d) in direction.iter().enumerate() {
            *x += options.step * n[(i, c)] * d / norm;
        }
    }
    chain.clamp_to_limits(&mut qn)?;
    project_to_pose(chain, &mut data, target, &mut qn, &options.projection)?;
    Ok(qn)
}

/// A seeded random walk of `steps` steps through the self-motion manifold from `q0`: each step goes along a
/// random unit direction of the nullspace and is projected back. Steps whose projection fails are retried with
/// another direction (up to 10 times) and the walk stops early if none succeeds. Returns the visited
/// configurations, `q0` first.
pub fn random_walk(
    chain: &Chain,
    target: &Pose,
    q0: &[f64],
    steps: usize,
    options: &SelfMotionOptions,
) -> Result<Vec<Vec<f64>>> {
    let mut rng = options.seed ^ 0xA11C_E5EE_D000_0001;
    let mut out = vec![q0.to_vec()];
    let r = chain.dof().saturating_sub(6);
    if r == 0 {
        return Ok(out);
    }
    'walk: for _ in 0..steps {
        let q = out.last().cloned().unwrap_or_default();
        for _ in 0..10 {
            // Uniform random direction: normalised Gaussian vector (Box-Muller).
            let d: Vec<f64> = (0..r)
                .map(|_| {
                    let (u1, u2) = (uniform(&mut rng).max(1e-300), uniform(&mut rng));
                    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
                })
                .collect();
            if let Ok(qn) = nullspace_step(chain, target, &q, &d, options) {
                out.push(qn);
                continue 'walk;
            }
        }
        break;
    }
    Ok(out)
}

/// Equally spaced samples (arc length `options.step` in joint space) of the 1-D self-motion of a 7-DoF arm
/// through `q0`, in both directions, until the manifold closes on itself, a joint limit is reached or
/// `max_samples` are taken on each side. Returns the samples ordered along the manifold and the index of `q0`.
/// Each step keeps the orientation of the previous one (the nullspace vector's sign is arbitrary).
pub fn self_motion_sweep(
    chain: &Chain,
    target: &Pose,
    q0: &[f64],
    max_samples: usize,
    options: &SelfMotionOptions,
) -> Result<(Vec<Vec<f64>>, usize)> {
    if chain.dof() != 7 {
        return Err(NullspaceError::InvalidOption {
            name: "chain DoF for the self-motion sweep",
            value: chain.dof() as f64,
            reason: "the sweep parametrises a 1-D self-motion: it needs exactly 7 joints",
        });
    }
    let mut data = chain.new_data();
    let mut svd = SvdWorkspace::new(6, 7);
    let mut sides: Vec<Vec<Vec<f64>>> = Vec::new();
    for sign in [1.0, -1.0] {
        let mut side = Vec::new();
        let mut q = q0.to_vec();
        let n0 = nullspace_basis(chain, &mut data, &mut svd, &q)?;
        let mut prev: Vec<f64> = (0..7).map(|i| sign * n0[(i, 0)]).collect();
        for _ in 0..max_samples {
            let n = nullspace_basis(chain, &mut data, &mut svd, &q)?;
            if n.ncols() != 1 {
                break;
            }
            let mut d: Vec<f64> = (0..7).map(|i| n[(i, 0)]).collect();
            let dot: f64 = d.iter().zip(&prev).map(|(a, b)| a * b).sum();
            if dot < 0.0 {
                d.iter_mut().for_each(|x| *x = -*x);
            }
            let mut qn: Vec<f64> = q
                .iter()
                .zip(&d)
                .map(|(a, b)| a + options.step * b)
                .collect();
            if !chain.within_limits(&qn)? {
                break;
            }
            if project_to_pose(chain, &mut data, target, &mut qn, &options.projection).is_err()
                || !chain.within_limits(&qn)?
            {
                break;
            }
            // Closed loop: back near the start after having left it.
            let dist0: f64 = qn
                .iter()
                .zip(q0)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            prev = d;
            q = qn.clone();
            side.push(qn);
            if side.len() > 3 && dist0 < 0.5 * options.step {
                break;
            }
        }
        sides.push(side);
    }
    let mut back = sides.remove(1);
    back.reverse();
    let index = back.len();
    let mut all = back;
    all.push(q0.to_vec());
    all.extend(sides.remove(0));
    Ok((all, index))
}

/// `count` samples of the self-motion manifold: seeded uniform random configurations inside the joint limits
/// (capped at +-pi) projected onto the pose by IK; seeds whose IK fails are skipped (up to `10 * count`
/// attempts). Errors if none succeeds. The same as [`crate::sample_manifold_parallel`] (which draws the IK
/// attempts in parallel; the result does not depend on the thread count).
pub fn sample_manifold(
    chain: &Chain,
    target: &Pose,
    count: usize,
    seed: u64,
) -> Result<Vec<Vec<f64>>> {
    crate::optimize::sample_manifold_parallel(chain, target, count, seed)
}

/// Reduces `samples` to `count` representatives by farthest-point sampling in joint space (deterministic:
/// starts from the first sample, then repeatedly takes the sample farthest from those chosen; ties by index).
/// Returns indices into `samples`.
pub fn farthest_point_representatives(samples: &[Vec<f64>], count: usize) -> Result<Vec<usize>> {
    if count == 0 || samples.is_empty() {
        return Err(NullspaceError::InvalidOption {
            name: "number of representatives",
            value: count as f64,
            reason: "need at least one representative and one sample",
        });
    }
    let dist = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>();
    let mut chosen = vec![0usize];
    let mut nearest: Vec<f64> = samples.iter().map(|s| dist(s, &samples[0])).collect();
    while chosen.len() < count.min(samples.len()) {
        let (best, _) = nearest
            .iter()
            .enumerate()
            .fold(
                (0usize, -1.0f64),
                |acc, (i, &d)| if d > acc.1 { (i, d) } else { acc },
            );
        if nearest[best] <= 0.0 {
            break;
        }
        chosen.push(best);
        for (i, s) in samples.iter().enumerate() {
            nearest[i] = nearest[i].min(dist(s, &samples[best]));
        }
    }
    Ok(chosen)
}
