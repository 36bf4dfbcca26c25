//! `vsa atlas` and `vsa place` end to end: the table, determinism for any thread count, shards that
//! concatenate to the whole, bad input (exit 2, a message, no file left behind).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};

use crate::common::{fixture, vsa};

/// A fresh directory for one test's files.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vsa-atlas-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ok(args: &[&str]) -> String {
    let out = vsa(args);
    assert!(
        out.status.success(),
        "vsa {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn bad(args: &[&str], needle: &str) {
    let out = vsa(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "vsa {args:?}: {err}");
    assert!(out.stdout.is_empty(), "vsa {args:?} wrote to stdout");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        err.contains(needle),
        "vsa {args:?}: '{err}' does not mention '{needle}'"
    );
}

fn atlas_args<'a>(urdf: &'a str, task: &'a str, out: &'a str) -> Vec<&'a str> {
    vec![
        "atlas",
        "--urdf",
        urdf,
        "--tip",
        "lwr_flange",
        "--task",
        task,
        "--representatives",
        "3",
        "--out",
        out,
    ]
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

#[test]
fn atlas_writes_one_row_per_point_the_same_for_any_thread_count() {
    let dir = scratch("rows");
    let (urdf, task) = (
        fixture("robots/lwr4.urdf"),
        fixture("tasks/lwr4_paper_like.toml"),
    );
    let (one, two) = (dir.join("one.csv"), dir.join("two.csv"));
    let grid = "0.35:0.55:2,0.0:0.2:2,0.55";
    let mut a = atlas_args(&urdf, &task, one.to_str().unwrap());
    a.extend(["--grid", grid, "--threads", "1", "--json"]);
    let doc: serde_json::Value = serde_json::from_str(&ok(&a)).unwrap();
    assert_eq!(doc["shard"]["points"], 4);
    assert_eq!(doc["representatives"], 3);
    assert!(doc["reachable"].as_u64().unwrap() >= 1);
    let mut b = atlas_args(&urdf, &task, two.to_str().unwrap());
    b.extend(["--grid", grid, "--threads", "2"]);
    let text = ok(&b);
    assert!(text.contains("points reachable"), "{text}");
    let table = read(&one);
    assert_eq!(table, read(&two));
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines.len(), 5);
    assert!(
        lines[0].starts_with("index,x,y,z,roll_deg,pitch_deg,yaw_deg,reachable,relative_objective")
    );
    assert!(lines[0].ends_with(",k_lwr_joint_7"));
    let cols = lines[0].split(',').count();
    assert!(lines.iter().all(|l| l.split(',').count() == cols));
    assert!(lines[2].starts_with("1,0.55,0,0.55,"), "{}", lines[2]);
    // Another seed: another table.
    let three = dir.join("three.csv");
    let mut c = atlas_args(&urdf, &task, three.to_str().unwrap());
    c.extend(["--grid", grid, "--seed", "7"]);
    ok(&c);
    assert_ne!(read(&three), table);
}

#[test]
fn shards_concatenate_to_the_whole_atlas() {
    let dir = scratch("shards");
    let (urdf, task) = (
        fixture("robots/lwr4.urdf"),
        fixture("tasks/lwr4_paper_like.toml"),
    );
    let grid = "0.35:0.55:3,0.0:0.2:2,0.55";
    let whole = dir.join("whole.csv");
    let mut a = atlas_args(&urdf, &task, whole.to_str().unwrap());
    a.extend(["--grid", grid, "--block", "2"]);
    ok(&a);
    let mut joined = String::new();
    for i in 1..=3 {
        let part = dir.join(format!("part{i}.csv"));
        let shard = format!("{i}/3");
        let mut s = atlas_args(&urdf, &task, part.to_str().unwrap());
        s.extend(["--grid", grid, "--block", "2", "--shard", &shard]);
        ok(&s);
        joined.push_str(&read(&part));
    }
    assert_eq!(joined, read(&whole));
    // Blocks of one point: no continuation, a different table.
    let single = dir.join("single.csv");
    let mut b = atlas_args(&urdf, &task, single.to_str().unwrap());
    b.extend(["--grid", grid, "--block", "1"]);
    ok(&b);
    assert_ne!(read(&single), read(&whole));
    // More shards than blocks: the extra shards are empty tables, not failures.
    let empty = dir.join("empty.csv");
    let mut e = atlas_args(&urdf, &task, empty.to_str().unwrap());
    e.extend(["--grid", grid, "--shard", "2/2"]);
    let out = ok(&e);
    assert!(out.contains("0 of 0 points"), "{out}");
    assert_eq!(read(&empty), "");
}

