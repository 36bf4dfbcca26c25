//! Every derivative against central finite differences: Jacobian columns against FK in all three frames,
//! and the closed-form tensor dJ/dq against differences of the Jacobian (property tests over random
//! configurations inside the limits of every robot fixture).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use nalgebra::{Matrix6xX, Vector3, Vector6};
use proptest::prelude::*;
use vsa_kinematics::{
    Chain, JacobianFrame, Pose, compute_jacobian, compute_jacobian_derivative, forward_kinematics,
    rotation_log,
};

const FRAMES: [JacobianFrame; 3] = [
    JacobianFrame::World,
    JacobianFrame::WorldAligned,
    JacobianFrame::Tool,
];

/// The twist `[v; w]` of the tool in `frame` computed from two FK poses (central difference with step h).
fn fd_twist(minus: &Pose, plus: &Pose, at: &Pose, h: f64, frame: JacobianFrame) -> Vector6<f64> {
    let dp = (plus.translation.vector - minus.translation.vector) / (2.0 * h);
    let w =
        rotation_log(&(plus.rotation.matrix() * minus.rotation.matrix().transpose())) / (2.0 * h);
    let (v, w): (Vector3<f64>, Vector3<f64>) = match frame {
        JacobianFrame::WorldAligned => (dp, w),
        JacobianFrame::World => (dp - w.cross(&at.translation.vector), w),
        JacobianFrame::Tool => {
            let rt = at.rotation.matrix().transpose();
            (rt * dp, rt * w)
        }
    };
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

fn check_jacobian(chain: &Chain, q: &[f64]) -> Result<(), TestCaseError> {
    let mut data = chain.new_data();
    let h = 1e-6;
    for frame in FRAMES {
        let j = compute_jacobian(chain, &mut data, q, frame)
            .unwrap()
            .clone();
        let at = *data.tool_pose();
        for k in 0..chain.dof() {
            let mut qp = q.to_vec();
            let mut qm = q.to_vec();
            qp[k] += h;
            qm[k] -= h;
            let tp = *forward_kinematics(chain, &mut data, &qp).unwrap();
            let tm = *forward_kinematics(chain, &mut data, &qm).unwrap();
            let fd = fd_twist(&tm, &tp, &at, h, frame);
            let err = (j.column(k) - fd).amax();
            prop_assert!(
                err < 1e-8,
                "{} {frame:?} column {k}: |J - FD| = {err:e}",
                chain.name()
            );
        }
    }
    Ok(())
}

fn check_djdq(chain: &Chain, q: &[f64]) -> Result<(), TestCaseError> {
    let n = chain.dof();
    let mut data = chain.new_data();
    let h = 1e-6;
    for frame in FRAMES {
        compute_jacobian_derivative(chain, &mut data, q, frame).unwrap();
        let tensor: Vec<Matrix6xX<f64>> = (0..n)
            .map(|k| data.dj_dq(k).unwrap().into_owned())
            .collect();
        let mut other = chain.new_data();
        for (k, dj) in tensor.iter().enumerate() {
            let mut qp = q.to_vec();
            let mut qm = q.to_vec();
            qp[k] += h;
            qm[k] -= h;
            let jp = compute_jacobian(chain, &mut other, &qp, frame)
                .unwrap()
                .clone();
            let jm = compute_jacobian(chain, &mut other, &qm, frame)
                .unwrap()
                .clone();
            let fd = (jp - jm) / (2.0 * h);
            let err = (dj - &fd).amax();
            prop_assert!(
                err < 1e-7,
                "{} {frame:?} dJ/dq_{k}: |closed form - FD| = {err:e}",
                chain.name()
            );
        }
        // The Jacobian stored beside the tensor is the one of the same frame.
        let j = compute_jacobian(chain, &mut other, q, frame).unwrap();
        prop_assert!((data.jacobian() - j).amax() < 1e-14);
    }
    Ok(())
}

fn unit_configs(n: usize) -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(0.0..1.0f64, n)
}

macro_rules! robot_props {
    ($modname:ident, $robot:literal, $n:literal) => {
        mod $modname {
            use super::*;
            proptest! {
                #![proptest_config(ProptestConfig::with_cases(24))]
                #[test]
                fn jacobian_matches_finite_differences_of_fk(u in unit_configs($n)) {
                    let chain = common::robot($robot);
                    let q = common::config_from_unit(&chain, &u);
                    check_jacobian(&chain, &q)?;
                }
                #[test]
                fn djdq_matches_finite_differences_of_jacobian(u in unit_configs($n)) {
                    let chain = common::robot($robot);
                    let q = common::config_from_unit(&chain, &u);
                    check_djdq(&chain, &q)?;
                }
            }
        }
    };
}

