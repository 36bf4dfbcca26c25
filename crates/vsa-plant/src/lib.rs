//! # vsa-plant
//!
//! A simulated variable-stiffness-actuator (VSA) robot: the rigid-body dynamics of a [`Chain`]
//! (`vsa_kinematics::dynamics`), an elastic transmission with adjustable stiffness in every joint, the motor
//! position servo and the stiffness-adjusting motor, an external wrench at the tool, and fixed-step
//! integration (semi-implicit Euler or RK4).
//!
//! ## Model
//! For each joint `i`, with link position `q_i`, motor (spring equilibrium) position `theta_i` and current
//! stiffness `k_i`:
//! - spring torque `tau_s,i = k_i (theta_i - q_i)` ([`SpringModel::Linear`]) or, for an antagonistic pair of
//!   exponential springs, `tau_s,i = (k_i / a) sinh(a (theta_i - q_i))` ([`SpringModel::Antagonistic`]): two
//!   springs `c sinh(a x)` pre-tensioned against each other give `2 c cosh(a b) sinh(a delta)`, whose slope at
//!   zero deflection `k = 2 c a cosh(a b)` is set by the co-contraction `b`; the stiffness grows as
//!   `k cosh(a delta)` with the deflection;
//! - link side: `M(q) qdd + C(q, qd) qd + g(q) = tau_s - d qd + J^T(q) F_ext + tau_extra`, with link damping
//!   `d`, the tool wrench `F_ext` (base axes at the tool point, force first) and the command's extra torque
//!   `tau_extra = torque + K_s (theta_cmd - q)` (an ideal torque in parallel to the spring: a constant part
//!   and an optional n x n software stiffness `K_s` evaluated at the joint rate, i.e. every integration
//!   stage, as a low-level joint controller would);
//! - motor: `theta` follows the command through a critically damped (by default) second-order servo
//!   `theta_dd = w^2 (theta_cmd - theta) - 2 zeta w theta_d`, `w = 2 pi bandwidth` (the spring's reaction
//!   does not load the servo: a stiff position-controlled motor);
//! - stiffness: `k` follows the command clamped to `[k_min, k_max]` through a first-order lag with time
//!   constant `stiffness_time_constant`, its rate limited to `stiffness_rate_limit`.
//!
//! Defaults ([`ActuatorParams::default`]) are of the class of the DLR FSJ / VSA joints of the paper's era:
//! stiffness 10 .. 5000 Nm/rad, the full range in about 0.25 s, a 30 Hz motor position loop, link damping
//! 2 Nms/rad. They are representative, not a datasheet.
//!
//! ## Energy
//! [`Plant::energy`] is `T + V_gravity + V_springs` (`V = k delta^2 / 2`, or `(k / a^2)(cosh(a delta) - 1)`);
//! with no damping, constant motor positions and stiffness and no external input it is conserved.
//!
//! Nothing allocates in [`Plant::step`].

use nalgebra::Vector6;
use thiserror::Error;
use vsa_kinematics::{
    Chain, DynamicsData, KinematicsData, KinematicsError, forward_dynamics_with_tool_wrench,
    kinetic_energy, potential_energy,
};

/// Everything that can go wrong in `vsa-plant`.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PlantError {
    /// A kinematics or dynamics failure.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// A parameter out of range.
    #[error("invalid plant parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The valid range.
        reason: &'static str,
    },
    /// A vector of the wrong length or with non-finite entries.
    #[error("{what}: {reason}")]
    InvalidInput {
        /// Which input.
        what: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The state became non-finite (unstable step size).
    #[error("simulation diverged at t = {time} s (non-finite state; reduce dt or add damping)")]
    Diverged {
        /// Simulated time.
        time: f64,
    },
}

/// Shorthand for `Result<T, PlantError>`.
pub type Result<T> = std::result::Result<T, PlantError>;

/// The spring characteristic of the elastic transmissions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpringModel {
    /// `tau = k delta`.
    Linear,
    /// `tau = (k / a) sinh(a delta)`, the antagonistic pair of exponential springs; `a` in 1/rad (> 0).
    Antagonistic {
        /// Nonlinearity (1/rad).
        a: f64,
    },
}

