//! Rigid-body dynamics of a chain, Pinocchio-style free functions on a model ([`Chain`]) and a reusable
//! workspace ([`DynamicsData`]): inverse dynamics (RNEA), the joint-space mass matrix (CRBA), gravity and
//! nonlinear-effect torques, a Coriolis matrix with the skew-symmetry property, forward dynamics and energies.
//!
//! All spatial quantities are in base coordinates about the base origin, **translation first** as everywhere
//! in this workspace: a twist is `(v, w)` (velocity of the point at the base origin, angular velocity), a
//! wrench `(f, n)` (force, moment about the base origin). The joint equation is
//! `M(q) qdd + C(q, qd) qd + g(q) = tau`, with gravity `data.gravity` (default `(0, 0, -9.81)` m/s^2, the
//! same as Pinocchio's default). Body `i` is everything joint `i` moves up to the next joint, with the mass
//! properties of [`crate::Joint::inertia`].
//!
//! Nothing allocates after [`DynamicsData::new`].

use nalgebra::{DMatrix, Vector3, Vector6};

use crate::bodies::{Body, BodyFrames, cross_force, cross_motion};
use crate::error::{KinematicsError, Result, check_vector};
use crate::kinematics::KinematicsData;
use crate::model::Chain;

/// Reusable buffers of the dynamics algorithms for one chain.
#[derive(Debug, Clone)]
pub struct DynamicsData {
    /// Joint twists and body inertias at the last configuration.
    frames: BodyFrames,
    /// Gravitational acceleration in base coordinates (m/s^2, default `(0, 0, -9.81)`).
    pub gravity: Vector3<f64>,
    /// Composite inertia of bodies `i..n` (CRBA).
    comp: Vec<Body>,
    /// Body twists (RNEA).
    v: Vec<Vector6<f64>>,
    /// Body accelerations (RNEA; gravity enters as a base acceleration).
    a: Vec<Vector6<f64>>,
    /// Body wrenches `I a + v x* I v` (RNEA).
    f: Vec<Vector6<f64>>,
    /// Joint torques of the last RNEA pass.
    tau: Vec<f64>,
    /// Joint accelerations of the last forward dynamics.
    qdd: Vec<f64>,
    /// Mass matrix (CRBA).
    mass: DMatrix<f64>,
    /// Cholesky factor of the mass matrix, lower triangle (forward dynamics).
    chol: DMatrix<f64>,
    /// Coriolis matrix.
    coriolis: DMatrix<f64>,
    /// Columns `v_j x s_j` of the body Jacobians' time derivative (Coriolis matrix).
    jdot: Vec<Vector6<f64>>,
}

impl DynamicsData {
    /// Buffers for `chain`.
    pub fn new(chain: &Chain) -> Self {
        let n = chain.dof();
        DynamicsData {
            frames: BodyFrames::new(chain),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            comp: vec![Body::ZERO; n],
            v: vec![Vector6::zeros(); n],
            a: vec![Vector6::zeros(); n],
            f: vec![Vector6::zeros(); n],
            tau: vec![0.0; n],
            qdd: vec![0.0; n],
            mass: DMatrix::zeros(n, n),
            chol: DMatrix::zeros(n, n),
            coriolis: DMatrix::zeros(n, n),
            jdot: vec![Vector6::zeros(); n],
        }
    }

    /// The kinematics data of the last update (tool pose, joint frames).
    pub fn kinematics(&self) -> &KinematicsData {
        &self.frames.kin
    }

    /// The last mass matrix computed by [`crba`] (or [`forward_dynamics`]).
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.mass
    }

    /// Joint twist of joint `i` (base coordinates about the base origin, translation first) at the last
    /// configuration.
    pub fn joint_twist(&self, i: usize) -> Option<Vector6<f64>> {
        self.frames.s.get(i).copied()
    }

    /// Joint twists and body spatial inertias at `q` (after checking that the data fits `chain`).
    fn update(&mut self, chain: &Chain, q: &[f64]) -> Result<()> {
        self.frames
            .check(chain, "DynamicsData (created for another chain)")?;
        self.frames.update(chain, q)
    }
}

fn check_len(what: &'static str, v: &[f64], n: usize) -> Result<()> {
    check_vector(what, v, n)
}

