//! Forward kinematics, geometric Jacobians and their closed-form derivative dJ/dq.
//!
//! All algorithms are free functions `f(&chain, &mut data, q, ...)` in the Pinocchio style: the [`Chain`] is
//! read-only, every result goes into the [`KinematicsData`], which is sized once and reused without
//! allocation. Each function checks the length and finiteness of `q` on entry.

use nalgebra::{Matrix3, Matrix6xX, MatrixView6xX, Rotation3, Vector3, Vector6};

use crate::error::{Result, check_vector};
use crate::geometry::{AxisKind, JointGeom, RotKind, TransKind};
use crate::model::Chain;
use crate::se3::{Pose, skew};

/// The frame a geometric Jacobian (and its derivative) is expressed in. Rows are always `[v; w]`
/// (translation first), `v` in m/s per joint velocity unit and `w` in rad/s.
///
/// With `p` the tool origin, `R` the tool orientation (both in base coordinates) and `(v_p, w)` the tool's
/// linear velocity and angular velocity in base coordinates:
/// - [`JacobianFrame::World`]: base axes, base origin (the *spatial* Jacobian, Pinocchio `WORLD`):
///   `v = v_p - w x p`, the velocity of the body-fixed point that momentarily coincides with the base origin.
/// - [`JacobianFrame::WorldAligned`]: base axes, tool origin (Pinocchio `LOCAL_WORLD_ALIGNED`): `v = v_p`.
///   Column `i` of a revolute joint is `[z_i x (p - p_i); z_i]`, of a prismatic joint `[z_i; 0]`.
/// - [`JacobianFrame::Tool`]: tool axes, tool origin (the *body* Jacobian, Pinocchio `LOCAL`):
///   `[R^T v_p; R^T w]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JacobianFrame {
    /// Base axes, base origin (spatial Jacobian).
    World,
    /// Base axes, tool origin.
    #[default]
    WorldAligned,
    /// Tool axes, tool origin (body Jacobian).
    Tool,
}

impl Chain {
    /// A fresh data/workspace sized for this chain.
    pub fn new_data(&self) -> KinematicsData {
        KinematicsData::new(self)
    }
}

/// Every buffer the kinematics algorithms write, sized once from a [`Chain`].
///
/// Which fields an algorithm fills is stated on the algorithm. One data per thread for parallel work.
#[derive(Debug, Clone)]
pub struct KinematicsData {
    n: usize,
    /// Joint frame rotations after motion, base coordinates.
    pub(crate) rot: Vec<Matrix3<f64>>,
    /// Joint frame origins, base coordinates.
    pub(crate) pos: Vec<Vector3<f64>>,
    /// Joint axes, base coordinates.
    pub(crate) axes: Vec<Vector3<f64>>,
    /// (sin, cos) of each rotational joint's angle.
    pub(crate) sincos: Vec<(f64, f64)>,
    /// Whether `rot` belongs to the last evaluated configuration.
    pub(crate) frames_valid: bool,
    pub(crate) tool: Pose,
    pub(crate) jacobian: Matrix6xX<f64>,
    pub(crate) jacobian_frame: JacobianFrame,
    /// 6 x n^2: column `k * n + j` is dJ[:, j]/dq_k.
    pub(crate) djdq: Matrix6xX<f64>,
    /// Scratch for IK: joint step (n).
    pub(crate) scratch_dq: Vec<f64>,
    /// Scratch for IK: trial configuration (n).
    pub(crate) scratch_q: Vec<f64>,
    /// Scratch for IK: joints frozen by the active set (n).
    pub(crate) scratch_frozen: Vec<bool>,
}

impl KinematicsData {
    /// Buffers for `chain`.
    pub fn new(chain: &Chain) -> Self {
        let n = chain.dof();
        KinematicsData {
            n,
            rot: vec![Matrix3::identity(); n],
            pos: vec![Vector3::zeros(); n],
            axes: vec![Vector3::z(); n],
            sincos: vec![(0.0, 1.0); n],
            frames_valid: false,
            tool: Pose::identity(),
            jacobian: Matrix6xX::zeros(n),
            jacobian_frame: JacobianFrame::WorldAligned,
            djdq: Matrix6xX::zeros(n * n),
            scratch_dq: vec![0.0; n],
            scratch_q: vec![0.0; n],
            scratch_frozen: vec![false; n],
        }
    }

    /// Number of joints this data was sized for.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Tool pose in base coordinates (filled by every algorithm of this module).
    pub fn tool_pose(&self) -> &Pose {
        &self.tool
    }