#[test]
fn atlas_reads_positions_with_orientations() {
    let dir = scratch("positions");
    let (urdf, task) = (
        fixture("robots/lwr4.urdf"),
        fixture("tasks/lwr4_paper_like.toml"),
    );
    let csv = dir.join("p.csv");
    std::fs::write(
        &csv,
        "x,y,z,roll_deg,pitch_deg,yaw_deg\n0.45,0.1,0.55,180,0,0\n0.45,0.1,0.55,180,0,40\n",
    )
    .unwrap();
    let out = dir.join("a.csv");
    let mut a = atlas_args(&urdf, &task, out.to_str().unwrap());
    a.extend(["--positions", csv.to_str().unwrap()]);
    ok(&a);
    let t = read(&out);
    let rows: Vec<&str> = t.lines().skip(1).collect();
    assert_eq!(rows.len(), 2);
    assert_eq!(
        rows[1]
            .split(',')
            .nth(6)
            .unwrap()
            .parse::<f64>()
            .unwrap()
            .round(),
        40.0
    );
}

#[test]
fn atlas_bad_input_exits_2_and_leaves_no_file() {
    let dir = scratch("bad");
    let (urdf, task) = (
        fixture("robots/lwr4.urdf"),
        fixture("tasks/lwr4_paper_like.toml"),
    );
    let out = dir.join("never.csv");
    let o = out.to_str().unwrap();
    let with = |extra: &[&str], needle: &str| {
        let mut a = atlas_args(&urdf, &task, o);
        a.extend(extra);
        bad(&a, needle);
        assert!(!out.exists(), "{extra:?} left {o}");
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert!(left.len() <= 3, "partial files left: {left:?}");
    };
    with(&["--grid", "0:1:0,0:1:2,0.5"], "nx = 0");
    with(&["--grid", "0:1:2,0:1:2"], "three axes");
    with(
        &["--grid", "0:1:2,0:1:2,0.5", "--shard", "3/2"],
        "shard 3 of 2",
    );
    with(
        &["--grid", "0:1:2,0:1:2,0.5", "--shard", "0/2"],
        "does not exist",
    );
    // `atlas_args` gives `--representatives 3`: these replace it.
    let representatives = |n: &str, needle: &str| {
        let mut a = atlas_args(&urdf, &task, o);
        let at = a.iter().position(|x| *x == "--representatives").unwrap();
        a[at + 1] = n;
        a.extend(["--grid", "0:1:2,0:1:2,0.5"]);
        bad(&a, needle);
        assert!(!out.exists());
    };
    representatives("0", "--representatives must be at least 1");
    representatives("2000000", "representatives = 2000000: more than 1000000");
    let nan = dir.join("nan.csv");
    std::fs::write(&nan, "x,y,z\n0.4,0.1,0.5\n0.4,NaN,0.5\n").unwrap();
    with(&["--positions", nan.to_str().unwrap()], "nan.csv:3");
    let row = dir.join("row.csv");
    std::fs::write(&row, "0.4,0.1,0.5\n\n0.4,0.1\n").unwrap();
    with(&["--positions", row.to_str().unwrap()], "row.csv:3");
    let empty = dir.join("empty.csv");
    std::fs::write(&empty, "x,y,z\n").unwrap();
    with(&["--positions", empty.to_str().unwrap()], "no positions");
    let xlsx = format!("{o}.xlsx");
    let mut x = atlas_args(&urdf, &task, &xlsx);
    x.extend(["--grid", "0:1:2,0:1:2,0.5"]);
    bad(&x, "unknown table format");
}

