//! The URDF reader: what real files contain and must load (empty textures, revolute joints without
//! limits, mimic joints), what is not a URDF, malformed elements named by line, and the tree API.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use nalgebra::{Rotation3, Vector3};
use vsa_kinematics::random::{SplitMix64, uniform_configuration};
use vsa_kinematics::{
    Chain, JointKind, KinematicsError, Mimic, UrdfJointType, UrdfModel, forward_kinematics,
};

fn pendulum_path() -> String {
    common::fixture("robots/pendulum_gripper.urdf")
}

#[test]
fn empty_texture_unbounded_revolute_and_mimic_load() {
    let chain = Chain::from_urdf_file(pendulum_path(), None, "finger_right").unwrap();
    assert_eq!(
        chain.joint_names(),
        ["shoulder", "elbow", "finger_right_joint"]
    );
    for j in &chain.joints()[..2] {
        assert_eq!(j.kind, JointKind::Revolute);
        assert!(j.limits.is_unbounded(), "{}", j.name);
        assert_eq!(j.limits.lower, f64::NEG_INFINITY);
    }
    // `<limit effort velocity/>` without a range, and no `<limit>` at all.
    assert_eq!(chain.joints()[0].limits.velocity, 5.0);
    assert_eq!(chain.joints()[1].limits.velocity, f64::INFINITY);
    assert!(!chain.joints()[2].limits.is_unbounded());
    assert_eq!(chain.joints()[0].mimic, None);
    assert_eq!(
        chain.joints()[2].mimic,
        Some(Mimic {
            joint: "finger_left_joint".into(),
            multiplier: -1.0,
            offset: 0.01,
        })
    );
}

#[test]
fn fk_of_the_pendulum_matches_the_hand_computation() {
    let chain = Chain::from_urdf_file(pendulum_path(), None, "finger_right").unwrap();
    let mut data = chain.new_data();
    // Far outside [-pi, pi]: an unbounded joint takes any value.
    for q in [[0.3, -1.1, 0.02], [7.5, 2.0, 0.0], [-20.0, 0.4, 0.035]] {
        let pose = *forward_kinematics(&chain, &mut data, &q).unwrap();
        let r1 = Rotation3::from_axis_angle(&Vector3::x_axis(), q[0]);
        let r2 = Rotation3::from_axis_angle(&Vector3::x_axis(), q[0] + q[1]);
        let rod = Vector3::new(0.0, 0.0, -0.5);
        let finger = Vector3::new(0.0, -0.02, -0.05) + q[2] * Vector3::new(0.0, -1.0, 0.0);
        let expected = r1 * rod + r2 * rod + r2 * finger;
        assert!(
            (pose.translation.vector - expected).norm() < 1e-12,
            "{q:?}: {} vs {expected}",
            pose.translation.vector
        );
        assert!((pose.rotation.matrix() - r2.matrix()).norm() < 1e-12);
    }
}

