//! The integration tests of `vsa-stiffness` in one binary (one link): each file of `tests/` is a module.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod alloc;
mod finger_dof;
mod global;
mod maps;
mod measures;
mod reference;
mod solve;
mod tracking;

#[path = "../../vsa-kinematics/tests/common/every_file.rs"]
mod every_file;
