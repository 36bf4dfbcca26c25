//! The robot of a request: a chain read from a URDF file, with every error naming the file.

use std::path::Path;

use vsa_kinematics::{Chain, KinematicsError};

use crate::error::{IoError, Result};

/// Reads the chain from `base` (`None`: the URDF's root link) to `tip` of the URDF at `path`. An error is
/// [`IoError::Chain`], which names the file.
pub fn load_chain(path: &Path, base: Option<&str>, tip: &str) -> Result<Chain> {
    Chain::from_urdf_file(path, base, tip).map_err(|source| IoError::Chain {
        file: path.display().to_string(),
        source,
    })
}

/// The message of [`IoError::Chain`]: the kinematics error, after the file's name unless the error names
/// the file itself (the URDF reader's errors do).
pub(crate) fn chain_message(file: &str, source: &KinematicsError) -> String {
    match source {
        KinematicsError::Urdf { .. }
        | KinematicsError::NotUrdf { .. }
        | KinematicsError::UrdfElement { .. } => source.to_string(),
        _ => format!("{file}: {source}"),
    }
}
