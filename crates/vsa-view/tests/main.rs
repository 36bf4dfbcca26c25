//! The integration tests of `vsa-view` in one binary (one link): each file of `tests/` is a module.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

mod browser;
mod meshes;
mod page;
mod scene;

#[path = "../../vsa-kinematics/tests/common/every_file.rs"]
mod every_file;
