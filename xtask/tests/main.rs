//! The integration tests of `xtask` in one binary (one link): each file of `tests/` is a module.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod figures;

mod alias;
mod cargo;
mod features;
mod msrv;
mod reproduce;

#[path = "../../crates/vsa-kinematics/tests/common/every_file.rs"]
mod every_file;
