//! What every closed-loop experiment of Fig. 6 starts from: a hand push, a closed force loop, static equilibria
//! (a staircase) and the ablation of the terms of eq. (16), each for the joint stiffness controller (eq. 13)
//! and the two-layer controller (eq. 14-16), beside the ideal displacement `K_C^-1 f`.
//!
//! Setup (documented defaults of [`PushOptions`]): the plant without gravity (an ideally
//! gravity-compensated arm, so that only the stiffness acts), link damping 5 Nms/rad, RK4 at
//! `dt = 1e-4` s, the two-layer controller at a 3 ms Cartesian period. The target stiffness is made exactly
//! realisable at `q_d` by diagonal joint springs ([`realisable_target`]): the best bounded joint stiffness
//! for the desired matrix is computed at `q_d` and the Cartesian stiffness it produces becomes the target of
//! both controllers and of the ideal, so that the comparison isolates the large-deflection effect.

use anyhow::{Result, bail};
use vsa_control::{JointStiffnessOptions, TwoLayerOptions};
use vsa_kinematics::{Chain, JacobianFrame, Pose, TaskSpace, compute_jacobian, solve_ik};
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, SolveOptions, StiffnessSolver, WeightMatrix,
};

use vsa_plant::ActuatorParams;

/// What every experiment starts from: the robot, the pose to hold, the desired stiffness (base axes at the
/// tool point), the joint stiffness bounds and the seed of the inverse kinematics for `x_d`.
#[derive(Debug, Clone)]
pub struct Scenario<'a> {
    /// The robot.
    pub chain: &'a Chain,
    /// The pose to hold.
    pub x_d: Pose,
    /// The desired Cartesian stiffness (6 x 6, base axes at the tool point); replaced by the realisable
    /// target of [`realisable_target`] at `q_d`.
    pub desired: CartesianStiffness,
    /// The joint stiffness bounds of the controllers.
    pub bounds: JointStiffnessBounds,
    /// The seed of `q_d = IK(x_d)`.
    pub q_seed: Vec<f64>,
}

/// Options of the closed-loop experiments, with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct PushOptions {
    /// Number of push directions, equally spaced in the x-y plane starting at +x (default 8).
    pub directions: usize,
    /// Peak force (N, default 40).
    pub peak_force: f64,
    /// Ramp-up and ramp-down time (s, default 1.0: quasi-static).
    pub ramp: f64,
    /// Hold time at the peak (s, default 0.2).
    pub hold: f64,
    /// Integration step (s, default 1e-4).
    pub dt: f64,
    /// Sampling interval of the recorded traces (s, default 5e-3).
    pub sample_every: f64,
    /// Actuator parameters (default: [`ActuatorParams::default`] with link damping 5 Nms/rad).
    pub params: ActuatorParams,
    /// The joint stiffness controller (default [`JointStiffnessOptions::default`]: the bounded optimum).
    pub joint: JointStiffnessOptions,
    /// The two-layer controller (default [`TwoLayerOptions::default`]: 3 ms, the bounded optimum in the
    /// springs, all terms of eq. 16).
    pub two_layer: TwoLayerOptions,
}

impl PushOptions {
    /// Checks every option.
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &str, value: f64, reason: &str| -> Result<()> {
            bail!("invalid push option {name} = {value}: {reason}")
        };
        if self.directions == 0 {
            return bad("directions", 0.0, "need at least one push direction");
        }
        for (name, v) in [
            ("dt", self.dt),
            ("peak_force", self.peak_force),
            ("ramp", self.ramp),
            ("sample_every", self.sample_every),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return bad(name, v, "must be positive and finite");
            }
        }
        if !(self.hold >= 0.0 && self.hold.is_finite()) {
            return bad("hold", self.hold, "must be >= 0 and finite");
        }
        self.two_layer.validate()?;
        if self.two_layer.period < self.dt {
            return bad(
                "two_layer.period",
                self.two_layer.period,
                "must be at least one integration step",
            );
        }
        self.params.validate()?;
        Ok(())
    }
}

impl Default for PushOptions {
    fn default() -> Self {
        PushOptions {
            directions: 8,
            peak_force: 40.0,
            ramp: 1.0,
            hold: 0.2,
            dt: 1e-4,
            sample_every: 5e-3,
            params: ActuatorParams {
                link_damping: 5.0,
                ..ActuatorParams::default()
            },
            joint: JointStiffnessOptions::default(),
            two_layer: TwoLayerOptions::default(),
        }
    }
}

/// Which controller a trace belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControllerKind {
    /// Eq. (13).
    JointStiffness,
    /// Eq. (14)-(16).
    TwoLayer,
}

impl ControllerKind {
    /// Short name for reports (`eq13`, `two-layer`).
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::JointStiffness => "eq13",
            ControllerKind::TwoLayer => "two-layer",
        }
    }
}

/// The Cartesian stiffness that the best bounded diagonal joint stiffness for `desired` produces at `q`
/// (world-aligned Jacobian), with that stiffness: the exactly realisable target closest to `desired`.
pub fn realisable_target(
    chain: &Chain,
    q: &[f64],
    desired: &CartesianStiffness,
    bounds: &JointStiffnessBounds,
) -> Result<(CartesianStiffness, Vec<f64>)> {
    let mut data = chain.new_data();
    let j = TaskSpace::SPATIAL.jacobian(compute_jacobian(
        chain,
        &mut data,
        q,
        JacobianFrame::WorldAligned,
    )?);
    let sol = StiffnessSolver::new().solve(
        &j,
        desired,
        &WeightMatrix::paper_eq17(),
        bounds,
        &SolveOptions::default(),
    )?;
    let target = CartesianStiffness::new(sol.cartesian.clone())?;
    Ok((target, sol.k))
}

/// The common start of every experiment: `q_d = IK(x_d)` from the seed, the realisable target there and
/// its joint stiffness, and the target's compliance (for the ideal displacement).
#[derive(Debug, Clone)]
pub struct Setup {
    /// The equilibrium posture `q_d`.
    pub q_d: Vec<f64>,
    /// The target stiffness (base axes at the tool point), realisable at `q_d`.
    pub target: CartesianStiffness,
    /// The joint stiffness that realises it at `q_d`.
    pub k_d: Vec<f64>,
    /// `target^-1`.
    pub compliance: nalgebra::DMatrix<f64>,
}

impl Setup {
    /// Solves the inverse kinematics (with `ik`) and the realisable target of `scenario`.
    pub fn new(scenario: &Scenario<'_>, ik: &vsa_kinematics::IkOptions) -> Result<Setup> {
        let chain = scenario.chain;
        let mut data = chain.new_data();
        let mut q_d = scenario.q_seed.clone();
        solve_ik(chain, &mut data, &scenario.x_d, &mut q_d, ik)?;
        let (target, k_d) = realisable_target(chain, &q_d, &scenario.desired, &scenario.bounds)?;
        let compliance = target.compliance();
        Ok(Setup {
            q_d,
            target,
            k_d,
            compliance,
        })
    }
}
