//! Build-time only: this crate has no code. Its manifest asks for the union of the dependency features that
//! `cargo test --workspace` enables, so that `cargo build -p vsa-cli` and `maturin develop` reuse the crates
//! that the test build compiled instead of compiling them again with other features (see its `Cargo.toml`).
