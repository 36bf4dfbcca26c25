//! The experiments of Fig. 6: hand pushes, a closed force loop and static equilibria (a staircase).

use anyhow::{Result, bail};
use nalgebra::{Vector3, Vector6};
use vsa_plant::HandPush;

use super::run::{ControllerSpec, simulate};
use super::setup::{ControllerKind, PushOptions, Scenario, Setup};
use super::trace::{PushTrace, rel_err};

/// The result of [`push_experiment`].
#[derive(Debug, Clone)]
pub struct PushResult {
    /// One trace per controller and direction (eq. 13 first, then the two-layer controller).
    pub traces: Vec<PushTrace>,
}

/// Runs the pushes (`options.directions` of them, each ramped to `options.peak_force`, held and
/// released) for both controllers. `x_d` is reached by IK from the seed; the desired stiffness is replaced
/// by the realisable target of [`super::setup::realisable_target`].
pub fn push_experiment(scenario: &Scenario<'_>, options: &PushOptions) -> Result<PushResult> {
    options.validate()?;
    let setup = Setup::new(scenario, &options.joint.ik)?;
    let mut traces = Vec::new();
    for spec in ControllerSpec::both(options) {
        for d in 0..options.directions {
            let push = hand_push(360.0 * d as f64 / options.directions as f64, options);
            traces.push(simulate(
                scenario,
                &setup,
                spec,
                &push,
                push.end(),
                options,
            )?);
        }
    }
    Ok(PushResult { traces })
}

/// The push of `options` along `angle_deg` (from +x in the x-y plane), starting at t = 0.
pub fn hand_push(angle_deg: f64, options: &PushOptions) -> HandPush {
    let a = angle_deg.to_radians();
    HandPush {
        direction: Vector3::new(a.cos(), a.sin(), 0.0),
        peak: options.peak_force,
        start: 0.0,
        ramp: options.ramp,
        hold: options.hold,
    }
}

/// A closed loop in force space that encloses area (see [`loop_experiment`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceLoop {
    /// The direction of the first ramp (degrees from +x in the x-y plane).
    pub from_deg: f64,
    /// The direction the force turns to at constant magnitude (degrees).
    pub to_deg: f64,
}

impl ForceLoop {
    /// The wrench at time `t` for the ramp, hold and peak of `o`; and the end time of the loop (s).
    pub fn profile(&self, o: &PushOptions) -> (impl Fn(f64) -> Vector6<f64> + use<>, f64) {
        let (r, h, f) = (o.ramp, o.hold, o.peak_force);
        let (a0, a1) = (self.from_deg.to_radians(), self.to_deg.to_radians());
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
        (profile, 3.0 * r + 2.0 * h)
    }
}

/// Net work over a closed loop in force space: the force ramps up along `from_deg` to
/// `options.peak_force` (`options.ramp` s), turns at constant magnitude to `to_deg` (`options.ramp` s),
/// holds (`options.hold` s), ramps down and rests (`options.hold` s). A conservative (potential) stiffness
/// returns all the work except what the damping dissipates: `net_work - dissipated ~ 0`. Returns one trace
/// per controller (eq. 13, then two-layer).
pub fn loop_experiment(
    scenario: &Scenario<'_>,
    force_loop: &ForceLoop,
    options: &PushOptions,
) -> Result<Vec<PushTrace>> {
    options.validate()?;
    let setup = Setup::new(scenario, &options.joint.ik)?;
    let (profile, end) = force_loop.profile(options);
    ControllerSpec::both(options)
        .into_iter()
        .map(|spec| simulate(scenario, &setup, spec, &profile, end, options))
        .collect()
}

/// The force levels of [`staircase_experiment`].
#[derive(Debug, Clone, PartialEq)]
pub struct Staircase {
    /// The force direction (degrees from +x in the x-y plane).
    pub direction_deg: f64,
    /// The force levels (N), each reached by a 0.5 s ramp from the previous one and held for
    /// `max(options.hold, 0.2)` s.
    pub levels: Vec<f64>,
}

/// One controller's static equilibria of [`staircase_experiment`]: `(|displacement| in m, relative error)`
/// per force level.
pub type StaircasePoints = (ControllerKind, Vec<(f64, f64)>);

/// Stiffness error versus deflection from static equilibria: the force steps through the levels of
/// `staircase`, and at the end of each hold the displacement is compared with the ideal `K_C^-1 f`.
/// Returns, per controller (eq. 13, then two-layer), `(|displacement| in m, relative error)` per level.
pub fn staircase_experiment(
    scenario: &Scenario<'_>,
    staircase: &Staircase,
    options: &PushOptions,
) -> Result<Vec<StaircasePoints>> {
    options.validate()?;
    let levels = &staircase.levels;
    if levels.is_empty() || levels.iter().any(|f| !f.is_finite()) {
        bail!(
            "invalid staircase: {} force levels, need at least one, all finite",
            levels.len()
        );
    }
    let setup = Setup::new(scenario, &options.joint.ik)?;
    let ramp = 0.5;
    let hold = options.hold.max(0.2);
    let lv = levels.clone();
    let a = staircase.direction_deg.to_radians();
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
    for spec in ControllerSpec::both(options) {
        let tr = simulate(scenario, &setup, spec, &profile, end, options)?;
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
        out.push((tr.controller, pts));
    }
    Ok(out)
}
