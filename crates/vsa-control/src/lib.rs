//! # vsa-control
//!
//! The controllers of section V of the paper (Albu-Schäffer et al., IROS 2004) for robots with variable,
//! passively compliant joints:
//! - [`JointStiffnessController`], eq. (13): `q_d = IK(x_d)` once, the joint stiffness that realises the
//!   desired Cartesian stiffness at `q_d` (the bounded optimum of `vsa-stiffness`, or `diag(J^T K_C J)`),
//!   both held constant. Locally right, it drifts for large deflections because `J` changes.
//! - [`TwoLayerController`], eq. (14)-(16): a Cartesian loop with period `T_C` (1-6 ms on the DLR robots)
//!   measures `q_C`, computes `J(q_C)`, `f(q_C)` and `dx_C = x_d - f(q_C)` (a proper rotation error, the
//!   rotation vector of `R_d R_C^T`; no quaternion sign flips), and commands for the step the spring
//!   equilibrium `q_C`, the joint stiffness for `K_C` at `q_C`, and in software term 1 of eq. (16),
//!   `J^T(q_C) K_C dx_C`, and term 3, `dq_J^T dJ^T/dq K_C dx_C` with `dq_J = q_C - q` (a software stiffness
//!   evaluated at the joint rate; with a non-diagonal `J^T K_C J` mode also its off-diagonal part).
//!
//! Both consume a [`Measurement`] and return a [`vsa_plant::ActuatorCommand`] (spring equilibrium, joint
//! stiffness, extra torque, software stiffness) that the plant executes; neither looks inside the plant.
//! Stiffness commands outside the actuator range are clamped and counted ([`CommandReport`]), never NaN.
//!
//! Conventions: the desired stiffness is given in base axes at the tool point (world-aligned), translation
//! first, SI units; [`world_aligned_stiffness`] converts one given in tool axes.
//!
//! The experiment of Fig. 6 (hand pushes in the x-y plane) is [`experiment::push_experiment`].

pub mod experiment;

use nalgebra::{DMatrix, Matrix6, Vector6};
use thiserror::Error;
use vsa_kinematics::{
    Chain, IkOptions, JacobianFrame, KinematicsData, Pose, TaskSpace, compute_jacobian,
    compute_jacobian_derivative, pose_error, solve_ik,
};
use vsa_plant::ActuatorCommand;
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, SolveOptions, TrackingSolver, WeightMatrix,
};

/// Everything that can go wrong in `vsa-control`.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A kinematics failure (IK, lengths, non-finite input).
    #[error(transparent)]
    Kinematics(#[from] vsa_kinematics::KinematicsError),
    /// A stiffness failure (singular posture, bounds).
    #[error(transparent)]
    Stiffness(#[from] vsa_stiffness::StiffnessError),
    /// A plant failure in an experiment.
    #[error(transparent)]
    Plant(#[from] vsa_plant::PlantError),
    /// A measurement with the wrong length or a non-finite entry.
    #[error("measurement {what}: {reason}")]
    BadMeasurement {
        /// Which signal.
        what: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A parameter out of range.
    #[error("invalid controller parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The valid range.
        reason: &'static str,
    },
}

/// Shorthand for `Result<T, ControlError>`.
pub type Result<T> = std::result::Result<T, ControlError>;

/// What a controller reads: link positions and velocities (motor positions and the actual stiffness are
/// optional and unused by the controllers here).
#[derive(Debug, Clone, Copy)]
pub struct Measurement<'a> {
    /// Link positions.
    pub q: &'a [f64],
    /// Link velocities.
    pub qd: &'a [f64],
}

impl Measurement<'_> {
    fn check(&self, n: usize) -> Result<()> {
        for (what, v) in [("q", self.q), ("qd", self.qd)] {
            if v.len() != n {
                return Err(ControlError::BadMeasurement {
                    what,
                    reason: format!("{} entries, the chain has {n} joints", v.len()),
                });
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(ControlError::BadMeasurement {
                    what,
                    reason: format!("entry {i} is {}", v[i]),
                });
            }
        }
        Ok(())
    }
}

/// How a controller chooses the diagonal joint stiffness for a Cartesian stiffness `K_C` at a posture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JointStiffnessMode {
    /// The bounded optimum `argmin ||K_C(q, k) - K_C||_G` of `vsa-stiffness` (eq. 12 done right; the
    /// global solve once, warm re-solves afterwards). Default.
    #[default]
    Optimised,
    /// `diag(J^T K_C J)` clamped to the bounds (eq. 2 projected on the diagonal; the two-layer controller
    /// adds the off-diagonal part in software).
    DiagonalOfJtKJ,
}

/// What a controller update reports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CommandReport {
    /// Joints whose stiffness command was clamped to the bounds.
    pub stiffness_saturated: usize,
}

