//! The `fk` document: tool pose and 6 x n Jacobian at a configuration.

use serde::Serialize;
use vsa_kinematics::{Chain, compute_jacobian};

use crate::error::Result;
use crate::names::FkFrame;
use crate::{check_q, matrix_rows};

/// Tool pose and Jacobian (`vsa fk --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FkDocument {
    /// Tool position in the base frame (m).
    pub position: [f64; 3],
    /// Tool rotation, row-major; its columns are the tool axes in base coordinates.
    pub rotation: [[f64; 3]; 3],
    /// The 6 x n Jacobian (rows vx vy vz wx wy wz) in `frame`.
    pub jacobian: Vec<Vec<f64>>,
    /// The Jacobian's frame.
    pub frame: FkFrame,
    /// The chain's joints, in order.
    pub joint_names: Vec<String>,
}

impl FkDocument {
    /// Forward kinematics and the Jacobian of `chain` at `q` in `frame`.
    pub fn compute(chain: &Chain, q: &[f64], frame: FkFrame) -> Result<Self> {
        check_q(chain, q, crate::Input::Q)?;
        let mut data = chain.new_data();
        let j = compute_jacobian(chain, &mut data, q, frame.into())?;
        let jacobian = matrix_rows(j.nrows(), j.ncols(), |r, c| j[(r, c)]);
        let tool = data.tool_pose();
        let p = tool.translation.vector;
        let r = tool.rotation.matrix();
        Ok(FkDocument {
            position: [p.x, p.y, p.z],
            rotation: [0, 1, 2].map(|i| [0, 1, 2].map(|k| r[(i, k)])),
            jacobian,
            frame,
            joint_names: chain.joint_names().iter().map(|s| s.to_string()).collect(),
        })
    }
}
