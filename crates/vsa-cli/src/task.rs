//! The task file (TOML): desired stiffness, weights, joint stiffness bounds and an optional pose.
//! Documented in docs/TASKS.md; unknown keys are errors that name the key.

use std::collections::BTreeMap;

use nalgebra::{DMatrix, Rotation3};
use serde::Deserialize;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskFile {
    /// Desired tool pose (needed by `optimize`, ignored by `stiffness`).
    pub pose: Option<PoseSpec>,
    /// Desired stiffness.
    pub stiffness: StiffnessSpec,
    /// Weights of the Frobenius norm.
    #[serde(default)]
    pub weights: WeightsSpec,
    /// Joint stiffness bounds.
    #[serde(default)]
    pub joints: JointsSpec,
}

/// `[pose]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseSpec {
    /// Position (m).
    pub position: [f64; 3],
    /// URDF roll-pitch-yaw (degrees).
    pub rotation_rpy_deg: Option<[f64; 3]>,
    /// Quaternion w, x, y, z.
    pub quaternion_wxyz: Option<[f64; 4]>,
}

/// Frame of the desired stiffness.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum FrameSpec {
    /// Tool axes at the tool point.
    #[default]
    Tool,
    /// World (base) axes at the tool point.
    World,
}

/// Task space of the stiffness.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum TaskSpaceSpec {
    /// All six components.
    #[default]
    Spatial,
    /// Planar x-y translation.
    PlanarXy,
    /// Planar x-y plus yaw.
    PlanarXyYaw,
}

impl TaskSpaceSpec {
    /// The kinematics task space.
    pub fn task(self) -> vsa_kinematics::TaskSpace {
        match self {
            TaskSpaceSpec::Spatial => vsa_kinematics::TaskSpace::SPATIAL,
            TaskSpaceSpec::PlanarXy => vsa_kinematics::TaskSpace::PLANAR_XY,
            TaskSpaceSpec::PlanarXyYaw => vsa_kinematics::TaskSpace::PLANAR_XY_YAW,
        }
    }
}

/// `[stiffness]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StiffnessSpec {
    /// `tool` (default) or `world`.
    #[serde(default)]
    pub frame: FrameSpec,
    /// `spatial` (default), `planar-xy`, `planar-xy-yaw`.
    #[serde(default)]
    pub task_space: TaskSpaceSpec,
    /// Principal axes as URDF roll-pitch-yaw in degrees (columns of the rotation are the axes).
    pub axes_rpy_deg: Option<[f64; 3]>,
    /// Translational eigenvalues (N/m).
    pub translational: Option<Vec<f64>>,
    /// Rotational eigenvalues (Nm/rad).
    pub rotational: Option<Vec<f64>>,
    /// The full matrix (m x m).
    pub matrix: Option<Vec<Vec<f64>>>,
}

/// `[weights]`.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct WeightsSpec {
    /// `"paper"` (eq. 17, the default for m = 6) or `"uniform"`.
    pub preset: Option<String>,
    /// A full m x m weight matrix.
    pub matrix: Option<Vec<Vec<f64>>>,
}

/// `[joints]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointsSpec {
    /// Lower stiffness bound for every joint (default 1).
    #[serde(default = "default_k_min")]
    pub k_min: f64,
    /// Upper stiffness bound for every joint (default 1e5).
    #[serde(default = "default_k_max")]
    pub k_max: f64,
    /// Joints without a spring (names).
    #[serde(default)]
    pub rigid: Vec<String>,
    /// Per-joint bounds `name = [k_min, k_max]`.
    #[serde(default)]
    pub bounds: BTreeMap<String, [f64; 2]>,
}

impl Default for JointsSpec {
    fn default() -> Self {
        JointsSpec {
            k_min: default_k_min(),
            k_max: default_k_max(),
            rigid: Vec::new(),
            bounds: BTreeMap::new(),
        }
    }
}

fn default_k_min() -> f64 {
    1.0
}
fn default_k_max() -> f64 {
    1e5
}

/// Bad task content, with the field named.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct TaskError(pub String);