/// Velocity and acceleration pass plus wrenches (data already updated at q).
fn rnea_updated<'d>(
    data: &'d mut DynamicsData,
    qd: &[f64],
    qdd: Option<&[f64]>,
    gravity: bool,
) -> &'d [f64] {
    let n = data.frames.s.len();
    let mut v = Vector6::zeros();
    let mut a = if gravity {
        Vector6::new(
            -data.gravity.x,
            -data.gravity.y,
            -data.gravity.z,
            0.0,
            0.0,
            0.0,
        )
    } else {
        Vector6::zeros()
    };
    for i in 0..n {
        let s = data.frames.s[i];
        v += s * qd[i];
        a += cross_motion(&v, &s) * qd[i];
        if let Some(qdd) = qdd {
            a += s * qdd[i];
        }
        data.v[i] = v;
        data.a[i] = a;
        let body = &data.frames.inertia[i];
        data.f[i] = body.mul(&a) + cross_force(&v, &body.mul(&v));
    }
    let mut acc = Vector6::zeros();
    for i in (0..n).rev() {
        acc += data.f[i];
        data.tau[i] = data.frames.s[i].dot(&acc);
    }
    &data.tau
}

/// Inverse dynamics (recursive Newton-Euler): `tau = M(q) qdd + C(q, qd) qd + g(q)`.
pub fn rnea<'d>(
    chain: &Chain,
    data: &'d mut DynamicsData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<&'d [f64]> {
    let n = chain.dof();
    check_len("q", q, n)?;
    check_len("qd", qd, n)?;
    check_len("qdd", qdd, n)?;
    data.update(chain, q)?;
    Ok(rnea_updated(data, qd, Some(qdd), true))
}

/// Gravity torques `g(q)`.
pub fn gravity_torques<'d>(
    chain: &Chain,
    data: &'d mut DynamicsData,
    q: &[f64],
) -> Result<&'d [f64]> {
    let n = chain.dof();
    check_len("q", q, n)?;
    data.update(chain, q)?;
    let zeros = [0.0; 64];
    if n <= 64 {
        return Ok(rnea_updated(data, &zeros[..n], None, true));
    }
    let z = vec![0.0; n];
    Ok(rnea_updated(data, &z, None, true))
}

/// Nonlinear effects `C(q, qd) qd + g(q)` (Pinocchio's `nonLinearEffects`).
pub fn nonlinear_effects<'d>(
    chain: &Chain,
    data: &'d mut DynamicsData,
    q: &[f64],
    qd: &[f64],
) -> Result<&'d [f64]> {
    let n = chain.dof();
    check_len("q", q, n)?;
    check_len("qd", qd, n)?;
    data.update(chain, q)?;
    Ok(rnea_updated(data, qd, None, true))
}

fn crba_updated(data: &mut DynamicsData) {
    let n = data.frames.s.len();
    let mut acc = Body::ZERO;
    for i in (0..n).rev() {
        acc.add(&data.frames.inertia[i]);
        data.comp[i] = acc;
    }
    for i in 0..n {
        let fi = data.comp[i].mul(&data.frames.s[i]);
        for j in 0..=i {
            let mij = data.frames.s[j].dot(&fi);
            data.mass[(i, j)] = mij;
            data.mass[(j, i)] = mij;
        }
    }
}

/// The joint-space mass matrix `M(q)` (composite rigid body algorithm), symmetric positive definite for a
/// chain whose every joint moves some mass.
pub fn crba<'d>(chain: &Chain, data: &'d mut DynamicsData, q: &[f64]) -> Result<&'d DMatrix<f64>> {
    check_len("q", q, chain.dof())?;
    data.update(chain, q)?;
    crba_updated(data);
    Ok(&data.mass)
}

/// A Coriolis matrix `C(q, qd)` with `C qd` the velocity-product torques and `M_dot - 2 C` skew-symmetric:
/// `C = sum_i J_i^T (I_i J_dot_i + crf(v_i) I_i J_i)` over the bodies, with `J_i` the base-frame spatial
/// Jacobian of body `i` (columns: the twists of joints 1..i), `J_dot_i` its columns `v_j x S_j` and `v_i` the
/// body twist.
pub fn coriolis_matrix<'d>(
    chain: &Chain,
    data: &'d mut DynamicsData,
    q: &[f64],
    qd: &[f64],
) -> Result<&'d DMatrix<f64>> {
    let n = chain.dof();
    check_len("q", q, n)?;
    check_len("qd", qd, n)?;
    data.update(chain, q)?;
    let mut v = Vector6::zeros();
    for i in 0..n {
        v += data.frames.s[i] * qd[i];
        data.v[i] = v;
        data.jdot[i] = cross_motion(&v, &data.frames.s[i]);
    }
    data.coriolis.fill(0.0);
    for i in 0..n {
        let ii = data.frames.inertia[i];
        let vi = data.v[i];
        for k in 0..=i {
            // Column k of B_i = I_i Jdot_i + crf(v_i) I_i J_i.
            let bk = ii.mul(&data.jdot[k]) + cross_force(&vi, &ii.mul(&data.frames.s[k]));
            for j in 0..=i {
                data.coriolis[(j, k)] += data.frames.s[j].dot(&bk);
            }
        }
    }
    Ok(&data.coriolis)
}

