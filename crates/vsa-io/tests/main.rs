//! The integration tests of vsa-io, in one test binary: the documents and the task file.

mod commands;
mod documents;
mod task_file;