impl SpringModel {
    /// Spring torque for deflection `delta = theta - q` and stiffness `k`.
    pub fn torque(self, k: f64, delta: f64) -> f64 {
        match self {
            SpringModel::Linear => k * delta,
            SpringModel::Antagonistic { a } => k / a * (a * delta).sinh(),
        }
    }

    /// Local stiffness `d tau / d delta`.
    pub fn stiffness(self, k: f64, delta: f64) -> f64 {
        match self {
            SpringModel::Linear => k,
            SpringModel::Antagonistic { a } => k * (a * delta).cosh(),
        }
    }

    /// Stored energy.
    pub fn energy(self, k: f64, delta: f64) -> f64 {
        match self {
            SpringModel::Linear => 0.5 * k * delta * delta,
            SpringModel::Antagonistic { a } => k / (a * a) * ((a * delta).cosh() - 1.0),
        }
    }
}

/// Actuator parameters (the same for every joint), with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorParams {
    /// Lowest stiffness (Nm/rad or N/m, default 10).
    pub k_min: f64,
    /// Highest stiffness (default 5000).
    pub k_max: f64,
    /// Time constant of the stiffness-adjusting motor (s, default 0.05).
    pub stiffness_time_constant: f64,
    /// Largest rate of stiffness change (per second, default 20000, the full range in 0.25 s).
    pub stiffness_rate_limit: f64,
    /// Bandwidth of the motor position servo (Hz, default 30).
    pub motor_bandwidth_hz: f64,
    /// Damping ratio of the motor servo (default 1, critically damped).
    pub motor_damping_ratio: f64,
    /// Viscous link-side damping (Nms/rad, default 2): the `D_J qd` of eq. (13), "inherently available in
    /// the joint springs by design or added by control". Below about 1 Nms/rad the two-layer controller of
    /// `vsa-control` (3 ms Cartesian period, 30 Hz motor servo) is unstable on the LWR4 fixture: the spring
    /// equilibrium chasing the measured posture through the servo lag is a delayed positive position
    /// feedback.
    pub link_damping: f64,
    /// Spring characteristic (default linear).
    pub spring: SpringModel,
}

impl Default for ActuatorParams {
    fn default() -> Self {
        ActuatorParams {
            k_min: 10.0,
            k_max: 5000.0,
            stiffness_time_constant: 0.05,
            stiffness_rate_limit: 20000.0,
            motor_bandwidth_hz: 30.0,
            motor_damping_ratio: 1.0,
            link_damping: 2.0,
            spring: SpringModel::Linear,
        }
    }
}

impl ActuatorParams {
    /// Checks every parameter.
    pub fn validate(&self) -> Result<()> {
        let bad = |name, value: f64, reason| {
            Err(PlantError::InvalidParameter {
                name,
                value,
                reason,
            })
        };
        if !(self.k_min > 0.0 && self.k_min.is_finite()) {
            return bad("k_min", self.k_min, "must be positive and finite");
        }
        if !(self.k_max >= self.k_min && self.k_max.is_finite()) {
            return bad("k_max", self.k_max, "must be finite and >= k_min");
        }
        if !(self.stiffness_time_constant > 0.0 && self.stiffness_time_constant.is_finite()) {
            return bad(
                "stiffness_time_constant",
                self.stiffness_time_constant,
                "must be positive",
            );
        }
        if self.stiffness_rate_limit.is_nan() || self.stiffness_rate_limit <= 0.0 {
            return bad(
                "stiffness_rate_limit",
                self.stiffness_rate_limit,
                "must be positive",
            );
        }
        if !(self.motor_bandwidth_hz > 0.0 && self.motor_bandwidth_hz.is_finite()) {
            return bad(
                "motor_bandwidth_hz",
                self.motor_bandwidth_hz,
                "must be positive",
            );
        }
        if !(self.motor_damping_ratio >= 0.0 && self.motor_damping_ratio.is_finite()) {
            return bad(
                "motor_damping_ratio",
                self.motor_damping_ratio,
                "must be >= 0",
            );
        }
        if !(self.link_damping >= 0.0 && self.link_damping.is_finite()) {
            return bad("link_damping", self.link_damping, "must be >= 0");
        }
        if let SpringModel::Antagonistic { a } = self.spring
            && !(a > 0.0 && a.is_finite())
        {
            return bad("spring a", a, "must be positive");
        }
        Ok(())
    }
}