    /// Pose of joint `i`'s frame (URDF convention: the child link frame of the joint, after its motion) in
    /// base coordinates. Filled by [`forward_kinematics`] only (the Jacobian algorithms skip the joint
    /// rotations to save time). `None` if `i >= n` or if the last algorithm run did not fill the frames.
    pub fn joint_frame(&self, i: usize) -> Option<Pose> {
        if !self.frames_valid {
            return None;
        }
        let r = self.rot.get(i)?;
        let p = self.pos.get(i)?;
        Some(Pose::from_parts(
            nalgebra::Translation3::from(*p),
            Rotation3::from_matrix_unchecked(*r),
        ))
    }

    /// Unit axis of joint `i` in base coordinates. Filled by every algorithm of this module.
    pub fn joint_axis(&self, i: usize) -> Option<Vector3<f64>> {
        self.axes.get(i).copied()
    }

    /// Origin of joint `i` (a point on its axis) in base coordinates. Filled by every algorithm of this
    /// module.
    pub fn joint_origin(&self, i: usize) -> Option<Vector3<f64>> {
        self.pos.get(i).copied()
    }

    /// The 6 x n Jacobian last computed by [`compute_jacobian`] or [`compute_jacobian_derivative`].
    pub fn jacobian(&self) -> &Matrix6xX<f64> {
        &self.jacobian
    }

    /// The frame of [`KinematicsData::jacobian`] (and of the derivative tensor).
    pub fn jacobian_frame(&self) -> JacobianFrame {
        self.jacobian_frame
    }

    /// `dJ/dq_k` (6 x n), the derivative of every Jacobian column with respect to joint `k`, as filled by
    /// [`compute_jacobian_derivative`]: entry `(r, j)` is `d J[r, j] / d q_k`. `None` if `k >= n`.
    pub fn dj_dq(&self, k: usize) -> Option<MatrixView6xX<'_, f64>> {
        (k < self.n).then(|| self.djdq.columns(k * self.n, self.n))
    }

    /// The whole tensor as a 6 x n^2 matrix: column `k * n + j` holds `dJ[:, j] / dq_k`.
    pub fn dj_dq_tensor(&self) -> &Matrix6xX<f64> {
        &self.djdq
    }

    fn check(&self, chain: &Chain) -> Result<()> {
        if self.n != chain.dof() {
            return Err(crate::KinematicsError::DimensionMismatch {
                what: "KinematicsData (created for another chain)",
                expected: chain.dof(),
                got: self.n,
            });
        }
        Ok(())
    }
}

/// Forward kinematics: fills every joint frame and the tool pose of `data`; returns the tool pose.
///
/// `q` holds one value per joint (rad for rotational, m for prismatic joints), in chain order.
pub fn forward_kinematics<'d>(
    chain: &Chain,
    data: &'d mut KinematicsData,
    q: &[f64],
) -> Result<&'d Pose> {
    data.check(chain)?;
    check_vector("q", q, chain.dof())?;
    fk_pass::<true>(chain, data, q);
    Ok(&data.tool)
}

/// The frame reached so far during a forward pass: the rotation as three columns (kept in registers by
/// constant indices only) and the origin, base coordinates.
#[derive(Clone, Copy)]
struct Frame {
    c0: Vector3<f64>,
    c1: Vector3<f64>,
    c2: Vector3<f64>,
    p: Vector3<f64>,
}

impl Frame {
    /// `R = R Rot(a, angle)` for the rotation by `(sin, cos)` about the frame's own axis `index` (0, 1, 2).
    #[inline(always)]
    fn rotate_about(&mut self, index: usize, sin: f64, cos: f64) {
        let (c0, c1, c2) = (self.c0, self.c1, self.c2);
        match index {
            0 => (self.c1, self.c2) = (c1 * cos + c2 * sin, c2 * cos - c1 * sin),
            1 => (self.c2, self.c0) = (c2 * cos + c0 * sin, c0 * cos - c2 * sin),
            _ => (self.c0, self.c1) = (c0 * cos + c1 * sin, c1 * cos - c0 * sin),
        }
    }

    /// `R = R Ro` for a general rotation matrix `Ro`.
    #[inline(always)]
    fn rotate(&mut self, ro: &Matrix3<f64>) {
        let (c0, c1, c2) = (self.c0, self.c1, self.c2);
        (self.c0, self.c1, self.c2) = (
            c0 * ro[(0, 0)] + c1 * ro[(1, 0)] + c2 * ro[(2, 0)],
            c0 * ro[(0, 1)] + c1 * ro[(1, 1)] + c2 * ro[(2, 1)],
            c0 * ro[(0, 2)] + c1 * ro[(1, 2)] + c2 * ro[(2, 2)],
        );
    }

