//! Inverse kinematics to a tool pose (Levenberg-Marquardt with joint limits) and the projection of a
//! configuration back onto `f(q) = x_d` with minimal joint motion.

use nalgebra::{Matrix6, Matrix6xX, Vector6};

use crate::error::{IkFailure, KinematicsError, Result, check_finite, check_vector};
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

/// What does not change during one solve.
struct Problem<'a> {
    chain: &'a Chain,
    target: &'a Pose,
    options: &'a IkOptions,
    enforce: bool,
}

/// The buffers one solve writes, taken from [`KinematicsData`] for its duration.
struct Buffers {
    /// The damped least-squares step (n).
    dq: Vec<f64>,
    /// The trial configuration `q + scale * dq` (n).
    trial: Vec<f64>,
    /// Joints frozen by the active set in the current step (n).
    frozen: Vec<bool>,
}

/// The Levenberg-Marquardt iterate.
struct LmState {
    /// Selected error twist at the accepted configuration (first `m` entries).
    e: Vector6<f64>,
    /// `|e|^2`.
    cost: f64,
    /// Damping factor.
    mu: f64,
    iterations: usize,
    evaluations: usize,
    need_jacobian: bool,
}

/// How the iteration ended: converged, or failed with the residual (position, rotation) and the reason.
type Outcome = std::result::Result<(f64, f64), (f64, f64, IkFailure)>;

/// Solves `f(q) = target` for the components in `options.task`, starting from the seed in `q` and writing the
/// solution back into `q`.
///
/// Levenberg-Marquardt on the world-aligned error twist `[p_d - p; log(R_d R^T)]` with error-dependent
/// damping; each step is `dq = J^T (J J^T + lambda I)^-1 e` (the damped minimum-norm step), so the
/// iteration becomes Gauss-Newton near the solution and converges quadratically. On failure `q` holds the
/// best configuration found and the error ([`KinematicsError::IkFailed`]) carries its residual and an
/// [`IkFailure`].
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
    let problem = Problem {
        chain,
        target,
        options,
        enforce: options.limits == LimitHandling::Enforce,
    };
    if problem.enforce {
        chain.clamp_to_limits(q)?;
    }
    let mut bufs = Buffers {
        dq: std::mem::take(&mut data.scratch_dq),
        trial: std::mem::take(&mut data.scratch_q),
        frozen: std::mem::take(&mut data.scratch_frozen),
    };
    let result = run(&problem, data, q, &mut bufs);
    data.scratch_dq = bufs.dq;
    data.scratch_q = bufs.trial;
    data.scratch_frozen = bufs.frozen;
    let (outcome, state) = result?;
    match outcome {
        Ok((position_error, rotation_error)) => Ok(IkReport {
            iterations: state.iterations,
            evaluations: state.evaluations,
            position_error,
            rotation_error,
        }),
        Err((position_error, rotation_error, reason)) => Err(KinematicsError::IkFailed {
            position_error,
            rotation_error,
            iterations: state.iterations,
            reason,
        }),
    }
}

/// The iteration from the seed `q` until it converges or fails.
fn run(
    p: &Problem<'_>,
    data: &mut KinematicsData,
    q: &mut [f64],
    bufs: &mut Buffers,
) -> Result<(Outcome, LmState)> {
    let pose = *forward_kinematics(p.chain, data, q)?;
    let e = p.options.task.select_vector(&pose_error(p.target, &pose));
    let mut state = LmState {
        e,
        cost: e.norm_squared(),
        mu: p.options.damping,
        iterations: 0,
        evaluations: 1,
        need_jacobian: true,
    };
    loop {
        if let Some(outcome) = iterate(p, data, q, bufs, &mut state)? {
            return Ok((outcome, state));
        }
    }
}

/// One linearised step: `Some` when the iteration ends here.
fn iterate(
    p: &Problem<'_>,
    data: &mut KinematicsData,
    q: &mut [f64],
    bufs: &mut Buffers,
    s: &mut LmState,
) -> Result<Option<Outcome>> {
    let o = p.options;
    let (pe, re) = split_error(&o.task, &pose_error(p.target, data.tool_pose()));
    if pe <= o.position_tolerance && re <= o.rotation_tolerance {
        return Ok(Some(Ok((pe, re))));
    }
    if s.iterations >= o.max_iterations {
        return Ok(Some(Err((pe, re, IkFailure::IterationLimit))));
    }
    if s.need_jacobian {
        compute_jacobian(p.chain, data, q, JacobianFrame::WorldAligned)?;
        s.need_jacobian = false;
    }
    s.iterations += 1;
    let lambda = s.mu * s.cost + 1e-14;
    if !damped_step(p, data.jacobian(), &s.e, lambda, q, bufs) {
        s.mu *= 10.0;
        if s.mu > 1e12 {
            return Ok(Some(Err((pe, re, IkFailure::DampingSaturated))));
        }
        return Ok(None);
    }
    let stalled = try_step(p, data, q, bufs, s)?;
    if s.mu > 1e12 || stalled {
        let reason = if stalled {
            IkFailure::NoProgress
        } else {
            IkFailure::DampingSaturated
        };
        return Ok(Some(Err((pe, re, reason))));
    }
    Ok(None)
}

