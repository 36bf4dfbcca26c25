//! Local posture searches on the self-motion manifold: the paper's finite-difference search and the analytic
//! (envelope-theorem gradient, BFGS) search, and what they share.

mod analytic;
mod paper;
mod projector;

pub use analytic::{AnalyticSearchOptions, local_search_analytic, track};
pub use paper::{PaperSearchOptions, local_search_paper};

use vsa_kinematics::{Chain, IkOptions, KinematicsData, Pose, forward_kinematics, pose_error};

use crate::error::{NullspaceError, Result};
use crate::evaluator::Evaluator;
use crate::report::{LocalSearchResult, SearchStop};

/// How a local search starts the inner stiffness solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StiffnessStart {
    /// A fresh global stiffness solve at the start posture (the default; what every representative gets).
    #[default]
    Global,
    /// Warm from the evaluator's last stiffness (tracking a slowly moving task, see [`track`]).
    Warm,
}

/// Checks that `q0` is within the limits and projects it onto the pose.
pub(crate) fn start_on_pose(
    chain: &Chain,
    data: &mut KinematicsData,
    target: &Pose,
    q0: &[f64],
    projection: &IkOptions,
) -> Result<Vec<f64>> {
    let n = chain.dof();
    let mut q = q0.to_vec();
    if !chain.within_limits(&q)? {
        let i = (0..n)
            .find(|&i| q[i] < chain.lower_limits()[i] || q[i] > chain.upper_limits()[i])
            .unwrap_or(0);
        return Err(NullspaceError::OutsideLimits {
            joint: chain.joint_names()[i].to_string(),
            value: q[i],
            lower: chain.lower_limits()[i],
            upper: chain.upper_limits()[i],
        });
    }
    vsa_kinematics::project_to_pose(chain, data, target, &mut q, projection)?;
    Ok(q)
}

/// Checks the step sizes shared by both searches (and the finite-difference step of the paper's).
fn check_steps(initial_step: f64, min_step: f64, delta: f64) -> Result<()> {
    if !(delta > 0.0 && initial_step > 0.0 && min_step > 0.0) {
        return Err(NullspaceError::InvalidOption {
            name: "local search step sizes",
            value: delta.min(initial_step).min(min_step),
            reason: "initial_step, min_step (and delta) must be positive",
        });
    }
    Ok(())
}

/// What a search loop ends with; [`SearchEnd::into_result`] adds the pose residual and the error vector.
struct SearchEnd {
    q: Vec<f64>,
    k: Vec<f64>,
    start_objective: f64,
    objective: f64,
    iterations: usize,
    evaluations: usize,
    stop: SearchStop,
}

impl SearchEnd {
    fn into_result(
        self,
        eval: &mut Evaluator<'_>,
        data: &mut KinematicsData,
    ) -> Result<LocalSearchResult> {
        let target = eval.task().pose;
        let tool = *forward_kinematics(eval.chain(), data, &self.q)?;
        let e = pose_error(&target, &tool);
        let errors = eval.error_vector_at(&self.q, &self.k).ok();
        Ok(LocalSearchResult {
            q: self.q,
            k: self.k,
            start_objective: self.start_objective,
            objective: self.objective,
            position_error: e.fixed_rows::<3>(0).norm(),
            rotation_error: e.fixed_rows::<3>(3).norm(),
            iterations: self.iterations,
            evaluations: self.evaluations,
            stop: self.stop,
            errors,
        })
    }
}