/// What the plant executes each step (per joint): spring equilibrium (motor position command), stiffness
/// command, and an extra torque in parallel to the spring.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorCommand {
    /// Motor position commands `theta_cmd` (rad or m).
    pub equilibrium: Vec<f64>,
    /// Stiffness commands (clamped to the actuator range by the plant, see [`StepReport`]).
    pub stiffness: Vec<f64>,
    /// Extra joint torques (Nm or N).
    pub torque: Vec<f64>,
    /// Optional software stiffness `K_s` (n x n, row-major; empty for none): adds `K_s (theta_cmd - q)` to
    /// the joint torques at the joint rate.
    pub coupling: Vec<f64>,
}

impl ActuatorCommand {
    /// Hold `q` with stiffness `k` and no extra torque.
    pub fn hold(q: &[f64], k: &[f64]) -> Self {
        ActuatorCommand {
            equilibrium: q.to_vec(),
            stiffness: k.to_vec(),
            torque: vec![0.0; q.len()],
            coupling: Vec::new(),
        }
    }
}

/// The integration scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Semi-implicit (symplectic) Euler: velocities first, positions with the new velocities.
    SemiImplicitEuler,
    /// Classical fourth-order Runge-Kutta (default).
    #[default]
    Rk4,
}

/// What one step reports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepReport {
    /// Number of joints whose stiffness command was outside `[k_min, k_max]` and was clamped.
    pub stiffness_saturated: usize,
}

/// The state of the plant.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantState {
    /// Time (s).
    pub time: f64,
    /// Link positions.
    pub q: Vec<f64>,
    /// Link velocities.
    pub qd: Vec<f64>,
    /// Motor positions (spring equilibria).
    pub theta: Vec<f64>,
    /// Motor velocities.
    pub theta_d: Vec<f64>,
    /// Current stiffnesses.
    pub k: Vec<f64>,
}

/// The simulated VSA robot. Holds the state, the command being executed and the external wrench.
#[derive(Debug, Clone)]
pub struct Plant<'a> {
    chain: &'a Chain,
    params: ActuatorParams,
    integrator: Integrator,
    state: PlantState,
    command: ActuatorCommand,
    k_target: Vec<f64>,
    wrench: Vector6<f64>,
    dynamics: DynamicsData,
    kin: KinematicsData,
    // RK4 stages: derivative buffers [qd, qdd, thd, thdd, kd] per stage, and a trial state.
    stages: Vec<[Vec<f64>; 5]>,
    trial: PlantState,
    tau: Vec<f64>,
}

fn check(what: &'static str, v: &[f64], n: usize) -> Result<()> {
    if v.len() != n {
        return Err(PlantError::InvalidInput {
            what,
            reason: format!("has {} entries, the chain has {n} joints", v.len()),
        });
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(PlantError::InvalidInput {
            what,
            reason: format!("entry {i} is {}, not finite", v[i]),
        });
    }
    Ok(())
}

/// The joint torque of joint `i` at state `s` under `cmd`: spring, minus link damping, plus the command's
/// extra torque and its software stiffness row `(K_s (theta_cmd - q))_i` (empty `K_s`: none).
fn joint_torque(p: &ActuatorParams, cmd: &ActuatorCommand, s: &PlantState, i: usize) -> f64 {
    let spring = p.spring.torque(s.k[i], s.theta[i] - s.q[i]);
    let mut tau = spring - p.link_damping * s.qd[i] + cmd.torque[i];
    let n = s.q.len();
    if let Some(row) = cmd.coupling.get(i * n..(i + 1) * n) {
        tau += row
            .iter()
            .zip(cmd.equilibrium.iter().zip(&s.q))
            .map(|(k, (e, q))| k * (e - q))
            .sum::<f64>();
    }
    tau
}

