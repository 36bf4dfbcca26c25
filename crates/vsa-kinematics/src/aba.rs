//! Forward dynamics by the articulated-body algorithm (ABA; Featherstone 1983, *Rigid Body Dynamics
//! Algorithms* (2008) table 7.1; Pinocchio's `aba`): `qdd = M(q)^-1 (tau - C(q, qd) qd - g(q))` in O(n)
//! operations, without forming or factorising the mass matrix.
//!
//! The same conventions as [`crate::forward_dynamics`]: every spatial quantity in base coordinates about the
//! base origin, translation first; gravity enters as an acceleration `-g` of the base. About one fixed point
//! no transforms are needed between bodies, so the three passes are plain sums over the chain:
//!
//! 1. base to tip: body twists `v_i = v_{i-1} + s_i qd_i`, velocity-product accelerations
//!    `c_i = v_i x s_i qd_i` and bias wrenches `p_i = v_i x* I_i v_i` (minus an external wrench);
//! 2. tip to base: articulated inertias `IA_i = I_i + Ia_{i+1}` and bias wrenches `pA_i = p_i + pa_{i+1}`,
//!    with `U_i = IA_i s_i`, `D_i = s_i . U_i`, `u_i = tau_i - s_i . pA_i` and what body `i` passes on to its
//!    parent, `Ia_i = IA_i - U_i U_i^T / D_i`, `pa_i = pA_i + Ia_i c_i + U_i u_i / D_i`;
//! 3. base to tip: `a'_i = a_{i-1} + c_i`, `qdd_i = (u_i - U_i . a'_i) / D_i`, `a_i = a'_i + s_i qdd_i`.
//!
//! A serial chain has one child per body, so the articulated inertia is one running 6 x 6 matrix, not one per
//! body. Nothing allocates after [`AbaData::new`].

use nalgebra::{Matrix6, Matrix6x2, Vector3, Vector6};

use crate::bodies::{BodyFrames, cross_force, cross_motion};
use crate::error::{KinematicsError, Result, check_vector};
use crate::kinematics::KinematicsData;
use crate::model::Chain;

/// Reusable buffers of the articulated-body algorithm for one chain ([`aba`], [`aba_with_tool_wrench`]).
///
/// One data per thread for parallel work; a data made for one chain is refused by another.
#[derive(Debug, Clone)]
pub struct AbaData {
    /// Joint twists `s_i` and body inertias `I_i` at the last configuration (with its kinematics).
    frames: BodyFrames,
    /// Gravitational acceleration in base coordinates (m/s^2, default `(0, 0, -9.81)`, as
    /// [`crate::DynamicsData::gravity`]).
    pub gravity: Vector3<f64>,
    /// Velocity-product acceleration `c_i = v_i x s_i qd_i` of each body (pass 1).
    c: Vec<Vector6<f64>>,
    /// Bias wrench `v_i x* I_i v_i` of each body, minus the external wrench on it (pass 1).
    bias: Vec<Vector6<f64>>,
    /// `U_i = IA_i s_i`, the articulated inertia applied to the joint twist (pass 2).
    u_force: Vec<Vector6<f64>>,
    /// `1 / D_i = 1 / (s_i . IA_i s_i)`, the inverse articulated inertia seen by joint `i` (pass 2).
    d_inv: Vec<f64>,
    /// `u_i = tau_i - s_i . pA_i`, the joint torque left after the articulated bias wrench (pass 2).
    u: Vec<f64>,
    /// Joint accelerations (pass 3), what [`aba`] returns.
    qdd: Vec<f64>,
}

impl AbaData {
    /// Buffers for `chain`.
    pub fn new(chain: &Chain) -> Self {
        let n = chain.dof();
        AbaData {
            frames: BodyFrames::new(chain),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            c: vec![Vector6::zeros(); n],
            bias: vec![Vector6::zeros(); n],
            u_force: vec![Vector6::zeros(); n],
            d_inv: vec![0.0; n],
            u: vec![0.0; n],
            qdd: vec![0.0; n],
        }
    }

    /// The kinematics data of the last call (tool pose, joint frames at its `q`).
    pub fn kinematics(&self) -> &KinematicsData {
        &self.frames.kin
    }

    /// The joint accelerations of the last call.
    pub fn joint_accelerations(&self) -> &[f64] {
        &self.qdd
    }
}

/// Forward dynamics by the articulated-body algorithm: `qdd = M(q)^-1 (tau - C(q, qd) qd - g(q))`, the same
/// quantity as [`crate::forward_dynamics`] in O(n).
///
/// Fills every buffer of `data` (kinematics at `q`, joint twists, body inertias, the three passes) and
/// returns the joint accelerations. Errors on wrong lengths or non-finite inputs, on a data made for another
/// chain, and with [`KinematicsError::MassMatrixNotPositiveDefinite`] naming the joint whose articulated
/// inertia `D_i` is not positive (a joint that moves no mass).
pub fn aba<'d>(
    chain: &Chain,
    data: &'d mut AbaData,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'d [f64]> {
    aba_inner(chain, data, q, qd, tau, None)
}

