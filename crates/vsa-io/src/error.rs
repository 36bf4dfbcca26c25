//! The one error type of the crate: every variant names the file (or source) and, where there is one, the
//! key and the value that is wrong.

/// Why a command cannot run: a file that cannot be read or parsed, a key or an input that cannot be used,
/// a task that does not fit the robot or the command, or the libraries' own refusals.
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
    /// TOML syntax or schema error (unknown key, wrong type), with its place in the text ([`TomlFault`]).
    #[error("{file}: {message}")]
    Parse {
        /// The file (or `task_toml` for inline text).
        file: String,
        /// The whole message as displayed after the file: `line L, column C: what (in `the line`)`.
        message: String,
        /// What is wrong and where, as fields.
        fault: Box<TomlFault>,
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
    /// An input of a request that cannot be used: which input ([`crate::Input`], spelled by each front end
    /// its own way) and what is wrong, after its name.
    #[error("{input}{message}")]
    Argument {
        /// The input.
        input: crate::Input,
        /// What is wrong, after the input's name and starting with its separator (` = 0: must be at least
        /// 1`, ` entry 2 (joint a3) is 1e300: not a plausible joint value ...`).
        message: String,
    },
    /// A joint value outside its joint's limits, refused because the request does not allow such values
    /// (each front end names its own way to allow them).
    #[error(
        "{input}{message}; allow values outside the limits (allow_outside_limits) to use it anyway"
    )]
    OutsideLimits {
        /// The joint vector.
        input: crate::Input,
        /// What is outside, after the input's name (` entry 0 (joint a1) is 3 rad, outside its limits ...`).
        message: String,
    },
    /// A command that works on the whole tool pose was given a task of fewer than six directions.
    #[error("{file}: {command} needs a spatial (6 x 6) task; task_space has dimension {dim}")]
    NotSpatial {
        /// The task file.
        file: String,
        /// The command.
        command: crate::SpatialCommand,
        /// The task space's dimension.
        dim: usize,
    },
    /// The chain cannot be read from a URDF file ([`crate::load_chain`]): the kinematics error, naming the
    /// file.
    #[error("{}", chain_message(file, source))]
    Chain {
        /// The URDF file.
        file: String,
        /// What the kinematics library says.
        source: vsa_kinematics::KinematicsError,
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
    /// The atlas or the placement refused the input.
    #[error(transparent)]
    Atlas(#[from] vsa_atlas::AtlasError),
    /// The 3-D view refused the input (only with the `view` feature).
    #[cfg(feature = "view")]
    #[error(transparent)]
    View(#[from] vsa_view::ViewError),
    /// The worker threads cannot be started (the system refused them).
    #[error("cannot start {threads} threads: {reason}")]
    Threads {
        /// How many were asked for.
        threads: usize,
        /// The system's reason.
        reason: String,
    },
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

/// What is wrong in a TOML text and where ([`IoError::Parse`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TomlFault {
    /// What is wrong, in the parser's words, on one line (without the place).
    pub what: String,
    /// Where, when the parser gives a place.
    pub place: Option<TomlPlace>,
}

/// The place of a [`TomlFault`]: line and column (from 1; the column in characters), and the `key = value`
/// written on that line, if it is such a line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TomlPlace {
    /// The line.
    pub line: usize,
    /// The column.
    pub column: usize,
    /// The key and the value as written (`("colour", "1")` of `colour = 1`).
    pub entry: Option<(String, String)>,
}

/// The message of [`IoError::Chain`]: the kinematics error, after the file's name unless the error names
/// the file itself (the URDF reader's errors do).
fn chain_message(file: &str, source: &vsa_kinematics::KinematicsError) -> String {
    match source {
        vsa_kinematics::KinematicsError::Urdf { .. }
        | vsa_kinematics::KinematicsError::NotUrdf { .. }
        | vsa_kinematics::KinematicsError::UrdfElement { .. } => source.to_string(),
        _ => format!("{file}: {source}"),
    }
}
