//! Local posture search on the self-motion manifold.

use vsa_kinematics::{IkOptions, SvdWorkspace, forward_kinematics, pose_error, project_to_pose};

use crate::error::{NullspaceError, Result};
use crate::manifold::nullspace_basis;
use crate::task::Evaluator;

/// Options of [`local_search_paper`], with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalSearchOptions {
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
    /// Keep the evaluator's warm-started stiffness instead of a fresh global inner solve at the start
    /// (default false; [`track`] sets it).
    pub warm: bool,
}

impl Default for LocalSearchOptions {
    fn default() -> Self {
        LocalSearchOptions {
            delta: 1e-4,
            initial_step: 0.1,
            min_step: 1e-4,
            max_iterations: 100,
            projection: IkOptions::projection(),
            warm: false,
        }
    }
}

/// Checks that `q0` is within the limits and projects it onto the pose.
fn start_on_pose(
    chain: &vsa_kinematics::Chain,
    data: &mut vsa_kinematics::KinematicsData,
    target: &vsa_kinematics::Pose,
    q0: &[f64],
    options: &LocalSearchOptions,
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
    project_to_pose(chain, data, target, &mut q, &options.projection)?;
    Ok(q)
}

/// Position and rotation error of `q` against the pose.
fn residual(
    chain: &vsa_kinematics::Chain,
    data: &mut vsa_kinematics::KinematicsData,
    target: &vsa_kinematics::Pose,
    q: &[f64],
) -> Result<(f64, f64)> {
    let tool = *forward_kinematics(chain, data, q)?;
    let e = pose_error(target, &tool);
    Ok((e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm()))
}

/// Why a local search stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SearchStop {
    /// The step length fell below `min_step` without further decrease.
    StepTooSmall,
    /// The iteration cap was reached.
    MaxIterations,
    /// The robot has no self-motion (n <= 6).
    NoNullspace,
}

/// The result of a local search.
#[derive(Debug, Clone, PartialEq)]
pub struct LocalSearchResult {
    /// The posture found (on the pose, within the limits).
    pub q: Vec<f64>,
    /// The best joint stiffness there.
    pub k: Vec<f64>,
    /// `B(q)` at the start.
    pub start_objective: f64,
    /// `B(q)` at the end (never above the start).
    pub objective: f64,
    /// Position error of the pose (m).
    pub position_error: f64,
    /// Rotation error of the pose (rad).
    pub rotation_error: f64,
    /// Iterations.
    pub iterations: usize,
    /// `B` evaluations.
    pub evaluations: usize,
    /// Why it stopped.
    pub stop: SearchStop,
}

