//! The integration tests of `vsa-kinematics` in one binary (one link): each file of `tests/` is a module.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

mod aba;
mod alloc;
mod derivatives;
mod dynamics;
mod errors;
mod fk;
mod ik;
mod reference;
mod svd;
mod task;
mod urdf;

#[path = "../../vsa-kinematics/tests/common/every_file.rs"]
mod every_file;
