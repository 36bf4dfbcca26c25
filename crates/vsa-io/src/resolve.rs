//! From a parsed [`TaskFile`] to the library's problem: pose, task space, desired stiffness, weights and
//! joint stiffness bounds for a chain. Every error names the file, the key and the value.

use nalgebra::{DMatrix, Matrix3, Quaternion, Translation3, UnitQuaternion};
use vsa_kinematics::{Chain, Pose, TaskSpace, rotation_from_rpy};
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};

use crate::auto_space;
use crate::error::{IoError, Result};
use crate::names::TaskFrame;
use crate::task::{TaskFile, WeightPreset};

/// A quaternion whose norm is off 1 by at most this is normalised (with a warning); beyond, it is an error.
pub const QUATERNION_TOLERANCE: f64 = 1e-6;

/// A task file resolved against a chain: everything a solve needs, and the pose a search needs
/// ([`Task::spatial`] turns it into the search's task).
#[derive(Debug, Clone)]
pub struct Task {
    /// The file (or `task_toml`) it came from.
    pub source: String,
    /// The desired tool pose of `[pose]`, if the file has one.
    pub pose: Option<Pose>,
    /// The desired stiffness (m x m) in the task frame.
    pub desired: CartesianStiffness,
    /// The task space (m directions).
    pub space: TaskSpace,
    /// The weights of the norm (m x m).
    pub weights: WeightMatrix,
    /// The joint stiffness bounds, one per joint of the chain.
    pub bounds: JointStiffnessBounds,
    /// The frame of the desired stiffness.
    pub frame: TaskFrame,
    /// Set when the file names no task space and the chain controls fewer than six twist directions: the
    /// sentence saying which task space was chosen (the CLI prints it on stderr).
    pub task_space_note: Option<String>,
}

fn degrees(rpy: [f64; 3]) -> [f64; 3] {
    rpy.map(f64::to_radians)
}

/// Values that are probably radians written where degrees are expected: all within +-pi, not all zero,
/// and not all whole degrees.
pub(crate) fn looks_like_radians(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.abs() <= std::f64::consts::PI + 1e-9)
        && v.iter().any(|x| *x != 0.0)
        && v.iter().any(|x| x.fract() != 0.0)
}

impl TaskFile {
    /// The desired tool pose of `[pose]`: `position` (m) and `rotation_rpy_deg` (URDF roll-pitch-yaw) or
    /// `quaternion_wxyz` (normalised when its norm is within [`QUATERNION_TOLERANCE`] of 1, else an error
    /// that prints the norm). Errors if `[pose]` is missing.
    pub fn pose(&self) -> Result<Pose> {
        let p = self
            .pose
            .as_ref()
            .ok_or_else(|| missing_pose(&self.source))?;
        if p.position.iter().any(|x| !x.is_finite()) {
            return Err(self.invalid("[pose] position", p.position, "not finite"));
        }
        let rot = match (p.rotation_rpy_deg, p.quaternion_wxyz) {
            (Some(_), Some(_)) => {
                return Err(self.missing(
                    "[pose]",
                    "give either rotation_rpy_deg or quaternion_wxyz, not both",
                ));
            }
            (None, None) => {
                return Err(
                    self.missing("[pose]", "rotation_rpy_deg or quaternion_wxyz is required")
                );
            }
            (Some(rpy), None) => {
                if rpy.iter().any(|x| !x.is_finite()) {
                    return Err(self.invalid("[pose] rotation_rpy_deg", rpy, "not finite"));
                }
                rotation_from_rpy(degrees(rpy))
            }
            (None, Some(w)) => {
                let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
                if !norm.is_finite() || (norm - 1.0).abs() > QUATERNION_TOLERANCE {
                    return Err(self.invalid(
                        "[pose] quaternion_wxyz",
                        w,
                        format!(
                            "norm {norm} is off 1 by {:.1e} (more than {QUATERNION_TOLERANCE:e}); give a unit quaternion, with at least 7 digits",
                            (norm - 1.0).abs()
                        ),
                    ));
                }
                UnitQuaternion::from_quaternion(Quaternion::new(w[0], w[1], w[2], w[3]))
                    .to_rotation_matrix()
            }
        };
        Ok(Pose::from_parts(
            Translation3::new(p.position[0], p.position[1], p.position[2]),
            rot,
        ))
    }

