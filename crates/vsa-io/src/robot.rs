//! The robot of a request: a chain read from a URDF file, with every error naming the file.

use std::path::Path;

use vsa_kinematics::Chain;

use crate::error::{IoError, Result};

/// Reads the chain from `base` (`None`: the URDF's root link) to `tip` of the URDF at `path`. An error is
/// [`IoError::Chain`], which names the file.
pub fn load_chain(path: &Path, base: Option<&str>, tip: &str) -> Result<Chain> {
    Chain::from_urdf_file(path, base, tip).map_err(|source| IoError::Chain {
        file: path.display().to_string(),
        source,
    })
}
