//! The `analyze` document: DoF counts, local rank of the stiffness map, Jacobian singular values, limits
//! and warnings at a posture.

use serde::Serialize;
use vsa_kinematics::{
    Chain, JacobianFrame, RankTolerance, SvdWorkspace, TaskSpace, compute_jacobian_derivative,
    forward_kinematics,
};
use vsa_stiffness::{local_stiffness_rank, stiffness_dof_count};

use crate::analysis::{distance_to_limits, model_warnings};
use crate::error::{IoError, Result};
use crate::task_space::{direction_names, rank_hint};
use crate::{check_q, names_of};

/// Relative singular-value tolerance of the ranks reported.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// Analysis of a chain at a posture (`vsa analyze --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalyzeDocument {
    /// Joints n.
    pub dof: usize,
    /// Task dimension m.
    pub task_dim: usize,
    /// The task-space directions.
    pub task_space: Vec<String>,
    /// `2n - m` (negative when the chain has too few joints for the task space).
    pub stiffness_dof: i64,
    /// `m (m + 1) / 2` entries of a symmetric stiffness.
    pub parameters: usize,
    /// The largest possible local rank.
    pub max_rank: usize,
    /// Rank of the task Jacobian here.
    pub jacobian_rank: usize,
    /// Local rank of the stiffness map here (`null` at a singular posture).
    pub local_rank: Option<usize>,
    /// Singular values of the task Jacobian, descending.
    pub jacobian_singular_values: Vec<f64>,
    /// Product of the singular values.
    pub manipulability: f64,
    /// Signed distance of each joint to its nearer limit (`null` without limits).
    pub distance_to_limits: Vec<Option<f64>>,
    /// The chain's joints, in order.
    pub joint_names: Vec<String>,
    /// What looks wrong here, one sentence each.
    pub warnings: Vec<String>,
}

impl AnalyzeDocument {
    /// Analyses `chain` at `q` with joint stiffness `k` (for the local rank) in task space `space`
    /// (Jacobian in the tool frame).
    pub fn compute(chain: &Chain, q: &[f64], k: &[f64], space: &TaskSpace) -> Result<Self> {
        check_q(chain, q, crate::Input::Q)?;
        let n = chain.dof();
        if k.len() != n || k.iter().any(|x| !(*x > 0.0 && x.is_finite())) {
            return Err(IoError::Argument {
                input: crate::Input::K,
                message: format!(" needs {n} positive values, got {k:?}"),
            });
        }
        let m = space.dim();
        let mut data = chain.new_data();
        compute_jacobian_derivative(chain, &mut data, q, JacobianFrame::Tool)?;
        let j = space.jacobian(data.jacobian());
        let mut ws = SvdWorkspace::new(m, n);
        ws.decompose(&j)?;
        let tol = RankTolerance::Relative(RANK_TOLERANCE);
        let rank = ws.rank(tol);
        let count = stiffness_dof_count(n, m);
        let mut warnings = Vec::new();
        let local_rank = if rank == m {
            let nb = ws.nullspace(tol);
            match local_stiffness_rank(&j, data.dj_dq_tensor(), space, &nb, k) {
                Ok(r) => Some(r.rank),
                Err(e) => {
                    warnings.push(format!("local rank not computed: {e}"));
                    None
                }
            }
        } else {
            let hint = rank_hint(data.jacobian(), space)
                .map(|h| format!("; {h}"))
                .unwrap_or_default();
            warnings.push(format!(
                "singular posture: Jacobian rank {rank} < {m}; the Cartesian stiffness is unbounded{hint}"
            ));
            None
        };
        forward_kinematics(chain, &mut data, q)?;
        warnings.extend(model_warnings(chain, &data, q));
        Ok(AnalyzeDocument {
            dof: n,
            task_dim: m,
            task_space: direction_names(space),
            stiffness_dof: 2 * n as i64 - m as i64,
            parameters: count.parameters,
            max_rank: count.max_rank,
            jacobian_rank: rank,
            local_rank,
            jacobian_singular_values: ws.singular_values().to_vec(),
            manipulability: ws.manipulability(),
            distance_to_limits: distance_to_limits(chain, q),
            joint_names: names_of(chain),
            warnings,
        })
    }
}
