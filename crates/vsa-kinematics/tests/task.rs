//! General task spaces: presets, custom direction lists, the task space a chain spans at a posture, and
//! the advice for rank-deficient tasks.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use nalgebra::Vector3;
use vsa_kinematics::{
    Chain, ChainBuilder, JacobianFrame, JointLimits, KinematicsError, RankTolerance, TaskSpace,
    TaskSpaceFitKind, TwistDirection, compute_jacobian, fit_task_space, pose_from_xyz_rpy,
    rank_advice,
};

#[test]
fn presets_parse_and_print_by_name() {
    for (name, t) in TaskSpace::PRESETS {
        assert_eq!(name.parse::<TaskSpace>().unwrap(), t);
        assert_eq!(t.to_string(), name);
    }
    assert_eq!("spatial".parse::<TaskSpace>().unwrap(), TaskSpace::SPATIAL);
    assert_eq!(
        "x-y-yaw".parse::<TaskSpace>().unwrap(),
        TaskSpace::PLANAR_XY_YAW
    );
    assert_eq!(TaskSpace::PLANAR_YZ.rows(), &[1, 2]);
    assert_eq!(TaskSpace::PLANAR_XZ.rows(), &[0, 2]);
    assert_eq!(TaskSpace::PLANAR_XZ_PITCH.rows(), &[0, 2, 4]);
    assert_eq!(TaskSpace::ROTATION.rows(), &[3, 4, 5]);
}

#[test]
fn custom_direction_lists_in_any_order() {
    let t: TaskSpace = r#"["vz", "wx", "vy"]"#.parse().unwrap();
    assert_eq!(t.rows(), &[1, 2, 3]);
    let t: TaskSpace = "vx wz".parse().unwrap();
    assert_eq!(t.rows(), &[0, 5]);
    assert_eq!(t.to_string(), "[vx, wz]");
    let dirs: Vec<TwistDirection> = t.directions().collect();
    assert_eq!(dirs, [TwistDirection::Vx, TwistDirection::Wz]);
    assert!(t.contains(TwistDirection::Wz) && !t.contains(TwistDirection::Vy));
    let t = TaskSpace::from_directions(&[TwistDirection::Wy, TwistDirection::Vx]).unwrap();
    assert_eq!(t.rows(), &[0, 4]);
    assert_eq!("WX".parse::<TwistDirection>().unwrap(), TwistDirection::Wx);
}

#[test]
fn bad_task_spaces_are_errors_that_list_the_choices() {
    let e = "planar-ab".parse::<TaskSpace>().unwrap_err();
    assert!(
        matches!(
            &e,
            KinematicsError::UnknownName {
                what: "task space",
                ..
            }
        ),
        "{e}"
    );
    assert!(
        e.to_string().contains("planar-yz") && e.to_string().contains("vx"),
        "{e}"
    );
    let e = "vx, vx".parse::<TaskSpace>().unwrap_err();
    assert!(e.to_string().contains("twice"), "{e}");
    assert!("".parse::<TaskSpace>().is_err());
    assert!(TaskSpace::from_directions(&[]).is_err());
    assert!("vq".parse::<TwistDirection>().is_err());
}

fn pendulum() -> Chain {
    Chain::from_urdf_file(
        common::fixture("robots/pendulum_gripper.urdf"),
        None,
        "hand",
    )
    .unwrap()
}

fn fit_at(chain: &Chain, q: &[f64], frame: JacobianFrame) -> vsa_kinematics::TaskSpaceFit {
    let mut data = chain.new_data();
    let j = compute_jacobian(chain, &mut data, q, frame).unwrap();
    fit_task_space(j, RankTolerance::Default).unwrap()
}

