//! The experiment of Fig. 6: a hand force applied slowly at the tool in several directions of the x-y plane,
//! for the joint stiffness controller (eq. 13) and the two-layer controller (eq. 14-16), beside the ideal
//! displacement `K_C^-1 f`.
//!
//! Setup (documented defaults of [`PushOptions`]): the plant of `vsa-plant` without gravity (an ideally
//! gravity-compensated arm, so that only the stiffness acts), link damping 5 Nms/rad, RK4 at
//! `dt = 1e-4` s, the two-layer controller at a 3 ms Cartesian period. The target stiffness is made exactly
//! realisable at `q_d` by diagonal joint springs ([`realisable_target`]): the best bounded joint stiffness
//! for the desired matrix is computed at `q_d` and the Cartesian stiffness it produces becomes the target of
//! both controllers and of the ideal, so that the comparison isolates the large-deflection effect.

use nalgebra::{Vector3, Vector6};
use vsa_kinematics::{Chain, JacobianFrame, Pose, TaskSpace, compute_jacobian, solve_ik};
use vsa_plant::{ActuatorParams, HandPush, Integrator, Plant};
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, SolveOptions, StiffnessSolver, WeightMatrix,
};

use crate::{
    ControlError, JointStiffnessController, JointStiffnessMode, Measurement, Result,
    TwoLayerController,
};

/// Options of [`push_experiment`], with documented defaults.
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
    /// Cartesian period of the two-layer controller (s, default 3e-3).
    pub cartesian_period: f64,
    /// Sampling interval of the recorded traces (s, default 5e-3).
    pub sample_every: f64,
    /// Actuator parameters (default: [`ActuatorParams::default`] with link damping 5 Nms/rad).
    pub params: ActuatorParams,
}

