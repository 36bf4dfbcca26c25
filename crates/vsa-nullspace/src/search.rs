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
pub(crate) fn start_on_pose(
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
        data: &mut vsa_kinematics::KinematicsData,
        target: &vsa_kinematics::Pose,
    ) -> Result<LocalSearchResult> {
        let (position_error, rotation_error) = residual(eval.chain(), data, target, &self.q)?;
        let errors = eval.error_vector_at(&self.q, &self.k).ok();
        Ok(LocalSearchResult {
            q: self.q,
            k: self.k,
            start_objective: self.start_objective,
            objective: self.objective,
            position_error,
            rotation_error,
            iterations: self.iterations,
            evaluations: self.evaluations,
            stop: self.stop,
            errors,
        })
    }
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
    /// The projected gradient vanished (relative to `B`), or `B` decreased by less than `1e-5 B` over the last
    /// 10 iterations (analytic search).
    Converged,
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
    /// The error vector of eq. (11) at the returned posture and stiffness (`None` if it could not be formed,
    /// e.g. a stiffness that is singular in some direction).
    pub errors: Option<vsa_stiffness::ErrorVector>,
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
            // Leave the evaluator's warm start at the returned point, not at the last rejected trial.
            eval.set_warm_stiffness(&k);
            stop = SearchStop::StepTooSmall;
            break;
        }
    }
    let end = SearchEnd {
        q,
        k,
        start_objective,
        objective: b,
        iterations,
        evaluations: eval.evaluations() - start_evals,
        stop,
    };
    end.into_result(eval, &mut data, &target)
}

/// Runs [`local_search_paper`] from every start in parallel; shorthand for
/// [`crate::search_from`] with [`crate::SearchMethod::Paper`].
pub fn search_representatives(
    chain: &vsa_kinematics::Chain,
    task: &crate::task::StiffnessTask,
    starts: &[Vec<f64>],
    options: &LocalSearchOptions,
) -> Result<Vec<LocalSearchResult>> {
    crate::optimize::search_from(chain, task, starts, crate::SearchMethod::Paper, options)
}

/// The analytic search: the exact gradient of `B` (envelope theorem, [`Evaluator::objective_and_gradient`])
/// projected on the tangent space of the self-motion manifold, a BFGS quasi-Newton direction (inverse Hessian
/// in joint space, updated with projected gradient differences; reset to steepest descent when the direction
/// is not a descent one), Armijo backtracking, steps capped at `4 initial_step`, every trial projected back
/// onto the pose within the limits. Stops when the projected gradient is below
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
    let (mut b, grad) = eval.objective_and_gradient(&q)?;
    let start_objective = b;
    let mut k = eval.last_stiffness().to_vec();
    let mut iterations = 0;
    let mut stop = if n <= 6 {
        SearchStop::NoNullspace
    } else {
        SearchStop::MaxIterations
    };
    // Inverse-Hessian approximation in joint space (BFGS), acting on tangent vectors; None = scaled identity.
    let mut h: Option<nalgebra::DMatrix<f64>> = None;
    let mut projector = Projector::new(n);
    let mut p = projector.project(chain, &mut data, &mut svd, &q, &grad)?;
    // B of the last iterations, for the stagnation test (decrease below 1e-5 B over 10 iterations).
    let mut history: std::collections::VecDeque<f64> =
        std::collections::VecDeque::with_capacity(11);
    while n > 6 && iterations < options.max_iterations {
        iterations += 1;
        if history.len() > 10 {
            history.pop_front();
        }
        history.push_back(b);
        let pn = p.iter().map(|x| x * x).sum::<f64>().sqrt();
        if pn.is_nan()
            || pn <= 1e-9 * b.max(f64::MIN_POSITIVE)
            || (history.len() > 10 && history[0] - b < 1e-5 * b)
        {
            stop = SearchStop::Converged;
            break;
        }
        // Quasi-Newton direction d = -H p, projected on the tangent space; steepest descent of length
        // `initial_step` when there is no curvature information yet or d is not a descent direction.
        let mut d: Vec<f64> = match &h {
            Some(hm) => {
                let hp = hm * nalgebra::DVector::from_column_slice(&p);
                let hp: Vec<f64> = hp.iter().map(|x| -x).collect();
                projector.project(chain, &mut data, &mut svd, &q, &hp)?
            }
            None => p.iter().map(|x| -options.initial_step * x / pn).collect(),
        };
        let mut slope: f64 = d.iter().zip(&p).map(|(a, b)| a * b).sum();
        if slope.is_nan() || slope >= 0.0 {
            h = None;
            d = p.iter().map(|x| -options.initial_step * x / pn).collect();
            slope = -options.initial_step * pn;
        }
        // Cap the step at 4 initial steps (rad).
        let dn = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        let cap = 4.0 * options.initial_step;
        if dn > cap {
            d.iter_mut().for_each(|x| *x *= cap / dn);
            slope *= cap / dn;
        }
        let dn = dn.min(cap);
        let mut alpha = 1.0;
        let mut accepted = false;
        while alpha * dn >= options.min_step {
            let mut qn: Vec<f64> = (0..n).map(|i| q[i] + alpha * d[i]).collect();
            chain.clamp_to_limits(&mut qn)?;
            if project_to_pose(chain, &mut data, &target, &mut qn, &options.projection).is_ok() {
                let (bn, gn) = eval.objective_and_gradient(&qn)?;
                // Armijo: sufficient decrease along d.
                if bn <= b + 1e-4 * alpha * slope {
                    let pn_new = projector.project(chain, &mut data, &mut svd, &qn, &gn)?;
                    let sv: Vec<f64> = qn.iter().zip(&q).map(|(a, b)| a - b).collect();
                    let yv: Vec<f64> = pn_new.iter().zip(&p).map(|(a, b)| a - b).collect();
                    let sy: f64 = sv.iter().zip(&yv).map(|(a, b)| a * b).sum();
                    let ss: f64 = sv.iter().map(|a| a * a).sum();
                    let yy: f64 = yv.iter().map(|a| a * a).sum();
                    if sy > 1e-10 * (ss * yy).sqrt() {
                        let sv = nalgebra::DVector::from_vec(sv);
                        let yv = nalgebra::DVector::from_vec(yv);
                        let hm = h.get_or_insert_with(|| {
                            // Initial scaling sy / yy (Nocedal-Wright 6.20).
                            nalgebra::DMatrix::identity(n, n) * (sy / yy)
                        });
                        let rho = 1.0 / sy;
                        let hy = &*hm * &yv;
                        let yhy = yv.dot(&hy);
                        // H+ = H - rho (s (Hy)^T + Hy s^T) + (rho^2 y^T H y + rho) s s^T
                        *hm -= rho * (&sv * hy.transpose() + &hy * sv.transpose());
                        *hm += (rho * rho * yhy + rho) * (&sv * sv.transpose());
                    }
                    q = qn;
                    b = bn;
                    p = pn_new;
                    k = eval.last_stiffness().to_vec();
                    accepted = true;
                    break;
                }
                // Re-anchor the warm start at the accepted point.
                eval.set_warm_stiffness(&k);
            }
            alpha *= 0.5;
        }
        if !accepted {
            if h.is_some() {
                // The quasi-Newton model misled (kinks of B where the inner active set changes): retry with
                // steepest descent before giving up.
                h = None;
                continue;
            }
            stop = SearchStop::StepTooSmall;
            break;
        }
    }
    let end = SearchEnd {
        q,
        k,
        start_objective,
        objective: b,
        iterations,
        evaluations: eval.evaluations() - start_evals,
        stop,
    };
    end.into_result(eval, &mut data, &target)
}