/// [`aba`] with an external wrench `w = (f, m)` acting at the tool origin (world-aligned axes, translation
/// first, N and Nm): `qdd = M^-1 (tau + J^T w - C qd - g)`, the same quantity as
/// [`crate::forward_dynamics_with_tool_wrench`]. The wrench acts on the last body; it is moved to the base
/// origin and enters pass 1 as a negative bias wrench. Fills what [`aba`] fills.
pub fn aba_with_tool_wrench<'d>(
    chain: &Chain,
    data: &'d mut AbaData,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    wrench: &Vector6<f64>,
) -> Result<&'d [f64]> {
    check_vector("tool wrench", wrench.as_slice(), 6)?;
    aba_inner(chain, data, q, qd, tau, Some(wrench))
}

fn aba_inner<'d>(
    chain: &Chain,
    data: &'d mut AbaData,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    tool_wrench: Option<&Vector6<f64>>,
) -> Result<&'d [f64]> {
    let n = chain.dof();
    data.frames
        .check(chain, "AbaData (created for another chain)")?;
    check_vector("q", q, n)?;
    check_vector("qd", qd, n)?;
    check_vector("tau", tau, n)?;
    data.frames.update(chain, q)?;
    velocity_pass(data, qd);
    if let (Some(w), Some(last)) = (tool_wrench, data.bias.last_mut()) {
        // The tool wrench about the base origin: (f, m + p_tool x f).
        let f = Vector3::new(w[0], w[1], w[2]);
        let p = data.frames.kin.tool_pose().translation.vector;
        let m0 = Vector3::new(w[3], w[4], w[5]) + p.cross(&f);
        *last -= Vector6::new(f.x, f.y, f.z, m0.x, m0.y, m0.z);
    }
    articulated_pass(chain, data, tau)?;
    acceleration_pass(data);
    Ok(&data.qdd)
}

/// Pass 1 (base to tip): `c_i` and the bias wrenches from the body twists.
#[inline]
fn velocity_pass(data: &mut AbaData, qd: &[f64]) {
    let frames = &data.frames;
    let mut v = Vector6::zeros();
    for (i, (c, bias)) in data.c.iter_mut().zip(data.bias.iter_mut()).enumerate() {
        let s = frames.s[i];
        v += s * qd[i];
        *c = cross_motion(&v, &s) * qd[i];
        *bias = cross_force(&v, &frames.inertia[i].mul(&v));
    }
}

/// Pass 2 (tip to base): the articulated inertia and bias wrench of each subchain, projected on its joint.
#[inline]
fn articulated_pass(chain: &Chain, data: &mut AbaData, tau: &[f64]) -> Result<()> {
    // What the subchain beyond joint i passes on to body i: Ia_{i+1} and pa_{i+1}.
    let mut ia = Matrix6::<f64>::zeros();
    let mut pa = Vector6::<f64>::zeros();
    for i in (0..data.u.len()).rev() {
        let s = data.frames.s[i];
        data.frames.inertia[i].add_to(&mut ia);
        pa += data.bias[i];
        // IA s and IA c in one pass over IA.
        let both = ia * Matrix6x2::from_columns(&[s, data.c[i]]);
        let (uf, iac) = (both.column(0).into_owned(), both.column(1).into_owned());
        let d = s.dot(&uf);
        if d.is_nan() || d <= 0.0 {
            return Err(KinematicsError::MassMatrixNotPositiveDefinite {
                joint: chain.joints()[i].name.clone(),
            });
        }
        let d_inv = 1.0 / d;
        let u = tau[i] - s.dot(&pa);
        data.u_force[i] = uf;
        data.d_inv[i] = d_inv;
        data.u[i] = u;
        // Ia_i = IA_i - U U^T / D, then pa_i = pA_i + Ia_i c_i + U u / D with
        // Ia_i c_i = IA_i c_i - U (U . c_i) / D.
        ia.ger(-d_inv, &uf, &uf, 1.0);
        pa += iac + uf * ((u - uf.dot(&data.c[i])) * d_inv);
    }
    Ok(())
}

/// Pass 3 (base to tip): the joint and body accelerations.
#[inline]
fn acceleration_pass(data: &mut AbaData) {
    let g = data.gravity;
    let mut a = Vector6::new(-g.x, -g.y, -g.z, 0.0, 0.0, 0.0);
    for (i, qdd) in data.qdd.iter_mut().enumerate() {
        a += data.c[i];
        let x = (data.u[i] - data.u_force[i].dot(&a)) * data.d_inv[i];
        a += data.frames.s[i] * x;
        *qdd = x;
    }
}
