//! The `vsa` command end to end: every subcommand, the JSON contract, and every class of bad input (exit 2,
//! one line on stderr, nothing on stdout, no panic).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;
use common::{fixture, json, vsa};

fn assert_bad_input(args: &[&str], needle: &str) {
    let out = vsa(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "vsa {args:?}: {err}");
    assert!(out.stdout.is_empty(), "vsa {args:?} wrote to stdout");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        err.to_lowercase().contains(&needle.to_lowercase()),
        "vsa {args:?}: '{err}' does not mention '{needle}'"
    );
}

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

fn write_temp(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("vsa-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn optimize_returns_a_posture_on_the_pose_consistent_with_fk_and_stiffness() {
    let urdf = fixture("robots/lwr4.urdf");
    let task = fixture("tasks/lwr4_paper_like.toml");
    let base = [
        "optimize",
        "--urdf",
        &urdf,
        "--tip",
        "lwr_flange",
        "--task",
        &task,
        "--representatives",
        "12",
        "--seed",
        "3",
    ];
    let out = json(&base);
    for key in [
        "q",
        "k",
        "objective",
        "errors",
        "pose_error",
        "stopped_because",
        "elapsed_s",
    ] {
        assert!(out.get(key).is_some(), "missing key {key}");
    }
    let q: Vec<f64> = serde_json::from_value(out["q"].clone()).unwrap();
    let k: Vec<f64> = serde_json::from_value(out["k"].clone()).unwrap();
    assert_eq!(q.len(), 7);
    assert!(k.iter().all(|&x| (10.0..=1e4).contains(&x)), "{k:?}");
    assert!(out["pose_error"]["position_m"].as_f64().unwrap() <= 1e-9);
    assert!(out["pose_error"]["rotation_rad"].as_f64().unwrap() <= 1e-9);
    for key in ["axis_t_deg", "axis_r_deg", "rel_t", "rel_r", "coupling"] {
        assert!(out["errors"].get(key).is_some(), "errors.{key}");
    }
    // The returned posture reaches the task's pose (position [0.45, 0.1, 0.55], tool z down).
    let qs: Vec<String> = q.iter().map(|x| format!("{x}")).collect();
    let qarg = format!("--q={}", qs.join(","));
    let fk = json(&["fk", "--urdf", &urdf, "--tip", "lwr_flange", &qarg]);
    let p: Vec<f64> = serde_json::from_value(fk["position"].clone()).unwrap();
    for (a, b) in p.iter().zip([0.45, 0.1, 0.55]) {
        assert!((a - b).abs() < 1e-9, "position {p:?}");
    }
    let r: Vec<Vec<f64>> = serde_json::from_value(fk["rotation"].clone()).unwrap();
    assert!((r[2][2] + 1.0).abs() < 1e-9, "tool z is not down: {r:?}");
    // The stiffness at that posture (global solve) is not better than what optimize reports.
    let st = json(&[
        "stiffness",
        "--urdf",
        &urdf,
        "--tip",
        "lwr_flange",
        &qarg,
        "--task",
        &task,
    ]);
    let (b_opt, b_st) = (
        out["objective"].as_f64().unwrap(),
        st["objective"].as_f64().unwrap(),
    );
    assert!(
        b_opt <= b_st * (1.0 + 1e-9) + 1e-9,
        "optimize {b_opt} vs stiffness {b_st}"
    );
    // Deterministic for any thread count; the paper's method runs too and is not better here.
    let mut one = base.to_vec();
    one.extend(["--threads", "1"]);
    let out1 = json(&one);
    assert_eq!(out1["q"], out["q"]);
    assert_eq!(out1["objective"], out["objective"]);
    let mut paper = base.to_vec();
    paper.extend(["--method", "paper"]);
    let outp = json(&paper);
    assert_eq!(outp["method"], "paper");
    assert!(outp["pose_error"]["position_m"].as_f64().unwrap() <= 1e-9);
    // Human-readable output.
    let text = vsa(&base);
    assert!(text.status.success());
    let s = String::from_utf8_lossy(&text.stdout);
    assert!(s.contains("objective") && s.contains("lwr_joint_7"), "{s}");
}

#[test]
fn optimize_bad_input_exits_2() {
    let urdf = fixture("robots/lwr4.urdf");
    let task = fixture("tasks/lwr4_paper_like.toml");
    let t = |extra: &[&str]| {
        let mut a = vec![
            "optimize",
            "--urdf",
            urdf.as_str(),
            "--tip",
            "lwr_flange",
            "--task",
        ];
        a.extend_from_slice(extra);
        a.into_iter().map(String::from).collect::<Vec<_>>()
    };
    let run = |args: Vec<String>, needle: &str| {
        let refs: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
        assert_bad_input(&refs, needle);
    };
    run(t(&[&task, "--representatives", "0"]), "representatives");
    run(t(&[&task, "--method", "newton"]), "'newton' for '--method");
    run(t(&[&task, "--threads", "0"]), "--threads");
    run(t(&[&task, "--q0", "0,0,0"]), "--q0 has 3 values");
    run(
        t(&[&task, "--q0=0,0,0,-2.5,0,0,nan"]),
        "not a finite number",
    );
    let text = std::fs::read_to_string(&task).unwrap();
    let far = write_temp(
        "far.toml",
        &text.replace("position = [0.45, 0.1, 0.55]", "position = [2.5, 0.0, 0.5]"),
    );
    run(t(&[&far]), "reaches the pose");
    let nopose = write_temp(
        "nopose.toml",
        &text
            .replace("[pose]", "")
            .replace("position = [0.45, 0.1, 0.55]", "")
            .replace("rotation_rpy_deg = [180.0, 0.0, 0.0]", ""),
    );
    run(t(&[&nopose]), "[pose] is missing");
    let badq = write_temp(
        "badquat.toml",
        &text.replace(
            "rotation_rpy_deg = [180.0, 0.0, 0.0]",
            "quaternion_wxyz = [1.0, 1.0, 0.0, 0.0]",
        ),
    );
    run(t(&[&badq]), "quaternion_wxyz");
    let planar = fixture("tasks/finger_planar.toml");
    let out = vsa(&t(&[&planar]).iter().map(|s| s.as_str()).collect::<Vec<_>>());
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn batch_keeps_order_reports_bad_lines_and_goes_on() {
    let urdf = fixture("robots/lwr4.urdf");
    let task = fixture("tasks/lwr4_paper_like.toml");
    let good_opt = serde_json::json!({"id": "opt", "urdf": urdf, "tip": "lwr_flange", "task": task,
        "representatives": 6});
    let good_fk = serde_json::json!({"id": 7, "command": "fk", "urdf": urdf, "tip": "lwr_flange",
        "q": [0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0], "frame": "tool"});
    let good_st = serde_json::json!({"id": "st", "command": "stiffness", "urdf": urdf, "tip": "lwr_flange",
        "q": [0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0], "task_toml": std::fs::read_to_string(&task).unwrap()});
    let bad_tip =
        serde_json::json!({"id": "bad", "command": "fk", "urdf": urdf, "tip": "nope", "q": [0.0]});
    let bad_key = serde_json::json!({"id": "key", "urdf": urdf, "tip": "lwr_flange", "task": task, "colour": 1});
    let input = format!("{good_opt}\n{{not json\n\n{good_fk}\n{bad_tip}\n{good_st}\n{bad_key}\n");
    let run = |input: &str, threads: &str| {
        assert_cmd::Command::cargo_bin("vsa")
            .unwrap()
            .args(["batch", "--threads", threads])
            .write_stdin(input.to_string())
            .output()
            .unwrap()
    };
    let out = run(&input, "2");
    assert_eq!(
        out.status.code(),
        Some(2),
        "a failed line makes the exit code 2"
    );
    let recs: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let lines: Vec<u64> = recs.iter().map(|r| r["line"].as_u64().unwrap()).collect();
    assert_eq!(
        lines,
        vec![1, 2, 4, 5, 6, 7],
        "input order, blank line skipped"
    );
    let oks: Vec<bool> = recs.iter().map(|r| r["ok"].as_bool().unwrap()).collect();
    assert_eq!(oks, vec![true, false, true, false, true, false]);
    assert_eq!(recs[0]["id"], "opt");
    assert!(
        recs[0]["result"]["pose_error"]["position_m"]
            .as_f64()
            .unwrap()
            <= 1e-9
    );
    assert_eq!(recs[2]["result"]["frame"], "tool");
    assert!(recs[3]["error"].as_str().unwrap().contains("nope"));
    assert!(recs[4]["result"]["objective"].as_f64().unwrap() > 0.0);
    assert!(recs[5]["error"].as_str().unwrap().contains("colour"));
    // The same records with one thread.
    let strip = |o: &std::process::Output| -> Vec<serde_json::Value> {
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .map(|l| {
                let mut v: serde_json::Value = serde_json::from_str(l).unwrap();
                if let Some(r) = v.get_mut("result").and_then(|r| r.as_object_mut()) {
                    r.remove("elapsed_s");
                }
                v
            })
            .collect()
    };
    let out1 = run(&input, "1");
    assert_eq!(
        strip(&out1),
        strip(&out),
        "identical records apart from the wall time"
    );
    // All good: exit 0.
    let ok = run(&format!("{good_fk}\n{good_st}\n"), "2");
    assert!(ok.status.success());
}