impl<'a> Plant<'a> {
    /// A plant at rest at `q0` (motors at `q0`, springs relaxed) with stiffness `k0` (clamped to the range).
    pub fn new(
        chain: &'a Chain,
        params: ActuatorParams,
        integrator: Integrator,
        q0: &[f64],
        k0: &[f64],
    ) -> Result<Self> {
        params.validate()?;
        let n = chain.dof();
        check("q0", q0, n)?;
        check("k0", k0, n)?;
        let k: Vec<f64> = k0
            .iter()
            .map(|k| k.clamp(params.k_min, params.k_max))
            .collect();
        let state = PlantState {
            time: 0.0,
            q: q0.to_vec(),
            qd: vec![0.0; n],
            theta: q0.to_vec(),
            theta_d: vec![0.0; n],
            k: k.clone(),
        };
        let zeros = || vec![0.0; n];
        Ok(Plant {
            chain,
            params,
            integrator,
            trial: state.clone(),
            state,
            command: ActuatorCommand::hold(q0, &k),
            k_target: k,
            wrench: Vector6::zeros(),
            dynamics: DynamicsData::new(chain),
            kin: chain.new_data(),
            stages: (0..4)
                .map(|_| [zeros(), zeros(), zeros(), zeros(), zeros()])
                .collect(),
            tau: zeros(),
        })
    }

