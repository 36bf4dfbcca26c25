//! Hand-specialised FK + world-aligned Jacobian of `fixtures/robots/lwr4.urdf`: axes and offsets are
//! compile-time constants, all matrices fixed-size. It exists only to measure what the generic chain code costs.

use nalgebra::{Matrix3, SMatrix, Vector3};

/// A 6 x 7 Jacobian.
pub type Matrix6x7<T> = SMatrix<T, 6, 7>;

const DZ: [f64; 7] = [0.1105, 0.2, 0.2, 0.2, 0.2, 0.19, 0.0];
const FLANGE: f64 = 0.078;

/// Axis of joint i: 0 = +z, 1 = -y, 2 = +y.
const AXIS: [u8; 7] = [0, 1, 0, 2, 0, 1, 0];

/// Tool position, tool rotation and the world-aligned Jacobian of the LWR4 fixture at `q`.
#[inline]
pub fn lwr4_fk_jacobian(q: &[f64; 7], jac: &mut Matrix6x7<f64>) -> (Vector3<f64>, Matrix3<f64>) {
    let mut r = Matrix3::<f64>::identity();
    let mut p = Vector3::<f64>::zeros();
    let mut zs = [Vector3::<f64>::zeros(); 7];
    let mut ps = [Vector3::<f64>::zeros(); 7];
    for i in 0..7 {
        p += r.column(2) * DZ[i];
        let (s, c) = q[i].sin_cos();
        match AXIS[i] {
            0 => {
                zs[i] = r.column(2).into_owned();
                let x = r.column(0).into_owned();
                let y = r.column(1).into_owned();
                r.set_column(0, &(x * c + y * s));
                r.set_column(1, &(y * c - x * s));
            }
            1 => {
                zs[i] = -r.column(1).into_owned();
                // Rotation about -y by q = rotation about y by -q.
                let x = r.column(0).into_owned();
                let z = r.column(2).into_owned();
                r.set_column(0, &(x * c + z * s));
                r.set_column(2, &(z * c - x * s));
            }
            _ => {
                zs[i] = r.column(1).into_owned();
                let x = r.column(0).into_owned();
                let z = r.column(2).into_owned();
                r.set_column(0, &(x * c - z * s));
                r.set_column(2, &(z * c + x * s));
            }
        }
        ps[i] = p;
    }
    let tool = p + r.column(2) * FLANGE;
    for i in 0..7 {
        let v = zs[i].cross(&(tool - ps[i]));
        let mut col = jac.column_mut(i);
        col[0] = v.x;
        col[1] = v.y;
        col[2] = v.z;
        col[3] = zs[i].x;
        col[4] = zs[i].y;
        col[5] = zs[i].z;
    }
    (tool, r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use vsa_kinematics::{Chain, JacobianFrame, compute_jacobian};

    #[test]
    fn specialised_matches_generic_chain() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/robots/lwr4.urdf");
        let chain = Chain::from_urdf_file(path, None, "lwr_flange").unwrap();
        let mut data = chain.new_data();
        let q = [0.3, -0.7, 1.1, -1.3, 0.4, 0.9, -0.2];
        let j = compute_jacobian(&chain, &mut data, &q, JacobianFrame::WorldAligned)
            .unwrap()
            .clone();
        let mut js = Matrix6x7::zeros();
        let (p, r) = lwr4_fk_jacobian(&q, &mut js);
        assert!((p - data.tool_pose().translation.vector).amax() < 1e-15);
        assert!((r - data.tool_pose().rotation.matrix()).amax() < 1e-15);
        assert!((j - js).amax() < 1e-15);
    }
}
