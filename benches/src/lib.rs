//! Criterion benchmarks live in `benches/`; this library only holds shared bench helpers.
pub mod specialised;
