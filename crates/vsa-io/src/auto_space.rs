//! The task space of a task file that names none: the full (spatial) one when the chain controls all six
//! twist directions, otherwise the one the chain spans ([`vsa_kinematics::fit_task_space`]), decided at a few
//! generic postures so that the choice is a property of the chain, not of one posture.

use nalgebra::DMatrix;
use vsa_kinematics::random::{SplitMix64, uniform_configuration};
use vsa_kinematics::{
    Chain, JacobianFrame, RankTolerance, TaskSpace, TaskSpaceFit, TaskSpaceFitKind,
    compute_jacobian, fit_task_space,
};

use crate::analyze::RANK_TOLERANCE;
use crate::error::Result;
use crate::names::TaskFrame;
use crate::task_space::direction_names;

/// Number of random postures (inside the joint limits) at which a chain's task space is decided; the fit
/// with the highest rank wins, so one posture that happens to be singular does not decide.
pub const GENERIC_POSTURES: usize = 4;

/// Seed of those postures (fixed: the choice is the same on every run).
const SEED: u64 = 0x7a5c_5eed;

/// The task space a chain spans at generic postures, in the directions of the task's frame (tool axes for
/// `tool`, base axes for `world`).
pub fn generic_fit(chain: &Chain, frame: TaskFrame) -> Result<TaskSpaceFit> {
    let jacobian_frame = match frame {
        TaskFrame::Tool => JacobianFrame::Tool,
        TaskFrame::World => JacobianFrame::WorldAligned,
    };
    let mut rng = SplitMix64::new(SEED);
    let mut data = chain.new_data();
    let mut q = vec![0.0; chain.dof()];
    let mut fit_at_random = || -> Result<TaskSpaceFit> {
        uniform_configuration(chain, &mut rng, &mut q)?;
        let j = compute_jacobian(chain, &mut data, &q, jacobian_frame)?;
        Ok(fit_task_space(j, RankTolerance::Relative(RANK_TOLERANCE))?)
    };
    let mut best = fit_at_random()?;
    for _ in 1..GENERIC_POSTURES {
        let fit = fit_at_random()?;
        if fit.rank > best.rank {
            best = fit;
        }
    }
    Ok(best)
}

/// The note shown when the task space was chosen for the user.
pub fn note(fit: &TaskSpaceFit, source: &str) -> Option<String> {
    if fit.kind == TaskSpaceFitKind::Full {
        return None;
    }
    Some(format!(
        "{source} names no [stiffness] task_space and {}; using it ({}), with the desired stiffness and the \
         weights restricted to these directions. Set [stiffness] task_space to choose another.",
        fit,
        direction_names(&fit.space).join(" ")
    ))
}

/// The principal submatrix of a 6 x 6 matrix on the rows (and columns) of `space`.
pub fn restrict(full: &DMatrix<f64>, space: &TaskSpace) -> DMatrix<f64> {
    let rows = space.rows();
    DMatrix::from_fn(rows.len(), rows.len(), |r, c| full[(rows[r], rows[c])])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TaskFile;

    fn pendulum() -> Chain {
        let urdf = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/robots/pendulum_gripper.urdf"
        );
        Chain::from_urdf_file(urdf, None, "hand").unwrap()
    }

    const SPATIAL: &str = "[stiffness]\nframe = \"world\"\ntranslational = [20.0, 60.0, 100.0]\nrotational = [5.0, 5.0, 5.0]\n";

    #[test]
    fn a_planar_chain_gets_its_plane_and_a_spatial_one_keeps_six() {
        let fit = generic_fit(&pendulum(), TaskFrame::World).unwrap();
        assert_eq!(fit.space, TaskSpace::PLANAR_YZ);
        let task = TaskFile::parse(SPATIAL, "t.toml")
            .unwrap()
            .resolve(&pendulum())
            .unwrap();
        assert_eq!(task.space, TaskSpace::PLANAR_YZ);
        let note = task.task_space_note.unwrap();
        assert!(
            note.starts_with("t.toml names no [stiffness] task_space") && note.contains("vy vz")
        );
        // The restriction of diag(20, 60, 100, 5, 5, 5) to vy, vz.
        assert_eq!(task.desired.matrix().as_slice(), &[60.0, 0.0, 0.0, 100.0]);
        assert_eq!(
            task.weights.matrix(),
            vsa_stiffness::WeightMatrix::uniform(2).matrix()
        );
        let urdf = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/robots/lwr4.urdf"
        );
        let lwr = Chain::from_urdf_file(urdf, None, "lwr_flange").unwrap();
        let task = TaskFile::parse(SPATIAL, "t.toml")
            .unwrap()
            .resolve(&lwr)
            .unwrap();
        assert_eq!((task.space.dim(), task.task_space_note), (6, None));
    }

    #[test]
    fn weights_the_file_gives_are_restricted_too() {
        let text = format!("{SPATIAL}[weights]\npreset = \"paper\"\n");
        let task = TaskFile::parse(&text, "t.toml")
            .unwrap()
            .resolve(&pendulum())
            .unwrap();
        let paper = vsa_stiffness::WeightMatrix::paper_eq17();
        assert_eq!(
            task.weights.matrix(),
            &restrict(paper.matrix(), &TaskSpace::PLANAR_YZ)
        );
        assert_ne!(
            task.weights.matrix(),
            vsa_stiffness::WeightMatrix::uniform(2).matrix()
        );
    }
}
