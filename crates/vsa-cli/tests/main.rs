//! The integration tests of the `vsa` command, in one test binary: each module is one area, and
//! `common` has the helpers that run the command.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod atlas;
mod cli;
mod common;
mod docs_examples;
mod fronts;
mod info;
mod inputs;
mod messages;
mod optimize;
mod pipes;
mod postures;
mod view;

#[path = "../../vsa-kinematics/tests/common/every_file.rs"]
mod every_file;