#[test]
fn a_pendulum_in_the_yz_plane_fits_planar_yz() {
    let fit = fit_at(&pendulum(), &[0.3, 0.8], JacobianFrame::WorldAligned);
    assert_eq!(fit.space, TaskSpace::PLANAR_YZ);
    assert_eq!((fit.rank, fit.moved), (2, 3));
    assert_eq!(fit.kind, TaskSpaceFitKind::Subset);
    assert!(fit.to_string().contains("planar-yz"), "{fit}");
    // The planar finger of the paper moves in x, y and yaw: planar-xy.
    let finger = common::robot("planar2");
    let fit = fit_at(&finger, &[0.4, 1.0], JacobianFrame::WorldAligned);
    assert_eq!(fit.space, TaskSpace::PLANAR_XY);
}

#[test]
fn a_planar_three_joint_chain_is_confined_to_planar_xy_yaw() {
    let o = |x: f64| pose_from_xyz_rpy([x, 0.0, 0.0], [0.0; 3]);
    let lim = JointLimits::symmetric(3.0);
    let chain = ChainBuilder::new("p3")
        .revolute("a", o(0.0), Vector3::z(), lim)
        .revolute("b", o(1.0), Vector3::z(), lim)
        .revolute("c", o(0.8), Vector3::z(), lim)
        .fixed(o(0.5))
        .build()
        .unwrap();
    let fit = fit_at(&chain, &[0.2, 0.7, -0.4], JacobianFrame::WorldAligned);
    assert_eq!(fit.space, TaskSpace::PLANAR_XY_YAW);
    assert_eq!(fit.kind, TaskSpaceFitKind::Confined);
    assert!(fit.to_string().contains("moves only in 3"), "{fit}");
}

#[test]
fn spatial_arms_fit_full_and_a_five_joint_arm_keeps_translations() {
    let lwr = common::robot("lwr4");
    let fit = fit_at(
        &lwr,
        &[0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0],
        JacobianFrame::Tool,
    );
    assert_eq!(fit.space, TaskSpace::SPATIAL);
    assert_eq!(fit.kind, TaskSpaceFitKind::Full);
    // The UR5 up to its fifth link: 5 joints.
    let ur = Chain::from_urdf_file(common::fixture("robots/ur5.urdf"), None, "ur_link_5").unwrap();
    assert_eq!(ur.dof(), 5);
    let fit = fit_at(
        &ur,
        &[0.3, -1.0, 1.2, -0.5, 0.7],
        JacobianFrame::WorldAligned,
    );
    assert_eq!(
        (fit.rank, fit.moved, fit.kind),
        (5, 6, TaskSpaceFitKind::Subset)
    );
    assert_eq!(fit.space.dim(), 5);
    assert!(fit.space.rows().starts_with(&[0, 1, 2]), "{}", fit.space);
}

#[test]
fn rank_advice_suggests_the_task_space_that_fits() {
    let chain = pendulum();
    let mut data = chain.new_data();
    let j = compute_jacobian(&chain, &mut data, &[0.3, 0.8], JacobianFrame::WorldAligned).unwrap();
    // The x-y plane: only vy moves, rank 1 of 2.
    let advice = rank_advice(j, &TaskSpace::PLANAR_XY, RankTolerance::Default)
        .unwrap()
        .unwrap();
    assert_eq!(advice.task_rank, 1);
    assert_eq!(advice.fit.space, TaskSpace::PLANAR_YZ);
    let text = advice.to_string();
    assert!(
        text.contains("task space planar-xy needs rank 2") && text.contains("fits is planar-yz"),
        "{text}"
    );
    assert!(
        rank_advice(j, &TaskSpace::PLANAR_YZ, RankTolerance::Default)
            .unwrap()
            .is_none()
    );
    // The tolerance decides what counts as rank: a huge one leaves nothing.
    let e = fit_task_space(j, RankTolerance::Absolute(1e3)).unwrap_err();
    assert!(e.to_string().contains("zero"), "{e}");
    let fit = fit_task_space(j, RankTolerance::Relative(0.9)).unwrap();
    assert_eq!(fit.rank, 1);
}