    /// Things in the file that are probably mistakes but not errors, one sentence each (print them on
    /// stderr): angles in degrees that look like radians, a quaternion that is normalised.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        let file = &self.source;
        let rpy_keys = [
            (
                "[pose] rotation_rpy_deg",
                self.pose.as_ref().and_then(|p| p.rotation_rpy_deg),
            ),
            ("[stiffness] axes_rpy_deg", self.stiffness.axes_rpy_deg),
        ];
        for (key, v) in rpy_keys {
            if let Some(v) = v.filter(looks_like_radians) {
                w.push(format!(
                    "{file}: {key} = {v:?} looks like radians; the values are degrees"
                ));
            }
        }
        for name in self
            .joints
            .rigid
            .iter()
            .filter(|n| self.joints.bounds.contains_key(*n))
        {
            w.push(format!(
                "{file}: [joints] joint '{name}' is rigid and has bounds; it is rigid (the bounds are unused)"
            ));
        }
        if let Some(q) = self.pose.as_ref().and_then(|p| p.quaternion_wxyz) {
            let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            // Off 1 by round-off only (a quaternion written in full precision): normalised silently.
            let off = (norm - 1.0).abs();
            if off > 1e-12 && off <= QUATERNION_TOLERANCE {
                w.push(format!(
                    "{file}: [pose] quaternion_wxyz = {q:?} has norm {norm}; normalised"
                ));
            }
        }
        w
    }

    /// The task space of `[stiffness] task_space` (`spatial` when the key is absent; [`TaskFile::resolve`]
    /// then picks the one the chain spans).
    pub fn task_space(&self) -> Result<TaskSpace> {
        let spec = self.stiffness.task_space.clone().unwrap_or_default();
        spec.task_space()
            .map_err(|reason| self.invalid("[stiffness] task_space", &spec, reason))
    }

    /// The desired stiffness in the task's frame (m x m for the task space).
    pub fn desired(&self) -> Result<CartesianStiffness> {
        let s = &self.stiffness;
        let space = self.task_space()?;
        let m = space.dim();
        let k = if let Some(rows) = &s.matrix {
            if s.translational.is_some() || s.rotational.is_some() || s.axes_rpy_deg.is_some() {
                return Err(self.missing(
                    "[stiffness]",
                    "give either `matrix` or `axes_rpy_deg` with eigenvalues, not both",
                ));
            }
            self.square(rows, m, "[stiffness] matrix")?
        } else if m == 6 {
            let rpy = s.axes_rpy_deg.unwrap_or([0.0; 3]);
            if let Some(i) = rpy.iter().position(|x| !x.is_finite()) {
                return Err(self.invalid(
                    "[stiffness] axes_rpy_deg",
                    rpy,
                    format!("entry {i} is {}: the angles must be finite", rpy[i]),
                ));
            }
            let axes = rotation_from_rpy(degrees(rpy));
            let t = self.eigenvalues("translational", &s.translational, 3)?;
            let r = self.eigenvalues("rotational", &s.rotational, 3)?;
            return CartesianStiffness::from_principal_axes(
                &axes,
                [t[0], t[1], t[2]],
                [r[0], r[1], r[2]],
            )
            .map_err(|e| self.invalid("[stiffness]", "eigenvalues", e.to_string()));
        } else {
            self.principal_subset(&space)?
        };
        CartesianStiffness::new(k).map_err(|e| self.invalid("[stiffness]", "matrix", e.to_string()))
    }

    fn eigenvalues(&self, key: &str, v: &Option<Vec<f64>>, want: usize) -> Result<Vec<f64>> {
        let full = format!("[stiffness] {key}");
        match v {
            None if want > 0 => Err(self.missing(
                &full,
                format!("missing (or give `matrix`): {want} values for this task space"),
            )),
            None => Ok(Vec::new()),
            Some(v) if want == 0 => Err(self.invalid(
                &full,
                v,
                "this task space has no such direction; remove the key",
            )),
            Some(v) if v.len() != want => Err(self.invalid(
                &full,
                v,
                format!("needs {want} values (one per direction of the task space)"),
            )),
            Some(v) => match v.iter().position(|x| !x.is_finite()) {
                Some(i) => Err(self.invalid(
                    &full,
                    v,
                    format!(
                        "entry {i} is {}: every eigenvalue must be a finite number",
                        v[i]
                    ),
                )),
                None => Ok(v.clone()),
            },
        }
    }

    /// `blockdiag(P_T diag(t) P_T^T, P_R diag(r) P_R^T)` where `P` is the rotation of `axes_rpy_deg`
    /// restricted to the selected directions; that restriction must itself be a rotation.
    fn principal_subset(&self, space: &TaskSpace) -> Result<DMatrix<f64>> {
        let s = &self.stiffness;
        let rpy = s.axes_rpy_deg.unwrap_or([0.0; 3]);
        let axes = *rotation_from_rpy(degrees(rpy)).matrix();
        let rows = space.rows();
        let t_idx: Vec<usize> = rows.iter().copied().filter(|&r| r < 3).collect();
        let r_idx: Vec<usize> = rows.iter().filter(|&&r| r >= 3).map(|r| r - 3).collect();
        let t = self.eigenvalues("translational", &s.translational, t_idx.len())?;
        let r = self.eigenvalues("rotational", &s.rotational, r_idx.len())?;
        let m = rows.len();
        let mut k = DMatrix::zeros(m, m);
        let mut offset = 0;
        for (idx, lambda) in [(&t_idx, &t), (&r_idx, &r)] {
            let p = restricted(&axes, idx);
            if (p.transpose() * &p - DMatrix::identity(idx.len(), idx.len())).amax() > 1e-9 {
                return Err(self.invalid(
                    "[stiffness] axes_rpy_deg",
                    rpy,
                    "the axes must stay within the task's directions (for a plane: a rotation about its normal only)",
                ));
            }
            let block = &p
                * DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(lambda))
                * p.transpose();
            k.view_mut((offset, offset), (idx.len(), idx.len()))
                .copy_from(&block);
            offset += idx.len();
        }
        Ok(k)
    }

    fn square(&self, rows: &[Vec<f64>], m: usize, key: &str) -> Result<DMatrix<f64>> {
        if rows.len() != m || rows.iter().any(|r| r.len() != m) {
            let shape = format!("{} rows", rows.len());
            return Err(self.invalid(key, shape, format!("must be {m} x {m} for this task space")));
        }
        Ok(DMatrix::from_fn(m, m, |r, c| rows[r][c]))
    }

    /// The weight matrix for task dimension `m`.
    pub fn weights(&self, m: usize) -> Result<WeightMatrix> {
        let w = &self.weights;
        if let Some(rows) = &w.matrix {
            if w.preset.is_some() {
                return Err(self.missing("[weights]", "give either `preset` or `matrix`"));
            }
            let g = self.square(rows, m, "[weights] matrix")?;
            return WeightMatrix::new(g)
                .map_err(|e| self.invalid("[weights] matrix", "", e.to_string()));
        }
        let default = if m == 6 {
            WeightPreset::Paper
        } else {
            WeightPreset::Uniform
        };
        match w.preset.unwrap_or(default) {
            WeightPreset::Paper if m == 6 => Ok(WeightMatrix::paper_eq17()),
            WeightPreset::Paper => Err(self.invalid(
                "[weights] preset",
                "paper",
                "the weights of eq. (17) are 6 x 6; use \"uniform\" or `matrix` for this task space",
            )),
            WeightPreset::Uniform => Ok(WeightMatrix::uniform(m)),
        }
    }

    /// Joint stiffness bounds for joints named `joint_names` (the chain's order).
    pub fn bounds(&self, joint_names: &[&str]) -> Result<JointStiffnessBounds> {
        let j = &self.joints;
        let mut lo = vec![j.k_min; joint_names.len()];
        let mut hi = vec![j.k_max; joint_names.len()];
        let index = |key: &str, name: &str| {
            joint_names
                .iter()
                .position(|n| *n == name)
                .ok_or_else(|| IoError::Robot {
                    file: self.source.clone(),
                    message: format!(
                        "{key}: unknown joint '{name}' (joints: {})",
                        joint_names.join(", ")
                    ),
                })
        };
        let mut own = vec![None; joint_names.len()];
        for (name, [a, b]) in &j.bounds {
            let i = index("[joints] bounds", name)?;
            lo[i] = *a;
            hi[i] = *b;
            own[i] = Some(name.as_str());
        }
        let mut bounds =
            JointStiffnessBounds::new(lo, hi).map_err(|e| self.bounds_error(e, &own))?;
        for name in &j.rigid {
            bounds = bounds.with_rigid(index("[joints] rigid", name)?);
        }
        Ok(bounds)
    }

    /// Checks the stiffness bounds that need no robot: the global `k_min, k_max` and every per-joint pair
    /// (the joint names are checked against a chain by [`TaskFile::bounds`]).
    pub fn check_bounds(&self) -> Result<()> {
        let j = &self.joints;
        JointStiffnessBounds::new(vec![j.k_min], vec![j.k_max])
            .map_err(|e| self.bounds_error(e, &[None]))?;
        for (name, [a, b]) in &j.bounds {
            JointStiffnessBounds::new(vec![*a], vec![*b])
                .map_err(|e| self.bounds_error(e, &[Some(name.as_str())]))?;
        }
        Ok(())
    }

    /// The error of bounds that describe no spring, naming the key that set them: `[joints] bounds` and the
    /// joint for a joint with its own entry (`own`, by joint index), else `[joints] k_min, k_max` (the same
    /// for every joint, so no joint is named).
    fn bounds_error(&self, e: vsa_stiffness::StiffnessError, own: &[Option<&str>]) -> IoError {
        match e {
            vsa_stiffness::StiffnessError::InvalidBounds {
                joint,
                k_min,
                k_max,
                reason,
            } => match own.get(joint).copied().flatten() {
                Some(name) => {
                    // A TOML dotted key: a name that is not a bare key is quoted (`bounds."joint.1"`).
                    let bare = name
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
                    let key = if bare {
                        format!("[joints] bounds.{name}")
                    } else {
                        format!("[joints] bounds.{name:?}")
                    };
                    self.invalid(&key, [k_min, k_max], reason)
                }
                None => self.invalid("[joints] k_min, k_max", [k_min, k_max], reason),
            },
            // Not reached: the bounds are one pair per joint by construction.
            other => self.invalid("[joints]", "bounds", other.to_string()),
        }
    }

    /// Everything a solve on `chain` needs, with the pose of `[pose]` if it is given (checked here, so
    /// that no command accepts a broken one; only the searches need it). Without
    /// `[stiffness] task_space`, a chain that controls fewer than six twist directions gets the task space it
    /// spans ([`auto_space::generic_fit`]) and the file's 6 x 6 desired stiffness and weights restricted to
    /// it; [`Task::task_space_note`] says so.
    pub fn resolve(&self, chain: &Chain) -> Result<Task> {
        let pose = self.pose.as_ref().map(|_| self.pose()).transpose()?;
        let bounds = self.bounds(&chain.joint_names())?;
        let frame = self.stiffness.frame;
        if self.stiffness.task_space.is_none() {
            let fit = auto_space::generic_fit(chain, frame)?;
            if let Some(note) = auto_space::note(&fit, &self.source) {
                let k = auto_space::restrict(self.desired()?.matrix(), &fit.space);
                // Weights the file does not give get the default of the restricted dimension (as with an
                // explicit task space); weights it gives (6 x 6) are restricted like the stiffness.
                let given = self.weights.preset.is_some() || self.weights.matrix.is_some();
                let g = if given {
                    auto_space::restrict(self.weights(6)?.matrix(), &fit.space)
                } else {
                    self.weights(fit.space.dim())?.matrix().clone()
                };
                return Ok(Task {
                    source: self.source.clone(),
                    pose,
                    desired: CartesianStiffness::new(k)
                        .map_err(|e| self.invalid("[stiffness]", "restricted", e.to_string()))?,
                    weights: WeightMatrix::new(g)
                        .map_err(|e| self.invalid("[weights]", "restricted", e.to_string()))?,
                    bounds,
                    space: fit.space,
                    frame,
                    task_space_note: Some(note),
                });
            }
        }
        let desired = self.desired()?;
        let space = self.task_space()?;
        Ok(Task {
            source: self.source.clone(),
            pose,
            weights: self.weights(space.dim())?,
            bounds,
            desired,
            space,
            frame,
            task_space_note: None,
        })
    }
}

fn restricted(axes: &Matrix3<f64>, idx: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(idx.len(), idx.len(), |a, b| axes[(idx[a], idx[b])])
}

/// The error of a task file without `[pose]` where a search needs one.
pub(crate) fn missing_pose(file: &str) -> IoError {
    IoError::Missing {
        file: file.to_string(),
        key: "[pose]".into(),
        reason: "[pose] is missing (the posture search needs the desired tool pose)".into(),
    }
}
