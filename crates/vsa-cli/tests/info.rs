//! `vsa info` end to end on a small fixture with unbounded joints, a mimic joint and two tips.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common::vsa;

fn fixture() -> String {
    format!(
        "{}/../../fixtures/robots/pendulum_gripper.urdf",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = vsa(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn info_lists_tree_joints_mimic_and_tips() {
    let f = fixture();
    let doc = json(&["info", "--urdf", &f, "--json"]);
    assert_eq!(doc["robot"], "pendulum_gripper");
    let links = doc["links"].as_array().unwrap();
    assert_eq!(links[0]["name"], "base_link");
    assert_eq!(links[0]["depth"], 0);
    assert!(links[0]["joint"].is_null());
    let joints = doc["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 4);
    let shoulder = &joints[0];
    assert_eq!(shoulder["type"], "revolute");
    assert!(
        shoulder["lower"].is_null() && shoulder["upper"].is_null(),
        "unbounded"
    );
    let right = joints
        .iter()
        .find(|j| j["name"] == "finger_right_joint")
        .unwrap();
    assert_eq!(right["mimic"]["joint"], "finger_left_joint");
    assert_eq!(right["mimic"]["multiplier"], -1.0);
    assert_eq!(right["mimic"]["offset"], 0.01);
    assert_eq!(
        doc["tips"],
        serde_json::json!(["finger_left", "finger_right"])
    );
    assert!(doc["chain"].is_null());
}

#[test]
fn info_with_a_tip_and_a_base_gives_the_chain() {
    let f = fixture();
    let doc = json(&["info", "--urdf", &f, "--tip", "finger_right", "--json"]);
    assert_eq!(doc["chain"]["dof"], 3);
    assert_eq!(
        doc["chain"]["joints"],
        serde_json::json!(["shoulder", "elbow", "finger_right_joint"])
    );
    let doc = json(&[
        "info",
        "--urdf",
        &f,
        "--base",
        "upper",
        "--tip",
        "finger_right",
        "--json",
    ]);
    assert_eq!(doc["chain"]["base"], "upper");
    assert_eq!(doc["chain"]["dof"], 2);
    let text = vsa(&["info", "--urdf", &f, "--tip", "finger_left"]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("    upper  [shoulder]"),
        "indented tree: {text}"
    );
    assert!(text.contains("mimics finger_left_joint"), "{text}");
}

#[test]
fn info_bad_input_exits_2_with_a_message() {
    let f = fixture();
    let out = vsa(&["info", "--urdf", &f, "--tip", "finger_lft"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("finger_left"), "closest names: {err}");
    let bad = std::env::temp_dir().join(format!("vsa-info-{}.urdf", std::process::id()));
    std::fs::write(&bad, "solid mesh\nfacet normal 0 0 1\n").unwrap();
    let out = vsa(&["info", "--urdf", &bad.to_string_lossy()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
}
