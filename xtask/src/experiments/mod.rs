//! The registry of the reproduction: one module per experiment, each an [`Experiment`] in four steps, and
//! [`ExperimentId`], the typed list `--only` selects from and `reproduce` runs in order.
//!
//! To add an experiment: a module here implementing [`Experiment`], a variant of [`ExperimentId`] (its
//! position is the run order), an arm in [`ExperimentId::run`], and `fixtures/expected/<name>.json`.

use anyhow::Result;

use crate::check::Expectations;
use crate::experiment::{Context, Outcome, run};

mod atlas;
mod conclusions;
mod dof;
mod fig3;
mod fig4;
mod fig5;
mod fig6;
mod finger;
mod identified;
mod kinematics;
mod methods;
mod table1;
mod views;

/// The experiments, in the order they run (`conclusions` reads the others' numbers and runs last).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ExperimentId {
    /// Every robot fixture against the Pinocchio reference values.
    Kinematics,
    /// The 2-DoF finger of section III.A (Fig. 1, 2).
    Finger,
    /// The stiffness-DoF count of section III.B.2.
    Dof,
    /// B along the 1-D self-motion of the 7-DoF arm.
    Fig3,
    /// Best B versus the number of representatives (10 DoF).
    Fig4,
    /// B along a random walk through the 10-DoF nullspace.
    Fig5,
    /// Hand pushes on the simulated VSA robot: eq. (13) versus the two-layer controller.
    Fig6,
    /// Table I and Fig. 7, 8.
    Table1,
    /// Fig. 7, 8 as live 3-D views (HTML).
    Views,
    /// Which scenario gives Table I (the committed result of the search in research/table1_identify).
    Identify,
    /// Comparison of methods on random tasks.
    Methods,
    /// Fig. 9, the stiffness atlas.
    Atlas,
    /// The paper's four conclusions with our evidence.
    Conclusions,
}

impl ExperimentId {
    /// Every experiment, in run order.
    pub const ALL: [ExperimentId; 13] = [
        ExperimentId::Kinematics,
        ExperimentId::Finger,
        ExperimentId::Dof,
        ExperimentId::Fig3,
        ExperimentId::Fig4,
        ExperimentId::Fig5,
        ExperimentId::Fig6,
        ExperimentId::Table1,
        ExperimentId::Views,
        ExperimentId::Identify,
        ExperimentId::Methods,
        ExperimentId::Atlas,
        ExperimentId::Conclusions,
    ];

    /// The name used by `--only`, the `<name>.json` files and `fixtures/expected/<name>.json`.
    pub fn name(self) -> &'static str {
        match self {
            ExperimentId::Kinematics => kinematics::NAME,
            ExperimentId::Finger => finger::NAME,
            ExperimentId::Dof => dof::NAME,
            ExperimentId::Fig3 => fig3::NAME,
            ExperimentId::Fig4 => fig4::NAME,
            ExperimentId::Fig5 => fig5::NAME,
            ExperimentId::Fig6 => fig6::NAME,
            ExperimentId::Table1 => table1::NAME,
            ExperimentId::Views => views::NAME,
            ExperimentId::Identify => identified::NAME,
            ExperimentId::Methods => methods::NAME,
            ExperimentId::Atlas => atlas::NAME,
            ExperimentId::Conclusions => conclusions::NAME,
        }
    }

    /// Whether `--check` needs an expected file for this experiment.
    pub fn expectations(self) -> Expectations {
        match self {
            ExperimentId::Conclusions => Expectations::Optional,
            _ => Expectations::Required,
        }
    }

    /// Runs the experiment's four steps.
    pub fn run(self, ctx: &Context<'_>) -> Result<Outcome> {
        match self {
            ExperimentId::Kinematics => run::<kinematics::Kinematics>(ctx),
            ExperimentId::Finger => run::<finger::Finger>(ctx),
            ExperimentId::Dof => run::<dof::Dof>(ctx),
            ExperimentId::Fig3 => run::<fig3::Fig3>(ctx),
            ExperimentId::Fig4 => run::<fig4::Fig4>(ctx),
            ExperimentId::Fig5 => run::<fig5::Fig5>(ctx),
            ExperimentId::Fig6 => run::<fig6::Fig6>(ctx),
            ExperimentId::Table1 => run::<table1::Table1>(ctx),
            ExperimentId::Views => run::<views::Views>(ctx),
            ExperimentId::Identify => run::<identified::Identified>(ctx),
            ExperimentId::Methods => run::<methods::Methods>(ctx),
            ExperimentId::Atlas => run::<atlas::Atlas>(ctx),
            ExperimentId::Conclusions => run::<conclusions::Conclusions>(ctx),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::ValueEnum;

    #[test]
    fn names_are_unique_and_match_the_command_line_names() {
        for (i, e) in ExperimentId::ALL.iter().enumerate() {
            let pv = e.to_possible_value().map(|p| p.get_name().to_string());
            assert_eq!(pv.as_deref(), Some(e.name()), "{e:?}");
            for f in &ExperimentId::ALL[i + 1..] {
                assert_ne!(e.name(), f.name());
            }
        }
        assert_eq!(
            ExperimentId::ALL.len(),
            ExperimentId::value_variants().len()
        );
        assert_eq!(ExperimentId::ALL.last(), Some(&ExperimentId::Conclusions));
    }
}