fn bad(msg: impl Into<String>) -> TaskError {
    TaskError(msg.into())
}

fn matrix_from(rows: &[Vec<f64>], m: usize, what: &str) -> Result<DMatrix<f64>, TaskError> {
    if rows.len() != m || rows.iter().any(|r| r.len() != m) {
        return Err(bad(format!("{what} must be {m} x {m} for this task space")));
    }
    Ok(DMatrix::from_fn(m, m, |r, c| rows[r][c]))
}

impl TaskFile {
    /// Parses TOML text (`source` names the file in messages).
    pub fn parse(text: &str, source: &str) -> Result<Self, TaskError> {
        toml::from_str(text).map_err(|e| {
            bad(format!(
                "{source}: {}",
                e.to_string().trim().replace('\n', " ")
            ))
        })
    }

    /// The desired tool pose of `[pose]`: `position` (m) and `rotation_rpy_deg` (URDF roll-pitch-yaw,
    /// `R = Rz(yaw) Ry(pitch) Rx(roll)`) or `quaternion_wxyz` (normalised; a norm off 1 by more than 1e-6 is an
    /// error). Errors if `[pose]` is missing.
    pub fn pose(&self) -> Result<vsa_kinematics::Pose, TaskError> {
        let p = self
            .pose
            .as_ref()
            .ok_or_else(|| bad("[pose] is missing (optimize needs the desired tool pose)"))?;
        if p.position.iter().any(|x| !x.is_finite()) {
            return Err(bad(format!(
                "[pose] position {:?} is not finite",
                p.position
            )));
        }
        let rot = match (p.rotation_rpy_deg, p.quaternion_wxyz) {
            (Some(_), Some(_)) => {
                return Err(bad(
                    "[pose]: give either rotation_rpy_deg or quaternion_wxyz, not both",
                ));
            }
            (None, None) => {
                return Err(bad(
                    "[pose]: rotation_rpy_deg or quaternion_wxyz is required",
                ));
            }
            (Some(rpy), None) => {
                if rpy.iter().any(|x| !x.is_finite()) {
                    return Err(bad(format!(
                        "[pose] rotation_rpy_deg {rpy:?} is not finite"
                    )));
                }
                Rotation3::from_euler_angles(
                    rpy[0].to_radians(),
                    rpy[1].to_radians(),
                    rpy[2].to_radians(),
                )
            }
            (None, Some(w)) => {
                let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
                if !norm.is_finite() || (norm - 1.0).abs() > 1e-6 {
                    return Err(bad(format!(
                        "[pose] quaternion_wxyz {w:?} has norm {norm}, not 1"
                    )));
                }
                nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    w[0], w[1], w[2], w[3],
                ))
                .to_rotation_matrix()
            }
        };
        Ok(vsa_kinematics::Pose::from_parts(
            nalgebra::Translation3::new(p.position[0], p.position[1], p.position[2]),
            rot,
        ))
    }

    /// The desired stiffness in the task's frame.
    pub fn desired(&self) -> Result<vsa_stiffness::CartesianStiffness, TaskError> {
        let s = &self.stiffness;
        let m = s.task_space.task().dim();
        let k = if let Some(rows) = &s.matrix {
            if s.translational.is_some() || s.rotational.is_some() || s.axes_rpy_deg.is_some() {
                return Err(bad(
                    "[stiffness]: give either `matrix` or `axes_rpy_deg` with eigenvalues, not both",
                ));
            }
            matrix_from(rows, m, "[stiffness] matrix")?
        } else {
            let rpy = s.axes_rpy_deg.unwrap_or([0.0; 3]);
            let r = Rotation3::from_euler_angles(
                rpy[0].to_radians(),
                rpy[1].to_radians(),
                rpy[2].to_radians(),
            );
            let t = s
                .translational
                .clone()
                .ok_or_else(|| bad("[stiffness]: missing `translational` (or `matrix`)"))?;
            match s.task_space {
                TaskSpaceSpec::Spatial => {
                    let rot = s
                        .rotational
                        .clone()
                        .ok_or_else(|| bad("[stiffness]: missing `rotational`"))?;
                    if t.len() != 3 || rot.len() != 3 {
                        return Err(bad(
                            "[stiffness]: `translational` and `rotational` need 3 values each",
                        ));
                    }
                    return vsa_stiffness::CartesianStiffness::from_principal_axes(
                        &r,
                        [t[0], t[1], t[2]],
                        [rot[0], rot[1], rot[2]],
                    )
                    .map_err(|e| bad(format!("[stiffness]: {e}")));
                }
                TaskSpaceSpec::PlanarXy | TaskSpaceSpec::PlanarXyYaw => {
                    if t.len() != 2 {
                        return Err(bad("[stiffness]: planar `translational` needs 2 values"));
                    }
                    // In the plane the axes are a rotation by the yaw angle.
                    let yaw = rpy[2].to_radians();
                    let (sn, cs) = yaw.sin_cos();
                    let p = nalgebra::Matrix2::new(cs, -sn, sn, cs);
                    let kt = p * nalgebra::Matrix2::new(t[0], 0.0, 0.0, t[1]) * p.transpose();
                    let mut k = DMatrix::zeros(m, m);
                    k.view_mut((0, 0), (2, 2)).copy_from(&kt);
                    if m == 3 {
                        let rot = s
                            .rotational
                            .clone()
                            .ok_or_else(|| bad("[stiffness]: missing `rotational` (1 value)"))?;
                        if rot.len() != 1 {
                            return Err(bad(
                                "[stiffness]: planar-xy-yaw `rotational` needs 1 value",
                            ));
                        }
                        k[(2, 2)] = rot[0];
                    }
                    k
                }
            }
        };
        vsa_stiffness::CartesianStiffness::new(k).map_err(|e| bad(format!("[stiffness]: {e}")))
    }

    /// The weight matrix.
    pub fn weights(&self, m: usize) -> Result<vsa_stiffness::WeightMatrix, TaskError> {
        let w = &self.weights;
        if let Some(rows) = &w.matrix {
            if w.preset.is_some() {
                return Err(bad("[weights]: give either `preset` or `matrix`"));
            }
            return vsa_stiffness::WeightMatrix::new(matrix_from(rows, m, "[weights] matrix")?)
                .map_err(|e| bad(format!("[weights]: {e}")));
        }
        match w
            .preset
            .as_deref()
            .unwrap_or(if m == 6 { "paper" } else { "uniform" })
        {
            "paper" if m == 6 => Ok(vsa_stiffness::WeightMatrix::paper_eq17()),
            "paper" => Err(bad(
                "[weights] preset = \"paper\" is the 6 x 6 matrix of eq. (17); use \"uniform\" or `matrix` for this task space",
            )),
            "uniform" => Ok(vsa_stiffness::WeightMatrix::uniform(m)),
            other => Err(bad(format!(
                "[weights] preset = \"{other}\": known presets are \"paper\" and \"uniform\""
            ))),
        }
    }

    /// Joint stiffness bounds for the chain's joints.
    pub fn bounds(
        &self,
        joint_names: &[&str],
    ) -> Result<vsa_stiffness::JointStiffnessBounds, TaskError> {
        let j = &self.joints;
        let mut lo = vec![j.k_min; joint_names.len()];
        let mut hi = vec![j.k_max; joint_names.len()];
        let index = |name: &str| {
            joint_names.iter().position(|n| *n == name).ok_or_else(|| {
                bad(format!(
                    "[joints]: unknown joint '{name}' (joints: {})",
                    joint_names.join(", ")
                ))
            })
        };
        for (name, [a, b]) in &j.bounds {
            let i = index(name)?;
            lo[i] = *a;
            hi[i] = *b;
        }
        let mut bounds = vsa_stiffness::JointStiffnessBounds::new(lo, hi)
            .map_err(|e| bad(format!("[joints]: {e}")))?;
        for name in &j.rigid {
            bounds = bounds.with_rigid(index(name)?);
        }
        Ok(bounds)
    }
}
