//! Exit codes: 2 for bad input (with one line on stderr naming the file, field or value), 1 for internal
//! failures.

use vsa_io::IoError;

/// A failure of one command.
pub enum CliError {
    /// The input is wrong: exit code 2.
    Input(String),
    /// Something failed that the input cannot explain: exit code 1.
    Internal(String),
}

/// `Result` of a command.
pub type CliResult<T> = Result<T, CliError>;

impl CliError {
    /// The message.
    pub fn message(&self) -> &str {
        match self {
            CliError::Input(m) | CliError::Internal(m) => m,
        }
    }
}

impl From<IoError> for CliError {
    fn from(e: IoError) -> Self {
        match e {
            // Every other failure is traceable to the input (file, pose, limits, bounds, options).
            IoError::Json(_) => CliError::Internal(e.to_string()),
            _ => CliError::Input(e.to_string()),
        }
    }
}

/// Maps any displayable input error.
pub fn input<E: std::fmt::Display>(e: E) -> CliError {
    CliError::Input(e.to_string())
}
