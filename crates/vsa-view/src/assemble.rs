//! [`SceneBuilder`]: one state per posture and joint stiffness, everything else computed by the library
//! (forward kinematics, eq. 4 for the obtained stiffness, the weighted norm, eq. 11, principal axes).

use nalgebra::{DMatrix, Matrix3};
use vsa_kinematics::{
    Chain, JacobianFrame, JointKind, KinematicsData, TaskSpace, compute_jacobian,
    forward_kinematics,
};
use vsa_nullspace::{StiffnessFrame, StiffnessTask};
use vsa_stiffness::{CartesianStiffness, cartesian_stiffness, error_vector, principal_axes};

use crate::error::{Result, ViewError};
use crate::scene::{
    ErrorsView, JointKindView, JointView, Note, NoteKind, Principal, RobotInfo, SCENE_FORMAT,
    Scene, Slider, SliderKind, State, StiffnessView, TaskFrame, ToolFrame,
};

/// The note every page carries while link meshes are not drawn.
pub const SKELETON_NOTE: &str = "Link meshes are not drawn (vsa view --meshes draws the URDF's STL meshes): the robot is shown as its kinematic skeleton (joint origins and axes).";

/// The note of a scene whose `--meshes` found no mesh to draw (no visual in the URDF, or none readable).
pub const NO_MESH_NOTE: &str =
    "No link mesh could be drawn; the robot is shown as its kinematic skeleton.";

/// Collects the states of a scene for one chain and one task.
///
/// ```
/// use vsa_kinematics::{Chain, forward_kinematics};
/// use vsa_nullspace::{StiffnessFrame, StiffnessTask};
/// use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};
/// use vsa_view::SceneBuilder;
/// let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/robots/lwr4.urdf");
/// let chain = Chain::from_urdf_file(urdf, None, "lwr_flange")?;
/// let q = vec![0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0];
/// let task = StiffnessTask {
///     pose: *forward_kinematics(&chain, &mut chain.new_data(), &q)?,
///     stiffness: CartesianStiffness::diagonal(&[800.0, 800.0, 800.0, 40.0, 40.0, 40.0])?,
///     frame: StiffnessFrame::Tool,
///     weights: WeightMatrix::paper_eq17(),
///     bounds: JointStiffnessBounds::uniform(7, 10.0, 1e4)?,
/// };
/// let mut builder = SceneBuilder::new(&chain, &task)?;
/// let at = builder.add_state("a posture", &q, &[500.0; 7])?;
/// let scene = builder.finish()?;
/// assert_eq!(scene.states[at].q, q);
/// assert!(scene.states[at].b > 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct SceneBuilder<'a> {
    chain: &'a Chain,
    task: &'a StiffnessTask,
    data: KinematicsData,
    scene: Scene,
}

impl<'a> SceneBuilder<'a> {
    /// A builder for `task` (a 6 x 6 desired stiffness and weights, one bound per joint) on `chain`.
    pub fn new(chain: &'a Chain, task: &'a StiffnessTask) -> Result<Self> {
        let n = chain.dof();
        if task.stiffness.dim() != 6 || task.weights.dim() != 6 {
            return Err(ViewError::InvalidInput {
                what: "task",
                reason: format!(
                    "the view needs a spatial (6 x 6) stiffness and weights, got {} x {} and {} x {}",
                    task.stiffness.dim(),
                    task.stiffness.dim(),
                    task.weights.dim(),
                    task.weights.dim()
                ),
            });
        }
        if task.bounds.len() != n {
            return Err(ViewError::InvalidInput {
                what: "joint stiffness bounds",
                reason: format!("{} bounds for {n} joints", task.bounds.len()),
            });
        }
        let desired_norm = task.weights.norm(task.stiffness.matrix())?;
        let lo = task
            .bounds
            .k_min()
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let hi = task.bounds.k_max().iter().copied().fold(0.0, f64::max);
        let scene = Scene {
            format: SCENE_FORMAT,
            robot: robot_info(chain),
            frame: match task.frame {
                StiffnessFrame::Tool => TaskFrame::Tool,
                StiffnessFrame::World => TaskFrame::World,
            },
            desired: stiffness_view(&task.stiffness)?,
            desired_norm,
            k_range: [lo, hi],
            states: Vec::new(),
            initial: 0,
            sliders: Vec::new(),
            notes: vec![Note::new(NoteKind::Skeleton, SKELETON_NOTE)],
            meshes: Vec::new(),
        };
        Ok(SceneBuilder {
            chain,
            task,
            data: chain.new_data(),
            scene,
        })
    }