/// `K` given in tool axes at the tool point, expressed in base axes at the tool point for a tool rotation
/// `r`: `blockdiag(R, R) K blockdiag(R, R)^T`.
pub fn world_aligned_stiffness(
    k_tool: &CartesianStiffness,
    r: &nalgebra::Rotation3<f64>,
) -> Result<CartesianStiffness> {
    Ok(k_tool.rotated(&r.inverse())?)
}

/// Shared stiffness selection: the diagonal joint stiffness for `k_c` with Jacobian `j` (world-aligned 6 x n).
#[derive(Debug)]
struct StiffnessChooser {
    mode: JointStiffnessMode,
    bounds: JointStiffnessBounds,
    weights: WeightMatrix,
    tracking: TrackingSolver,
}

impl StiffnessChooser {
    fn new(mode: JointStiffnessMode, bounds: JointStiffnessBounds) -> Self {
        StiffnessChooser {
            mode,
            bounds,
            weights: WeightMatrix::paper_eq17(),
            tracking: TrackingSolver::new(SolveOptions {
                error_vector: false,
                ..SolveOptions::default()
            }),
        }
    }

    /// Writes the (clamped) stiffness into `k`; returns the number of clamped joints.
    fn choose(
        &mut self,
        j: &DMatrix<f64>,
        k_c: &CartesianStiffness,
        k: &mut [f64],
    ) -> Result<usize> {
        let n = j.ncols();
        let mut sat = 0;
        match self.mode {
            JointStiffnessMode::Optimised => {
                let sol = self.tracking.solve(j, k_c, &self.weights, &self.bounds)?;
                // The optimum lies within the bounds by construction (rigid joints: the upper bound).
                for i in 0..n {
                    let (lo, hi) = (self.bounds.k_min()[i], self.bounds.k_max()[i]);
                    let v = sol.k[i];
                    k[i] = if v.is_finite() { v.clamp(lo, hi) } else { hi };
                }
            }
            JointStiffnessMode::DiagonalOfJtKJ => {
                let kc = k_c.matrix();
                for i in 0..n {
                    let ji = j.column(i);
                    let v = (kc * ji).dot(&ji);
                    let (lo, hi) = (self.bounds.k_min()[i], self.bounds.k_max()[i]);
                    let c = if v.is_finite() { v.clamp(lo, hi) } else { hi };
                    if c != v {
                        sat += 1;
                    }
                    k[i] = c;
                }
            }
        }
        Ok(sat)
    }
}

/// Eq. (13): constant spring equilibrium `q_d = IK(x_d)` and constant joint stiffness.
#[derive(Debug)]
pub struct JointStiffnessController {
    command: ActuatorCommand,
    q_d: Vec<f64>,
    report: CommandReport,
}

impl JointStiffnessController {
    /// Solves `q_d = IK(x_d)` from `q_seed` (within the joint limits) and the joint stiffness for `k_c`
    /// (base axes at the tool point) at `q_d`. Errors if the pose is unreachable (with the IK residual) or
    /// singular.
    pub fn new(
        chain: &Chain,
        x_d: &Pose,
        k_c: &CartesianStiffness,
        bounds: JointStiffnessBounds,
        mode: JointStiffnessMode,
        q_seed: &[f64],
    ) -> Result<Self> {
        check_dims(chain, k_c, &bounds)?;
        let mut data = chain.new_data();
        let mut q_d = q_seed.to_vec();
        solve_ik(chain, &mut data, x_d, &mut q_d, &IkOptions::default())?;
        let j = TaskSpace::SPATIAL.jacobian(compute_jacobian(
            chain,
            &mut data,
            &q_d,
            JacobianFrame::WorldAligned,
        )?);
        let mut chooser = StiffnessChooser::new(mode, bounds);
        let mut k = vec![0.0; chain.dof()];
        let sat = chooser.choose(&j, k_c, &mut k)?;
        Ok(JointStiffnessController {
            command: ActuatorCommand::hold(&q_d, &k),
            q_d,
            report: CommandReport {
                stiffness_saturated: sat,
            },
        })
    }

    /// The equilibrium `q_d`.
    pub fn equilibrium(&self) -> &[f64] {
        &self.q_d
    }

    /// The command (constant); the measurement is only validated.
    pub fn update(&mut self, m: &Measurement<'_>) -> Result<(&ActuatorCommand, CommandReport)> {
        m.check(self.q_d.len())?;
        Ok((&self.command, self.report))
    }
}

