//! The ablation of eq. (16): the two-layer controller with term 1 only, terms 1 + 2, terms 1 + 2 + 3, and
//! terms 1 + 2 + 3 with the off-diagonal part of `J^T K_C J` in software, each measured by the stiffness
//! error at the peak of a hand push and by the energy remainder of a closed force loop.

use anyhow::Result;
use vsa_control::{Eq16Terms, JointStiffnessMode, TwoLayerOptions};

use super::experiments::{ForceLoop, hand_push};
use super::run::{ControllerSpec, simulate};
use super::setup::{PushOptions, Scenario, Setup};

/// One configuration of the two-layer controller in [`ablation`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AblationVariant {
    /// Term 1 only ([`Eq16Terms::CartesianOnly`]; the springs at their lowest stiffness).
    Term1,
    /// Terms 1 and 2 ([`Eq16Terms::WithJointStiffness`], the bounded optimum in the springs).
    Terms12,
    /// Terms 1, 2 and 3 ([`Eq16Terms::Full`], the bounded optimum in the springs): the default.
    Terms123,
    /// Terms 1, 2 and 3 with term 2 as the full `J^T K_C J`: its diagonal in the springs, its off-diagonal
    /// part in software ([`JointStiffnessMode::JtKJWithSoftwareOffDiagonal`]).
    Terms123OffDiagonal,
}

impl AblationVariant {
    /// All variants, in the order of the table.
    pub const ALL: [AblationVariant; 4] = [
        AblationVariant::Term1,
        AblationVariant::Terms12,
        AblationVariant::Terms123,
        AblationVariant::Terms123OffDiagonal,
    ];

    /// A short label (`1`, `1+2`, `1+2+3`, `1+2+3+offdiag`).
    pub fn name(self) -> &'static str {
        match self {
            AblationVariant::Term1 => "1",
            AblationVariant::Terms12 => "1+2",
            AblationVariant::Terms123 => "1+2+3",
            AblationVariant::Terms123OffDiagonal => "1+2+3+offdiag",
        }
    }

    /// The two-layer options of this variant, with the period of `base`.
    pub fn options(self, base: &TwoLayerOptions) -> TwoLayerOptions {
        let (terms, stiffness) = match self {
            AblationVariant::Term1 => (Eq16Terms::CartesianOnly, JointStiffnessMode::Optimised),
            AblationVariant::Terms12 => {
                (Eq16Terms::WithJointStiffness, JointStiffnessMode::Optimised)
            }
            AblationVariant::Terms123 => (Eq16Terms::Full, JointStiffnessMode::Optimised),
            AblationVariant::Terms123OffDiagonal => (
                Eq16Terms::Full,
                JointStiffnessMode::JtKJWithSoftwareOffDiagonal,
            ),
        };
        TwoLayerOptions {
            period: base.period,
            stiffness,
            terms,
        }
    }
}

/// The numbers of one [`AblationVariant`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AblationRow {
    /// The variant.
    pub variant: AblationVariant,
    /// Tool deflection at the peak force of the push (m).
    pub deflection: f64,
    /// Relative stiffness error `|d - d_ideal| / |d_ideal|` at the peak force of the push.
    pub peak_error: f64,
    /// Energy remainder of the closed force loop, `net work - damping losses` (J): ~0 for a conservative
    /// stiffness, > 0 absorbed, < 0 generated.
    pub loop_remainder: f64,
    /// Work put into the loop up to the peak (J), the scale of `loop_remainder`.
    pub loop_work: f64,
}

/// Runs every [`AblationVariant`] of the two-layer controller (with the period of `options.two_layer`):
/// a hand push along `push_deg` (the ramp, hold and peak of `options`) and the closed force loop
/// `force_loop`. One row per variant, in the order of [`AblationVariant::ALL`].
pub fn ablation(
    scenario: &Scenario<'_>,
    push_deg: f64,
    force_loop: &ForceLoop,
    options: &PushOptions,
) -> Result<Vec<AblationRow>> {
    options.validate()?;
    let setup = Setup::new(scenario, &options.joint.ik)?;
    let push = hand_push(push_deg, options);
    let (profile, end) = force_loop.profile(options);
    AblationVariant::ALL
        .into_iter()
        .map(|variant| {
            let spec = ControllerSpec::TwoLayer(variant.options(&options.two_layer));
            let tr = simulate(scenario, &setup, spec, &push, push.end(), options)?;
            let lp = simulate(scenario, &setup, spec, &profile, end, options)?;
            let i = tr.peak_index();
            let d = tr.displacement[i];
            Ok(AblationRow {
                variant,
                deflection: (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt(),
                peak_error: tr.peak_error(),
                loop_remainder: lp.net_work - lp.dissipated,
                loop_work: lp.peak_work,
            })
        })
        .collect()
}
