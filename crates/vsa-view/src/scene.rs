//! The scene: every number the page draws, as plain serialisable data (the page's `vsa-scene` JSON).
//!
//! Vectors are `[x, y, z]` in base coordinates (m) unless said otherwise; matrices are lists of rows.
//! Stiffness matrices and their principal axes are in the task frame (see [`TaskFrame`]), as the library
//! computes them; the page turns them into base coordinates with the tool rotation of each state.

use serde::{Deserialize, Serialize};

/// Version of the scene format (bumped when a field changes meaning).
pub const SCENE_FORMAT: u32 = 2;

/// Everything the page shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// [`SCENE_FORMAT`].
    pub format: u32,
    /// The robot's chain.
    pub robot: RobotInfo,
    /// The frame of the desired and obtained stiffness.
    pub frame: TaskFrame,
    /// The desired stiffness `K_CD` (constant over the states).
    pub desired: StiffnessView,
    /// `||K_CD||_G`, the weighted Frobenius norm of the desired stiffness (the scale of `B`).
    pub desired_norm: f64,
    /// Range of the joint stiffness colour scale (log scale, N/m or Nm/rad): the bounds' smallest `k_min` and
    /// largest `k_max`.
    pub k_range: [f64; 2],
    /// The postures the page can show; `states[initial]` is drawn first.
    pub states: Vec<State>,
    /// Index of the first state drawn.
    pub initial: usize,
    /// Sliders over subsets of the states (none for a single posture).
    pub sliders: Vec<Slider>,
    /// Remarks shown under the numbers (what is not drawn, and why).
    pub notes: Vec<Note>,
    /// The URDF's visual meshes ([`crate::attach_meshes`]; empty: the skeleton only).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub meshes: Vec<crate::MeshView>,
}

/// Names of the chain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotInfo {
    /// Robot (URDF) name.
    pub name: String,
    /// Base link.
    pub base_link: String,
    /// Tip link.
    pub tip_link: String,
    /// Movable joints, base to tip.
    pub joint_names: Vec<String>,
    /// Kind of each joint.
    pub joint_kinds: Vec<JointKindView>,
}

/// The kind of a joint, for units (rad or m, Nm/rad or N/m).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKindView {
    /// Rotates about its axis.
    Revolute,
    /// Slides along its axis.
    Prismatic,
}

/// The frame of a Cartesian stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TaskFrame {
    /// Tool axes at the tool point.
    Tool,
    /// Base axes at the tool point.
    World,
}

/// A 6 x 6 Cartesian stiffness with the principal axes of its two diagonal blocks (eq. 8).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StiffnessView {
    /// The matrix, rows (translation first; N/m, N/rad, Nm/rad).
    pub matrix: [[f64; 6]; 6],
    /// Principal axes of the translational block `K_T` (N/m).
    pub translational: Principal,
    /// Principal axes of the rotational block `K_R` (Nm/rad).
    pub rotational: Principal,
}

/// Principal axes and values of a symmetric 3 x 3 block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Principal {
    /// Eigenvalues, ascending.
    pub values: [f64; 3],
    /// `axes[i]` is the unit axis of `values[i]` (task-frame coordinates; a right-handed frame).
    pub axes: [[f64; 3]; 3],
}

/// One posture with its joint stiffness and everything that follows from them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// What this state is (shown beside the sliders).
    pub label: String,
    /// Joint values (rad or m).
    pub q: Vec<f64>,
    /// Joint stiffnesses (`None` for a rigid joint).
    pub k: Vec<Option<f64>>,
    /// Joint origins and axes at `q` (base coordinates).
    pub joints: Vec<JointView>,
    /// The tool frame at `q`.
    pub tool: ToolFrame,
    /// The obtained stiffness `K_C(q, k)`, task frame.
    pub obtained: StiffnessView,
    /// `B = ||K_C - K_CD||_G`.
    pub b: f64,
    /// `B / ||K_CD||_G`.
    pub b_relative: f64,
    /// The five errors of eq. (11).
    pub errors: ErrorsView,
    /// Joint frames at `q` (base coordinates), which place the meshes; empty without meshes.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub frames: Vec<ToolFrame>,
}