/// The damped minimum-norm step `dq = J^T (J J^T + lambda I)^-1 e` into `bufs.dq`, with an active set:
/// joints on a limit that the step pushes outwards are frozen and the step is solved again. `false` if the
/// system could not be solved (Cholesky failed, or the active set did not settle).
fn damped_step(
    p: &Problem<'_>,
    jac: &Matrix6xX<f64>,
    e: &Vector6<f64>,
    lambda: f64,
    q: &[f64],
    bufs: &mut Buffers,
) -> bool {
    let (lower, upper) = (p.chain.lower_limits(), p.chain.upper_limits());
    let rows = p.options.task.rows();
    let (n, m) = (p.chain.dof(), rows.len());
    bufs.frozen.fill(false);
    for _ in 0..=n {
        let mut a = Matrix6::<f64>::identity();
        for r in 0..m {
            for c in 0..=r {
                let mut s = 0.0;
                for j in (0..n).filter(|&j| !bufs.frozen[j]) {
                    s += jac[(rows[r], j)] * jac[(rows[c], j)];
                }
                if r == c {
                    s += lambda;
                }
                a[(r, c)] = s;
                a[(c, r)] = s;
            }
        }
        let Some(chol) = a.cholesky() else {
            return false;
        };
        let y = chol.solve(e);
        let mut newly = false;
        for j in 0..n {
            let fj = bufs.frozen[j];
            let mut s = 0.0;
            if !fj {
                for r in 0..m {
                    s += jac[(rows[r], j)] * y[r];
                }
            }
            bufs.dq[j] = s;
            if p.enforce && !fj && ((q[j] <= lower[j] && s < 0.0) || (q[j] >= upper[j] && s > 0.0))
            {
                bufs.frozen[j] = true;
                newly = true;
            }
        }
        if !newly {
            return true;
        }
    }
    false
}

/// Takes the step `bufs.dq` (scaled to `max_step`, clamped into the limits) if it lowers the cost, and
/// adapts the damping. Returns whether the step was negligible (below 1e-15) and rejected.
fn try_step(
    p: &Problem<'_>,
    data: &mut KinematicsData,
    q: &mut [f64],
    bufs: &mut Buffers,
    s: &mut LmState,
) -> Result<bool> {
    let (lower, upper) = (p.chain.lower_limits(), p.chain.upper_limits());
    let step_inf = bufs.dq.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let scale = if step_inf > p.options.max_step {
        p.options.max_step / step_inf
    } else {
        1.0
    };
    for j in 0..q.len() {
        let mut v = q[j] + scale * bufs.dq[j];
        if p.enforce {
            v = v.clamp(lower[j], upper[j]);
        }
        bufs.trial[j] = v;
    }
    s.evaluations += 1;
    let tpose = *forward_kinematics(p.chain, data, &bufs.trial)?;
    let te = p.options.task.select_vector(&pose_error(p.target, &tpose));
    let tcost = te.norm_squared();
    if tcost < s.cost {
        q.copy_from_slice(&bufs.trial);
        s.e = te;
        s.cost = tcost;
        s.mu = (s.mu * 0.1).max(1e-12);
        s.need_jacobian = true;
        return Ok(false);
    }
    // Restore the data to the accepted configuration.
    s.evaluations += 1;
    forward_kinematics(p.chain, data, q)?;
    s.mu *= 10.0;
    Ok(step_inf * scale < 1e-15)
}

/// Moves `q` back onto `f(q) = target` with (to first order) minimal joint motion: Gauss-Newton with
/// minimum-norm steps, within the joint limits. This is what a nullspace walk calls after each step along
/// the nullspace basis (which changes the pose at second order).
///
/// The same iteration as [`solve_ik`] with the caller's `options`; pass [`IkOptions::projection`] (tiny
/// damping, small steps) for the minimal-motion behaviour described here.
pub fn project_to_pose(
    chain: &Chain,
    data: &mut KinematicsData,
    target: &Pose,
    q: &mut [f64],
    options: &IkOptions,
) -> Result<IkReport> {
    solve_ik(chain, data, target, q, options)
}
