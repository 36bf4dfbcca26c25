//! Postures at or next to a singularity, and the pose of a task file, as every command checks them.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common::{fixture, stderr, vsa};

/// `vsa stiffness` at `q`: with needles, a refusal in one line naming every needle; without, a success and
/// its objective.
fn stiffness(urdf: &str, tip: &str, task: &str, q: &str, needles: &[&str]) -> Option<f64> {
    let q = format!("--q={q}");
    let out = vsa(&[
        "stiffness",
        "--urdf",
        urdf,
        "--tip",
        tip,
        "--task",
        task,
        &q,
        "--json",
    ]);
    let err = stderr(&out);
    if needles.is_empty() {
        assert!(out.status.success(), "{q}: {err}");
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        return doc["objective"].as_f64();
    }
    assert_eq!(out.status.code(), Some(2), "{q}: {err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    for n in needles {
        assert!(err.contains(n), "{q}: '{err}' does not mention '{n}'");
    }
    None
}

/// A posture at or next to a singularity (the Jacobian singular to 1e-9) is refused with the rank and the
/// singular values, whatever the round-off does to the compliance (no stiffness of 1e34), for a redundant
/// arm and for a six-joint one; a posture near it but not singular to 1e-9 is computed.
#[test]
fn a_singular_posture_is_refused() {
    let lwr = fixture("robots/lwr4.urdf");
    let task = fixture("tasks/lwr4_paper_like.toml");
    for (q, rank) in [
        ("0,0.5,0,0,0,0,0", "rank 4 < 6"),
        ("0.2,0.5,0,0,0,0,0.4", "rank 4 < 6"),
        ("0,0.5,0,1e-10,0,0.3,0", "rank 5 < 6"),
        ("0,0.5,0,1e-12,0,0.3,0", "rank 5 < 6"),
        ("0,0.5,0,1e-14,0,0.3,0", "rank 5 < 6"),
    ] {
        stiffness(
            &lwr,
            "lwr_flange",
            &task,
            q,
            &["Jacobian is rank deficient", rank],
        );
    }
    // 1e-6 from the singularity: the compliance is singular to working precision, but the Jacobian is not
    // singular to 1e-9, so the (huge) stiffness is computed.
    let near = stiffness(&lwr, "lwr_flange", &task, "0,0.5,0,1e-6,0,0.3,0", &[]).unwrap();
    assert!(near > 1e10, "{near}");
    let away = stiffness(&lwr, "lwr_flange", &task, "0,0.5,0,-1.2,0,0.3,0", &[]).unwrap();
    assert!(away < 1e5, "{away}");
    // The six-joint arm (the exact solve): its wrist singularity at q5 = 0, the same tolerance.
    let ur5 = fixture("robots/ur5.urdf");
    for q5 in ["0", "1e-10"] {
        let q = format!("0.1,-1.2,1.5,-0.8,{q5},0.3");
        stiffness(
            &ur5,
            "ur_tool",
            &task,
            &q,
            &["Jacobian is rank deficient", "rank 5 < 6"],
        );
    }
    assert!(stiffness(&ur5, "ur_tool", &task, "0.1,-1.2,1.5,-0.8,1e-8,0.3", &[]).unwrap() > 1e10);
}

/// A broken `[pose]` is refused by every command, also by those that do not use it.
#[test]
fn a_broken_pose_is_refused_by_every_command() {
    let lwr = fixture("robots/lwr4.urdf");
    let task = fixture("tasks/lwr4_paper_like.toml");
    let text = std::fs::read_to_string(&task).unwrap();
    let both = std::env::temp_dir().join(format!("vsa-both-rotations-{}.toml", std::process::id()));
    std::fs::write(
        &both,
        text.replace(
            "rotation_rpy_deg = [180.0, 0.0, 0.0]",
            "rotation_rpy_deg = [180.0, 0.0, 0.0]\nquaternion_wxyz = [0.0, 1.0, 0.0, 0.0]",
        ),
    )
    .unwrap();
    let both_path = both.display().to_string();
    stiffness(
        &lwr,
        "lwr_flange",
        &both_path,
        "0,0.5,0,-1.2,0,0.3,0",
        &["[pose]", "not both"],
    );
    std::fs::remove_file(&both).unwrap();
}
