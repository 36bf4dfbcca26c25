//! The integration tests of `vsa-nullspace` in one binary (one link): each file of `tests/` is a module.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod alloc;
mod heldout;
mod nullspace;
mod search;

#[path = "../../vsa-kinematics/tests/common/every_file.rs"]
mod every_file;