pub(crate) const WAYPOINTS: &str = r#"
[stiffness]
frame = "tool"
axes_rpy_deg = [0.0, 0.0, 30.0]
translational = [500.0, 1500.0, 3000.0]
rotational = [20.0, 60.0, 150.0]

[joints]
k_min = 10.0
k_max = 10000.0

[[waypoint]]
position = [1.45, 0.1, 0.55]
rotation_rpy_deg = [180.0, 0.0, 0.0]

[[waypoint]]
position = [1.40, -0.1, 0.60]
rotation_rpy_deg = [180.0, 0.0, 20.0]
"#;

#[test]
fn place_finds_the_placement_with_the_best_worst_waypoint() {
    let dir = scratch("place");
    let urdf = fixture("robots/lwr4.urdf");
    let wp = dir.join("w.toml");
    std::fs::write(&wp, WAYPOINTS).unwrap();
    let csv = dir.join("place.csv");
    let out = ok(&[
        "place",
        "--urdf",
        &urdf,
        "--tip",
        "lwr_flange",
        "--tasks",
        wp.to_str().unwrap(),
        "--region",
        "0.9:1.1:2,0,-10:10:2",
        "--representatives",
        "3",
        "--out",
        csv.to_str().unwrap(),
        "--json",
    ]);
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    let cands = doc["candidates"].as_array().unwrap();
    assert_eq!(cands.len(), 4);
    let worst = doc["best"]["worst"].as_f64().unwrap();
    for c in cands {
        if let Some(w) = c["worst"].as_f64() {
            assert!(worst <= w);
        }
    }
    assert_eq!(doc["waypoints"].as_array().unwrap().len(), 2);
    assert_eq!(read(&csv).lines().count(), 5);
    let text = ok(&[
        "place",
        "--urdf",
        &urdf,
        "--tip",
        "lwr_flange",
        "--tasks",
        wp.to_str().unwrap(),
        "--region",
        "0.9:1.1:2,0,-10:10:2",
        "--representatives",
        "3",
    ]);
    assert!(text.contains("best of 4 placements"), "{text}");
}

#[test]
fn place_bad_input_exits_2() {
    let dir = scratch("place-bad");
    let urdf = fixture("robots/lwr4.urdf");
    let wp = dir.join("w.toml");
    std::fs::write(&wp, WAYPOINTS).unwrap();
    let w = wp.to_str().unwrap();
    let csv = dir.join("never.csv");
    let c = csv.to_str().unwrap();
    let args = |region: &'static str| {
        vec![
            "place",
            "--urdf",
            &urdf,
            "--tip",
            "lwr_flange",
            "--tasks",
            w,
            "--region",
            region,
            "--representatives",
            "2",
            "--out",
            c,
        ]
    };
    bad(&args("20:21:2,0"), "no placement reaches every waypoint");
    assert!(!csv.exists());
    bad(&args("0:1:0,0"), "nx = 0");
    bad(&args("0:1:2,0,nan"), "not finite");
    bad(
        &args("0.9:1.1:100000,-0.2:0.2:100000,0:1:100000"),
        "region: 1000000000000000 points is more than 10000000",
    );
    // A table file name that is not .csv is refused, as by vsa atlas.
    let mut json = args("0,0");
    let json_out = dir.join("p.json");
    let at = json.iter().position(|a| *a == c).unwrap();
    json[at] = json_out.to_str().unwrap();
    bad(&json, "unknown table format '.json'");
    assert!(!json_out.exists());
    let mut many = args("0,0");
    let at = many.iter().position(|a| *a == "2").unwrap();
    many[at] = "2000000";
    bad(&many, "representatives = 2000000: more than 1000000");
    let none = dir.join("none.toml");
    std::fs::write(
        &none,
        "[stiffness]\ntranslational = [1.0, 2.0, 3.0]\nrotational = [1.0, 2.0, 3.0]\n",
    )
    .unwrap();
    bad(
        &[
            "place",
            "--urdf",
            &urdf,
            "--tip",
            "lwr_flange",
            "--tasks",
            none.to_str().unwrap(),
            "--region",
            "0,0",
        ],
        "no waypoint",
    );
}
