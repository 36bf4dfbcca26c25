//! The crate's seeded streams, on the workspace's one generator ([`vsa_kinematics::random::SplitMix64`]):
//! every sample is a fixed function of the seed on every platform and thread count.

use vsa_kinematics::random::SplitMix64;

/// An independent stream for item `i` of a parallel batch seeded by `seed` (`salt` separates uses).
pub(crate) fn stream(seed: u64, salt: u64, i: usize) -> SplitMix64 {
    let mut s = SplitMix64::new(seed ^ salt ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    // Decorrelate neighbouring indices.
    let _ = s.uniform();
    s
}
