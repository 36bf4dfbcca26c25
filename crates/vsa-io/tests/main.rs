//! The integration tests of vsa-io, in one test binary: the documents and the task file.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod commands;
mod documents;
mod task_file;

#[path = "../../vsa-kinematics/tests/common/every_file.rs"]
mod every_file;