/// The paper's search (section IV.C): the gradient of `B` along the orthonormal nullspace basis `N` by forward
/// differences, `g_i = (B(P(q + delta N_i)) - B(q)) / delta` with `P` the projection onto the pose, then a step
/// `q <- P(q - alpha N g / |g|)`, accepted only if `B` decreases (then `alpha` grows by 1.5), otherwise halved.
/// `q0` must lie on the pose (it is projected first) and within the limits.
pub fn local_search_paper<'a>(
    eval: &mut Evaluator<'a>,
    q0: &[f64],
    options: &LocalSearchOptions,
) -> Result<LocalSearchResult> {
    if !(options.delta > 0.0 && options.initial_step > 0.0 && options.min_step > 0.0) {
        return Err(NullspaceError::InvalidOption {
            name: "LocalSearchOptions step sizes",
            value: options
                .delta
                .min(options.initial_step)
                .min(options.min_step),
            reason: "delta, initial_step and min_step must be positive",
        });
    }
    let chain = eval.chain();
    let target = eval.task().pose;
    let n = chain.dof();
    let mut data = chain.new_data();
    let mut svd = SvdWorkspace::new(6, n);
    let mut q = start_on_pose(chain, &mut data, &target, q0, options)?;
    let start_evals = eval.evaluations();
    if !options.warm {
        eval.reset_warm_start();
    }
    let mut b = eval.objective(&q)?;
    let start_objective = b;
    let mut k = eval.last_stiffness().to_vec();
    let mut alpha = options.initial_step;
    let mut iterations = 0;
    let mut stop = if n <= 6 {
        SearchStop::NoNullspace
    } else {
        SearchStop::MaxIterations
    };
    while n > 6 && iterations < options.max_iterations {
        iterations += 1;
        let basis = nullspace_basis(chain, &mut data, &mut svd, &q)?;
        let r = basis.ncols();
        let mut g = vec![0.0; r];
        for c in 0..r {
            let mut qp: Vec<f64> = (0..n)
                .map(|i| q[i] + options.delta * basis[(i, c)])
                .collect();
            chain.clamp_to_limits(&mut qp)?;
            if project_to_pose(chain, &mut data, &target, &mut qp, &options.projection).is_err() {
                continue;
            }
            let bp = eval.objective(&qp)?;
            g[c] = (bp - b) / options.delta;
        }
        let gn = g.iter().map(|x| x * x).sum::<f64>().sqrt();
        if gn.is_nan() || gn <= 0.0 {
            stop = SearchStop::StepTooSmall;
            break;
        }
        // Step with backtracking.
        let mut accepted = false;
        while alpha >= options.min_step {
            let mut qn: Vec<f64> = (0..n)
                .map(|i| q[i] - alpha * (0..r).map(|c| basis[(i, c)] * g[c]).sum::<f64>() / gn)
                .collect();
            chain.clamp_to_limits(&mut qn)?;
            if project_to_pose(chain, &mut data, &target, &mut qn, &options.projection).is_ok() {
                let bn = eval.objective(&qn)?;
                if bn < b {
                    q = qn;
                    b = bn;
                    k = eval.last_stiffness().to_vec();
                    alpha *= 1.5;
                    accepted = true;
                    break;
                }
            }
            alpha *= 0.5;
        }
        if !accepted {
            // Leave the evaluator's warm start at the returned point, not at the last rejected trial. (After an
            // accepted step the last evaluation already was at q.)
            eval.objective(&q)?;
            stop = SearchStop::StepTooSmall;
            break;
        }
    }
    let (position_error, rotation_error) = residual(chain, &mut data, &target, &q)?;
    Ok(LocalSearchResult {
        q,
        k,
        start_objective,
        objective: b,
        position_error,
        rotation_error,
        iterations,
        evaluations: eval.evaluations() - start_evals,
        stop,
    })
}

/// Runs [`local_search_paper`] from every start in parallel (rayon, one [`Evaluator`] per worker) and returns
/// the results in the order of `starts`. Each search is independent and seeded, so the results are identical
/// for any thread count.
pub fn search_representatives(
    chain: &vsa_kinematics::Chain,
    task: &crate::task::StiffnessTask,
    starts: &[Vec<f64>],
    options: &LocalSearchOptions,
) -> Result<Vec<LocalSearchResult>> {
    use rayon::prelude::*;
    if starts.is_empty() {
        return Err(NullspaceError::InvalidOption {
            name: "number of representatives",
            value: 0.0,
            reason: "need at least one start",
        });
    }
    // Validate once so that workers cannot fail on construction.
    Evaluator::new(chain, task)?;
    starts
        .par_iter()
        .map_init(
            || Evaluator::new(chain, task),
            |eval, q0| match eval {
                Ok(e) => local_search_paper(e, q0, options),
                Err(err) => Err(err.clone()),
            },
        )
        .collect()
}