robot_props!(planar2, "planar2", 2);
robot_props!(lwr4, "lwr4", 7);
robot_props!(lwr4_on_base, "lwr4_on_base", 10);
robot_props!(lwr4x2, "lwr4x2", 14);
robot_props!(ur5, "ur5", 6);
robot_props!(panda, "panda", 7);

#[test]
fn joint_frames_follow_urdf_convention() {
    // The frame of joint i is the child link frame: its axis in base coordinates is R_i * axis_i.
    let chain = common::robot("lwr4");
    let mut data = chain.new_data();
    let q = [0.3, -0.4, 0.5, 1.0, -0.7, 0.2, 0.9];
    forward_kinematics(&chain, &mut data, &q).unwrap();
    for i in 0..7 {
        let f = data.joint_frame(i).unwrap();
        let axis = f.rotation * chain.joints()[i].axis.into_inner();
        assert!((axis - data.joint_axis(i).unwrap()).norm() < 1e-14);
        assert!((f.translation.vector - data.joint_origin(i).unwrap()).norm() < 1e-15);
    }
    // The tool frame is the last joint frame followed by the tip offset.
    let last = data.joint_frame(6).unwrap() * chain.tip_offset();
    assert!((last.translation.vector - data.tool_pose().translation.vector).norm() < 1e-15);
    assert!(data.joint_frame(7).is_none());
}

/// A chain with skewed (non axis-aligned) axes, general origin rotations, prismatic and continuous joints.
fn skewed_chain() -> Chain {
    use vsa_kinematics::{ChainBuilder, JointLimits, pose_from_xyz_rpy};
    ChainBuilder::new("skewed")
        .revolute(
            "a",
            pose_from_xyz_rpy([0.1, 0.0, 0.2], [0.3, -0.2, 0.1]),
            Vector3::new(0.3, -0.5, 0.8),
            JointLimits::symmetric(3.0),
        )
        .prismatic(
            "b",
            pose_from_xyz_rpy([0.0, 0.3, 0.1], [0.0, 0.7, 0.0]),
            Vector3::new(1.0, 1.0, 0.0),
            JointLimits::new(-0.5, 0.5),
        )
        .continuous(
            "c",
            pose_from_xyz_rpy([0.2, -0.1, 0.3], [1.1, 0.4, -0.6]),
            Vector3::new(-0.2, 0.9, 0.1),
        )
        .fixed(pose_from_xyz_rpy([0.05, 0.0, 0.0], [0.0, 0.0, 0.9]))
        .revolute(
            "d",
            pose_from_xyz_rpy([0.0, 0.0, 0.25], [0.0; 3]),
            Vector3::new(0.0, -1.0, 0.0),
            JointLimits::symmetric(2.0),
        )
        .prismatic(
            "e",
            pose_from_xyz_rpy([0.1, 0.1, 0.1], [0.2, 0.2, 0.2]),
            Vector3::new(0.0, 0.0, -1.0),
            JointLimits::new(-0.2, 0.3),
        )
        .revolute(
            "f",
            pose_from_xyz_rpy([0.0, 0.0, 0.1], [0.0; 3]),
            Vector3::new(1.0, 2.0, 3.0),
            JointLimits::symmetric(2.5),
        )
        .fixed(pose_from_xyz_rpy([0.0, 0.05, 0.12], [0.3, 0.0, 0.0]))
        .build()
        .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn skewed_chain_jacobian_matches_finite_differences(u in unit_configs(6)) {
        let chain = skewed_chain();
        let q = common::config_from_unit(&chain, &u);
        check_jacobian(&chain, &q)?;
    }
    #[test]
    fn skewed_chain_djdq_matches_finite_differences(u in unit_configs(6)) {
        let chain = skewed_chain();
        let q = common::config_from_unit(&chain, &u);
        check_djdq(&chain, &q)?;
    }
    #[test]
    fn skewed_chain_fk_equals_product_of_transforms(u in unit_configs(6)) {
        // Independent evaluation: compose the user-level joint transforms with nalgebra's axis-angle rotation.
        let chain = skewed_chain();
        let q = common::config_from_unit(&chain, &u);
        let mut t = Pose::identity();
        for (j, &qi) in chain.joints().iter().zip(&q) {
            let motion = if j.kind.is_rotational() {
                Pose::from_parts(nalgebra::Translation3::identity(), nalgebra::Rotation3::from_axis_angle(&j.axis, qi))
            } else {
                Pose::from_parts(nalgebra::Translation3::from(j.axis.into_inner() * qi), nalgebra::Rotation3::identity())
            };
            t = t * j.origin * motion;
        }
        t *= chain.tip_offset();
        let mut data = chain.new_data();
        let fk = *forward_kinematics(&chain, &mut data, &q).unwrap();
        prop_assert!((fk.translation.vector - t.translation.vector).amax() < 1e-14);
        prop_assert!((fk.rotation.matrix() - t.rotation.matrix()).amax() < 1e-14);
    }
}
