//! The one error type of the crate: every variant names the file (or source) and, where there is one, the
//! key and the value that is wrong.

/// A task file that cannot be read, parsed or turned into a problem.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IoError {
    /// The file cannot be read.
    #[error("cannot read task file {file}: {source}")]
    Read {
        /// The file.
        file: String,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// TOML syntax or schema error (unknown key, wrong type); the message carries the line and the key.
    #[error("{file}: {message}")]
    Parse {
        /// The file (or `task_toml` for inline text).
        file: String,
        /// The TOML parser's message, on one line.
        message: String,
    },
    /// A key has a value that cannot be used.
    #[error("{file}: {key} = {value}: {reason}")]
    Invalid {
        /// The file.
        file: String,
        /// The key, with its table (`[joints] k_min`).
        key: String,
        /// The value as written (or as read).
        value: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A required key or table is missing, or two keys that exclude each other are both given.
    #[error("{file}: {key}: {reason}")]
    Missing {
        /// The file.
        file: String,
        /// The key or table.
        key: String,
        /// What is needed.
        reason: String,
    },
    /// The task does not fit the robot (for example a joint name that the chain does not have).
    #[error("{file}: {message}")]
    Robot {
        /// The file.
        file: String,
        /// What does not fit.
        message: String,
    },
    /// A value given outside a file (a joint vector, an option) that cannot be used.
    #[error("{message}")]
    Input {
        /// What is wrong, naming the value.
        message: String,
    },
    /// The kinematics library refused the input.
    #[error(transparent)]
    Kinematics(#[from] vsa_kinematics::KinematicsError),
    /// The stiffness library refused the input.
    #[error(transparent)]
    Stiffness(#[from] vsa_stiffness::StiffnessError),
    /// The posture search refused the input.
    #[error(transparent)]
    Nullspace(#[from] vsa_nullspace::NullspaceError),
    /// A document cannot be written as JSON.
    #[error("cannot write JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// A JSON text is not the document it should be (its line, column and what is wrong).
    #[error("cannot read a {document} from JSON: {message}")]
    ReadJson {
        /// The document expected (`StiffnessDocument`, ...).
        document: &'static str,
        /// The JSON parser's message with the line and column.
        message: String,
    },
}

/// `Result` with [`IoError`].
pub type Result<T> = std::result::Result<T, IoError>;
