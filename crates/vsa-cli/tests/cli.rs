//! The `vsa` command end to end: fk, stiffness, finger, analyze, the JSON contract, and every class of bad input (exit 2,
//! one line on stderr, nothing on stdout, no panic).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common::{assert_bad_input, fixture, json, vsa};

#[test]
fn fk_matches_the_library() {
    let urdf = fixture("robots/lwr4.urdf");
    let q = "0.1,0.5,-0.2,-1.2,0.3,0.8,0";
    let out = json(&[
        "fk",
        "--urdf",
        &urdf,
        "--tip",
        "lwr_flange",
        "--q",
        q,
        "--frame",
        "tool",
    ]);
    let chain = vsa_kinematics::Chain::from_urdf_file(&urdf, None, "lwr_flange").unwrap();
    let mut data = chain.new_data();
    let qv = [0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0];
    let j = vsa_kinematics::compute_jacobian(
        &chain,
        &mut data,
        &qv,
        vsa_kinematics::JacobianFrame::Tool,
    )
    .unwrap();
    for r in 0..6 {
        for c in 0..7 {
            assert!((out["jacobian"][r][c].as_f64().unwrap() - j[(r, c)]).abs() < 1e-15);
        }
    }
    let p = data.tool_pose().translation.vector;
    for i in 0..3 {
        assert!((out["position"][i].as_f64().unwrap() - p[i]).abs() < 1e-15);
    }
    assert_eq!(out["frame"], "tool");
    assert_eq!(out["joint_names"][0], "lwr_joint_1");
    // Negative first value after a space and with '='.
    assert!(
        vsa(&[
            "fk",
            "--urdf",
            &urdf,
            "--tip",
            "lwr_flange",
            "--q",
            "-0.1,0,0,0,0,0,0"
        ])
        .status
        .success()
    );
    assert!(
        vsa(&[
            "fk",
            "--urdf",
            &urdf,
            "--tip",
            "lwr_flange",
            "--q=-0.1,0,0,0,0,0,0"
        ])
        .status
        .success()
    );
}

