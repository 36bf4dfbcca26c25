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

use nalgebra::{DMatrix, Matrix3, Vector3, Vector6};

use crate::error::{KinematicsError, Result, check_vector};
use crate::kinematics::{KinematicsData, forward_kinematics};
use crate::model::Chain;

/// Reusable buffers of the dynamics algorithms for one chain.
#[derive(Debug, Clone)]
pub struct DynamicsData {
    kin: KinematicsData,
    /// Gravitational acceleration in base coordinates (m/s^2, default `(0, 0, -9.81)`).
    pub gravity: Vector3<f64>,
    s: Vec<Vector6<f64>>,
    inertia: Vec<Body>,
    comp: Vec<Body>,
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

/// A body's spatial inertia about the base origin in base coordinates, in the parametrisation that makes
/// products and sums cheap: mass `m`, first moment `m c`, rotational inertia about the base origin
/// `I_O = I_c - m [c]x [c]x`. As a 6 x 6 matrix (translation first): `[[m 1, -[mc]x], [[mc]x, I_O]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Body {
    m: f64,
    mc: Vector3<f64>,
    io: Matrix3<f64>,
}

impl Body {
    const ZERO: Body = Body {
        m: 0.0,
        mc: Vector3::new(0.0, 0.0, 0.0),
        io: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// `I X` for a twist `X = (v, w)`: the momentum `(m v - mc x w, mc x v + I_O w)`.
    #[inline]
    fn mul(&self, x: &Vector6<f64>) -> Vector6<f64> {
        let v = x.fixed_rows::<3>(0).into_owned();
        let w = x.fixed_rows::<3>(3).into_owned();
        let l = v * self.m - self.mc.cross(&w);
        let a = self.mc.cross(&v) + self.io * w;
        Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
    }

    fn add(&mut self, o: &Body) {
        self.m += o.m;
        self.mc += o.mc;
        self.io += o.io;
    }
}

/// Motion cross product `V x X` of twists (translation first): `(w x xv + v x xw, w x xw)`.
#[inline]
fn cross_motion(t: &Vector6<f64>, x: &Vector6<f64>) -> Vector6<f64> {
    let (v, w) = (t.fixed_rows::<3>(0), t.fixed_rows::<3>(3));
    let (xv, xw) = (x.fixed_rows::<3>(0), x.fixed_rows::<3>(3));
    let a = w.cross(&xv) + v.cross(&xw);
    let b = w.cross(&xw);
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

/// Force cross product `V x* F` of a twist and a wrench `(f, n)`: `(w x f, v x f + w x n)`.
#[inline]
fn cross_force(t: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let (v, w) = (t.fixed_rows::<3>(0), t.fixed_rows::<3>(3));
    let (ff, n) = (f.fixed_rows::<3>(0), f.fixed_rows::<3>(3));
    let a = w.cross(&ff);
    let b = v.cross(&ff) + w.cross(&n);
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

impl DynamicsData {
    /// Buffers for `chain`.
    pub fn new(chain: &Chain) -> Self {
        let n = chain.dof();
        DynamicsData {
            kin: chain.new_data(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            s: vec![Vector6::zeros(); n],
            inertia: vec![Body::ZERO; n],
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
            // Parallel axis to the base origin: I_O = I_c + m (|c|^2 1 - c c^T).
            let io = ic + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * b.mass;
            self.inertia[i] = Body {
                m: b.mass,
                mc: c * b.mass,
                io,
            };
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
        a += cross_motion(&v, &s) * qd[i];
        if let Some(qdd) = qdd {
            a += s * qdd[i];
        }
        data.v[i] = v;
        data.a[i] = a;
        let body = &data.inertia[i];
        data.f[i] = body.mul(&a) + cross_force(&v, &body.mul(&v));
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
    let mut acc = Body::ZERO;
    for i in (0..n).rev() {
        acc.add(&data.inertia[i]);
        data.comp[i] = acc;
    }
    for i in 0..n {
        let fi = data.comp[i].mul(&data.s[i]);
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
        data.jdot[i] = cross_motion(&v, &data.s[i]);
    }
    data.coriolis.fill(0.0);
    for i in 0..n {
        let ii = data.inertia[i];
        let vi = data.v[i];
        for k in 0..=i {
            // Column k of B_i = I_i Jdot_i + crf(v_i) I_i J_i.
            let bk = ii.mul(&data.jdot[k]) + cross_force(&vi, &ii.mul(&data.s[k]));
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
        let p = data.kin.tool_pose().translation.vector;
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
        let mut s = tau[i] - data.tau[i] + w0.map_or(0.0, |w| data.s[i].dot(&w));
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
        t += 0.5 * v.dot(&data.inertia[i].mul(&v));
    }
    Ok(t)
}

/// Potential energy of gravity `-sum_i m_i g . c_i` (J, zero at the base origin).
pub fn potential_energy(chain: &Chain, data: &mut DynamicsData, q: &[f64]) -> Result<f64> {
    check_len("q", q, chain.dof())?;
    data.update(chain, q)?;
    let mut u = 0.0;
    for b in &data.inertia {
        u -= data.gravity.dot(&b.mc);
    }
    Ok(u)
}
