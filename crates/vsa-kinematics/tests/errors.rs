//! Bad input: each case gives a clear error naming what is wrong, never a panic.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use vsa_kinematics::{
    Chain, ChainBuilder, JacobianFrame, JointLimits, KinematicsError, Pose, compute_jacobian,
    forward_kinematics,
};

const GOOD: &str = r#"<robot name="r">
  <link name="base"/><link name="a"/><link name="b"/><link name="side"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="a"/><child link="side"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#;

fn with_joint(kind: &str, axis: &str) -> String {
    format!(
        r#"<robot name="r"><link name="base"/><link name="a"/>
  <joint name="bad" type="{kind}"><parent link="base"/><child link="a"/><axis xyz="{axis}"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#
    )
}

#[test]
fn good_urdf_loads_and_ignores_side_branch() {
    let c = Chain::from_urdf_str(GOOD, None, "b").unwrap();
    assert_eq!(c.joint_names(), ["j1", "j2"]);
    let c = Chain::from_urdf_str(GOOD, Some("a"), "b").unwrap();
    assert_eq!(c.joint_names(), ["j2"]);
}

#[test]
fn malformed_urdf() {
    let e = Chain::from_urdf_str("<robot name='x'><link name='a'>", None, "a").unwrap_err();
    assert!(matches!(e, KinematicsError::NotUrdf { .. }), "{e}");
    assert!(
        e.to_string().contains("<string>") && e.to_string().contains("not XML"),
        "{e}"
    );
    let e = Chain::from_urdf_file("/nonexistent/robot.urdf", None, "a").unwrap_err();
    assert!(e.to_string().contains("/nonexistent/robot.urdf"), "{e}");
}

#[test]
fn unknown_base_or_tip_link() {
    let e = Chain::from_urdf_str(GOOD, None, "hand").unwrap_err();
    assert!(
        matches!(&e, KinematicsError::UnknownLink { role: "tip", link, .. } if link == "hand"),
        "{e}"
    );
    assert!(e.to_string().contains("base, a, b, side"), "{e}");
    let e = Chain::from_urdf_str(GOOD, Some("floor"), "b").unwrap_err();
    assert!(
        matches!(&e, KinematicsError::UnknownLink { role: "base", .. }),
        "{e}"
    );
}

#[test]
fn no_path_between_base_and_tip() {
    let e = Chain::from_urdf_str(GOOD, Some("side"), "b").unwrap_err();
    assert!(
        matches!(&e, KinematicsError::NoPath { base, tip } if base == "side" && tip == "b"),
        "{e}"
    );
}

#[test]
fn base_equals_tip_is_an_empty_chain() {
    let e = Chain::from_urdf_str(GOOD, Some("a"), "a").unwrap_err();
    assert!(matches!(e, KinematicsError::EmptyChain { .. }), "{e}");
}

#[test]
fn unsupported_joint_types() {
    for kind in ["floating", "planar"] {
        let e = Chain::from_urdf_str(&with_joint(kind, "0 0 1"), None, "a").unwrap_err();
        assert!(
            matches!(&e, KinematicsError::UnsupportedJoint { joint, kind: k } if joint == "bad" && k == kind),
            "{e}"
        );
        assert!(e.to_string().contains(kind));
    }
}

#[test]
fn zero_length_axis() {
    let e = Chain::from_urdf_str(&with_joint("revolute", "0 0 0"), None, "a").unwrap_err();
    assert!(
        matches!(&e, KinematicsError::InvalidJoint { joint, .. } if joint == "bad"),
        "{e}"
    );
    assert!(e.to_string().contains("zero"), "{e}");
}

#[test]
fn prismatic_with_zero_range_is_rejected_with_advice() {
    let xml = r#"<robot name="r"><link name="base"/><link name="a"/>
      <joint name="zero" type="prismatic"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
      <limit lower="0" upper="0" effort="1" velocity="1"/></joint></robot>"#;
    let e = Chain::from_urdf_str(xml, None, "a").unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("zero") && text.contains("line 3") && text.contains("fixed"),
        "{e}"
    );
}

