//! Inverse kinematics to a tool pose (Levenberg-Marquardt with joint limits) and the projection of a
//! configuration back onto `f(q) = x_d` with minimal joint motion.

use nalgebra::{Matrix6, Vector6};

use crate::error::{KinematicsError, Result, check_finite, check_vector};
use crate::kinematics::{JacobianFrame, KinematicsData, compute_jacobian, forward_kinematics};
use crate::model::Chain;
use crate::se3::{Pose, pose_error};
use crate::task::TaskSpace;

/// Whether the solver keeps the joints inside their position limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LimitHandling {
    /// Start from the seed clamped into the limits and keep every iterate inside them (joints that sit on a
    /// limit and are pushed outwards are frozen for that step).
    #[default]
    Enforce,
    /// Ignore the limits.
    Ignore,
}

/// Options of [`solve_ik`] and [`project_to_pose`]; every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Which pose components must match (default: all six).
    pub task: TaskSpace,
    /// Maximum number of linearised steps, accepted or rejected (default 200).
    pub max_iterations: usize,
    /// Converged when the position error norm is at most this (m, default 1e-12).
    pub position_tolerance: f64,
    /// ... and the rotation error angle is at most this (rad, default 1e-12).
    pub rotation_tolerance: f64,
    /// Initial factor `mu` of the error-dependent damping `lambda = mu * |e|^2 + 1e-14` (default 1e-2). It is
    /// decreased after a successful step and increased tenfold after a rejected one.
    pub damping: f64,
    /// Largest joint change of one step, infinity norm (rad or m, default 0.5).
    pub max_step: f64,
    /// Joint limit handling (default: enforce).
    pub limits: LimitHandling,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            task: TaskSpace::SPATIAL,
            max_iterations: 200,
            position_tolerance: 1e-12,
            rotation_tolerance: 1e-12,
            damping: 1e-2,
            max_step: 0.5,
            limits: LimitHandling::Enforce,
        }
    }
}

impl IkOptions {
    /// Options for [`project_to_pose`]: tiny damping, so each step is the minimum-norm Gauss-Newton step, and
    /// small steps (0.2).
    pub fn projection() -> Self {
        IkOptions {
            damping: 1e-8,
            max_step: 0.2,
            ..Self::default()
        }
    }

    fn validate(&self) -> Result<()> {
        let pos = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(KinematicsError::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be finite and > 0",
                })
            }
        };
        pos("IkOptions::position_tolerance", self.position_tolerance)?;
        pos("IkOptions::rotation_tolerance", self.rotation_tolerance)?;
        pos("IkOptions::damping", self.damping)?;
        pos("IkOptions::max_step", self.max_step)?;
        if self.max_iterations == 0 {
            return Err(KinematicsError::InvalidParameter {
                name: "IkOptions::max_iterations",
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        Ok(())
    }
}

/// How a successful solve ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkReport {
    /// Linearised steps taken (accepted and rejected).
    pub iterations: usize,
    /// Forward-kinematics evaluations.
    pub evaluations: usize,
    /// Final position error norm over the task's translational components (m).
    pub position_error: f64,
    /// Final rotation error angle over the task's rotational components (rad).
    pub rotation_error: f64,
}

/// Position and rotation parts of the selected error.
fn split_error(task: &TaskSpace, e: &Vector6<f64>) -> (f64, f64) {
    let (mut p, mut r) = (0.0, 0.0);
    for &row in task.rows() {
        if row < 3 {
            p += e[row] * e[row];
        } else {
            r += e[row] * e[row];
        }
    }
    (p.sqrt(), r.sqrt())
}

