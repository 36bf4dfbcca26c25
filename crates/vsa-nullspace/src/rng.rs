//! The crate's deterministic random numbers: splitmix64 uniforms, Box-Muller normals and uniform postures
//! inside the joint limits. Hand-written (a dozen lines) so that every sample is a fixed function of the seed
//! on every platform and thread count, without a `rand` dependency in a numerical library.

use vsa_kinematics::Chain;

/// splitmix64 uniform numbers in [0, 1).
pub(crate) fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

/// A standard normal number (Box-Muller, cosine branch).
pub(crate) fn normal(state: &mut u64) -> f64 {
    let (a, b) = (uniform(state).max(1e-300), uniform(state));
    (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
}

/// An independent stream for item `i` of a parallel batch seeded by `seed` (`salt` separates uses).
pub(crate) fn stream(seed: u64, salt: u64, i: usize) -> u64 {
    let mut s = seed ^ salt ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    // Decorrelate neighbouring indices.
    let _ = uniform(&mut s);
    s
}

/// A uniform posture inside the joint limits, each range capped at +-pi, written into `q` (length n).
pub(crate) fn uniform_in_limits(chain: &Chain, state: &mut u64, q: &mut [f64]) {
    for (x, (l, u)) in q
        .iter_mut()
        .zip(chain.lower_limits().iter().zip(chain.upper_limits()))
    {
        let (l, u) = (l.max(-std::f64::consts::PI), u.min(std::f64::consts::PI));
        *x = l + (u - l) * uniform(state);
    }
}
