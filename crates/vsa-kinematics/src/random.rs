//! Seeded random numbers for reproducible sampling: splitmix64, uniform and normal numbers, and uniform
//! postures inside the joint limits.
//!
//! Hand-written (a dozen lines) rather than the `rand` crates: results must be identical on every platform
//! and version, which a generator we own guarantees, and the library stays dependency-light. Not for
//! cryptography.
//!
//! ```
//! use vsa_kinematics::random::SplitMix64;
//! let mut rng = SplitMix64::new(42);
//! let u = rng.uniform();
//! assert!((0.0..1.0).contains(&u));
//! let mut again = SplitMix64::new(42);
//! assert_eq!(again.uniform(), u);
//! ```

use crate::error::{KinematicsError, Result};
use crate::model::Chain;

/// The splitmix64 generator (Steele, Lea, Flood 2014): a 64-bit state advanced by a constant and mixed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplitMix64 {
    /// The state; any value is a valid seed.
    pub state: u64,
}

impl SplitMix64 {
    /// A generator starting from `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in `[0, 1)` (53 random bits).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A uniform number in `[lo, hi)`, `lo + (hi - lo) * u`.
    pub fn uniform_in(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// A standard normal number (Box-Muller, cosine branch; two uniforms per call, the first floored at
    /// 1e-300 so that its logarithm is finite).
    pub fn normal(&mut self) -> f64 {
        let u1 = self.uniform().max(1e-300);
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// Fills `q` with a posture drawn uniformly inside the joint limits, each joint from
/// [`crate::JointLimits::sampling_range`] (the limits capped at `[-pi, pi]`, so `[-pi, pi]` for an unbounded
/// joint), one uniform number per joint in chain order. Errors if `q` has the wrong length.
///
/// ```
/// use vsa_kinematics::{ChainBuilder, JointLimits, Pose, random::{SplitMix64, uniform_configuration}};
/// let chain = ChainBuilder::new("c")
///     .revolute("a", Pose::identity(), nalgebra::Vector3::z(), JointLimits::new(-0.5, 0.5))
///     .continuous("b", Pose::identity(), nalgebra::Vector3::z())
///     .build()?;
/// let mut q = [0.0; 2];
/// uniform_configuration(&chain, &mut SplitMix64::new(1), &mut q)?;
/// assert!(q[0].abs() <= 0.5 && q[1].abs() <= std::f64::consts::PI);
/// # Ok::<(), vsa_kinematics::KinematicsError>(())
/// ```
pub fn uniform_configuration(chain: &Chain, rng: &mut SplitMix64, q: &mut [f64]) -> Result<()> {
    if q.len() != chain.dof() {
        return Err(KinematicsError::DimensionMismatch {
            what: "q",
            expected: chain.dof(),
            got: q.len(),
        });
    }
    for (x, joint) in q.iter_mut().zip(chain.joints()) {
        let (lo, hi) = joint.limits.sampling_range();
        *x = rng.uniform_in(lo, hi);
    }
    Ok(())
}