    /// The fixed origin of a joint: `p += R t`, then `R = R R_o`.
    #[inline(always)]
    fn apply_origin(&mut self, g: &JointGeom) {
        match g.origin_t {
            TransKind::Zero => {}
            TransKind::Axis(0, d) => self.p += self.c0 * d,
            TransKind::Axis(1, d) => self.p += self.c1 * d,
            TransKind::Axis(_, d) => self.p += self.c2 * d,
            TransKind::General(t) => self.p += self.c0 * t.x + self.c1 * t.y + self.c2 * t.z,
        }
        match g.origin_r {
            RotKind::Identity => {}
            RotKind::Plane { index, cos, sin } => self.rotate_about(index, sin, cos),
            RotKind::General(ro) => self.rotate(&ro),
        }
    }

    /// The joint's motion by `q` with `(s, co)` its sine and cosine: returns the joint axis in base
    /// coordinates and applies `R = R Rot(axis, q)` (rotational joints) or `p += axis q` (prismatic).
    #[inline(always)]
    fn apply_motion(&mut self, g: &JointGeom, q: f64, s: f64, co: f64) -> Vector3<f64> {
        let z = match g.axis {
            AxisKind::Aligned { index, sign } => {
                let z = match index {
                    0 => self.c0,
                    1 => self.c1,
                    _ => self.c2,
                } * sign;
                if g.rotational {
                    self.rotate_about(index, s, co);
                }
                z
            }
            AxisKind::General(a) => {
                let z = self.c0 * a.x + self.c1 * a.y + self.c2 * a.z;
                if g.rotational {
                    // Rodrigues: Rot(a, q) = cos I + sin [a]x + (1 - cos) a a^T.
                    let ro =
                        Matrix3::identity() * co + skew(&a) * s + a * a.transpose() * (1.0 - co);
                    self.rotate(&ro);
                }
                z
            }
        };
        if !g.rotational {
            self.p += z * q;
        }
        z
    }

    fn rotation(&self) -> Matrix3<f64> {
        Matrix3::from_columns(&[self.c0, self.c1, self.c2])
    }
}

/// Forward kinematics. `STORE_ROT` selects whether the joint frame rotations are stored (only
/// [`forward_kinematics`] needs them; the Jacobian needs joint origins and axes only).
#[inline]
fn fk_pass<const STORE_ROT: bool>(chain: &Chain, data: &mut KinematicsData, q: &[f64]) {
    data.frames_valid = STORE_ROT;
    // All sines and cosines first: a call to sincos clobbers every vector register, so keeping calls out of
    // the geometry loop lets the frame stay in registers.
    for ((sc, g), &qi) in data.sincos.iter_mut().zip(&chain.geom).zip(q) {
        if g.angle_sign != 0.0 {
            *sc = (qi * g.angle_sign).sin_cos();
        }
    }
    let mut f = Frame {
        c0: Vector3::x(),
        c1: Vector3::y(),
        c2: Vector3::z(),
        p: Vector3::zeros(),
    };
    let outputs = data
        .pos
        .iter_mut()
        .zip(data.axes.iter_mut())
        .zip(data.rot.iter_mut());
    for (((g, &qi), &(s, co)), ((pos_out, axis_out), rot_out)) in
        chain.geom.iter().zip(q).zip(&data.sincos).zip(outputs)
    {
        f.apply_origin(g);
        let z = f.apply_motion(g, qi, s, co);
        if STORE_ROT {
            *rot_out = f.rotation();
        }
        *pos_out = f.p;
        *axis_out = z;
    }
    let t = &chain.tool_total;
    let r = f.rotation();
    data.tool = Pose::from_parts(
        nalgebra::Translation3::from(f.p + r * t.translation.vector),
        Rotation3::from_matrix_unchecked(r * t.rotation.matrix()),
    );
}

/// Fills the world-aligned Jacobian from fresh frames.
#[inline]
fn jacobian_world_aligned(chain: &Chain, data: &mut KinematicsData) {
    let p = data.tool.translation.vector;
    for (i, g) in chain.geom.iter().enumerate() {
        let z = data.axes[i];
        let mut col = data.jacobian.column_mut(i);
        if g.rotational {
            let v = z.cross(&(p - data.pos[i]));
            col.copy_from(&Vector6::new(v.x, v.y, v.z, z.x, z.y, z.z));
        } else {
            col.copy_from(&Vector6::new(z.x, z.y, z.z, 0.0, 0.0, 0.0));
        }
    }
}

/// Re-expresses the world-aligned 6-vector columns of `m` in `frame`, given the tool pose.
#[inline]
fn convert_columns(m: &mut Matrix6xX<f64>, frame: JacobianFrame, tool: &Pose) {
    match frame {
        JacobianFrame::WorldAligned => {}
        JacobianFrame::World => {
            let p = tool.translation.vector;
            for mut c in m.column_iter_mut() {
                let w = Vector3::new(c[3], c[4], c[5]);
                let dv = p.cross(&w);
                c[0] += dv.x;
                c[1] += dv.y;
                c[2] += dv.z;
            }
        }
        JacobianFrame::Tool => {
            let rt = tool.rotation.matrix().transpose();
            for mut c in m.column_iter_mut() {
                let v = rt * Vector3::new(c[0], c[1], c[2]);
                let w = rt * Vector3::new(c[3], c[4], c[5]);
                c.copy_from(&Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z));
            }
        }
    }
}

