//! One function per command, shared by every front end (the `vsa` command, `vsa batch`, the Python package):
//! each takes the robot and a typed request (the resolved task with its pose, the inputs and options) and
//! returns the command's typed document, with the warnings about its inputs ([`InputWarning`]) for the
//! front end to show in its own words. Nothing here prints, reads a command line or writes a file.
//!
//! | command | function | request | result |
//! |---|---|---|---|
//! | `fk` | [`fk`] | [`FkRequest`] | [`FkDocument`] |
//! | `stiffness` | [`stiffness`] | [`StiffnessRequest`] | [`StiffnessDocument`] |
//! | `analyze` | [`analyze`] | [`AnalyzeRequest`] | [`AnalyzeDocument`] |
//! | `finger` | [`finger`] | [`FingerRequest`] | [`FingerDocument`] |
//! | `info` | [`info`] | [`InfoRequest`] | [`InfoDocument`] |
//! | `optimize` | [`optimize`] | [`OptimizeRequest`] | [`Optimized`] ([`crate::OptimizeDocument`]) |
//! | `atlas` | [`atlas`] | [`AtlasRequest`] | [`Atlased`] ([`crate::AtlasDocument`] and the table) |
//! | `place` | [`place`] | [`PlaceRequest`] | [`Placed`] ([`crate::PlaceDocument`] and the table) |
//! | `view` | `view` (feature `view`) | `ViewRequest` | `Viewed` (the scene and its `ViewDocument`) |

mod atlas;
mod optimize;
#[cfg(feature = "view")]
mod view;

pub use atlas::{AtlasRequest, Atlased, PlaceRequest, Placed, Shard, atlas, place};
pub use optimize::{OptimizeRequest, Optimized, optimize};
#[cfg(feature = "view")]
pub use view::{MeshRequest, SliderDocument, ViewDocument, ViewOf, ViewRequest, Viewed, view};

use vsa_kinematics::{Chain, TaskSpace, UrdfModel};

use crate::error::Result;
use crate::input::{Input, InputWarning};
use crate::joint_values::{LimitPolicy, check_joint_values};
use crate::names::FkFrame;
use crate::resolve::Task;
use crate::stiffness::StiffnessRun;
use crate::{AnalyzeDocument, FingerDocument, FkDocument, InfoDocument, StiffnessDocument};

/// A command's document and the warnings about its inputs (values outside the limits that the request
/// allows, values that look like degrees).
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome<D> {
    /// The document.
    pub document: D,
    /// What to tell the user about the inputs, in order.
    pub warnings: Vec<InputWarning>,
}

/// `fk`: the tool pose and the Jacobian at a posture.
#[derive(Debug, Clone, PartialEq)]
pub struct FkRequest {
    /// The posture (rad or m), one value per joint.
    pub q: Vec<f64>,
    /// Whether `q` may lie outside the joint limits.
    pub limits: LimitPolicy,
    /// The Jacobian's frame.
    pub frame: FkFrame,
}

/// Runs `fk`.
pub fn fk(chain: &Chain, request: &FkRequest) -> Result<Outcome<FkDocument>> {
    let warnings = check_joint_values(chain, &request.q, Input::Q, request.limits)?;
    let document = FkDocument::compute(chain, &request.q, request.frame)?;
    Ok(Outcome { document, warnings })
}

/// `stiffness`: the best joint stiffness at a posture for a task.
#[derive(Debug, Clone)]
pub struct StiffnessRequest {
    /// The task (its pose, if any, is not used).
    pub task: Task,
    /// The posture (rad or m), one value per joint.
    pub q: Vec<f64>,
    /// Whether `q` may lie outside the joint limits.
    pub limits: LimitPolicy,
    /// Starts and seed of the solve.
    pub run: StiffnessRun,
}

/// Runs `stiffness`.
pub fn stiffness(chain: &Chain, request: &StiffnessRequest) -> Result<Outcome<StiffnessDocument>> {
    let warnings = check_joint_values(chain, &request.q, Input::Q, request.limits)?;
    let document = StiffnessDocument::compute(chain, &request.q, &request.task, request.run)?;
    Ok(Outcome { document, warnings })
}

/// `analyze`: degrees of freedom, local rank of the stiffness map, singular values and warnings.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyzeRequest {
    /// The posture (`None`: the middle of each joint's range).
    pub q: Option<Vec<f64>>,
    /// Whether `q` may lie outside the joint limits.
    pub limits: LimitPolicy,
    /// Joint stiffnesses for the local rank (`None`: 100 for every joint).
    pub k: Option<Vec<f64>>,
    /// The task space.
    pub space: TaskSpace,
}

/// Runs `analyze`.
pub fn analyze(chain: &Chain, request: &AnalyzeRequest) -> Result<Outcome<AnalyzeDocument>> {
    let (q, warnings) = match &request.q {
        Some(q) => (
            q.clone(),
            check_joint_values(chain, q, Input::Q, request.limits)?,
        ),
        None => (chain.neutral_configuration(), Vec::new()),
    };
    let k = request
        .k
        .clone()
        .unwrap_or_else(|| vec![100.0; chain.dof()]);
    let document = AnalyzeDocument::compute(chain, &q, &k, &request.space)?;
    Ok(Outcome { document, warnings })
}

/// `finger`: the planar 2-DoF finger of the paper's section III.A.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerRequest {
    /// Length of link 1 (m).
    pub l1: f64,
    /// Length of link 2 (m).
    pub l2: f64,
    /// Joint 1 angle (rad).
    pub q1: f64,
    /// Joint 2 angle (rad).
    pub q2: f64,
    /// Joint 1 stiffness (Nm/rad).
    pub k1: f64,
    /// Joint 2 stiffness (Nm/rad).
    pub k2: f64,
}

/// Runs `finger`.
pub fn finger(request: &FingerRequest) -> Result<FingerDocument> {
    let r = request;
    let f = vsa_stiffness::finger_stiffness(r.l1, r.l2, r.q1, r.q2, r.k1, r.k2)?;
    Ok(FingerDocument::from(&f))
}

/// `info`: what a URDF holds, and with a tip the chain's joints.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct InfoRequest {
    /// The chain's base link (`None`: the URDF's root).
    pub base: Option<String>,
    /// The chain's tip link (`None`: no chain).
    pub tip: Option<String>,
}

/// Runs `info` on a parsed URDF.
pub fn info(model: &UrdfModel, request: &InfoRequest) -> Result<InfoDocument> {
    InfoDocument::new(model, request.base.as_deref(), request.tip.as_deref())
}
