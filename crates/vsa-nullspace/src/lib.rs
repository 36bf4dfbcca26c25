//! # vsa-nullspace (planned)
//!
//! The full problem of section IV of the paper: the posture on the self-motion manifold `f(q) = x_d` and the
//! joint stiffness that minimise `B(q) = ||K_C^best(q) - K_CD||_G`. This crate will own self-motion sampling
//! and walks, cluster representatives, the paper's finite-difference local search and an analytic one,
//! parallel over representatives with rayon, and a warm-started tracking mode. See issue 4; nothing is
//! implemented yet.