    /// Adds the state of posture `q` with joint stiffness `k` (`+inf` for a rigid joint) and returns its index.
    /// The obtained stiffness is eq. (4) at `q` in the task frame, `B` the weighted norm of its difference to
    /// the desired one, the errors those of eq. (11).
    pub fn add_state(&mut self, label: impl Into<String>, q: &[f64], k: &[f64]) -> Result<usize> {
        let n = self.chain.dof();
        if q.len() != n || k.len() != n {
            return Err(ViewError::InvalidInput {
                what: "state",
                reason: format!(
                    "{} joint values and {} stiffnesses for {n} joints",
                    q.len(),
                    k.len()
                ),
            });
        }
        forward_kinematics(self.chain, &mut self.data, q)?;
        let joints = (0..n)
            .map(|i| {
                let o = self.data.joint_origin(i).unwrap_or_default();
                let a = self.data.joint_axis(i).unwrap_or_default();
                JointView {
                    origin: [o.x, o.y, o.z],
                    axis: [a.x, a.y, a.z],
                }
            })
            .collect();
        let tool = tool_frame(self.data.tool_pose());
        let frame = match self.task.frame {
            StiffnessFrame::Tool => JacobianFrame::Tool,
            StiffnessFrame::World => JacobianFrame::WorldAligned,
        };
        let j6 = compute_jacobian(self.chain, &mut self.data, q, frame)?;
        let j: DMatrix<f64> = TaskSpace::SPATIAL.jacobian(j6);
        let obtained = cartesian_stiffness(&j, k)?;
        let b = self
            .task
            .weights
            .norm(&(obtained.matrix() - self.task.stiffness.matrix()))?;
        let e = error_vector(&self.task.stiffness, &obtained)?;
        self.scene.states.push(State {
            label: label.into(),
            q: q.to_vec(),
            k: k.iter().map(|&x| x.is_finite().then_some(x)).collect(),
            joints,
            tool,
            obtained: stiffness_view(&obtained)?,
            b,
            b_relative: b / self.scene.desired_norm,
            errors: ErrorsView {
                axis_t_deg: e.axis_t.angle_deg,
                axis_r_deg: e.axis_r.angle_deg,
                rel_t: e.rel_t,
                rel_r: e.rel_r,
                coupling: e.coupling,
            },
            frames: Vec::new(),
        });
        Ok(self.scene.states.len() - 1)
    }

    /// Adds a slider over `states` (indices returned by [`SceneBuilder::add_state`]), showing position
    /// `initial` first.
    pub fn add_slider(
        &mut self,
        kind: SliderKind,
        label: impl Into<String>,
        states: Vec<usize>,
        initial: usize,
    ) -> Result<()> {
        let count = self.scene.states.len();
        if states.is_empty() || initial >= states.len() || states.iter().any(|&s| s >= count) {
            return Err(ViewError::InvalidInput {
                what: "slider",
                reason: format!(
                    "{} positions, initial {initial}, state indices must be below {count}",
                    states.len()
                ),
            });
        }
        self.scene.sliders.push(Slider {
            kind,
            label: label.into(),
            states,
            initial,
        });
        Ok(())
    }

    /// `B` of a state added with [`SceneBuilder::add_state`] (`None` for an unknown index).
    pub fn b(&self, state: usize) -> Option<f64> {
        self.scene.states.get(state).map(|s| s.b)
    }

    /// The chain.
    pub fn chain(&self) -> &'a Chain {
        self.chain
    }

    /// The task.
    pub fn task(&self) -> &'a StiffnessTask {
        self.task
    }

    /// Adds a remark shown under the numbers.
    pub fn add_note(&mut self, note: Note) {
        self.scene.notes.push(note);
    }

    /// Chooses the state drawn first (default: the first added).
    pub fn set_initial(&mut self, state: usize) -> Result<()> {
        if state >= self.scene.states.len() {
            return Err(ViewError::InvalidInput {
                what: "initial state",
                reason: format!("{state} is not below {}", self.scene.states.len()),
            });
        }
        self.scene.initial = state;
        Ok(())
    }

    /// The scene; errors if no state was added. A colour range the bounds leave open (infinite `k_max`) is
    /// closed by the stiffnesses of the states.
    pub fn finish(mut self) -> Result<Scene> {
        if self.scene.states.is_empty() {
            return Err(ViewError::InvalidInput {
                what: "scene",
                reason: "no state was added".into(),
            });
        }
        let finite = self
            .scene
            .states
            .iter()
            .flat_map(|s| s.k.iter().flatten().copied());
        let (lo, hi) = finite.fold((f64::INFINITY, 0.0f64), |(l, h), k| (l.min(k), h.max(k)));
        let range = &mut self.scene.k_range;
        if !(range[0].is_finite() && range[0] > 0.0) {
            range[0] = lo;
        }
        if !range[1].is_finite() {
            range[1] = hi;
        }
        if !(range[0] > 0.0 && range[1] >= range[0]) {
            *range = [1.0, 1.0];
        }
        Ok(self.scene)
    }
}

fn robot_info(chain: &Chain) -> RobotInfo {
    RobotInfo {
        name: chain.name().to_string(),
        base_link: chain.base_link().to_string(),
        tip_link: chain.tip_link().to_string(),
        joint_names: chain.joint_names().iter().map(|s| s.to_string()).collect(),
        joint_kinds: chain
            .joints()
            .iter()
            .map(|j| match j.kind {
                JointKind::Prismatic => JointKindView::Prismatic,
                JointKind::Revolute | JointKind::Continuous => JointKindView::Revolute,
            })
            .collect(),
    }
}

fn tool_frame(pose: &vsa_kinematics::Pose) -> ToolFrame {
    let p = pose.translation.vector;
    let r = pose.rotation.matrix();
    ToolFrame {
        position: [p.x, p.y, p.z],
        rotation: std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)])),
    }
}

/// The matrix and the principal axes of both diagonal blocks of a 6 x 6 stiffness.
pub(crate) fn stiffness_view(k: &CartesianStiffness) -> Result<StiffnessView> {
    let Some(blocks) = k.blocks() else {
        return Err(ViewError::InvalidInput {
            what: "stiffness",
            reason: format!("{} x {} is not 6 x 6", k.dim(), k.dim()),
        });
    };
    let m = k.matrix();
    Ok(StiffnessView {
        matrix: std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])),
        translational: principal(&blocks.k_t),
        rotational: principal(&blocks.k_r),
    })
}

fn principal(block: &Matrix3<f64>) -> Principal {
    let p = principal_axes(block);
    let a = p.axes.matrix();
    Principal {
        values: p.values,
        axes: std::array::from_fn(|i| std::array::from_fn(|r| a[(r, i)])),
    }
}
