//! Self-motion manifold tools: the nullspace basis, nullspace steps with projection, random walks and the
//! 1-D sweep of a 7-DoF arm.

use nalgebra::DMatrix;
use vsa_kinematics::random::SplitMix64;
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

/// The orthonormal nullspace basis (n x (n - 6)) of the world-aligned spatial Jacobian, with its buffers
/// sized once: [`NullspaceBasis::compute`] allocates nothing after the first call at a posture of full rank.
#[derive(Debug)]
pub(crate) struct NullspaceBasis {
    svd: SvdWorkspace,
    jt: DMatrix<f64>,
    basis: DMatrix<f64>,
}

impl NullspaceBasis {
    /// Buffers for an `n`-joint chain.
    pub(crate) fn new(n: usize) -> Self {
        NullspaceBasis {
            svd: SvdWorkspace::new(6, n),
            jt: DMatrix::zeros(6, n),
            basis: DMatrix::zeros(n, n.saturating_sub(6)),
        }
    }

    /// The basis of the last [`NullspaceBasis::compute`].
    pub(crate) fn get(&self) -> &DMatrix<f64> {
        &self.basis
    }

    /// The basis at `q` (columns orthonormal; fewer than n - 6 at a singular posture).
    pub(crate) fn compute(
        &mut self,
        chain: &Chain,
        data: &mut KinematicsData,
        q: &[f64],
    ) -> Result<&DMatrix<f64>> {
        let j = compute_jacobian(chain, data, q, JacobianFrame::WorldAligned)?;
        TaskSpace::SPATIAL.select_jacobian(j, &mut self.jt);
        self.svd.decompose(&self.jt)?;
        self.svd
            .nullspace_into(RankTolerance::Relative(1e-9), &mut self.basis);
        Ok(&self.basis)
    }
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
    let mut basis = NullspaceBasis::new(chain.dof());
    let n = basis.compute(chain, &mut data, q)?;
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
    let mut rng = SplitMix64::new(options.seed ^ 0xA11C_E5EE_D000_0001);
    let mut out = vec![q0.to_vec()];
    let r = chain.dof().saturating_sub(6);
    if r == 0 {
        return Ok(out);
    }
    'walk: for _ in 0..steps {
        let q = out.last().cloned().unwrap_or_default();
        for _ in 0..10 {
            // Uniform random direction: normalised Gaussian vector (Box-Muller).
            let d: Vec<f64> = (0..r).map(|_| rng.normal()).collect();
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
    let mut basis = NullspaceBasis::new(7);
    let mut sides: Vec<Vec<Vec<f64>>> = Vec::new();
    for sign in [1.0, -1.0] {
        let mut side = Vec::new();
        let mut q = q0.to_vec();
        let n0 = basis.compute(chain, &mut data, &q)?;
        let mut prev: Vec<f64> = (0..7).map(|i| sign * n0[(i, 0)]).collect();
        for _ in 0..max_samples {
            let n = basis.compute(chain, &mut data, &q)?;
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