impl PushOptions {
    /// Checks every option.
    pub fn validate(&self) -> Result<()> {
        let bad = |name, value: f64, reason| {
            Err(ControlError::InvalidParameter {
                name,
                value,
                reason,
            })
        };
        if self.directions == 0 {
            return bad("directions", 0.0, "need at least one push direction");
        }
        if !(self.dt > 0.0 && self.dt.is_finite()) {
            return bad("dt", self.dt, "must be positive and finite");
        }
        for (name, v) in [
            ("peak_force", self.peak_force),
            ("ramp", self.ramp),
            ("cartesian_period", self.cartesian_period),
            ("sample_every", self.sample_every),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return bad(name, v, "must be positive and finite");
            }
        }
        if !(self.hold >= 0.0 && self.hold.is_finite()) {
            return bad("hold", self.hold, "must be >= 0 and finite");
        }
        if self.cartesian_period < self.dt {
            return bad(
                "cartesian_period",
                self.cartesian_period,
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
            cartesian_period: 3e-3,
            sample_every: 5e-3,
            params: ActuatorParams {
                link_damping: 5.0,
                ..ActuatorParams::default()
            },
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

/// One push: samples of the force and of the tool's x-y displacement from `x_d`.
#[derive(Debug, Clone, PartialEq)]
pub struct PushTrace {
    /// The controller.
    pub controller: ControllerKind,
    /// Push direction (degrees from +x).
    pub direction_deg: f64,
    /// Sample times (s).
    pub time: Vec<f64>,
    /// Force vector (N, base axes) per sample.
    pub force: Vec<[f64; 3]>,
    /// Tool displacement from the desired position (m, base axes) per sample.
    pub displacement: Vec<[f64; 3]>,
    /// The ideal displacement `(K_C^-1 (f, 0))_translation` per sample.
    pub ideal: Vec<[f64; 3]>,
    /// Net work `integral f . dx` over the whole push (J): ~0 for a conservative, slowly pushed system
    /// (minus what the link damping dissipates).
    pub net_work: f64,
    /// Work put in up to the peak (J), the scale of `net_work`.
    pub peak_work: f64,
    /// Energy dissipated by the link damping over the push (J): for a conservative controller
    /// `net_work - dissipated` ~ 0.
    pub dissipated: f64,
    /// Number of stiffness commands clamped to the bounds (summed over updates).
    pub saturated: usize,
}

impl PushTrace {
    /// Relative stiffness error `|d - d_ideal| / |d_ideal|` at the peak force, at the end of the hold (the
    /// last sample with the largest force magnitude, the most settled one).
    pub fn peak_error(&self) -> f64 {
        let i = self.peak_index();
        rel_err(&self.displacement[i], &self.ideal[i])
    }

    /// Index of the last sample with the largest force magnitude.
    pub fn peak_index(&self) -> usize {
        let (i, _) = self
            .force
            .iter()
            .enumerate()
            .map(|(i, f)| (i, f[0] * f[0] + f[1] * f[1] + f[2] * f[2]))
            .fold((0, -1.0), |a, b| if b.1 >= a.1 { b } else { a });
        i
    }

    /// `(|d_ideal|, relative error)` for every sample of the ramp up with a force above 5 % of the peak: the
    /// stiffness error versus the displacement magnitude.
    pub fn error_versus_displacement(&self) -> Vec<(f64, f64)> {
        let fmax = self
            .force
            .iter()
            .map(|f| (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt())
            .fold(0.0, f64::max);
        let mut out = Vec::new();
        let mut prev = 0.0;
        for i in 0..self.force.len() {
            let f = self.force[i];
            let fm = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
            if fm < prev {
                break; // ramp up only
            }
            prev = fm;
            if fm > 0.05 * fmax {
                let ideal = self.ideal[i];
                let d = (ideal[0] * ideal[0] + ideal[1] * ideal[1] + ideal[2] * ideal[2]).sqrt();
                out.push((d, rel_err(&self.displacement[i], &ideal)));
            }
        }
        out
    }
}

fn rel_err(d: &[f64; 3], ideal: &[f64; 3]) -> f64 {
    let e =
        ((d[0] - ideal[0]).powi(2) + (d[1] - ideal[1]).powi(2) + (d[2] - ideal[2]).powi(2)).sqrt();
    let n = (ideal[0].powi(2) + ideal[1].powi(2) + ideal[2].powi(2)).sqrt();
    if n > 0.0 { e / n } else { 0.0 }
}

/// The result of [`push_experiment`].
#[derive(Debug, Clone)]
pub struct PushResult {
    /// The equilibrium posture `q_d`.
    pub q_d: Vec<f64>,
    /// The joint stiffness of eq. (13) at `q_d`.
    pub k_d: Vec<f64>,
    /// The target stiffness (base axes at the tool point), realisable at `q_d`.
    pub target: CartesianStiffness,
    /// One trace per controller and direction (eq. 13 first, then the two-layer controller).
    pub traces: Vec<PushTrace>,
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

/// The common start of every experiment: `q_d = IK(x_d)` from `q_seed`, the realisable target there and its
/// joint stiffness, and the target's compliance (for the ideal displacement).
struct Setup {
    q_d: Vec<f64>,
    target: CartesianStiffness,
    k_d: Vec<f64>,
    compliance: nalgebra::DMatrix<f64>,
}

fn setup(
    chain: &Chain,
    x_d: &Pose,
    desired: &CartesianStiffness,
    bounds: &JointStiffnessBounds,
    q_seed: &[f64],
) -> Result<Setup> {
    let mut data = chain.new_data();
    let mut q_d = q_seed.to_vec();
    solve_ik(
        chain,
        &mut data,
        x_d,
        &mut q_d,
        &vsa_kinematics::IkOptions::default(),
    )?;
    let (target, k_d) = realisable_target(chain, &q_d, desired, bounds)?;
    let compliance = target.compliance();
    Ok(Setup {
        q_d,
        target,
        k_d,
        compliance,
    })
}

/// Runs the pushes for both controllers. `x_d` is reached by IK from `q_seed`; `desired` (base axes at the
/// tool point) is replaced by the realisable target of [`realisable_target`].
pub fn push_experiment(
    chain: &Chain,
    x_d: &Pose,
    desired: &CartesianStiffness,
    bounds: &JointStiffnessBounds,
    q_seed: &[f64],
    options: &PushOptions,
) -> Result<PushResult> {
    options.validate()?;
    let setup = setup(chain, x_d, desired, bounds, q_seed)?;
    let mut traces = Vec::new();
    for kind in [ControllerKind::JointStiffness, ControllerKind::TwoLayer] {
        for d in 0..options.directions {
            let angle = 360.0 * d as f64 / options.directions as f64;
            let dir = Vector3::new(angle.to_radians().cos(), angle.to_radians().sin(), 0.0);
            let push = HandPush {
                direction: dir,
                peak: options.peak_force,
                start: 0.0,
                ramp: options.ramp,
                hold: options.hold,
            };
            traces.push(simulate(
                chain,
                x_d,
                bounds,
                &setup,
                kind,
                &push,
                push.end(),
                options,
            )?);
        }
    }
    Ok(PushResult {
        q_d: setup.q_d,
        k_d: setup.k_d,
        target: setup.target,
        traces,
    })
}

/// One simulation of `kind` under the wrench profile `push` until `end` (s), from the common `setup`.
#[allow(clippy::too_many_arguments)]
fn simulate(
    chain: &Chain,
    x_d: &Pose,
    bounds: &JointStiffnessBounds,
    setup: &Setup,
    kind: ControllerKind,
    push: &dyn vsa_plant::WrenchProfile,
    end: f64,
    o: &PushOptions,
) -> Result<PushTrace> {
    let Setup {
        q_d,
        target,
        k_d,
        compliance,
    } = setup;
    let k0: Vec<f64> = k_d
        .iter()
        .map(|k| if k.is_finite() { *k } else { o.params.k_max })
        .collect();
    let mut plant = Plant::new(chain, o.params, Integrator::Rk4, q_d, &k0)?;
    plant.set_gravity(Vector3::zeros());
    let mut eq13 = None;
    let mut two = None;
    match kind {
        ControllerKind::JointStiffness => {
            eq13 = Some(JointStiffnessController::new(
                chain,
                x_d,
                target,
                bounds.clone(),
                JointStiffnessMode::Optimised,
                q_d,
            )?)
        }
        ControllerKind::TwoLayer => {
            two = Some(TwoLayerController::new(
                chain,
                x_d,
                target,
                bounds.clone(),
                JointStiffnessMode::Optimised,
                o.cartesian_period,
                false,
            )?)
        }
    }
    let steps = (end / o.dt).round() as usize;
    let per_cart = ((o.cartesian_period / o.dt).round() as usize).max(1);
    let per_sample = ((o.sample_every / o.dt).round() as usize).max(1);
    let p_d = x_d.translation.vector;
    let mut trace = PushTrace {
        controller: kind,
        direction_deg: 0.0,
        time: Vec::new(),
        force: Vec::new(),
        displacement: Vec::new(),
        ideal: Vec::new(),
        net_work: 0.0,
        peak_work: 0.0,
        dissipated: 0.0,
        saturated: 0,
    };
    let mut prev_x = plant.tool_pose()?.translation.vector;
    let mut work = 0.0;
    let mut fmax = 0.0;
    for s in 0..=steps {
        let t = s as f64 * o.dt;
        if s % per_cart == 0 {
            let st = plant.state();
            let m = Measurement {
                q: &st.q,
                qd: &st.qd,
            };
            let (cmd, rep) = match (&mut eq13, &mut two) {
                (Some(c), _) => c.update(&m)?,
                (_, Some(c)) => c.update(&m)?,
                _ => unreachable!("one controller is set"),
            };
            let cmd = cmd.clone();
            trace.saturated += rep.stiffness_saturated;
            plant.set_command(&cmd)?;
        }
        let w = push.wrench(t);
        plant.set_wrench(w)?;
        let x = plant.tool_pose()?.translation.vector;
        let f = Vector3::new(w[0], w[1], w[2]);
        work += f.dot(&(x - prev_x));
        prev_x = x;
        if f.norm() >= fmax {
            fmax = f.norm();
            trace.peak_work = work;
        }
        if s % per_sample == 0 {
            let ideal = compliance
                * nalgebra::DVector::from_column_slice(
                    Vector6::new(w[0], w[1], w[2], 0.0, 0.0, 0.0).as_slice(),
                );
            let d = x - p_d;
            trace.time.push(t);
            trace.force.push([w[0], w[1], w[2]]);
            trace.displacement.push([d.x, d.y, d.z]);
            trace.ideal.push([ideal[0], ideal[1], ideal[2]]);
        }
        if s < steps {
            let d = o.params.link_damping;
            trace.dissipated += d * plant.state().qd.iter().map(|v| v * v).sum::<f64>() * o.dt;
            plant.step(o.dt)?;
        }
    }
    trace.net_work = work;
    if let Some(f) = trace.force.iter().find(|f| f[0] != 0.0 || f[1] != 0.0) {
        trace.direction_deg = f[1].atan2(f[0]).to_degrees().rem_euclid(360.0);
    }
    Ok(trace)
}

/// Net work over a closed loop in force space that encloses area: the force ramps up along `from_deg` to
/// `options.peak_force` (`options.ramp` s), turns at constant magnitude to `to_deg` (`options.ramp` s),
/// holds (`options.hold` s) and ramps down. A conservative (potential) stiffness returns all the work except
/// what the damping dissipates: `net_work - dissipated ~ 0`. Returns one trace per controller (eq. 13, then
/// two-layer).
#[allow(clippy::too_many_arguments)]
pub fn loop_experiment(
    chain: &Chain,
    x_d: &Pose,
    desired: &CartesianStiffness,
    bounds: &JointStiffnessBounds,
    q_seed: &[f64],
    from_deg: f64,
    to_deg: f64,
    options: &PushOptions,
) -> Result<Vec<PushTrace>> {
    options.validate()?;
    let setup = setup(chain, x_d, desired, bounds, q_seed)?;
    let (r, h, f) = (options.ramp, options.hold, options.peak_force);
    let (a0, a1) = (from_deg.to_radians(), to_deg.to_radians());
    let profile = move |t: f64| {
        let (mag, ang) = if t < r {
            (f * t / r, a0)
        } else if t < 2.0 * r {
            (f, a0 + (a1 - a0) * (t - r) / r)
        } else if t < 2.0 * r + h {
            (f, a1)
        } else if t < 3.0 * r + h {
            (f * (3.0 * r + h - t) / r, a1)
        } else {
            (0.0, a1)
        };
        Vector6::new(mag * ang.cos(), mag * ang.sin(), 0.0, 0.0, 0.0, 0.0)
    };
    let end = 3.0 * r + h + h;
    [ControllerKind::JointStiffness, ControllerKind::TwoLayer]
        .into_iter()
        .map(|kind| simulate(chain, x_d, bounds, &setup, kind, &profile, end, options))
        .collect()
}

/// One controller's static equilibria of [`staircase_experiment`]: `(|displacement| in m, relative error)` per
/// force level.
pub type Staircase = (ControllerKind, Vec<(f64, f64)>);

/// Stiffness error versus deflection from static equilibria: the force along `direction_deg` steps through
/// `levels` (N; each reached by a 0.5 s ramp and held for `options.hold` s), and at the end of each hold
/// the displacement is compared with the ideal `K_C^-1 f`. Returns, per controller (eq. 13, then two-layer),
/// `(|displacement| in m, relative error)` per level.
#[allow(clippy::too_many_arguments)]
pub fn staircase_experiment(
    chain: &Chain,
    x_d: &Pose,
    desired: &CartesianStiffness,
    bounds: &JointStiffnessBounds,
    q_seed: &[f64],
    direction_deg: f64,
    levels: &[f64],
    options: &PushOptions,
) -> Result<Vec<Staircase>> {
    options.validate()?;
    if levels.is_empty() || levels.iter().any(|f| !f.is_finite()) {
        return Err(ControlError::InvalidParameter {
            name: "levels",
            value: levels.len() as f64,
            reason: "need at least one finite force level",
        });
    }
    let setup = setup(chain, x_d, desired, bounds, q_seed)?;
    let ramp = 0.5;
    let hold = options.hold.max(0.2);
    let lv = levels.to_vec();
    let a = direction_deg.to_radians();
    let profile = move |t: f64| {
        let seg = ramp + hold;
        let i = ((t / seg).floor() as usize).min(lv.len() - 1);
        let prev = if i == 0 { 0.0 } else { lv[i - 1] };
        let x = t - i as f64 * seg;
        let mag = if x < ramp {
            prev + (lv[i] - prev) * x / ramp
        } else {
            lv[i]
        };
        Vector6::new(mag * a.cos(), mag * a.sin(), 0.0, 0.0, 0.0, 0.0)
    };
    let end = levels.len() as f64 * (ramp + hold);
    let mut out = Vec::new();
    for kind in [ControllerKind::JointStiffness, ControllerKind::TwoLayer] {
        let tr = simulate(chain, x_d, bounds, &setup, kind, &profile, end, options)?;
        let mut pts = Vec::new();
        for i in 0..levels.len() {
            let t_end = (i + 1) as f64 * (ramp + hold) - 0.5 * options.sample_every;
            let k = tr.time.iter().rposition(|&t| t <= t_end).unwrap_or(0);
            let d = tr.displacement[k];
            pts.push((
                (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt(),
                rel_err(&d, &tr.ideal[k]),
            ));
        }
        out.push((kind, pts));
    }
    Ok(out)
}
