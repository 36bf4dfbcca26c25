//! The analytic search: the exact gradient of `B` (envelope theorem) and tangent-space BFGS with Armijo
//! backtracking ([`crate::bfgs`]) on the posture objective; and tracking, its warm-started form.

use vsa_kinematics::{IkOptions, KinematicsData, Pose, project_to_pose};

use super::projector::Projector;
use super::{SearchEnd, StiffnessStart, check_steps, start_on_pose};
use crate::bfgs::Bfgs;
use crate::error::Result;
use crate::evaluator::Evaluator;
use crate::objective::Objective;
use crate::report::{LocalSearchResult, SearchStop};

/// Options of [`local_search_analytic`], with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalyticSearchOptions {
    /// Length of a steepest-descent step (rad, default 0.1); steps are capped at 4 times this.
    pub initial_step: f64,
    /// Stop when no step of at least this length decreases `B` enough (rad, default 1e-4).
    pub min_step: f64,
    /// Iteration cap (default 100).
    pub max_iterations: usize,
    /// Projection back onto the pose (default [`IkOptions::projection`]).
    pub projection: IkOptions,
    /// How the inner stiffness solve starts (default [`StiffnessStart::Global`]; [`track`] uses
    /// [`StiffnessStart::Warm`]).
    pub stiffness_start: StiffnessStart,
}

impl Default for AnalyticSearchOptions {
    fn default() -> Self {
        AnalyticSearchOptions {
            initial_step: 0.1,
            min_step: 1e-4,
            max_iterations: 100,
            projection: IkOptions::projection(),
            stiffness_start: StiffnessStart::Global,
        }
    }
}

/// The posture objective as the BFGS engine sees it: `B` on the self-motion manifold within the limits.
struct Posture<'e, 'a> {
    eval: &'e mut Evaluator<'a>,
    data: KinematicsData,
    target: Pose,
    projection: IkOptions,
    projector: Projector,
    /// The optimal stiffness at the iterate (restored as warm start after a rejected trial).
    k: Vec<f64>,
    /// The start posture is evaluated but `k` not yet filled.
    first: bool,
}

impl Objective for Posture<'_, '_> {
    fn value_gradient(&mut self, x: &[f64], grad: &mut [f64]) -> Result<f64> {
        let b = self.eval.objective_and_gradient(x, grad)?;
        if self.first {
            self.first = false;
            self.k.copy_from_slice(self.eval.last_stiffness());
        }
        Ok(b)
    }

    fn retract(&mut self, x: &mut [f64]) -> Result<bool> {
        let chain = self.eval.chain();
        chain.clamp_to_limits(x)?;
        Ok(project_to_pose(chain, &mut self.data, &self.target, x, &self.projection).is_ok())
    }

    fn project(&mut self, x: &[f64], v: &mut [f64]) -> Result<()> {
        self.projector
            .project(self.eval.chain(), &mut self.data, x, v)
    }

    fn accepted(&mut self) {
        self.k.copy_from_slice(self.eval.last_stiffness());
    }

    fn rejected(&mut self) -> Result<()> {
        // Re-anchor the warm start at the iterate.
        self.eval.set_warm_stiffness(&self.k)
    }
}

/// The analytic search: the exact gradient of `B` (envelope theorem, [`Evaluator::objective_and_gradient`])
/// projected on the tangent space of the self-motion manifold, a BFGS quasi-Newton direction (inverse Hessian
/// in joint space, updated with projected gradient differences; reset to steepest descent when the direction
/// is not a descent one), Armijo backtracking, steps capped at `4 initial_step`, every trial projected back
/// onto the pose within the limits. Stops when the projected gradient is below `1e-9 B`, `B` decreased by
/// less than `1e-5 B` over 10 iterations, or no step of at least `min_step` decreases `B` enough.
pub fn local_search_analytic(
    eval: &mut Evaluator<'_>,
    q0: &[f64],
    options: &AnalyticSearchOptions,
) -> Result<LocalSearchResult> {
    check_steps(options.initial_step, options.min_step, 1.0)?;
    let chain = eval.chain();
    let target = eval.task().pose;
    let n = chain.dof();
    let mut data = chain.new_data();
    let mut q = start_on_pose(chain, &mut data, &target, q0, &options.projection)?;
    let start_evals = eval.evaluations();
    if options.stiffness_start == StiffnessStart::Global {
        eval.reset_warm_start();
    }
    let mut posture = Posture {
        eval,
        data,
        target,
        projection: options.projection,
        projector: Projector::new(n),
        k: vec![0.0; n],
        first: true,
    };
    let (start_objective, objective, iterations, stop) = if n <= 6 {
        let b = posture.value_gradient(&q, &mut vec![0.0; n])?;
        (b, b, 0, SearchStop::NoNullspace)
    } else {
        let bfgs = Bfgs {
            initial_step: options.initial_step,
            min_step: options.min_step,
            max_iterations: options.max_iterations,
        };
        let end = bfgs.minimize(&mut posture, &mut q)?;
        (end.start, end.value, end.iterations, end.stop)
    };
    let Posture {
        eval, mut data, k, ..
    } = posture;
    let end = SearchEnd {
        q,
        k,
        start_objective,
        objective,
        iterations,
        evaluations: eval.evaluations() - start_evals,
        stop,
    };
    end.into_result(eval, &mut data)
}

/// Tracking mode: re-optimise from the previous solution `q_prev` after the evaluator's task moved a little
/// ([`Evaluator::set_task`]): `q_prev` is projected onto the new pose with minimal joint motion and the analytic
/// search continues from there with warm-started stiffness and at most `max_iterations` steps (no global
/// search), first step 2 mrad. For use at control rate: on the 10-DoF fixture a 1 mm / 1 deg / 5 % change is
/// followed to within 2e-6 relative of the converged `B` in 3 iterations.
pub fn track(
    eval: &mut Evaluator<'_>,
    q_prev: &[f64],
    max_iterations: usize,
) -> Result<LocalSearchResult> {
    // A small move needs a small first step: 2 mrad (the global default of 0.1 rad would be backtracked).
    let options = AnalyticSearchOptions {
        max_iterations,
        stiffness_start: StiffnessStart::Warm,
        initial_step: 2e-3,
        ..AnalyticSearchOptions::default()
    };
    local_search_analytic(eval, q_prev, &options)
}
