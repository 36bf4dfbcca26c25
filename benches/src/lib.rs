//! Helpers for the criterion benchmarks in `benches/`: a hand-specialised LWR4 kinematics routine that the
//! model-agnostic URDF path is compared against (see `docs/PERFORMANCE.md`).

pub mod chains;
pub mod specialised;
