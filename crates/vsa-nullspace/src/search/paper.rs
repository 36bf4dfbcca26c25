//! The paper's local search (section IV.C): forward differences of `B` along the orthonormal nullspace
//! basis, projected steps, a step length that grows on success and halves on failure.

use vsa_kinematics::{IkOptions, KinematicsData, Pose, project_to_pose};

use super::{SearchEnd, StiffnessStart, check_steps, start_on_pose};
use crate::error::Result;
use crate::evaluator::Evaluator;
use crate::manifold::NullspaceBasis;
use crate::report::{LocalSearchResult, SearchStop};

/// Options of [`local_search_paper`], with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperSearchOptions {
    /// Finite-difference step along each nullspace basis vector (rad, default 1e-4).
    pub delta: f64,
    /// First step length along the negative gradient (rad, default 0.1).
    pub initial_step: f64,
    /// Stop when the step length falls below this (rad, default 1e-4).
    pub min_step: f64,
    /// Iteration cap (default 100).
    pub max_iterations: usize,
    /// Projection back onto the pose (default [`IkOptions::projection`]).
    pub projection: IkOptions,
    /// How the inner stiffness solve starts (default [`StiffnessStart::Global`]).
    pub stiffness_start: StiffnessStart,
}

impl Default for PaperSearchOptions {
    fn default() -> Self {
        PaperSearchOptions {
            delta: 1e-4,
            initial_step: 0.1,
            min_step: 1e-4,
            max_iterations: 100,
            projection: IkOptions::projection(),
            stiffness_start: StiffnessStart::Global,
        }
    }
}

/// The state of one run: the iterate, its value and stiffness, and the buffers of the trials.
struct Run<'o, 'e, 'a> {
    eval: &'e mut Evaluator<'a>,
    options: &'o PaperSearchOptions,
    target: Pose,
    data: KinematicsData,
    basis: NullspaceBasis,
    q: Vec<f64>,
    b: f64,
    k: Vec<f64>,
    g: Vec<f64>,
    trial: Vec<f64>,
    alpha: f64,
}

impl Run<'_, '_, '_> {
    /// Moves `self.trial` onto the pose within the limits; false if the projection fails.
    fn retract_trial(&mut self) -> Result<bool> {
        let chain = self.eval.chain();
        chain.clamp_to_limits(&mut self.trial)?;
        Ok(project_to_pose(
            chain,
            &mut self.data,
            &self.target,
            &mut self.trial,
            &self.options.projection,
        )
        .is_ok())
    }

    /// `B` at the trial point, or `None` at a singular posture (the stiffness solve refuses it; the warm
    /// start is re-anchored at the iterate). Other errors end the search.
    fn trial_objective(&mut self) -> Result<Option<f64>> {
        match self.eval.objective(&self.trial) {
            Ok(b) => Ok(Some(b)),
            Err(e) if e.is_singular_posture() => {
                self.eval.set_warm_stiffness(&self.k)?;
                Ok(None)
            }
            Err(e) => Err(e),
        }
    }

    /// The forward-difference gradient along the basis at `q` into `g`; returns its norm.
    fn gradient(&mut self) -> Result<f64> {
        let chain = self.eval.chain();
        let r = self.basis.compute(chain, &mut self.data, &self.q)?.ncols();
        self.g.resize(r, 0.0);
        for c in 0..r {
            self.g[c] = 0.0;
            for i in 0..self.q.len() {
                self.trial[i] = self.q[i] + self.options.delta * self.basis.get()[(i, c)];
            }
            if !self.retract_trial()? {
                continue;
            }
            // A probe at a singular posture gives no slope along this direction (as a failed projection).
            let Some(bp) = self.trial_objective()? else {
                continue;
            };
            self.g[c] = (bp - self.b) / self.options.delta;
        }
        Ok(self.g.iter().map(|x| x * x).sum::<f64>().sqrt())
    }

    /// Backtracking along `-N g / |g|` from `alpha`: true if a trial decreased `B` (it becomes the iterate).
    fn step(&mut self, gn: f64) -> Result<bool> {
        while self.alpha >= self.options.min_step {
            let basis = self.basis.get();
            for i in 0..self.q.len() {
                let along: f64 = (0..self.g.len()).map(|c| basis[(i, c)] * self.g[c]).sum();
                self.trial[i] = self.q[i] - self.alpha * along / gn;
            }
            if self.retract_trial()? {
                // A trial at a singular posture is a rejected step, not the end of the search.
                let bn = self.trial_objective()?.unwrap_or(f64::INFINITY);
                if bn < self.b {
                    std::mem::swap(&mut self.q, &mut self.trial);
                    self.b = bn;
                    self.k.copy_from_slice(self.eval.last_stiffness());
                    self.alpha *= 1.5;
                    return Ok(true);
                }
            }
            self.alpha *= 0.5;
        }
        // Leave the evaluator's warm start at the returned point, not at the last rejected trial.
        self.eval.set_warm_stiffness(&self.k)?;
        Ok(false)
    }

    /// Iterates until no step decreases `B` or the cap; returns the iterations and the reason.
    fn iterate(&mut self) -> Result<(usize, SearchStop)> {
        let mut iterations = 0;
        while iterations < self.options.max_iterations {
            iterations += 1;
            let gn = self.gradient()?;
            if gn.is_nan() || gn <= 0.0 || !self.step(gn)? {
                return Ok((iterations, SearchStop::StepTooSmall));
            }
        }
        Ok((iterations, SearchStop::MaxIterations))
    }
}

/// The paper's search (section IV.C): the gradient of `B` along the orthonormal nullspace basis `N` by forward
/// differences, `g_i = (B(P(q + delta N_i)) - B(q)) / delta` with `P` the projection onto the pose, then a step
/// `q <- P(q - alpha N g / |g|)`, accepted only if `B` decreases (then `alpha` grows by 1.5), otherwise halved.
/// `q0` must lie within the limits (it is projected onto the pose first).
pub fn local_search_paper(
    eval: &mut Evaluator<'_>,
    q0: &[f64],
    options: &PaperSearchOptions,
) -> Result<LocalSearchResult> {
    check_steps(options.initial_step, options.min_step, options.delta)?;
    let chain = eval.chain();
    let target = eval.task().pose;
    let n = chain.dof();
    let mut data = chain.new_data();
    let q = start_on_pose(chain, &mut data, &target, q0, &options.projection)?;
    let start_evals = eval.evaluations();
    if options.stiffness_start == StiffnessStart::Global {
        eval.reset_warm_start();
    }
    let b = eval.objective(&q)?;
    let k = eval.last_stiffness().to_vec();
    let mut run = Run {
        eval,
        options,
        target,
        data,
        basis: NullspaceBasis::new(n),
        q,
        b,
        k,
        g: Vec::with_capacity(n),
        trial: vec![0.0; n],
        alpha: options.initial_step,
    };
    let (iterations, stop) = if n <= 6 {
        (0, SearchStop::NoNullspace)
    } else {
        run.iterate()?
    };
    let Run {
        eval,
        mut data,
        q,
        b: objective,
        k,
        ..
    } = run;
    let end = SearchEnd {
        q,
        k,
        start_objective: b,
        objective,
        iterations,
        evaluations: eval.evaluations() - start_evals,
        stop,
    };
    end.into_result(eval, &mut data)
}
