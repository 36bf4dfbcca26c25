//! Which task space a chain spans at a posture, and the advice a rank-deficiency message gives.

use std::fmt;

use nalgebra::{DMatrix, Matrix6xX};

use crate::error::{KinematicsError, Result, check_finite};
use crate::svd::{RankTolerance, SvdWorkspace};
use crate::task::TaskSpace;

/// How the chain relates to the task space [`fit_task_space`] picked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskSpaceFitKind {
    /// The chain controls all six directions here: the full (spatial) task space.
    Full,
    /// The chain moves only in these directions (the other Jacobian rows vanish) and controls all of them,
    /// e.g. a planar chain in its plane.
    Confined,
    /// The chain moves in more directions than it controls independently (rank `r` below the number of
    /// directions it moves in, e.g. a 5-joint arm, or a 2-joint pendulum moving in y, z and roll); the task
    /// space is the `r` of them it controls best, translations first.
    Subset,
}

/// The task space a chain spans at a posture ([`fit_task_space`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskSpaceFit {
    /// The fitting task space; its dimension equals `rank`.
    pub space: TaskSpace,
    /// Numerical rank of the 6 x n Jacobian.
    pub rank: usize,
    /// Number of twist directions the chain moves in (non-zero Jacobian rows).
    pub moved: usize,
    /// How the chain relates to `space`.
    pub kind: TaskSpaceFitKind,
}

impl fmt::Display for TaskSpaceFit {
    /// A sentence for users, e.g. "the chain controls 2 of the 6 twist directions here (it moves in 3);
    /// the task space that fits is planar-yz".
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.kind {
            TaskSpaceFitKind::Full => write!(
                f,
                "the chain controls all 6 twist directions here; the task space that fits is full"
            ),
            TaskSpaceFitKind::Confined => write!(
                f,
                "the chain moves only in {} of the 6 twist directions and controls them; the task space that fits is {}",
                self.rank, self.space
            ),
            TaskSpaceFitKind::Subset => write!(
                f,
                "the chain controls {} of the 6 twist directions here (it moves in {}); the task space that fits is {}",
                self.rank, self.moved, self.space
            ),
        }
    }
}

/// Picks the task space the chain spans at the posture of `jacobian` (6 x n, any frame: the directions are
/// that frame's): the directions whose Jacobian rows are non-zero if the chain controls all of them,
/// otherwise the `rank` of them whose rows are best conditioned, preferring translations. Singular values at
/// or below `tolerance` (of the full Jacobian) count as zero; a row counts as zero at the numerical
/// tolerance ([`RankTolerance::Default`]) or at `tolerance` if that is smaller.
///
/// Allocates (it is meant for set-up and messages, not for inner loops).
///
/// ```
/// use vsa_kinematics::{ChainBuilder, JacobianFrame, JointLimits, RankTolerance, TaskSpace, TaskSpaceFitKind,
///     compute_jacobian, fit_task_space, pose_from_xyz_rpy};
/// // A double pendulum swinging about x: it moves in vy, vz and wx but has two joints.
/// let pendulum = ChainBuilder::new("p")
///     .revolute("a", pose_from_xyz_rpy([0.0; 3], [0.0; 3]), nalgebra::Vector3::x(), JointLimits::unlimited())
///     .revolute("b", pose_from_xyz_rpy([0.0, 0.0, -1.0], [0.0; 3]), nalgebra::Vector3::x(), JointLimits::unlimited())
///     .fixed(pose_from_xyz_rpy([0.0, 0.0, -1.0], [0.0; 3]))
///     .build()?;
/// let mut data = pendulum.new_data();
/// let j = compute_jacobian(&pendulum, &mut data, &[0.3, 0.5], JacobianFrame::WorldAligned)?;
/// let fit = fit_task_space(j, RankTolerance::Default)?;
/// assert_eq!(fit.space, TaskSpace::PLANAR_YZ);
/// assert_eq!((fit.rank, fit.moved, fit.kind), (2, 3, TaskSpaceFitKind::Subset));
/// # Ok::<(), vsa_kinematics::KinematicsError>(())
/// ```
pub fn fit_task_space(jacobian: &Matrix6xX<f64>, tolerance: RankTolerance) -> Result<TaskSpaceFit> {
    check_finite("Jacobian", jacobian.as_slice())?;
    let n = jacobian.ncols();
    if n == 0 {
        return Err(KinematicsError::DimensionMismatch {
            what: "Jacobian columns (at least 1)",
            expected: 1,
            got: 0,
        });
    }
    let full = DMatrix::from_fn(6, n, |r, c| jacobian[(r, c)]);
    let mut ws = SvdWorkspace::new(6, n);
    ws.decompose(&full)?;
    let rank = ws.rank(tolerance);
    if rank == 0 {
        return Err(KinematicsError::InvalidParameter {
            name: "Jacobian",
            value: 0.0,
            reason: "it is zero: the chain does not move its tip at this posture",
        });
    }
    // A row is zero at the numerical tolerance (or at `tolerance` if that is smaller).
    let row_threshold = ws
        .threshold(tolerance)
        .min(ws.threshold(RankTolerance::Default));
    let moved_rows: Vec<usize> = (0..6)
        .filter(|&r| jacobian.row(r).norm() > row_threshold)
        .collect();
    let moved = moved_rows.len();
    let rank = rank.min(moved);
    if rank == moved {
        let space = TaskSpace::from_rows(&moved_rows)?;
        let kind = if moved == 6 {
            TaskSpaceFitKind::Full
        } else {
            TaskSpaceFitKind::Confined
        };
        return Ok(TaskSpaceFit {
            space,
            rank,
            moved,
            kind,
        });
    }
    let space = best_subset(jacobian, &moved_rows, rank, tolerance)?;
    Ok(TaskSpaceFit {
        space,
        rank,
        moved,
        kind: TaskSpaceFitKind::Subset,
    })
}