#[test]
fn stiffness_reports_a_bounded_optimum() {
    let urdf = fixture("robots/lwr4.urdf");
    let task = fixture("tasks/lwr4_paper_like.toml");
    let out = json(&[
        "stiffness",
        "--urdf",
        &urdf,
        "--tip",
        "lwr_flange",
        "--q",
        "0.3,0.8,-0.4,-1.3,0.5,0.9,-0.2",
        "--task",
        &task,
    ]);
    for key in [
        "k",
        "objective",
        "cartesian_stiffness",
        "errors",
        "method",
        "active_bounds",
    ] {
        assert!(out.get(key).is_some(), "missing {key}");
    }
    assert_eq!(out["method"], "stiffness-space-global");
    let k: Vec<f64> = out["k"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(k.iter().all(|v| (10.0..=1e4).contains(v)), "{k:?}");
    assert!(out["errors"]["axis_t_deg"].as_f64().is_some());
    // Planar task on the finger.
    let out = json(&[
        "stiffness",
        "--urdf",
        &fixture("robots/planar2.urdf"),
        "--tip",
        "tip",
        "--q",
        "0.3,1.2",
        "--task",
        &fixture("tasks/finger_planar.toml"),
    ]);
    assert_eq!(out["method"], "exact-linear");
    assert!(out["errors"].is_null());
}

#[test]
fn finger_and_analyze() {
    let out = json(&[
        "finger", "--l1", "1", "--l2", "1", "--q1", "-0.3", "--q2", "1.1", "--k1", "2", "--k2", "5",
    ]);
    let ev = out["eigenvalues"].as_array().unwrap();
    assert!(ev[0].as_f64().unwrap() <= ev[1].as_f64().unwrap());
    let out = json(&[
        "analyze",
        "--urdf",
        &fixture("robots/lwr4.urdf"),
        "--tip",
        "lwr_flange",
        "--q",
        "0.3,0.8,-0.4,-1.3,0.5,0.9,-0.2",
    ]);
    assert_eq!(out["dof"], 7);
    assert_eq!(out["stiffness_dof"], 8);
    assert_eq!(out["parameters"], 21);
    assert_eq!(out["local_rank"], 8);
    // At q = 0 the LWR is singular and joints 1, 3, 5, 7 are collinear: warnings, no rank.
    let out = json(&[
        "analyze",
        "--urdf",
        &fixture("robots/lwr4.urdf"),
        "--tip",
        "lwr_flange",
        "--q",
        "0,0,0,0,0,0,0",
    ]);
    let w = out["warnings"].as_array().unwrap();
    assert!(
        w.iter().any(|s| s.as_str().unwrap().contains("singular")),
        "{w:?}"
    );
    assert!(
        w.iter().any(|s| s.as_str().unwrap().contains("collinear")),
        "{w:?}"
    );
    assert!(out["local_rank"].is_null());
}

#[test]
fn bad_input_exits_2_with_a_named_cause() {
    let dir = std::env::temp_dir().join(format!("vsa-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let broken = dir.join("broken.urdf");
    std::fs::write(&broken, "<robot name='x'><link name='a'/><joint").unwrap();
    let urdf = fixture("robots/lwr4.urdf");
    let q7 = "0.3,0.8,-0.4,-1.3,0.5,0.9,-0.2";
    assert_bad_input(
        &[
            "fk",
            "--urdf",
            broken.to_str().unwrap(),
            "--tip",
            "a",
            "--q",
            "0",
        ],
        "broken.urdf",
    );
    assert_bad_input(
        &[
            "fk",
            "--urdf",
            "/no/such/file.urdf",
            "--tip",
            "a",
            "--q",
            "0",
        ],
        "/no/such/file.urdf",
    );
    assert_bad_input(&["fk", "--urdf", &urdf, "--tip", "hand", "--q", q7], "hand");
    assert_bad_input(
        &["fk", "--urdf", &urdf, "--tip", "lwr_flange", "--q", "0,0"],
        "7 joints",
    );
    assert_bad_input(
        &[
            "fk",
            "--urdf",
            &urdf,
            "--tip",
            "lwr_flange",
            "--q",
            "0,nan,0,0,0,0,0",
        ],
        "entry 1",
    );
    assert_bad_input(
        &[
            "fk",
            "--urdf",
            &urdf,
            "--tip",
            "lwr_flange",
            "--q",
            "0,x,0,0,0,0,0",
        ],
        "'x'",
    );
    let task = |name: &str, body: &str| {
        let p = dir.join(name);
        std::fs::write(&p, body).unwrap();
        p.to_str().unwrap().to_string()
    };
    let good = std::fs::read_to_string(fixture("tasks/lwr4_paper_like.toml")).unwrap();
    let cases = [
        ("unknown.toml", format!("{good}\n[extra]\nx = 1\n"), "extra"),
        (
            "unknown_key.toml",
            good.replace("k_min = 10.0", "k_minimum = 10.0"),
            "k_minimum",
        ),
        (
            "nonspd.toml",
            good.replace("[500.0, 1500.0, 3000.0]", "[-500.0, 1500.0, 3000.0]"),
            "positive definite",
        ),
        (
            "bounds.toml",
            good.replace("k_min = 10.0", "k_min = 0.0"),
            "k_min",
        ),
        (
            "inverted.toml",
            good.replace("k_min = 10.0", "k_min = 1e6"),
            "k_min > k_max",
        ),
        (
            "rigid.toml",
            good.replace("k_max = 10000.0", "k_max = 10000.0\nrigid = [\"elbow\"]"),
            "elbow",
        ),
        ("syntax.toml", "[stiffness\n".to_string(), "syntax.toml"),
        (
            "size.toml",
            good.replace("[20.0, 60.0, 150.0]", "[20.0, 60.0]"),
            "3 values",
        ),
    ];
    for (name, body, needle) in &cases {
        let p = task(name, body);
        assert_bad_input(
            &[
                "stiffness",
                "--urdf",
                &urdf,
                "--tip",
                "lwr_flange",
                "--q",
                q7,
                "--task",
                &p,
            ],
            needle,
        );
    }
    // Singular posture.
    let p = task("ok.toml", &good);
    assert_bad_input(
        &[
            "stiffness",
            "--urdf",
            &urdf,
            "--tip",
            "lwr_flange",
            "--q",
            "0,0,0,0,0,0,0",
            "--task",
            &p,
        ],
        "rank",
    );
    assert_bad_input(
        &[
            "finger", "--l1", "1", "--l2", "1", "--q1", "0", "--q2", "0", "--k1", "1", "--k2", "1",
        ],
        "rank",
    );
    assert_bad_input(
        &[
            "finger", "--l1", "1", "--l2", "1", "--q1", "0", "--q2", "1", "--k1", "-1", "--k2", "1",
        ],
        "k[0]",
    );
}

/// Random bytes as a task file or URDF: always an error record (exit 2), never a panic.
#[test]
fn garbage_files_never_panic() {
    let dir = std::env::temp_dir().join(format!("vsa-cli-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = std::fs::read_to_string(fixture("tasks/lwr4_paper_like.toml")).unwrap();
    let urdf_text = std::fs::read_to_string(fixture("robots/planar2.urdf")).unwrap();
    let mut state = 0x1234_5678_9abc_def0u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for case in 0..40 {
        // Mutate a valid file: flip, delete or insert bytes.
        let (base, name) = if case % 2 == 0 {
            (good.as_bytes().to_vec(), "t.toml")
        } else {
            (urdf_text.as_bytes().to_vec(), "r.urdf")
        };
        let mut bytes = base;
        for _ in 0..(1 + next() % 6) {
            let i = (next() as usize) % bytes.len().max(1);
            match next() % 3 {
                0 => bytes[i] = (next() % 256) as u8,
                1 => {
                    bytes.remove(i);
                }
                _ => bytes.insert(i, b"[]=\"<>/,.0e9"[(next() % 12) as usize]),
            }
        }
        let p = dir.join(name);
        std::fs::write(&p, &bytes).unwrap();
        let ps = p.to_str().unwrap();
        let out = if case % 2 == 0 {
            vsa(&[
                "stiffness",
                "--urdf",
                &fixture("robots/lwr4.urdf"),
                "--tip",
                "lwr_flange",
                "--q",
                "0.3,0.8,-0.4,-1.3,0.5,0.9,-0.2",
                "--task",
                ps,
                "--json",
            ])
        } else {
            vsa(&[
                "fk", "--urdf", ps, "--tip", "tip", "--q", "0.3,0.2", "--json",
            ])
        };
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "case {case}: {err}");
        assert!(
            matches!(out.status.code(), Some(0) | Some(2)),
            "case {case}: exit {:?}: {err}",
            out.status.code()
        );
        if out.status.code() == Some(2) {
            assert!(out.stdout.is_empty());
        }
    }
}