fn check_dims(
    chain: &Chain,
    k_c: &CartesianStiffness,
    bounds: &JointStiffnessBounds,
) -> Result<()> {
    if k_c.dim() != 6 {
        return Err(ControlError::InvalidParameter {
            name: "Cartesian stiffness dimension",
            value: k_c.dim() as f64,
            reason: "the controllers need a 6 x 6 stiffness",
        });
    }
    if bounds.len() != chain.dof() {
        return Err(ControlError::InvalidParameter {
            name: "joint stiffness bounds (one per joint)",
            value: bounds.len() as f64,
            reason: "need one bound per joint",
        });
    }
    Ok(())
}

/// Eq. (14)-(16): the two-layer controller. Call [`TwoLayerController::update`] once per Cartesian period
/// (the plant runs the returned command in between).
#[derive(Debug)]
pub struct TwoLayerController<'a> {
    chain: &'a Chain,
    x_d: Pose,
    k_c: CartesianStiffness,
    k6: Matrix6<f64>,
    period: f64,
    chooser: StiffnessChooser,
    data: KinematicsData,
    jt: DMatrix<f64>,
    command: ActuatorCommand,
    off_diagonal: bool,
}

impl<'a> TwoLayerController<'a> {
    /// A controller for pose `x_d` and stiffness `k_c` (base axes at the tool point) with Cartesian period
    /// `period` (s, in (0, 0.1]). With [`JointStiffnessMode::DiagonalOfJtKJ`] the off-diagonal part of
    /// `J^T K_C J` is added in software when `off_diagonal_in_software` is set.
    pub fn new(
        chain: &'a Chain,
        x_d: &Pose,
        k_c: &CartesianStiffness,
        bounds: JointStiffnessBounds,
        mode: JointStiffnessMode,
        period: f64,
        off_diagonal_in_software: bool,
    ) -> Result<Self> {
        check_dims(chain, k_c, &bounds)?;
        if !(period > 0.0 && period <= 0.1) {
            return Err(ControlError::InvalidParameter {
                name: "Cartesian period",
                value: period,
                reason: "must be in (0, 0.1] s (1-6 ms is typical)",
            });
        }
        let n = chain.dof();
        let kc = k_c.matrix();
        Ok(TwoLayerController {
            chain,
            x_d: *x_d,
            k_c: k_c.clone(),
            k6: Matrix6::from_fn(|i, j| kc[(i, j)]),
            period,
            chooser: StiffnessChooser::new(mode, bounds),
            data: chain.new_data(),
            jt: DMatrix::zeros(6, n),
            command: ActuatorCommand {
                equilibrium: vec![0.0; n],
                stiffness: vec![0.0; n],
                torque: vec![0.0; n],
                coupling: vec![0.0; n * n],
            },
            off_diagonal: off_diagonal_in_software && mode == JointStiffnessMode::DiagonalOfJtKJ,
        })
    }

    /// The Cartesian period (s).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// One Cartesian cycle at the measured `q_C`: equilibrium `q_C`, stiffness for `K_C` at `q_C`, term 1
    /// of eq. (16) as a constant torque and term 3 (plus the off-diagonal stiffness if configured) as the
    /// software stiffness acting on `q_C - q`.
    pub fn update(&mut self, m: &Measurement<'_>) -> Result<(&ActuatorCommand, CommandReport)> {
        let n = self.chain.dof();
        m.check(n)?;
        let q_c = m.q;
        compute_jacobian_derivative(self.chain, &mut self.data, q_c, JacobianFrame::WorldAligned)?;
        let dx = pose_error(&self.x_d, self.data.tool_pose());
        TaskSpace::SPATIAL.select_jacobian(self.data.jacobian(), &mut self.jt);
        let sat = self
            .chooser
            .choose(&self.jt, &self.k_c, &mut self.command.stiffness)?;
        let w: Vector6<f64> = self.k6 * dx;
        let j = self.data.jacobian();
        for i in 0..n {
            self.command.equilibrium[i] = q_c[i];
            // Term 1: J^T K_C dx_C.
            self.command.torque[i] = j.column(i).dot(&w);
        }
        // Term 3: (K_G)_{i l} = (dJ_i / dq_l) . (K_C dx_C), applied to dq_J = q_C - q.
        let tensor = self.data.dj_dq_tensor();
        for l in 0..n {
            for i in 0..n {
                let mut s = 0.0;
                for r in 0..6 {
                    s += tensor[(r, l * n + i)] * w[r];
                }
                self.command.coupling[i * n + l] = s;
            }
        }
        if self.off_diagonal {
            for i in 0..n {
                let kji = self.k6 * j.column(i);
                for l in 0..n {
                    if l != i {
                        self.command.coupling[i * n + l] += j.column(l).dot(&kji);
                    }
                }
            }
        }
        Ok((
            &self.command,
            CommandReport {
                stiffness_saturated: sat,
            },
        ))
    }
}
