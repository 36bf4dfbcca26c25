//! Forward kinematics against closed forms, and the DH and URDF versions of the same robots against each
//! other.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use nalgebra::Vector3;
use proptest::prelude::*;
use vsa_kinematics::{
    Chain, ChainBuilder, DhConvention, DhRow, JacobianFrame, JointKind, JointLimits, Pose,
    TaskSpace, compute_jacobian, forward_kinematics, pose_from_xyz_rpy,
};

fn max_pose_diff(a: &Pose, b: &Pose) -> f64 {
    let dp = (a.translation.vector - b.translation.vector).amax();
    let dr = (a.rotation.matrix() - b.rotation.matrix()).amax();
    dp.max(dr)
}

proptest! {
    #[test]
    fn finger_fk_and_jacobian_match_closed_form(q1 in -3.1..3.1f64, q2 in -3.1..3.1f64) {
        let chain = common::robot("planar2");
        let mut data = chain.new_data();
        let j = compute_jacobian(&chain, &mut data, &[q1, q2], JacobianFrame::WorldAligned).unwrap().clone();
        let p = data.tool_pose().translation.vector;
        let (l1, l2) = (1.0, 1.0);
        let x = l1 * q1.cos() + l2 * (q1 + q2).cos();
        let y = l1 * q1.sin() + l2 * (q1 + q2).sin();
        prop_assert!((p - Vector3::new(x, y, 0.0)).norm() < 1e-15);
        // Planar x-y rows: [[-y, -l2 s12], [x, l2 c12]].
        let jt = TaskSpace::PLANAR_XY.jacobian(&j);
        let expect = nalgebra::DMatrix::from_row_slice(2, 2, &[
            -y, -l2 * (q1 + q2).sin(),
            x, l2 * (q1 + q2).cos(),
        ]);
        prop_assert!((jt - expect).amax() < 1e-15);
        // The yaw row is [1, 1].
        prop_assert!((j[(5, 0)] - 1.0).abs() < 1e-15 && (j[(5, 1)] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn ur5_urdf_equals_standard_dh(u in proptest::collection::vec(0.0..1.0f64, 6)) {
        let urdf = common::robot("ur5");
        let d = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823];
        let a = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0];
        let pi2 = std::f64::consts::FRAC_PI_2;
        let alpha = [pi2, 0.0, 0.0, pi2, -pi2, 0.0];
        let rows: Vec<DhRow> = (0..6)
            .map(|i| DhRow::revolute(format!("j{i}"), a[i], alpha[i], d[i], JointLimits::symmetric(6.3)))
            .collect();
        let dh = Chain::from_dh("ur5-dh", &rows, DhConvention::Standard).unwrap();
        let q = common::config_from_unit(&urdf, &u);
        let mut d1 = urdf.new_data();
        let mut d2 = dh.new_data();
        let t1 = *forward_kinematics(&urdf, &mut d1, &q).unwrap();
        let t2 = *forward_kinematics(&dh, &mut d2, &q).unwrap();
        prop_assert!(max_pose_diff(&t1, &t2) < 1e-14, "UR5 URDF vs DH: {:e}", max_pose_diff(&t1, &t2));
        let j1 = compute_jacobian(&urdf, &mut d1, &q, JacobianFrame::Tool).unwrap().clone();
        let j2 = compute_jacobian(&dh, &mut d2, &q, JacobianFrame::Tool).unwrap();
        prop_assert!((j1 - j2).amax() < 1e-14);
    }

    #[test]
    fn panda_urdf_equals_modified_dh(u in proptest::collection::vec(0.0..1.0f64, 7)) {
        let urdf = common::robot("panda");
        let a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088];
        let d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.107];
        let p = std::f64::consts::FRAC_PI_2;
        let alpha = [0.0, -p, p, p, -p, p, p];
        let rows: Vec<DhRow> = (0..7)
            .map(|i| DhRow::revolute(format!("j{i}"), a[i], alpha[i], d[i], JointLimits::symmetric(3.0)))
            .collect();
        let dh = Chain::from_dh("panda-dh", &rows, DhConvention::Modified).unwrap();
        let q = common::config_from_unit(&urdf, &u);
        let mut d1 = urdf.new_data();
        let mut d2 = dh.new_data();
        let t1 = *forward_kinematics(&urdf, &mut d1, &q).unwrap();
        let t2 = *forward_kinematics(&dh, &mut d2, &q).unwrap();
        prop_assert!(max_pose_diff(&t1, &t2) < 1e-14, "Panda URDF vs DH: {:e}", max_pose_diff(&t1, &t2));
    }
}

