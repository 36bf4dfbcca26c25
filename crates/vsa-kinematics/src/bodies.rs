//! The bodies of a chain at one configuration, in the form every dynamics algorithm starts from: the joint
//! twists (motion subspaces) and the body spatial inertias, all in base coordinates about the base origin
//! (translation first), plus the spatial cross products on such vectors.
//!
//! Shared by the joint-space algorithms (`dynamics.rs`: RNEA, CRBA, Coriolis, the Cholesky forward dynamics)
//! and the articulated-body algorithm (`aba.rs`). Working about one fixed point means no coordinate
//! transforms between bodies: sums of twists, wrenches and inertias are plain sums.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::error::{KinematicsError, Result};
use crate::kinematics::{KinematicsData, forward_kinematics};
use crate::model::Chain;

/// A body's spatial inertia about the base origin in base coordinates, in the parametrisation that makes
/// products and sums cheap: mass `m`, first moment `m c`, rotational inertia about the base origin
/// `I_O = I_c - m [c]x [c]x`. As a 6 x 6 matrix (translation first): `[[m 1, -[mc]x], [[mc]x, I_O]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Body {
    /// Mass (kg).
    pub(crate) m: f64,
    /// First moment `m c` about the base origin (kg m).
    pub(crate) mc: Vector3<f64>,
    /// Rotational inertia about the base origin, base axes (kg m^2).
    pub(crate) io: Matrix3<f64>,
}

impl Body {
    pub(crate) const ZERO: Body = Body {
        m: 0.0,
        mc: Vector3::new(0.0, 0.0, 0.0),
        io: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// `I X` for a twist `X = (v, w)`: the momentum `(m v - mc x w, mc x v + I_O w)`.
    #[inline]
    pub(crate) fn mul(&self, x: &Vector6<f64>) -> Vector6<f64> {
        let v = x.fixed_rows::<3>(0).into_owned();
        let w = x.fixed_rows::<3>(3).into_owned();
        let l = v * self.m - self.mc.cross(&w);
        let a = self.mc.cross(&v) + self.io * w;
        Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
    }

    /// `self += o` (the rigid union of two bodies about the same point).
    pub(crate) fn add(&mut self, o: &Body) {
        self.m += o.m;
        self.mc += o.mc;
        self.io += o.io;
    }

    /// `m += I` for the 6 x 6 matrix `I = [[m 1, -[mc]x], [[mc]x, I_O]]` of this body (its 24 non-zero
    /// entries only).
    #[inline]
    pub(crate) fn add_to(&self, out: &mut Matrix6<f64>) {
        let c = self.mc;
        for k in 0..3 {
            out[(k, k)] += self.m;
        }
        // Upper right -[mc]x, lower left [mc]x.
        for (r, col, x) in [
            (0, 1, -c.z),
            (0, 2, c.y),
            (1, 0, c.z),
            (1, 2, -c.x),
            (2, 0, -c.y),
            (2, 1, c.x),
        ] {
            out[(r + 3, col)] += x;
            out[(col, r + 3)] += x;
        }
        for r in 0..3 {
            for col in 0..3 {
                out[(r + 3, col + 3)] += self.io[(r, col)];
            }
        }
    }
}

/// Motion cross product `V x X` of twists (translation first): `(w x xv + v x xw, w x xw)`.
#[inline]
pub(crate) fn cross_motion(t: &Vector6<f64>, x: &Vector6<f64>) -> Vector6<f64> {
    let (v, w) = (t.fixed_rows::<3>(0), t.fixed_rows::<3>(3));
    let (xv, xw) = (x.fixed_rows::<3>(0), x.fixed_rows::<3>(3));
    let a = w.cross(&xv) + v.cross(&xw);
    let b = w.cross(&xw);
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

/// Force cross product `V x* F` of a twist and a wrench `(f, n)`: `(w x f, v x f + w x n)`.
#[inline]
pub(crate) fn cross_force(t: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let (v, w) = (t.fixed_rows::<3>(0), t.fixed_rows::<3>(3));
    let (ff, n) = (f.fixed_rows::<3>(0), f.fixed_rows::<3>(3));
    let a = w.cross(&ff);
    let b = v.cross(&ff) + w.cross(&n);
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

/// The joint twists and body inertias of a chain at the last configuration given to
/// [`BodyFrames::update`], with the kinematics data of that pass.
#[derive(Debug, Clone)]
pub(crate) struct BodyFrames {
    /// Joint frames and tool pose of the last update.
    pub(crate) kin: KinematicsData,
    /// Joint twist `s_i` of each joint (the motion of a unit joint velocity).
    pub(crate) s: Vec<Vector6<f64>>,
    /// Spatial inertia of each body.
    pub(crate) inertia: Vec<Body>,
}

impl BodyFrames {
    /// Buffers for `chain`.
    pub(crate) fn new(chain: &Chain) -> Self {
        let n = chain.dof();
        BodyFrames {
            kin: chain.new_data(),
            s: vec![Vector6::zeros(); n],
            inertia: vec![Body::ZERO; n],
        }
    }

    /// Errors if these buffers were made for a chain with another number of joints; `what` names the
    /// caller's data struct in the message.
    pub(crate) fn check(&self, chain: &Chain, what: &'static str) -> Result<()> {
        if self.s.len() != chain.dof() {
            return Err(KinematicsError::DimensionMismatch {
                what,
                expected: chain.dof(),
                got: self.s.len(),
            });
        }
        Ok(())
    }

    /// Joint twists and body spatial inertias in base coordinates at `q` (forward kinematics first).
    pub(crate) fn update(&mut self, chain: &Chain, q: &[f64]) -> Result<()> {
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