    /// The chain.
    pub fn chain(&self) -> &'a Chain {
        self.chain
    }

    /// The actuator parameters.
    pub fn params(&self) -> &ActuatorParams {
        &self.params
    }

    /// The current state.
    pub fn state(&self) -> &PlantState {
        &self.state
    }

    /// Replaces the state (e.g. to start from a deflected posture). Errors on wrong lengths or non-finite
    /// values.
    pub fn set_state(&mut self, state: PlantState) -> Result<()> {
        let n = self.chain.dof();
        for (what, v) in [
            ("state.q", &state.q),
            ("state.qd", &state.qd),
            ("state.theta", &state.theta),
            ("state.theta_d", &state.theta_d),
            ("state.k", &state.k),
        ] {
            check(what, v, n)?;
        }
        self.state = state;
        Ok(())
    }

    /// Sets the gravity vector of the dynamics (m/s^2, base frame; default `(0, 0, -9.81)`).
    pub fn set_gravity(&mut self, g: nalgebra::Vector3<f64>) {
        self.dynamics.gravity = g;
    }

    /// Sets the external wrench at the tool point (base axes, force first: `(f, n)`). Errors on NaN/inf.
    pub fn set_wrench(&mut self, w: Vector6<f64>) -> Result<()> {
        check("external wrench", w.as_slice(), 6)?;
        self.wrench = w;
        Ok(())
    }

    /// Sets the command executed from now on. Stiffness commands outside the actuator range are clamped
    /// (the count is reported); NaN/inf or wrong lengths are errors and leave the previous command in place.
    pub fn set_command(&mut self, cmd: &ActuatorCommand) -> Result<StepReport> {
        let n = self.chain.dof();
        check("command.equilibrium", &cmd.equilibrium, n)?;
        check("command.stiffness", &cmd.stiffness, n)?;
        check("command.torque", &cmd.torque, n)?;
        if !cmd.coupling.is_empty() {
            check("command.coupling (n x n)", &cmd.coupling, n * n)?;
        }
        let mut sat = 0;
        for (t, &k) in self.k_target.iter_mut().zip(&cmd.stiffness) {
            let c = k.clamp(self.params.k_min, self.params.k_max);
            if c != k {
                sat += 1;
            }
            *t = c;
        }
        self.command.equilibrium.copy_from_slice(&cmd.equilibrium);
        self.command.stiffness.copy_from_slice(&cmd.stiffness);
        self.command.torque.copy_from_slice(&cmd.torque);
        self.command.coupling.clear();
        self.command.coupling.extend_from_slice(&cmd.coupling);
        Ok(StepReport {
            stiffness_saturated: sat,
        })
    }

    /// Derivatives of `s` into stage `si`.
    fn derivatives(&mut self, si: usize, trial: bool) -> Result<()> {
        let n = self.chain.dof();
        let s = if trial { &self.trial } else { &self.state };
        let p = self.params;
        // Joint torques: springs, damping, the command's torque and software stiffness (evaluated at this
        // stage's state: the joint rate); the external wrench enters the forward dynamics as J^T w (one
        // kinematics pass for both).
        for i in 0..n {
            self.tau[i] = joint_torque(&p, &self.command, s, i);
        }
        let qdd = forward_dynamics_with_tool_wrench(
            self.chain,
            &mut self.dynamics,
            &s.q,
            &s.qd,
            &self.tau,
            &self.wrench,
        )?;
        let w = 2.0 * std::f64::consts::PI * p.motor_bandwidth_hz;
        let st = &mut self.stages[si];
        for i in 0..n {
            st[0][i] = s.qd[i];
            st[1][i] = qdd[i];
            st[2][i] = s.theta_d[i];
            st[3][i] = w * w * (self.command.equilibrium[i] - s.theta[i])
                - 2.0 * p.motor_damping_ratio * w * s.theta_d[i];
            st[4][i] = ((self.k_target[i] - s.k[i]) / p.stiffness_time_constant)
                .clamp(-p.stiffness_rate_limit, p.stiffness_rate_limit);
        }
        Ok(())
    }

    /// trial = state + h * stage[si].
    fn trial_from(&mut self, si: usize, h: f64) {
        let st = &self.stages[si];
        let (s, t) = (&self.state, &mut self.trial);
        for i in 0..s.q.len() {
            t.q[i] = s.q[i] + h * st[0][i];
            t.qd[i] = s.qd[i] + h * st[1][i];
            t.theta[i] = s.theta[i] + h * st[2][i];
            t.theta_d[i] = s.theta_d[i] + h * st[3][i];
            t.k[i] = s.k[i] + h * st[4][i];
        }
    }

    /// Advances the simulation by `dt` seconds with the current command and wrench.
    pub fn step(&mut self, dt: f64) -> Result<()> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(PlantError::InvalidParameter {
                name: "dt",
                value: dt,
                reason: "must be positive and finite",
            });
        }
        let n = self.chain.dof();
        match self.integrator {
            Integrator::SemiImplicitEuler => {
                self.derivatives(0, false)?;
                let st = &self.stages[0];
                let s = &mut self.state;
                for i in 0..n {
                    s.qd[i] += dt * st[1][i];
                    s.q[i] += dt * s.qd[i];
                    s.theta_d[i] += dt * st[3][i];
                    s.theta[i] += dt * s.theta_d[i];
                    s.k[i] += dt * st[4][i];
                }
            }
            Integrator::Rk4 => {
                self.derivatives(0, false)?;
                self.trial_from(0, 0.5 * dt);
                self.derivatives(1, true)?;
                self.trial_from(1, 0.5 * dt);
                self.derivatives(2, true)?;
                self.trial_from(2, dt);
                self.derivatives(3, true)?;
                let s = &mut self.state;
                let [a, b, c, d] = [
                    &self.stages[0],
                    &self.stages[1],
                    &self.stages[2],
                    &self.stages[3],
                ];
                let comb = |x: usize, i: usize| {
                    dt / 6.0 * (a[x][i] + 2.0 * b[x][i] + 2.0 * c[x][i] + d[x][i])
                };
                for i in 0..n {
                    s.q[i] += comb(0, i);
                    s.qd[i] += comb(1, i);
                    s.theta[i] += comb(2, i);
                    s.theta_d[i] += comb(3, i);
                    s.k[i] += comb(4, i);
                }
            }
        }
        let s = &mut self.state;
        for k in s.k.iter_mut() {
            *k = k.clamp(self.params.k_min, self.params.k_max);
        }
        s.time += dt;
        let finite =
            s.q.iter()
                .chain(&s.qd)
                .chain(&s.theta)
                .chain(&s.theta_d)
                .all(|x| x.is_finite());
        if !finite {
            return Err(PlantError::Diverged { time: s.time });
        }
        Ok(())
    }

    /// Total mechanical energy `T + V_gravity + V_springs` (J).
    pub fn energy(&mut self) -> Result<f64> {
        let s = &self.state;
        let t = kinetic_energy(self.chain, &mut self.dynamics, &s.q, &s.qd)?;
        let v = potential_energy(self.chain, &mut self.dynamics, &s.q)?;
        let springs: f64 = (0..s.q.len())
            .map(|i| self.params.spring.energy(s.k[i], s.theta[i] - s.q[i]))
            .sum();
        Ok(t + v + springs)
    }

    /// Tool pose at the current state.
    pub fn tool_pose(&mut self) -> Result<vsa_kinematics::Pose> {
        Ok(*vsa_kinematics::forward_kinematics(
            self.chain,
            &mut self.kin,
            &self.state.q,
        )?)
    }

    /// The joint torques the actuators apply at the current state, without the external wrench: spring,
    /// minus link damping, plus the command's `torque + K_s (theta_cmd - q)`. This is the `tau` of the
    /// model's link-side equation (the dynamics add `J^T F_ext`).
    pub fn applied_torques(&self) -> Vec<f64> {
        (0..self.state.q.len())
            .map(|i| joint_torque(&self.params, &self.command, &self.state, i))
            .collect()
    }

    /// Spring torques at the current state (what joint torque sensors would measure).
    pub fn spring_torques(&self) -> Vec<f64> {
        let s = &self.state;
        (0..s.q.len())
            .map(|i| self.params.spring.torque(s.k[i], s.theta[i] - s.q[i]))
            .collect()
    }
}

