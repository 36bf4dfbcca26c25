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

use nalgebra::{DMatrix, Matrix3, Matrix6, Vector3, Vector6};

use crate::error::{KinematicsError, Result, check_vector};
use crate::kinematics::{KinematicsData, forward_kinematics};
use crate::model::Chain;
use crate::se3::skew;

/// Reusable buffers of the dynamics algorithms for one chain.
#[derive(Debug, Clone)]
pub struct DynamicsData {
    kin: KinematicsData,
    /// Gravitational acceleration in base coordinates (m/s^2, default `(0, 0, -9.81)`).
    pub gravity: Vector3<f64>,
    s: Vec<Vector6<f64>>,
    inertia: Vec<Matrix6<f64>>,
    comp: Vec<Matrix6<f64>>,
    v: Vec<Vector6<f64>>,
    a: Vec<Vector6<f64>>,
    f: Vec<Vector6<f64>>,
    tau: Vec<f64>,
    qdd: Vec<f64>,
    mass: DMatrix<f64>,
    chol: DMatrix<f64>,
    coriolis: DMatrix<f64>,
    jdot: Vec<Vector6<f64>>,
}

/// Motion cross product matrix of a twist `(v, w)`, translation first: `crm(V) X = V x X`.
fn crm(t: &Vector6<f64>) -> Matrix6<f64> {
    let v = skew(&Vector3::new(t[0], t[1], t[2]));
    let w = skew(&Vector3::new(t[3], t[4], t[5]));
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&v);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
    m
}

/// Force cross product matrix `crf(V) = -crm(V)^T`, acting on wrenches `(f, n)`.
fn crf(t: &Vector6<f64>) -> Matrix6<f64> {
    -crm(t).transpose()
}

impl DynamicsData {
    /// Buffers for `chain`.
    pub fn new(chain: &Chain) -> Self {
        let n = chain.dof();
        DynamicsData {
            kin: chain.new_data(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            s: vec![Vector6::zeros(); n],
            inertia: vec![Matrix6::zeros(); n],
            comp: vec![Matrix6::zeros(); n],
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
        &self.kin
    }

    /// The last mass matrix computed by [`crba`] (or [`forward_dynamics`]).
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.mass
    }

    /// Joint twist of joint `i` (base coordinates about the base origin, translation first) at the last
    /// configuration.
    pub fn joint_twist(&self, i: usize) -> Option<Vector6<f64>> {
        self.s.get(i).copied()
    }

    fn check(&self, chain: &Chain) -> Result<()> {
        if self.s.len() != chain.dof() {
            return Err(KinematicsError::DimensionMismatch {
                what: "DynamicsData (created for another chain)",
                expected: chain.dof(),
                got: self.s.len(),
            });
        }
        Ok(())
    }

    /// Joint twists and body spatial inertias in base coordinates at `q`.
    fn update(&mut self, chain: &Chain, q: &[f64]) -> Result<()> {
        self.check(chain)?;
        forward_kinematics(chain, &mut self.kin, q)?;
        for (i, joint) in chain.joints().iter().enumerate() {
            let frame = self
                .kin
                .joint_frame(i)
                .ok_or(KinematicsError::DimensionMismatch {
                    what: "joint frames",
                    expected: chain.dof(),
                    got: i,
                })?;
            let r = frame.rotation.matrix();
            let p = frame.translation.vector;
            let z = r * joint.axis.into_inner();
            self.s[i] = if joint.kind.is_rotational() {
                let v = p.cross(&z);
                Vector6::new(v.x, v.y, v.z, z.x, z.y, z.z)
            } else {
                Vector6::new(z.x, z.y, z.z, 0.0, 0.0, 0.0)
            };
            let b = &joint.inertia;
            let c = p + r * b.com;
            let ic: Matrix3<f64> = r * b.inertia * r.transpose();
            let cx = skew(&c);
            let mut m6 = Matrix6::zeros();
            m6.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&(Matrix3::identity() * b.mass));
            m6.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-b.mass * cx));
            m6.fixed_view_mut::<3, 3>(3, 0).copy_from(&(b.mass * cx));
            m6.fixed_view_mut::<3, 3>(3, 3)
                .copy_from(&(ic - b.mass * cx * cx));
            self.inertia[i] = m6;
        }
        Ok(())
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
    let n = data.s.len();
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
        let s = data.s[i];
        v += s * qd[i];
        a += crm(&v) * s * qd[i];
        if let Some(qdd) = qdd {
            a += s * qdd[i];
        }
        data.v[i] = v;
        data.a[i] = a;
        let iv = data.inertia[i] * v;
        data.f[i] = data.inertia[i] * a + crf(&v) * iv;
    }
    let mut acc = Vector6::zeros();
    for i in (0..n).rev() {
        acc += data.f[i];
        data.tau[i] = data.s[i].dot(&acc);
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
    let n = data.s.len();
    let mut acc = Matrix6::zeros();
    for i in (0..n).rev() {
        acc += data.inertia[i];
        data.comp[i] = acc;
    }
    for i in 0..n {
        let fi = data.comp[i] * data.s[i];
        for j in 0..=i {
            let mij = data.s[j].dot(&fi);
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
        v += data.s[i] * qd[i];
        data.v[i] = v;
        data.jdot[i] = crm(&v) * data.s[i];
    }
    data.coriolis.fill(0.0);
    for i in 0..n {
        let ii = data.inertia[i];
        let x = crf(&data.v[i]) * ii;
        for k in 0..=i {
            // Column k of B_i = I_i Jdot_i + crf(v_i) I_i J_i.
            let bk = ii * data.jdot[k] + x * data.s[k];
            for j in 0..=i {
                data.coriolis[(j, k)] += data.s[j].dot(&bk);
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
    let n = chain.dof();
    check_len("q", q, n)?;
    check_len("qd", qd, n)?;
    check_len("tau", tau, n)?;
    data.update(chain, q)?;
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
        let mut s = tau[i] - data.tau[i];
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
        v += data.s[i] * qd[i];
        t += 0.5 * v.dot(&(data.inertia[i] * v));
    }
    Ok(t)
}

/// Potential energy of gravity `-sum_i m_i g . c_i` (J, zero at the base origin).
pub fn potential_energy(chain: &Chain, data: &mut DynamicsData, q: &[f64]) -> Result<f64> {
    check_len("q", q, chain.dof())?;
    data.update(chain, q)?;
    let mut u = 0.0;
    for m6 in &data.inertia {
        // m c = the (3, 0) block's skew part: m [c]x -> m c.
        let mc = Vector3::new(m6[(5, 1)], m6[(3, 2)], m6[(4, 0)]);
        u -= data.gravity.dot(&mc);
    }
    Ok(u)
}