#[test]
fn dh_offsets_and_prismatic_rows() {
    // A standard-DH row with a theta offset equals a builder joint followed by the rotated fixed part.
    let rows = [
        DhRow {
            theta: 0.3,
            ..DhRow::revolute("r", 0.5, 0.2, 0.1, JointLimits::symmetric(3.0))
        },
        DhRow {
            kind: JointKind::Prismatic,
            theta: -0.4,
            ..DhRow::revolute("p", 0.2, -0.7, 0.05, JointLimits::new(-1.0, 1.0))
        },
    ];
    let dh = Chain::from_dh("mixed", &rows, DhConvention::Standard).unwrap();
    let q = [0.7, 0.25];
    let mut data = dh.new_data();
    let t = *forward_kinematics(&dh, &mut data, &q).unwrap();
    let rz = |t: f64| pose_from_xyz_rpy([0.0; 3], [0.0, 0.0, t]);
    let rx = |t: f64| pose_from_xyz_rpy([0.0; 3], [t, 0.0, 0.0]);
    let tr = |x: f64, z: f64| pose_from_xyz_rpy([x, 0.0, z], [0.0; 3]);
    let expect = rz(0.7 + 0.3)
        * tr(0.0, 0.1)
        * tr(0.5, 0.0)
        * rx(0.2)
        * rz(-0.4)
        * tr(0.0, 0.05 + 0.25)
        * tr(0.2, 0.0)
        * rx(-0.7);
    assert!(max_pose_diff(&t, &expect) < 1e-15);
}

#[test]
fn builder_tool_offset_and_fixed_folding() {
    let chain = ChainBuilder::new("two")
        .fixed(pose_from_xyz_rpy([0.0, 0.0, 0.5], [0.0; 3]))
        .revolute(
            "a",
            Pose::identity(),
            Vector3::new(0.0, 0.0, 2.0),
            JointLimits::symmetric(3.0),
        )
        .fixed(pose_from_xyz_rpy([0.3, 0.0, 0.0], [0.1, 0.2, 0.3]))
        .prismatic(
            "b",
            pose_from_xyz_rpy([0.2, 0.0, 0.0], [0.0; 3]),
            Vector3::new(-1.0, 0.0, 0.0),
            JointLimits::new(-1.0, 1.0),
        )
        .fixed(pose_from_xyz_rpy([0.0, 0.1, 0.0], [0.0; 3]))
        .build()
        .unwrap()
        .with_tool_offset(pose_from_xyz_rpy([0.0, 0.0, 0.05], [0.0; 3]));
    assert_eq!(chain.dof(), 2);
    let q = [0.4, 0.3];
    let mut data = chain.new_data();
    let t = *forward_kinematics(&chain, &mut data, &q).unwrap();
    let expect = pose_from_xyz_rpy([0.0, 0.0, 0.5], [0.0; 3])
        * pose_from_xyz_rpy([0.0; 3], [0.0, 0.0, 0.4])
        * pose_from_xyz_rpy([0.3, 0.0, 0.0], [0.1, 0.2, 0.3])
        * pose_from_xyz_rpy([0.2 - 0.3, 0.0, 0.0], [0.0; 3])
        * pose_from_xyz_rpy([0.0, 0.1, 0.0], [0.0; 3])
        * pose_from_xyz_rpy([0.0, 0.0, 0.05], [0.0; 3]);
    assert!(
        max_pose_diff(&t, &expect) < 1e-15,
        "{:e}",
        max_pose_diff(&t, &expect)
    );
    // Non-unit axes are normalised.
    assert!((chain.joints()[0].axis.norm() - 1.0).abs() < 1e-15);
}

#[test]
fn urdf_loader_folds_fixed_joints_and_collects_inertia() {
    let chain = common::robot("lwr4_on_base");
    assert_eq!(chain.dof(), 10);
    assert_eq!(chain.joint_names()[..3], ["base_x", "base_y", "base_yaw"]);
    // The platform (30 kg) and the arm base (4 kg, fixed to it) form the body of the yaw joint.
    let yaw = &chain.joints()[2];
    assert!((yaw.inertia.mass - 34.0).abs() < 1e-12);
    // The arm mount is folded into joint 1's origin: 0.2 m in front of the yaw axis, 0.4 + 0.1105 m up.
    let j1 = &chain.joints()[3];
    assert!((j1.origin.translation.vector - Vector3::new(0.2, 0.0, 0.5105)).norm() < 1e-15);
    assert_eq!(chain.joints()[0].kind, JointKind::Prismatic);
    // Trailing fixed joint: the flange 0.078 m beyond joint 7.
    assert!((chain.tip_offset().translation.vector - Vector3::new(0.0, 0.0, 0.078)).norm() < 1e-15);
}

#[test]
fn singular_lwr_at_zero_reports_rank_loss() {
    // At q = 0 the LWR stands straight up: axes 1, 3, 5, 7 coincide, joints 2, 4, 6 are parallel.
    let chain = common::robot("lwr4");
    let mut data = chain.new_data();
    let j = compute_jacobian(&chain, &mut data, &[0.0; 7], JacobianFrame::WorldAligned).unwrap();
    let jt = TaskSpace::SPATIAL.jacobian(j);
    let a = vsa_kinematics::analyze_jacobian(&jt, vsa_kinematics::RankTolerance::Default).unwrap();
    assert_eq!(a.rank, 3);
    assert_eq!(a.nullspace.ncols(), 4);
    assert!(a.manipulability < 1e-12);
}
