//! External wrench inputs: a scripted hand push and arbitrary profiles.

use nalgebra::Vector6;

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