#[test]
fn two_parents_and_several_roots() {
    let xml = r#"<robot name="r"><link name="x"/><link name="y"/><link name="a"/>
      <joint name="j1" type="fixed"><parent link="x"/><child link="a"/></joint>
      <joint name="j2" type="fixed"><parent link="y"/><child link="a"/></joint></robot>"#;
    let e = Chain::from_urdf_str(xml, None, "a").unwrap_err();
    assert!(e.to_string().contains("two joints"), "{e}");
    let xml = r#"<robot name="r"><link name="x"/><link name="y"/><link name="a"/>
      <joint name="j1" type="continuous"><parent link="x"/><child link="a"/><axis xyz="0 0 1"/></joint></robot>"#;
    let e = Chain::from_urdf_str(xml, None, "a").unwrap_err();
    assert!(e.to_string().contains("several root links"), "{e}");
    assert!(Chain::from_urdf_str(xml, Some("x"), "a").is_ok());
}

/// Malformed trees are reported with the file they come from.
#[test]
fn a_cycle_and_several_roots_name_the_file() {
    let dir = std::env::temp_dir().join(format!("vsa-kin-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cycle = dir.join("cycle.urdf");
    std::fs::write(
        &cycle,
        r#"<robot name="r"><link name="a"/><link name="b"/>
      <joint name="j1" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
      <joint name="j2" type="continuous"><parent link="b"/><child link="a"/><axis xyz="0 0 1"/></joint></robot>"#,
    )
    .unwrap();
    let e = Chain::from_urdf_file(&cycle, None, "b")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cycle.urdf: no root link (the joints form a cycle)"),
        "{e}"
    );
    let e = Chain::from_urdf_file(&cycle, Some("x"), "b")
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown base link 'x'"), "{e}");
    let roots = dir.join("roots.urdf");
    std::fs::write(
        &roots,
        r#"<robot name="r"><link name="x"/><link name="y"/><link name="a"/>
      <joint name="j1" type="continuous"><parent link="x"/><child link="a"/><axis xyz="0 0 1"/></joint></robot>"#,
    )
    .unwrap();
    let e = Chain::from_urdf_file(&roots, None, "a")
        .unwrap_err()
        .to_string();
    assert!(e.contains("roots.urdf: several root links (x, y)"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn wrong_length_and_non_finite_q() {
    let chain = common::robot("lwr4");
    let mut data = chain.new_data();
    let e = forward_kinematics(&chain, &mut data, &[0.0; 6]).unwrap_err();
    assert_eq!(
        e,
        KinematicsError::DimensionMismatch {
            what: "q",
            expected: 7,
            got: 6
        }
    );
    assert!(e.to_string().contains("expected 7, got 6"));
    for bad in [f64::NAN, f64::INFINITY] {
        let mut q = [0.0; 7];
        q[3] = bad;
        let e = compute_jacobian(&chain, &mut data, &q, JacobianFrame::Tool).unwrap_err();
        assert!(
            matches!(
                e,
                KinematicsError::NonFinite {
                    what: "q",
                    index: 3,
                    ..
                }
            ),
            "{e}"
        );
    }
    // Data made for another chain.
    let other = common::robot("ur5");
    let mut wrong = other.new_data();
    assert!(forward_kinematics(&chain, &mut wrong, &[0.0; 7]).is_err());
}

#[test]
fn builder_validation() {
    let e = ChainBuilder::new("x")
        .revolute(
            "j",
            Pose::identity(),
            nalgebra::Vector3::z(),
            JointLimits::new(1.0, -1.0),
        )
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("lower limit 1"), "{e}");
    let e = ChainBuilder::new("x")
        .prismatic(
            "p",
            Pose::identity(),
            nalgebra::Vector3::z(),
            JointLimits::unlimited(),
        )
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("finite limits"), "{e}");
    let e = ChainBuilder::new("x").build().unwrap_err();
    assert!(matches!(e, KinematicsError::EmptyChain { .. }));
    let e = ChainBuilder::new("x")
        .revolute(
            "j",
            Pose::identity(),
            nalgebra::Vector3::new(f64::NAN, 0.0, 1.0),
            JointLimits::symmetric(1.0),
        )
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("axis"), "{e}");
}