/// A joint's origin and unit axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointView {
    /// A point on the axis (m).
    pub origin: [f64; 3],
    /// Unit axis.
    pub axis: [f64; 3],
}

/// Position and orientation of the tool.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ToolFrame {
    /// Tool point (m).
    pub position: [f64; 3],
    /// Rotation, rows; its columns are the tool axes in base coordinates.
    pub rotation: [[f64; 3]; 3],
}

/// The error vector of eq. (11).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ErrorsView {
    /// Rotation between the translational principal frames (degrees; `None` when undefined: isotropic).
    pub axis_t_deg: Option<f64>,
    /// Rotation between the rotational principal frames (degrees; `None` when undefined).
    pub axis_r_deg: Option<f64>,
    /// Mean relative error of the translational eigenvalues (fraction).
    pub rel_t: f64,
    /// Mean relative error of the rotational eigenvalues (fraction).
    pub rel_r: f64,
    /// Largest absolute coupling entry of the obtained stiffness (N).
    pub coupling: f64,
}

/// A slider over some of the states.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Slider {
    /// What it runs over.
    pub kind: SliderKind,
    /// Its title.
    pub label: String,
    /// Indices into [`Scene::states`], in slider order.
    pub states: Vec<usize>,
    /// The slider position shown first.
    pub initial: usize,
}

/// What a slider runs over.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SliderKind {
    /// The local optima of the posture search from each representative, sorted by `B`.
    LocalOptima,
    /// The 1-D self-motion of a 7-DoF arm through the best posture, in order along the manifold.
    SelfMotion,
}

impl Scene {
    /// The scene as JSON (what the page carries).
    pub fn to_json(&self) -> crate::Result<String> {
        serde_json::to_string(self).map_err(|e| crate::ViewError::Json(e.to_string()))
    }

    /// Reads a scene back from its JSON.
    pub fn from_json(text: &str) -> crate::Result<Scene> {
        serde_json::from_str(text).map_err(|e| crate::ViewError::Json(e.to_string()))
    }
}

/// What a [`Note`] is about, so that a front end can choose which notes to tell its user without reading
/// their text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NoteKind {
    /// Link meshes are not drawn: the robot is its kinematic skeleton ([`crate::SKELETON_NOTE`]).
    Skeleton,
    /// Meshes were asked for and none could be drawn ([`crate::NO_MESH_NOTE`]).
    NoMesh,
    /// One mesh file was not drawn, and why.
    MeshNotDrawn,
    /// The self-motion slider asked for is not drawn, and why.
    NoSelfMotion,
}

/// A remark shown under the numbers of the page: its kind and its text. It reads as its text (`Deref` to
/// `str`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Note {
    /// What it is about.
    pub kind: NoteKind,
    /// The sentence shown.
    pub text: String,
}

impl Note {
    /// A note of `kind` saying `text`.
    pub fn new(kind: NoteKind, text: impl Into<String>) -> Self {
        Note {
            kind,
            text: text.into(),
        }
    }

    /// Whether the note reports what became of the meshes asked for (a mesh not drawn, or none drawn): the
    /// notes a front end tells its user after drawing meshes.
    pub fn reports_meshes(&self) -> bool {
        matches!(self.kind, NoteKind::NoMesh | NoteKind::MeshNotDrawn)
    }
}

impl std::ops::Deref for Note {
    type Target = str;
    fn deref(&self) -> &str {
        &self.text
    }
}

impl PartialEq<str> for Note {
    fn eq(&self, other: &str) -> bool {
        self.text == other
    }
}

impl std::fmt::Display for Note {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}
