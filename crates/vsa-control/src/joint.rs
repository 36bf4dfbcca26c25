//! Eq. (13): the joint stiffness controller, a constant command.

use vsa_kinematics::{
    Chain, IkOptions, JacobianFrame, Pose, TaskSpace, compute_jacobian, solve_ik,
};
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds};

use crate::chooser::{JointStiffnessMode, StiffnessChooser};
use crate::{ActuatorCommand, CommandReport, Controller, Measurement, Result, check_dims};

/// Options of [`JointStiffnessController::new`], with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointStiffnessOptions {
    /// How the joint stiffness is chosen at `q_d` (default [`JointStiffnessMode::Optimised`]).
    pub mode: JointStiffnessMode,
    /// The inverse kinematics for `q_d = IK(x_d)` (default [`IkOptions::default`]).
    pub ik: IkOptions,
}

/// Eq. (13): constant spring equilibrium `q_d = IK(x_d)` and constant joint stiffness (with
/// [`JointStiffnessMode::JtKJWithSoftwareOffDiagonal`] also a constant software stiffness about `q_d`).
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
        q_seed: &[f64],
        options: &JointStiffnessOptions,
    ) -> Result<Self> {
        check_dims(chain, k_c, &bounds)?;
        let mut data = chain.new_data();
        let mut q_d = q_seed.to_vec();
        solve_ik(chain, &mut data, x_d, &mut q_d, &options.ik)?;
        let j = TaskSpace::SPATIAL.jacobian(compute_jacobian(
            chain,
            &mut data,
            &q_d,
            JacobianFrame::WorldAligned,
        )?);
        let mut chooser = StiffnessChooser::new(options.mode, bounds);
        let n = chain.dof();
        let mut command = ActuatorCommand::hold(&q_d, &vec![0.0; n]);
        if options.mode == JointStiffnessMode::JtKJWithSoftwareOffDiagonal {
            command.coupling = vec![0.0; n * n];
        }
        let sat = chooser.choose(&j, k_c, &mut command.stiffness, &mut command.coupling)?;
        Ok(JointStiffnessController {
            command,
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
}

impl Controller for JointStiffnessController {
    /// The command (constant); the measurement is only validated.
    fn update(&mut self, m: &Measurement<'_>) -> Result<(&ActuatorCommand, CommandReport)> {
        m.check(self.q_d.len())?;
        Ok((&self.command, self.report))
    }

    /// `None`: the command never changes.
    fn period(&self) -> Option<f64> {
        None
    }
}
