//! The actuator model: spring characteristic and actuator parameters with documented defaults.

use crate::{PlantError, Result};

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