/// Forward dynamics `qdd = M(q)^-1 (tau - C(q, qd) qd - g(q))` (CRBA + RNEA + an in-place Cholesky
/// factorisation). Errors if the mass matrix is not positive definite (a joint that moves no mass).
pub fn forward_dynamics<'d>(
    chain: &Chain,
    data: &'d mut DynamicsData,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'d [f64]> {
    forward_dynamics_inner(chain, data, q, qd, tau, None)
}

/// Forward dynamics with an external wrench `w = (f, m)` acting at the tool origin (world-aligned axes,
/// translation first, N and Nm): `qdd = M^-1 (tau + J^T w - C qd - g)` with `J` the world-aligned geometric
/// Jacobian of the tool. The same as [`forward_dynamics`] with `tau + J^T w`, but from one kinematics pass (J
/// is not formed: the wrench is moved to the base origin and projected on the joints' motion subspaces).
pub fn forward_dynamics_with_tool_wrench<'d>(
    chain: &Chain,
    data: &'d mut DynamicsData,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    wrench: &Vector6<f64>,
) -> Result<&'d [f64]> {
    check_vector("tool wrench", wrench.as_slice(), 6)?;
    forward_dynamics_inner(chain, data, q, qd, tau, Some(wrench))
}

fn forward_dynamics_inner<'d>(
    chain: &Chain,
    data: &'d mut DynamicsData,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    tool_wrench: Option<&Vector6<f64>>,
) -> Result<&'d [f64]> {
    let n = chain.dof();
    check_len("q", q, n)?;
    check_len("qd", qd, n)?;
    check_len("tau", tau, n)?;
    data.update(chain, q)?;
    // The tool wrench moved to the base origin, where the motion subspaces s_i are expressed:
    // (J^T w)_i = s_i . (f, m + p_tool x f) for the world-aligned tool Jacobian J.
    let w0 = tool_wrench.map(|w| {
        let f = Vector3::new(w[0], w[1], w[2]);
        let p = data.frames.kin.tool_pose().translation.vector;
        let m0 = Vector3::new(w[3], w[4], w[5]) + p.cross(&f);
        Vector6::new(f.x, f.y, f.z, m0.x, m0.y, m0.z)
    });
    rnea_updated(data, qd, None, true);
    crba_updated(data);
    // Cholesky M = L L^T in place (lower triangle of `chol`).
    data.chol.copy_from(&data.mass);
    for j in 0..n {
        let mut d = data.chol[(j, j)];
        for k in 0..j {
            d -= data.chol[(j, k)] * data.chol[(j, k)];
        }
        if d.is_nan() || d <= 0.0 {
            return Err(KinematicsError::MassMatrixNotPositiveDefinite {
                joint: chain.joint_names()[j].to_string(),
            });
        }
        let l = d.sqrt();
        data.chol[(j, j)] = l;
        for i in j + 1..n {
            let mut s = data.chol[(i, j)];
            for k in 0..j {
                s -= data.chol[(i, k)] * data.chol[(j, k)];
            }
            data.chol[(i, j)] = s / l;
        }
    }
    for i in 0..n {
        let mut s = tau[i] - data.tau[i] + w0.map_or(0.0, |w| data.frames.s[i].dot(&w));
        for k in 0..i {
            s -= data.chol[(i, k)] * data.qdd[k];
        }
        data.qdd[i] = s / data.chol[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = data.qdd[i];
        for k in i + 1..n {
            s -= data.chol[(k, i)] * data.qdd[k];
        }
        data.qdd[i] = s / data.chol[(i, i)];
    }
    Ok(&data.qdd)
}

/// Kinetic energy `1/2 qd^T M(q) qd` (J).
pub fn kinetic_energy(
    chain: &Chain,
    data: &mut DynamicsData,
    q: &[f64],
    qd: &[f64],
) -> Result<f64> {
    let n = chain.dof();
    check_len("q", q, n)?;
    check_len("qd", qd, n)?;
    data.update(chain, q)?;
    let mut v = Vector6::zeros();
    let mut t = 0.0;
    for i in 0..n {
        v += data.frames.s[i] * qd[i];
        t += 0.5 * v.dot(&data.frames.inertia[i].mul(&v));
    }
    Ok(t)
}

/// Potential energy of gravity `-sum_i m_i g . c_i` (J, zero at the base origin).
pub fn potential_energy(chain: &Chain, data: &mut DynamicsData, q: &[f64]) -> Result<f64> {
    check_len("q", q, chain.dof())?;
    data.update(chain, q)?;
    let mut u = 0.0;
    for b in &data.frames.inertia {
        u -= data.gravity.dot(&b.mc);
    }
    Ok(u)
}