/// Solves `f(q) = target` for the components in `options.task`, starting from the seed in `q` and writing the
/// solution back into `q`.
///
/// Levenberg-Marquardt on the world-aligned error twist `[p_d - p; log(R_d R^T)]` with error-dependent
/// damping; each step is `dq = J^T (J J^T + lambda I)^-1 e` (the damped minimum-norm step), so the
/// iteration becomes Gauss-Newton near the solution and converges quadratically. On failure `q` holds the
/// best configuration found and the error carries its residual.
///
/// Uses `data` for FK and Jacobians; allocates nothing.
pub fn solve_ik(
    chain: &Chain,
    data: &mut KinematicsData,
    target: &Pose,
    q: &mut [f64],
    options: &IkOptions,
) -> Result<IkReport> {
    options.validate()?;
    check_vector("q (IK seed)", q, chain.dof())?;
    check_finite("target translation", target.translation.vector.as_slice())?;
    check_finite("target rotation", target.rotation.matrix().as_slice())?;
    if data.dof() != chain.dof() {
        return Err(KinematicsError::DimensionMismatch {
            what: "KinematicsData (created for another chain)",
            expected: chain.dof(),
            got: data.dof(),
        });
    }
    let n = chain.dof();
    let task = options.task;
    let m = task.dim();
    let enforce = options.limits == LimitHandling::Enforce;
    if enforce {
        chain.clamp_to_limits(q)?;
    }
    let lower = chain.lower_limits();
    let upper = chain.upper_limits();

    let mut dq = std::mem::take(&mut data.scratch_dq);
    let mut trial = std::mem::take(&mut data.scratch_q);

    let mut evaluations = 1;
    let pose = *forward_kinematics(chain, data, q)?;
    let mut e = task.select_vector(&pose_error(target, &pose));
    let mut cost = e.norm_squared();
    let mut mu = options.damping;
    let mut iterations = 0;
    let mut reason = "iteration limit reached";
    let mut need_jacobian = true;

    let result = loop {
        let full = pose_error(target, data.tool_pose());
        let (pe, re) = split_error(&task, &full);
        if pe <= options.position_tolerance && re <= options.rotation_tolerance {
            break Ok(IkReport {
                iterations,
                evaluations,
                position_error: pe,
                rotation_error: re,
            });
        }
        if iterations >= options.max_iterations {
            break Err((pe, re));
        }
        if need_jacobian {
            compute_jacobian(chain, data, q, JacobianFrame::WorldAligned)?;
            need_jacobian = false;
        }
        iterations += 1;
        let jac = data.jacobian();
        let lambda = mu * cost + 1e-14;

        // Active set: freeze joints on a limit that the step pushes outwards, then re-solve.
        let mut frozen: u64 = 0;
        let mut solved = false;
        for _ in 0..=n.min(63) {
            let mut a = Matrix6::<f64>::identity();
            for r in 0..m {
                for c in 0..=r {
                    let mut s = 0.0;
                    for j in 0..n {
                        if j < 64 && frozen & (1 << j) != 0 {
                            continue;
                        }
                        s += jac[(task.rows()[r], j)] * jac[(task.rows()[c], j)];
                    }
                    if r == c {
                        s += lambda;
                    }
                    a[(r, c)] = s;
                    a[(c, r)] = s;
                }
            }
            let Some(chol) = a.cholesky() else {
                break;
            };
            let y = chol.solve(&e);
            let mut newly = false;
            for j in 0..n {
                let fj = j < 64 && frozen & (1 << j) != 0;
                let mut s = 0.0;
                if !fj {
                    for r in 0..m {
                        s += jac[(task.rows()[r], j)] * y[r];
                    }
                }
                dq[j] = s;
                if enforce
                    && !fj
                    && j < 64
                    && ((q[j] <= lower[j] && s < 0.0) || (q[j] >= upper[j] && s > 0.0))
                {
                    frozen |= 1 << j;
                    newly = true;
                }
            }
            if !newly {
                solved = true;
                break;
            }
        }
        if !solved {
            mu *= 10.0;
            if mu > 1e12 {
                reason = "damping saturated (singular or unreachable target)";
                let (pe, re) = split_error(&task, &full);
                break Err((pe, re));
            }
            continue;
        }
        let step_inf = dq.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let scale = if step_inf > options.max_step {
            options.max_step / step_inf
        } else {
            1.0
        };
        for j in 0..n {
            let mut v = q[j] + scale * dq[j];
            if enforce {
                v = v.clamp(lower[j], upper[j]);
            }
            trial[j] = v;
        }
        evaluations += 1;
        let tpose = *forward_kinematics(chain, data, &trial)?;
        let te = task.select_vector(&pose_error(target, &tpose));
        let tcost = te.norm_squared();
        if tcost < cost {
            q.copy_from_slice(&trial);
            e = te;
            cost = tcost;
            mu = (mu * 0.1).max(1e-12);
            need_jacobian = true;
        } else {
            // Restore the data to the accepted configuration.
            evaluations += 1;
            forward_kinematics(chain, data, q)?;
            mu *= 10.0;
            if mu > 1e12 || step_inf * scale < 1e-15 {
                reason = if step_inf * scale < 1e-15 {
                    "no further progress (local minimum or joint limits)"
                } else {
                    "damping saturated (singular or unreachable target)"
                };
                let (pe, re) = split_error(&task, &full);
                break Err((pe, re));
            }
        }
    };
    data.scratch_dq = dq;
    data.scratch_q = trial;
    match result {
        Ok(r) => Ok(r),
        Err((position_error, rotation_error)) => Err(KinematicsError::IkFailed {
            position_error,
            rotation_error,
            iterations,
            reason,
        }),
    }
}

/// Moves `q` back onto `f(q) = target` with (to first order) minimal joint motion: Gauss-Newton with
/// minimum-norm steps, within the joint limits. This is what a nullspace walk calls after each step along
/// the nullspace basis (which changes the pose at second order).
///
/// Equivalent to [`solve_ik`] with [`IkOptions::projection`]; `options` may override those settings.
pub fn project_to_pose(
    chain: &Chain,
    data: &mut KinematicsData,
    target: &Pose,
    q: &mut [f64],
    options: &IkOptions,
) -> Result<IkReport> {
    solve_ik(chain, data, target, q, options)
}
