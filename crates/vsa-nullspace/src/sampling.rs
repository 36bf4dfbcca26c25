//! Samples of the self-motion manifold (IK from seeded random postures, in parallel) and their reduction to
//! representatives by farthest-point sampling.

use rayon::prelude::*;
use vsa_kinematics::{Chain, IkOptions, KinematicsError, Pose, solve_ik};

use crate::error::{NullspaceError, Result};
use crate::planar_base::{PlanarBase, SampleSpace};
use crate::rng::stream;

/// Salt of the IK attempt streams.
const ATTEMPT_SALT: u64 = 0x5A3F_1E55_0000_0042;

/// One IK attempt: the converged configuration or the residual (position, rotation).
type Attempt = std::result::Result<Vec<f64>, (f64, f64)>;

/// The IK attempt `i` of `seed`: a uniform random posture inside the limits (capped at +-pi), its planar
/// base placed if `base` is given, moved onto `target`.
fn attempt(
    chain: &Chain,
    data: &mut vsa_kinematics::KinematicsData,
    target: &Pose,
    (seed, i): (u64, usize),
    base: Option<&PlanarBase>,
    opts: &IkOptions,
) -> Result<Attempt> {
    let mut rng = stream(seed, ATTEMPT_SALT, i);
    let mut q = vec![0.0; chain.dof()];
    vsa_kinematics::random::uniform_configuration(chain, &mut rng, &mut q)?;
    if let Some(b) = base {
        b.place(chain, data, target, &mut q)?;
    }
    match solve_ik(chain, data, target, &mut q, opts) {
        Ok(_) => Ok(Ok(q)),
        Err(KinematicsError::IkFailed {
            position_error,
            rotation_error,
            ..
        }) => Ok(Err((position_error, rotation_error))),
        Err(e) => Err(e.into()),
    }
}

/// `count` samples of the self-motion manifold of `target`: attempt `i` starts IK from a uniform random
/// configuration inside the joint limits (capped at +-pi) seeded by `(seed, i)`. Attempts run in parallel
/// batches (a third more than the samples still missing) until `count` succeed or `10 count` were made;
/// samples are returned in attempt order, so the result does not depend on the thread count, and the samples
/// of a smaller `count` are a prefix of those of a larger one. Errors with the last IK residual if none
/// succeeds.
pub fn sample_manifold(
    chain: &Chain,
    target: &Pose,
    count: usize,
    seed: u64,
) -> Result<Vec<Vec<f64>>> {
    sample_manifold_in(chain, target, count, seed, SampleSpace::Joints)
}

/// [`sample_manifold`] with the IK starts drawn in `space` (with [`SampleSpace::Joints`] it is
/// [`sample_manifold`]); the same prefix and thread-count properties hold.
pub fn sample_manifold_in(
    chain: &Chain,
    target: &Pose,
    count: usize,
    seed: u64,
    space: SampleSpace,
) -> Result<Vec<Vec<f64>>> {
    if count == 0 {
        return Err(NullspaceError::InvalidOption {
            name: "number of samples",
            value: 0.0,
            reason: "must be at least 1",
        });
    }
    Sampler::new(chain, target, seed, space).more(count)
}

/// A continuing [`sample_manifold_in`]: each call of [`Sampler::more`] goes on with the attempts after the
/// last sample returned, so consecutive calls return the samples one call for their total would (as long as
/// fewer than one in ten attempts fails per call, the attempt cap of a call).
pub(crate) struct Sampler<'c> {
    chain: &'c Chain,
    target: Pose,
    seed: u64,
    base: Option<PlanarBase>,
    next: usize,
}

impl<'c> Sampler<'c> {
    /// A sampler of the manifold of `target` from attempt 0.
    pub(crate) fn new(chain: &'c Chain, target: &Pose, seed: u64, space: SampleSpace) -> Self {
        let base = match space {
            SampleSpace::Joints => None,
            #[cfg(feature = "bench-support")]
            SampleSpace::Arm => PlanarBase::detect(chain),
        };
        Sampler {
            chain,
            target: *target,
            seed,
            base,
            next: 0,
        }
    }

    /// The next `count` samples (fewer if the attempt cap of `10 count` is reached; an error if none).
    pub(crate) fn more(&mut self, count: usize) -> Result<Vec<Vec<f64>>> {
        // Converging seeds need about 11 steps on the LWR4 (mean over 148 of 200 random seeds, max < 50);
        // failing seeds would otherwise spend the whole budget, so the cap is 60.
        let opts = IkOptions {
            max_iterations: 60,
            ..IkOptions::default()
        };
        let (chain, target, seed, base) = (self.chain, &self.target, self.seed, self.base.as_ref());
        let mut out: Vec<Vec<f64>> = Vec::with_capacity(count);
        let mut last = (f64::INFINITY, f64::INFINITY);
        let (start, mut tried) = (self.next, 0);
        while out.len() < count && tried < 10 * count {
            // About 3 in 4 random seeds converge on the fixtures: ask for a third more than still missing.
            let batch = ((count - out.len()) * 4 / 3 + 1).min(10 * count - tried);
            let first = start + tried;
            let results: Vec<Result<Attempt>> = (first..first + batch)
                .into_par_iter()
                .map_init(
                    || chain.new_data(),
                    |data, i| attempt(chain, data, target, (seed, i), base, &opts),
                )
                .collect();
            tried += batch;
            for (i, r) in (first..).zip(results) {
                match r? {
                    Ok(q) if out.len() < count => {
                        out.push(q);
                        self.next = i + 1;
                    }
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
        if out.len() < count {
            self.next = start + tried;
        }
        Ok(out)
    }
}

/// Reduces `samples` to `count` representatives by farthest-point sampling in joint space (deterministic:
/// starts from the first sample, then repeatedly takes the sample farthest from those chosen; ties by index).
/// Returns indices into `samples`; the first `m` of them are the `m` representatives of the same samples.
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