#[test]
fn revolute_with_zero_limits_is_unbounded_like_a_missing_range() {
    // CAD exporters write `lower="0" upper="0"` when no limit was set; Pinocchio reads it.
    let xml = |limit: &str| {
        format!(
            r#"<robot name="r"><link name="base"/><link name="a"/>
      <joint name="j" type="revolute"><parent link="base"/><child link="a"/><axis xyz="1 0 0"/>
      {limit}</joint></robot>"#
        )
    };
    for limit in [
        r#"<limit lower="0" upper="0" effort="0" velocity="0"/>"#,
        r#"<limit effort="3" velocity="1"/>"#,
        "",
    ] {
        let chain = Chain::from_urdf_str(&xml(limit), None, "a").unwrap();
        assert!(chain.joints()[0].limits.is_unbounded(), "{limit}");
    }
    // A range that is given is kept (one missing side is the URDF default 0).
    let chain = Chain::from_urdf_str(&xml(r#"<limit upper="1.5"/>"#), None, "a").unwrap();
    assert_eq!(chain.lower_limits(), [0.0]);
    assert_eq!(chain.upper_limits(), [1.5]);
}

#[test]
fn the_tree_api_lists_links_joints_and_tips() {
    let urdf = UrdfModel::from_urdf_file(pendulum_path()).unwrap();
    assert_eq!(urdf.name(), "pendulum_gripper");
    assert_eq!(urdf.root().unwrap(), "base_link");
    assert_eq!(urdf.leaves(), ["finger_left", "finger_right"]);
    assert_eq!(urdf.links().len(), 6);
    let movable: Vec<&str> = urdf.movable_joints().map(|j| j.name.as_str()).collect();
    assert_eq!(
        movable,
        [
            "shoulder",
            "elbow",
            "finger_left_joint",
            "finger_right_joint"
        ]
    );
    let wrist = urdf.joint("wrist_fixed").unwrap();
    assert_eq!(wrist.joint_type, UrdfJointType::Fixed);
    assert_eq!(
        (wrist.parent.as_str(), wrist.child.as_str()),
        ("lower", "hand")
    );
    assert_eq!(wrist.line, 44);
    assert_eq!(urdf.parent_joint("hand").unwrap().name, "wrist_fixed");
    assert!(urdf.parent_joint("base_link").is_none());
    let children: Vec<&str> = urdf.child_joints("hand").map(|j| j.name.as_str()).collect();
    assert_eq!(children, ["finger_left_joint", "finger_right_joint"]);
    let elbow = urdf.joint("elbow").unwrap();
    assert_eq!(elbow.axis, Vector3::x());
    assert!(elbow.limits.is_unbounded());
    let path: Vec<&str> = urdf
        .path(Some("upper"), "finger_left")
        .unwrap()
        .iter()
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(path, ["elbow", "wrist_fixed", "finger_left_joint"]);
    // The inertial is read in the link frame.
    let upper = urdf.link("upper").unwrap().inertial.unwrap();
    assert_eq!(upper.mass, 1.0);
    assert_eq!(upper.com, Vector3::new(0.0, 0.0, -0.25));
    assert!(urdf.link("hand").unwrap().inertial.is_none());
    // The chain from the model equals the chain from the file.
    assert_eq!(
        urdf.chain(None, "finger_right").unwrap(),
        Chain::from_urdf_file(pendulum_path(), None, "finger_right").unwrap()
    );
}

#[test]
fn visual_and_material_data_are_ignored_whatever_they_hold() {
    let xml = r#"<robot name="r">
      <material name="m"><texture/></material>
      <link name="base"><visual><material name="m"><texture/></material><geometry/></visual></link>
      <link name="a"><visual><geometry><mesh filename=""/></geometry></visual><collision/></link>
      <gazebo reference="a"><anything/></gazebo>
      <transmission name="t"><type>x</type></transmission>
      <joint name="j" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
    </robot>"#;
    let chain = Chain::from_urdf_str(xml, None, "a").unwrap();
    assert_eq!(chain.dof(), 1);
}

fn one_joint(joint_body: &str) -> String {
    format!(
        "<robot name=\"r\">\n<link name=\"base\"/><link name=\"a\"/>\n\
         <joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/>\n{joint_body}\n\
         </joint></robot>"
    )
}

#[test]
fn malformed_elements_are_named_with_their_line() {
    let cases = [
        (
            one_joint(r#"<origin xyz="1 2"/>"#),
            "<origin> of joint 'j'",
            "xyz",
        ),
        (
            one_joint(r#"<limit lower="-1" upper="one"/>"#),
            "<limit> of joint 'j'",
            "'one' is not a number",
        ),
        (
            one_joint(r#"<mimic multiplier="2"/>"#),
            "<mimic> of joint 'j'",
            "missing attribute `joint`",
        ),
        (
            one_joint(r#"<axis xyz="0 0 1 0"/>"#),
            "<axis> of joint 'j'",
            "three numbers",
        ),
    ];
    for (xml, element, reason) in &cases {
        let e = Chain::from_urdf_str(xml, None, "a").unwrap_err();
        match &e {
            KinematicsError::UrdfElement {
                line, element: el, ..
            } => {
                assert_eq!(*line, 4, "{e}");
                assert_eq!(el, element, "{e}");
            }
            other => panic!("{other}"),
        }
        assert!(e.to_string().contains(reason), "{e}");
        assert!(e.to_string().contains("line 4"), "{e}");
    }
    let xml = r#"<robot name="r"><link name="base"/><link name="a"/>
      <joint name="j" type="hinge"><parent link="base"/><child link="a"/></joint></robot>"#;
    let e = Chain::from_urdf_str(xml, None, "a").unwrap_err();
    assert!(
        e.to_string().contains("line 2") && e.to_string().contains("unknown type 'hinge'"),
        "{e}"
    );
    let xml = r#"<robot name="r"><link name="base"/>
      <link name="base"/></robot>"#;
    let e = UrdfModel::from_urdf_str(xml).unwrap_err();
    assert!(
        e.to_string().contains("defined twice (lines 1 and 2)"),
        "{e}"
    );
    // Two joints of one name would make per-name settings (bounds, rigid joints) reach only one of them.
    let xml = r#"<robot name="r"><link name="base"/><link name="a"/><link name="b"/>
      <joint name="j" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
    let e = Chain::from_urdf_str(xml, None, "b")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(
            "<string>: joint 'j' is defined twice (lines 2 and 4); joint names must be unique"
        ),
        "{e}"
    );
}

#[test]
fn input_that_is_not_a_urdf_says_what_it_is() {
    let not_urdf = |xml: &str| match UrdfModel::from_urdf_str(xml).unwrap_err() {
        KinematicsError::NotUrdf { reason, .. } => reason,
        other => panic!("{other}"),
    };
    let stl = "solid cube\n  facet normal 0 0 1\n  endfacet\nendsolid cube\n";
    assert!(not_urdf(stl).starts_with("not XML"));
    let xacro = r#"<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
      <xacro:macro name="segment" params="n"><link name="l${n}"/></xacro:macro>
      <xacro:segment n="1"/></robot>"#;
    let r = not_urdf(xacro);
    assert!(
        r.contains("no links found") && r.contains("run `xacro`"),
        "{r}"
    );
    assert!(not_urdf(r#"<robot name="empty"></robot>"#).contains("no links found"));
    assert!(not_urdf(r#"<sdf version="1.6"><model/></sdf>"#).contains("<sdf>, not <robot>"));
    // A binary file (a mesh) is not text at all.
    let dir = std::env::temp_dir().join(format!("vsa-kin-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mesh = dir.join("link.stl");
    std::fs::write(&mesh, [0u8, 159, 146, 150, 255, 0, 1]).unwrap();
    let e = Chain::from_urdf_file(&mesh, None, "tip").unwrap_err();
    assert!(
        matches!(&e, KinematicsError::NotUrdf { source_name, reason }
            if source_name.ends_with("link.stl") && reason.contains("not UTF-8")),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn unknown_link_in_a_large_model_lists_the_closest_names() {
    let mut xml = String::from("<robot name=\"big\"><link name=\"link_0\"/>");
    for i in 1..60 {
        xml += &format!(
            "<link name=\"link_{i}\"/><joint name=\"j{i}\" type=\"continuous\"><parent link=\"link_{}\"/>\
             <child link=\"link_{i}\"/></joint>",
            i - 1
        );
    }
    xml += "</robot>";
    let e = Chain::from_urdf_str(&xml, None, "lnk_47").unwrap_err();
    let text = e.to_string();
    assert!(text.contains("closest of its 60 links: link_47"), "{text}");
    assert!(!text.contains("link_12"), "{text}");
    // A small model lists every link, not the closest.
    let e = Chain::from_urdf_file(pendulum_path(), None, "fingr").unwrap_err();
    assert!(
        e.to_string()
            .contains("links: base_link, upper, lower, hand, finger_left, finger_right"),
        "{e}"
    );
}

#[test]
fn unbounded_joints_are_sampled_in_minus_pi_pi() {
    let chain = Chain::from_urdf_file(pendulum_path(), None, "finger_right").unwrap();
    let pi = std::f64::consts::PI;
    assert_eq!(chain.joints()[0].limits.sampling_range(), (-pi, pi));
    assert_eq!(chain.joints()[2].limits.sampling_range(), (0.0, 0.04));
    let mut rng = SplitMix64::new(7);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut q = [0.0; 3];
    for _ in 0..2000 {
        uniform_configuration(&chain, &mut rng, &mut q).unwrap();
        lo = lo.min(q[0]);
        hi = hi.max(q[0]);
        assert!((0.0..0.04).contains(&q[2]), "{q:?}");
    }
    // The whole circle is covered, and nothing beyond it.
    assert!(lo >= -pi && lo < -3.0 && hi < pi && hi > 3.0, "{lo} {hi}");
    assert!(uniform_configuration(&chain, &mut rng, &mut [0.0; 2]).is_err());
}