/// Forward kinematics plus the 6 x n geometric Jacobian in `frame`: fills frames, tool pose,
/// `jacobian` and `jacobian_frame` of `data`, and returns the Jacobian.
pub fn compute_jacobian<'d>(
    chain: &Chain,
    data: &'d mut KinematicsData,
    q: &[f64],
    frame: JacobianFrame,
) -> Result<&'d Matrix6xX<f64>> {
    data.check(chain)?;
    check_vector("q", q, chain.dof())?;
    fk_pass::<false>(chain, data, q);
    jacobian_world_aligned(chain, data);
    convert_columns(&mut data.jacobian, frame, &data.tool);
    data.jacobian_frame = frame;
    Ok(&data.jacobian)
}

/// Forward kinematics, the Jacobian and the full derivative tensor `dJ/dq_k` for every `k`, all in `frame`,
/// in closed form (no finite differences). Fills everything [`compute_jacobian`] fills plus the tensor read
/// by [`KinematicsData::dj_dq`].
///
/// In the world-aligned frame, with `J_j = [v_j; w_j]` (`w_j = z_j` for rotational joints, 0 for prismatic):
/// - for `k <= j`: `dJ_j/dq_k = [w_k x v_j; w_k x w_j]` (joint `k` rotates everything beyond it),
/// - for `k > j`: `dJ_j/dq_k = [w_j x v_k; 0]` (joint `k` only moves the tool point),
///
/// The world frame adds the motion of the reference point, `[v_k x w_j; 0]`, and the tool frame the rotation
/// of the tool axes, `-[w_k x v_j; w_k x w_j]`, each mapped like the Jacobian itself.
pub fn compute_jacobian_derivative(
    chain: &Chain,
    data: &mut KinematicsData,
    q: &[f64],
    frame: JacobianFrame,
) -> Result<()> {
    data.check(chain)?;
    check_vector("q", q, chain.dof())?;
    fk_pass::<false>(chain, data, q);
    jacobian_world_aligned(chain, data);
    let n = chain.dof();
    let jac = &data.jacobian;
    let djdq = &mut data.djdq;
    for k in 0..n {
        let vk = Vector3::new(jac[(0, k)], jac[(1, k)], jac[(2, k)]);
        let wk = Vector3::new(jac[(3, k)], jac[(4, k)], jac[(5, k)]);
        for j in 0..n {
            let vj = Vector3::new(jac[(0, j)], jac[(1, j)], jac[(2, j)]);
            let wj = Vector3::new(jac[(3, j)], jac[(4, j)], jac[(5, j)]);
            let (mut dv, mut dw) = if k <= j {
                (wk.cross(&vj), wk.cross(&wj))
            } else {
                (wj.cross(&vk), Vector3::zeros())
            };
            match frame {
                JacobianFrame::WorldAligned => {}
                JacobianFrame::World => {
                    // d/dq_k of (v + p x w): the Jacobian part is converted below; add dp/dq_k x w_j here.
                    dv += vk.cross(&wj);
                }
                JacobianFrame::Tool => {
                    dv -= wk.cross(&vj);
                    dw -= wk.cross(&wj);
                }
            }
            djdq.column_mut(k * n + j)
                .copy_from(&Vector6::new(dv.x, dv.y, dv.z, dw.x, dw.y, dw.z));
        }
    }
    convert_columns(djdq, frame, &data.tool);
    convert_columns(&mut data.jacobian, frame, &data.tool);
    data.jacobian_frame = frame;
    Ok(())
}

/// The time derivative `J_dot = sum_k dJ/dq_k qdot_k` in `frame`, written into `out` (6 x n). Fills
/// everything [`compute_jacobian_derivative`] fills.
pub fn jacobian_time_derivative(
    chain: &Chain,
    data: &mut KinematicsData,
    q: &[f64],
    qdot: &[f64],
    frame: JacobianFrame,
    out: &mut Matrix6xX<f64>,
) -> Result<()> {
    check_vector("qdot", qdot, chain.dof())?;
    if out.ncols() != chain.dof() {
        return Err(crate::KinematicsError::DimensionMismatch {
            what: "J_dot output columns",
            expected: chain.dof(),
            got: out.ncols(),
        });
    }
    compute_jacobian_derivative(chain, data, q, frame)?;
    let n = chain.dof();
    out.fill(0.0);
    for (k, &qd) in qdot.iter().enumerate() {
        for j in 0..n {
            for r in 0..6 {
                out[(r, j)] += data.djdq[(r, k * n + j)] * qd;
            }
        }
    }
    Ok(())
}