/// A scripted "hand push": the force ramps up linearly along `direction` to `peak` over `ramp` seconds
/// (starting at `start`), is held for `hold` seconds and ramps down over `ramp` seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandPush {
    /// Unit direction of the force (base axes).
    pub direction: nalgebra::Vector3<f64>,
    /// Peak force (N).
    pub peak: f64,
    /// Start time (s).
    pub start: f64,
    /// Ramp duration (s), up and down.
    pub ramp: f64,
    /// Hold duration (s).
    pub hold: f64,
}

impl HandPush {
    /// The force magnitude at time `t`.
    pub fn magnitude(&self, t: f64) -> f64 {
        let x = t - self.start;
        let r = self.ramp.max(f64::MIN_POSITIVE);
        if x <= 0.0 {
            0.0
        } else if x < r {
            self.peak * x / r
        } else if x < r + self.hold {
            self.peak
        } else if x < 2.0 * r + self.hold {
            self.peak * (2.0 * r + self.hold - x) / r
        } else {
            0.0
        }
    }

    /// The wrench at time `t` (force only, no moment).
    pub fn wrench(&self, t: f64) -> Vector6<f64> {
        let f = self.direction * self.magnitude(t);
        Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0)
    }

    /// When the push is over.
    pub fn end(&self) -> f64 {
        self.start + 2.0 * self.ramp + self.hold
    }
}

/// An arbitrary wrench profile: any `Fn(t) -> wrench`.
pub trait WrenchProfile {
    /// The wrench (base axes at the tool point, force first) at time `t`.
    fn wrench(&self, t: f64) -> Vector6<f64>;
}

impl WrenchProfile for HandPush {
    fn wrench(&self, t: f64) -> Vector6<f64> {
        HandPush::wrench(self, t)
    }
}

impl<F: Fn(f64) -> Vector6<f64>> WrenchProfile for F {
    fn wrench(&self, t: f64) -> Vector6<f64> {
        self(t)
    }
}

/// A recording of a simulation: time, link positions, tool position and total energy per sample.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct History {
    /// Sample times (s).
    pub time: Vec<f64>,
    /// Link positions per sample.
    pub q: Vec<Vec<f64>>,
    /// Tool positions (base frame, m) per sample.
    pub tool_position: Vec<[f64; 3]>,
    /// Total energy per sample (J), see [`Plant::energy`].
    pub energy: Vec<f64>,
}

impl History {
    /// Appends the plant's current state.
    pub fn record(&mut self, plant: &mut Plant<'_>) -> Result<()> {
        let p = plant.tool_pose()?.translation.vector;
        let e = plant.energy()?;
        let s = plant.state();
        self.time.push(s.time);
        self.q.push(s.q.clone());
        self.tool_position.push([p.x, p.y, p.z]);
        self.energy.push(e);
        Ok(())
    }
}
