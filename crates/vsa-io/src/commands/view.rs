//! `view` (feature `view`): the scene of the 3-D page, at a given posture or at the result of the optimize
//! run (the same run as `optimize`, so the page and the document cannot differ), with the URDF's meshes if
//! asked for.

use std::path::PathBuf;

use serde::Serialize;
use vsa_kinematics::{Chain, forward_kinematics};
use vsa_view::{MeshOptions, OptimizeSceneOptions, Scene, SelfMotion};

use super::optimize::{OptimizeRequest, Optimized, run};
use super::{StiffnessRequest, stiffness};
use crate::error::Result;
use crate::input::InputWarning;
use crate::spatial::SpatialCommand;

/// What the page shows.
#[derive(Clone)]
pub enum ViewOf {
    /// A given posture with its best joint stiffness (the request of `stiffness`).
    Posture(StiffnessRequest),
    /// The result of the optimize run of `optimize`, with a slider along the self-motion of a 7-joint arm.
    Search(OptimizeRequest, SelfMotion),
}

/// The URDF's meshes on the links.
#[derive(Debug, Clone)]
pub struct MeshRequest {
    /// The URDF file the chain was read from (mesh file names are relative to it).
    pub urdf: PathBuf,
    /// Package folders and the triangle budget.
    pub options: MeshOptions,
}

/// `view`: the scene of the page.
#[derive(Clone)]
pub struct ViewRequest {
    /// What it shows.
    pub of: ViewOf,
    /// The meshes to draw (`None`: the kinematic skeleton).
    pub meshes: Option<MeshRequest>,
}

/// The result of `view`: the scene, the optimize run it shows (for a search) and the warnings about the
/// inputs.
#[derive(Debug, Clone)]
pub struct Viewed {
    /// The scene ([`vsa_view::render_html`] makes the page of it).
    pub scene: Scene,
    /// The optimize run of a search view.
    pub optimized: Option<Optimized>,
    /// What to tell the user about the inputs.
    pub warnings: Vec<InputWarning>,
}

/// Runs `view`.
pub fn view(chain: &Chain, request: &ViewRequest) -> Result<Viewed> {
    let mut viewed = match &request.of {
        ViewOf::Posture(posture) => {
            posture.task.check_spatial(SpatialCommand::View)?;
            let solved = stiffness(chain, posture)?;
            let mut data = chain.new_data();
            let pose = *forward_kinematics(chain, &mut data, &posture.q)?;
            let task = posture.task.spatial_at(pose, SpatialCommand::View)?;
            let scene = vsa_view::posture_scene(chain, &task, &posture.q, &solved.document.k)?;
            Viewed {
                scene,
                optimized: None,
                warnings: solved.warnings,
            }
        }
        ViewOf::Search(search, self_motion) => {
            let optimized = run(chain, search, SpatialCommand::View)?;
            let options = OptimizeSceneOptions {
                self_motion: *self_motion,
            };
            let scene =
                vsa_view::optimize_scene(chain, &optimized.task, &optimized.result, &options)?;
            Viewed {
                scene,
                warnings: optimized.warnings.clone(),
                optimized: Some(optimized),
            }
        }
    };
    if let Some(m) = &request.meshes {
        vsa_view::attach_meshes(&mut viewed.scene, chain, &m.urdf, &m.options)?;
    }
    Ok(viewed)
}

/// One slider of the page.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct SliderDocument {
    /// Its label.
    pub label: String,
    /// The postures along it.
    pub positions: usize,
}

/// The summary of `vsa view` (`--json`): the page written and what it shows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViewDocument {
    /// The page written.
    pub out: String,
    /// `B` of the posture drawn first.
    pub objective: f64,
    /// `B / ||K_CD||_G` there.
    pub relative_objective: f64,
    /// Postures the page can show.
    pub postures: usize,
    /// The sliders.
    pub sliders: Vec<SliderDocument>,
    /// Link meshes drawn.
    pub meshes: usize,
    /// The notes of the page about the meshes asked for (a mesh not drawn, or none drawn).
    pub notes: Vec<String>,
}

impl ViewDocument {
    /// The summary of `scene`, written to `out`.
    pub fn new(scene: &Scene, out: String) -> Self {
        let first = &scene.states[scene.initial];
        ViewDocument {
            out,
            objective: first.b,
            relative_objective: first.b_relative,
            postures: scene.states.len(),
            sliders: scene
                .sliders
                .iter()
                .map(|s| SliderDocument {
                    label: s.label.clone(),
                    positions: s.states.len(),
                })
                .collect(),
            meshes: scene.meshes.len(),
            notes: scene
                .notes
                .iter()
                .filter(|n| n.reports_meshes())
                .map(|n| n.text.clone())
                .collect(),
        }
    }
}