/// Among the `rank`-element subsets of `rows` whose Jacobian rows have full rank, the one with the most
/// translations, then the largest smallest singular value (first in row order on ties).
fn best_subset(
    jacobian: &Matrix6xX<f64>,
    rows: &[usize],
    rank: usize,
    tolerance: RankTolerance,
) -> Result<TaskSpace> {
    let n = jacobian.ncols();
    let mut best: Option<(usize, f64, Vec<usize>)> = None;
    for mask in 0u32..(1 << rows.len()) {
        if mask.count_ones() as usize != rank {
            continue;
        }
        let subset: Vec<usize> = (0..rows.len())
            .filter(|i| mask & (1 << i) != 0)
            .map(|i| rows[i])
            .collect();
        let sub = DMatrix::from_fn(rank, n, |a, c| jacobian[(subset[a], c)]);
        let mut ws = SvdWorkspace::new(rank, n);
        ws.decompose(&sub)?;
        if ws.rank(tolerance) < rank {
            continue;
        }
        let sigma_min = ws.singular_values().last().copied().unwrap_or(0.0);
        let translations = subset.iter().filter(|&&r| r < 3).count();
        let better = match &best {
            None => true,
            Some((t, s, _)) => translations > *t || (translations == *t && sigma_min > *s),
        };
        if better {
            best = Some((translations, sigma_min, subset));
        }
    }
    match best {
        Some((_, _, subset)) => TaskSpace::from_rows(&subset),
        // Every chain with rank >= 1 has a subset of full rank (the rows span the row space).
        None => TaskSpace::from_rows(&rows[..rank.max(1).min(rows.len())]),
    }
}

/// Advice for a rank-deficient task: the rank the Jacobian has in the task's rows and the task space that
/// fits instead ([`rank_advice`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RankAdvice {
    /// The task space that was asked for.
    pub task: TaskSpace,
    /// Numerical rank of the Jacobian's rows of `task` (below `task.dim()`).
    pub task_rank: usize,
    /// The task space the chain spans here.
    pub fit: TaskSpaceFit,
}

impl fmt::Display for RankAdvice {
    /// E.g. "task space full needs rank 6, the Jacobian has rank 5 in it at this posture; the chain
    /// controls 5 of the 6 twist directions here (it moves in 6); the task space that fits is [vx, vy, vz,
    /// wx, wy]".
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "task space {} needs rank {}, the Jacobian has rank {} in it at this posture; {}",
            self.task,
            self.task.dim(),
            self.task_rank,
            self.fit
        )
    }
}

/// `None` if the Jacobian has full rank `task.dim()` in the rows of `task`, otherwise the advice to show
/// with the rank-deficiency message (which task space fits; see [`fit_task_space`]). Allocates.
pub fn rank_advice(
    jacobian: &Matrix6xX<f64>,
    task: &TaskSpace,
    tolerance: RankTolerance,
) -> Result<Option<RankAdvice>> {
    check_finite("Jacobian", jacobian.as_slice())?;
    let sub = task.jacobian(jacobian);
    let mut ws = SvdWorkspace::new(sub.nrows(), sub.ncols());
    ws.decompose(&sub)?;
    let task_rank = ws.rank(tolerance);
    if task_rank >= task.dim() {
        return Ok(None);
    }
    Ok(Some(RankAdvice {
        task: *task,
        task_rank,
        fit: fit_task_space(jacobian, tolerance)?,
    }))
}
