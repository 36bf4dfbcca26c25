//! # vsa-view
//!
//! A 3-D view of what a robot with variable-stiffness joints can do at a posture, as one self-contained
//! HTML file: the chain as a kinematic skeleton (links between joint origins, joint axes as arrows
//! coloured by joint stiffness on a log scale), the desired and the obtained Cartesian stiffness at the
//! tool as ellipsoids (semi-axes along the principal axes of the translational or the rotational block of
//! eq. 8, lengths proportional to the eigenvalues), the numbers (`B`, `B / ||K_CD||_G`, the five errors of
//! eq. 11, `q`, `k`), and sliders over the local optima of a posture search and over the self-motion of a
//! 7-DoF arm.
//!
//! Two steps: a [`Scene`] (plain data, serialisable, every number computed by the library crates:
//! forward kinematics from `vsa-kinematics`, eq. 4 and eq. 11 and the principal axes from
//! `vsa-stiffness`, the self-motion sweep from `vsa-nullspace`), then [`render_html`]. The page embeds the
//! scene as `<script type="application/json" id="vsa-scene">` and three.js (vendored, pinned: see
//! [`THREE_VERSION`]); nothing is fetched when it opens, and it sets `document.body.dataset.vsaReady` to
//! `"true"` once its first frame is drawn.
//!
//! ```
//! use vsa_kinematics::{Chain, forward_kinematics};
//! use vsa_nullspace::{Evaluator, StiffnessFrame, StiffnessTask};
//! use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};
//! let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/robots/lwr4.urdf");
//! let chain = Chain::from_urdf_file(urdf, None, "lwr_flange")?;
//! let q = vec![0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0];
//! // Hold the tool where q puts it, 800 N/m and 40 Nm/rad along the tool axes.
//! let task = StiffnessTask {
//!     pose: *forward_kinematics(&chain, &mut chain.new_data(), &q)?,
//!     stiffness: CartesianStiffness::diagonal(&[800.0, 800.0, 800.0, 40.0, 40.0, 40.0])?,
//!     frame: StiffnessFrame::Tool,
//!     weights: WeightMatrix::paper_eq17(),
//!     bounds: JointStiffnessBounds::uniform(7, 10.0, 1e4)?,
//! };
//! let best = Evaluator::new(&chain, &task)?.solve_full(&q)?; // best joint stiffness at q
//! let scene = vsa_view::posture_scene(&chain, &task, &q, &best.k)?;
//! assert!((scene.states[0].b - best.objective).abs() <= 1e-9 * best.objective);
//! let html = vsa_view::render_html(&scene)?;
//! assert!(html.contains(r#"<script type="application/json" id="vsa-scene">"#));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod assemble;
mod embed;
mod error;
mod html;
mod meshes;
mod scene;
mod sources;
mod vendor;

pub use assemble::{NO_MESH_NOTE, SKELETON_NOTE, SceneBuilder};
pub use embed::{EmbedOptions, embed_in_iframe};
pub use error::{Result, ViewError};
pub use html::render_html;
pub use meshes::{MeshOptions, MeshView, attach_meshes, load_meshes, resolve_mesh};
pub use scene::{
    ErrorsView, JointKindView, JointView, Note, NoteKind, Principal, RobotInfo, SCENE_FORMAT,
    Scene, Slider, SliderKind, State, StiffnessView, TaskFrame, ToolFrame,
};
pub use sources::{OptimizeSceneOptions, SelfMotion, optimize_scene, posture_scene};
pub use vendor::{
    ORBIT_CONTROLS, ORBIT_CONTROLS_SHA256, THREE_LICENSE, THREE_LICENSE_SHA256, THREE_MODULE,
    THREE_MODULE_SHA256, THREE_VERSION,
};