/// `(I - J^+ J) g` at `q` (world-aligned spatial Jacobian): by a Cholesky factorisation of `J J^T` when its
/// smallest pivot is above 1e-10 of the largest diagonal entry, else with the orthonormal SVD nullspace basis.
/// The factorisation of the last posture is kept: the search projects two vectors (the new gradient, then the
/// quasi-Newton direction) at every accepted posture.
struct Projector {
    q: Vec<f64>,
    j: nalgebra::Matrix6xX<f64>,
    chol: Option<nalgebra::Cholesky<f64, nalgebra::U6>>,
}

impl Projector {
    fn new(n: usize) -> Self {
        Projector {
            q: Vec::new(),
            j: nalgebra::Matrix6xX::zeros(n),
            chol: None,
        }
    }

    fn project(
        &mut self,
        chain: &vsa_kinematics::Chain,
        data: &mut vsa_kinematics::KinematicsData,
        svd: &mut SvdWorkspace,
        q: &[f64],
        g: &[f64],
    ) -> Result<Vec<f64>> {
        use nalgebra::{Matrix6, Vector6};
        let n = chain.dof();
        if self.q != q {
            let j = vsa_kinematics::compute_jacobian(
                chain,
                data,
                q,
                vsa_kinematics::JacobianFrame::WorldAligned,
            )?;
            self.j.copy_from(j);
            let jjt: Matrix6<f64> = &self.j * self.j.transpose();
            let diag_max = (0..6).map(|i| jjt[(i, i)]).fold(0.0, f64::max);
            self.chol = jjt.cholesky().filter(|ch| {
                let l = ch.l_dirty();
                let dmin = (0..6)
                    .map(|i| l[(i, i)] * l[(i, i)])
                    .fold(f64::INFINITY, f64::min);
                dmin > 1e-10 * diag_max
            });
            self.q.clear();
            self.q.extend_from_slice(q);
        }
        if let Some(ch) = &self.chol {
            let jg: Vector6<f64> = &self.j * nalgebra::DVector::from_column_slice(g);
            let y = ch.solve(&jg);
            let corr = self.j.transpose() * y;
            return Ok((0..n).map(|i| g[i] - corr[i]).collect());
        }
        let basis = nullspace_basis(chain, data, svd, q)?;
        let coords: Vec<f64> = (0..basis.ncols())
            .map(|c| (0..n).map(|i| basis[(i, c)] * g[i]).sum())
            .collect();
        Ok((0..n)
            .map(|i| (0..basis.ncols()).map(|c| basis[(i, c)] * coords[c]).sum())
            .collect())
    }
}

/// Tracking mode: re-optimise from the previous solution `q_prev` after the evaluator's task moved a little
/// ([`Evaluator::set_task`]): `q_prev` is projected onto the new pose with minimal joint motion and the analytic
/// search continues from there with warm-started stiffness and at most `max_iterations` steps (no global
/// search), first step 2 mrad. For use at control rate: on the 10-DoF fixture a 1 mm / 1 deg / 5 % change is
/// followed to within 2e-6 relative of the converged `B` in 3 iterations.
pub fn track<'a>(
    eval: &mut Evaluator<'a>,
    q_prev: &[f64],
    max_iterations: usize,
) -> Result<LocalSearchResult> {
    // A small move needs a small first step: 2 mrad (the global default of 0.1 rad would be backtracked).
    let options = LocalSearchOptions {
        max_iterations,
        warm: true,
        initial_step: 2e-3,
        ..LocalSearchOptions::default()
    };
    local_search_analytic(eval, q_prev, &options)
}