/// The analytic search: the exact gradient of `B` (envelope theorem, [`Evaluator::objective_and_gradient`])
/// projected on the nullspace, steepest descent with Barzilai-Borwein step lengths and Armijo backtracking,
/// every trial projected back onto the pose within the limits. Stops when the projected gradient is below
/// `1e-9 B` or the step falls below `min_step`. Same options and result as [`local_search_paper`] (`delta` is
/// unused).
pub fn local_search_analytic<'a>(
    eval: &mut Evaluator<'a>,
    q0: &[f64],
    options: &LocalSearchOptions,
) -> Result<LocalSearchResult> {
    if !(options.initial_step > 0.0 && options.min_step > 0.0) {
        return Err(NullspaceError::InvalidOption {
            name: "LocalSearchOptions step sizes",
            value: options.initial_step.min(options.min_step),
            reason: "initial_step and min_step must be positive",
        });
    }
    let chain = eval.chain();
    let target = eval.task().pose;
    let n = chain.dof();
    let mut data = chain.new_data();
    let mut svd = SvdWorkspace::new(6, n);
    let mut q = start_on_pose(chain, &mut data, &target, q0, options)?;
    let start_evals = eval.evaluations();
    if !options.warm {
        eval.reset_warm_start();
    }
    let (mut b, mut grad) = eval.objective_and_gradient(&q)?;
    let start_objective = b;
    let mut k = eval.last_stiffness().to_vec();
    let mut alpha = options.initial_step;
    let mut iterations = 0;
    let mut stop = if n <= 6 {
        SearchStop::NoNullspace
    } else {
        SearchStop::MaxIterations
    };
    let mut prev: Option<(Vec<f64>, Vec<f64>)> = None;
    while n > 6 && iterations < options.max_iterations {
        iterations += 1;
        let basis = nullspace_basis(chain, &mut data, &mut svd, &q)?;
        // Projected gradient p = N N^T grad.
        let coords: Vec<f64> = (0..basis.ncols())
            .map(|c| (0..n).map(|i| basis[(i, c)] * grad[i]).sum())
            .collect();
        let p: Vec<f64> = (0..n)
            .map(|i| (0..basis.ncols()).map(|c| basis[(i, c)] * coords[c]).sum())
            .collect();
        let pn = p.iter().map(|x| x * x).sum::<f64>().sqrt();
        if pn <= 1e-9 * b.max(f64::MIN_POSITIVE) {
            stop = SearchStop::StepTooSmall;
            break;
        }
        // Barzilai-Borwein step from the last accepted pair, bounded to [min_step, 4 * initial_step] in rad.
        if let Some((dq, dg)) = &prev {
            let sy: f64 = dq.iter().zip(dg).map(|(a, b)| a * b).sum();
            let ss: f64 = dq.iter().map(|a| a * a).sum();
            if sy > 0.0 {
                alpha = ((ss / sy) * pn).clamp(options.min_step, 4.0 * options.initial_step);
            }
        }
        let mut accepted = false;
        while alpha >= options.min_step {
            let mut qn: Vec<f64> = (0..n).map(|i| q[i] - alpha * p[i] / pn).collect();
            chain.clamp_to_limits(&mut qn)?;
            if project_to_pose(chain, &mut data, &target, &mut qn, &options.projection).is_ok() {
                let (bn, gn) = eval.objective_and_gradient(&qn)?;
                // Armijo: sufficient decrease along the projected gradient.
                if bn <= b - 1e-4 * alpha * pn {
                    let dq: Vec<f64> = qn.iter().zip(&q).map(|(a, b)| a - b).collect();
                    let dg: Vec<f64> = gn.iter().zip(&grad).map(|(a, b)| a - b).collect();
                    prev = Some((dq, dg));
                    q = qn;
                    b = bn;
                    grad = gn;
                    k = eval.last_stiffness().to_vec();
                    accepted = true;
                    break;
                }
                // Re-anchor the warm start at the accepted point.
                eval.objective(&q)?;
            }
            alpha *= 0.5;
        }
        if !accepted {
            stop = SearchStop::StepTooSmall;
            break;
        }
    }
    let (position_error, rotation_error) = residual(chain, &mut data, &target, &q)?;
    Ok(LocalSearchResult {
        q,
        k,
        start_objective,
        objective: b,
        position_error,
        rotation_error,
        iterations,
        evaluations: eval.evaluations() - start_evals,
        stop,
    })
}

/// Tracking mode: re-optimise from the previous solution `q_prev` after the evaluator's task moved a little
/// ([`Evaluator::set_task`]): `q_prev` is projected onto the new pose with minimal joint motion and the analytic
/// search continues from there with warm-started stiffness and at most `max_iterations` steps (no global
/// search). For use at control rate.
pub fn track<'a>(
    eval: &mut Evaluator<'a>,
    q_prev: &[f64],
    max_iterations: usize,
) -> Result<LocalSearchResult> {
    let options = LocalSearchOptions {
        max_iterations,
        warm: true,
        ..LocalSearchOptions::default()
    };
    local_search_analytic(eval, q_prev, &options)
}
