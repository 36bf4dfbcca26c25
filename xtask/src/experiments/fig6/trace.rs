//! The recording of one closed-loop run under a wrench profile.

use super::setup::ControllerKind;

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
    /// A trace of `controller` with no samples yet.
    pub fn empty(controller: ControllerKind) -> Self {
        PushTrace {
            controller,
            direction_deg: 0.0,
            time: Vec::new(),
            force: Vec::new(),
            displacement: Vec::new(),
            ideal: Vec::new(),
            net_work: 0.0,
            peak_work: 0.0,
            dissipated: 0.0,
            saturated: 0,
        }
    }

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
}

/// `|d - ideal| / |ideal|` (0 for a zero ideal).
pub fn rel_err(d: &[f64; 3], ideal: &[f64; 3]) -> f64 {
    let e =
        ((d[0] - ideal[0]).powi(2) + (d[1] - ideal[1]).powi(2) + (d[2] - ideal[2]).powi(2)).sqrt();
    let n = (ideal[0].powi(2) + ideal[1].powi(2) + ideal[2].powi(2)).sqrt();
    if n > 0.0 { e / n } else { 0.0 }
}
