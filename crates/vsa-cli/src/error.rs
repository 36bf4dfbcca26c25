//! Exit codes: 2 for bad input (with one line on stderr naming the file, field or value), 1 for internal
//! failures. The library's typed errors and warnings are rendered here in the command line's words (its
//! option names).

use vsa_io::{Input, InputWarning, IoError};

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

/// How a front end spells the inputs of a request in its messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spelling {
    /// The command line: `--q0`, and `--allow-outside-limits` to allow values outside the limits.
    Flags,
    /// A batch line: `"q0"`, and `"allow_outside_limits": true`.
    BatchKeys,
}

impl Spelling {
    /// The name of `input`.
    pub fn name(self, input: Input) -> String {
        match self {
            Spelling::Flags => input.flag(),
            Spelling::BatchKeys => format!("\"{}\"", input.name()),
        }
    }

    /// A warning about an input, in these words.
    pub fn warning(self, w: &InputWarning) -> String {
        w.spelled(&self.name(w.input))
    }

    /// An error of the library, in these words.
    pub fn error(self, e: IoError) -> CliError {
        match e {
            IoError::Argument { input, message } => {
                CliError::Input(format!("{}{message}", self.name(input)))
            }
            IoError::OutsideLimits { input, message } => {
                let allow = match self {
                    Spelling::Flags => "give --allow-outside-limits",
                    Spelling::BatchKeys => "set \"allow_outside_limits\": true in the line",
                };
                CliError::Input(format!(
                    "{}{message}; {allow} to use it anyway",
                    self.name(input)
                ))
            }
            IoError::Json(_)
            | IoError::Threads { .. }
            | IoError::View(vsa_view::ViewError::Json(_) | vsa_view::ViewError::Vendor { .. }) => {
                CliError::Internal(e.to_string())
            }
            // Every other failure is traceable to the input (file, pose, limits, bounds, options).
            _ => CliError::Input(e.to_string()),
        }
    }
}

impl From<IoError> for CliError {
    fn from(e: IoError) -> Self {
        Spelling::Flags.error(e)
    }
}

/// Prints the warnings about a command's inputs on stderr.
pub fn print_warnings(warnings: &[InputWarning]) {
    for w in warnings {
        eprintln!("vsa: warning: {}", Spelling::Flags.warning(w));
    }
}

/// Maps any displayable input error.
pub fn input<E: std::fmt::Display>(e: E) -> CliError {
    CliError::Input(e.to_string())
}
