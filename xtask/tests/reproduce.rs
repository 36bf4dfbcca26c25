//! `cargo xtask reproduce --quick` end to end: every listed file exists and is non-empty, every PNG decodes,
//! every figure passes the checker of `figures` (axis labels with units, no data in a legend, file sizes),
//! the report has Table I with both rows, and `--check` fails when an expected value is moved beyond its
//! tolerance.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::PathBuf;
use std::process::Command;

use crate::figures;

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("xtask-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn xtask() -> Command {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
}

#[test]
fn quick_reproduction_writes_every_file_and_table_one() {
    let out = temp("quick");
    let o = xtask()
        .args(["reproduce", "--quick", "--check", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "reproduce failed: {}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let list = std::fs::read_to_string(out.join("files.txt")).unwrap();
    let files: Vec<&str> = list.lines().filter(|l| !l.is_empty()).collect();
    for expected in [
        "report.md",
        "fig1.png",
        "fig1.svg",
        "fig2.png",
        "fig3.png",
        "fig3.svg",
        "fig4.png",
        "fig5.png",
        "fig6.png",
        "fig7.png",
        "fig8.png",
        "fig9_atlas_7dof.png",
        "fig9_atlas_10dof.png",
        "table1.csv",
        "methods.csv",
        "fig6.csv",
        "table1_rows.json",
    ] {
        assert!(
            files.contains(&expected),
            "{expected} is not listed in files.txt"
        );
    }
    let mut pngs = 0;
    for f in &files {
        let p = out.join(f);
        let meta = std::fs::metadata(&p).unwrap_or_else(|_| panic!("{f} missing"));
        assert!(meta.len() > 0, "{f} is empty");
        if f.ends_with(".png") {
            let decoder = png::Decoder::new(std::fs::File::open(&p).unwrap());
            let mut reader = decoder.read_info().unwrap_or_else(|e| panic!("{f}: {e}"));
            let mut buf = vec![0; reader.output_buffer_size()];
            let info = reader
                .next_frame(&mut buf)
                .unwrap_or_else(|e| panic!("{f}: {e}"));
            assert!(
                info.width >= 400 && info.height >= 300,
                "{f}: {}x{}",
                info.width,
                info.height
            );
            // Not a blank image: some pixels differ from white.
            assert!(buf.iter().any(|&b| b < 200), "{f} is blank");
            pngs += 1;
        }
        if f.ends_with(".svg") {
            let text = std::fs::read_to_string(&p).unwrap();
            assert!(text.contains("<svg"), "{f} is not SVG");
        }
    }
    assert!(pngs >= 10, "only {pngs} PNGs");
    let mut problems = Vec::new();
    for f in files
        .iter()
        .filter(|f| f.ends_with(".svg") || f.ends_with(".png"))
    {
        problems.extend(figures::size_problems(&out.join(f)));
        if f.ends_with(".svg") {
            problems.extend(figures::svg_problems(&out.join(f)));
        }
    }
    assert!(
        problems.is_empty(),
        "figure problems:\n{}",
        problems.join("\n")
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## Table I"));
    assert!(report.contains("| 7 DoF | paper (Table I) |"));
    assert!(report.contains("| 10 DoF | paper (Table I) |"));
    assert!(report.contains("| 7 DoF | ours (analytic, screened) |"));
    assert!(report.contains("| 10 DoF | ours (analytic, screened) |"));
    assert!(report.contains("four conclusions"));
    assert!(report.contains("## Which scenario gives Table I?"));
    table1_rows_recompute_from_the_urdf(&out);
}

/// Every row of `table1_rows.json` recomputed from its URDF, posture and joint stiffness through the
/// library alone: the obtained stiffness (eq. 4) and the error vector (eq. 11).
fn table1_rows_recompute_from_the_urdf(out: &std::path::Path) {
    use vsa_kinematics::{Chain, JacobianFrame, TaskSpace, compute_jacobian};
    use vsa_stiffness::{CartesianStiffness, cartesian_stiffness, error_vector};
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(out.join("table1_rows.json")).unwrap();
    let rows: Vec<serde_json::Value> = serde_json::from_str(&text).unwrap();
    assert_eq!(rows.len(), 4, "two systems x two methods");
    let matrix = |v: &serde_json::Value| {
        let r: Vec<Vec<f64>> = serde_json::from_value(v.clone()).unwrap();
        nalgebra::DMatrix::from_fn(6, 6, |i, j| r[i][j])
    };
    for row in &rows {
        let robot = root.join(row["robot"].as_str().unwrap());
        let base = row["base"].as_str();
        let chain = Chain::from_urdf_file(&robot, base, row["tip"].as_str().unwrap()).unwrap();
        let q: Vec<f64> = serde_json::from_value(row["q"].clone()).unwrap();
        let k: Vec<f64> = serde_json::from_value(row["k"].clone()).unwrap();
        let frame = match row["frame"].as_str().unwrap() {
            "tool" => JacobianFrame::Tool,
            "world" => JacobianFrame::WorldAligned,
            other => panic!("frame {other}"),
        };
        let mut data = chain.new_data();
        let j =
            TaskSpace::SPATIAL.jacobian(compute_jacobian(&chain, &mut data, &q, frame).unwrap());
        let obtained = cartesian_stiffness(&j, &k).unwrap();
        let listed = matrix(&row["obtained_stiffness"]);
        let scale = listed.abs().max();
        assert!(
            (obtained.matrix() - &listed).abs().max() <= 1e-9 * scale,
            "{}: obtained stiffness differs",
            row["system"]
        );
        let desired = CartesianStiffness::new(matrix(&row["desired_stiffness"])).unwrap();
        let e = error_vector(&desired, &obtained).unwrap();
        let errs = &row["errors"];
        let near = |a: f64, key: &str| {
            let b = errs[key].as_f64().unwrap();
            assert!(
                (a - b).abs() <= 1e-7 * b.abs().max(1.0),
                "{key}: {a} vs {b}"
            );
        };
        near(e.rel_t, "rel_t");
        near(e.rel_r, "rel_r");
        near(e.coupling, "coupling");
        for (a, key) in [
            (e.axis_t.angle_deg, "axis_t_deg"),
            (e.axis_r.angle_deg, "axis_r_deg"),
        ] {
            match a {
                Some(a) => near(a, key),
                None => assert!(errs[key].is_null(), "{key} should be undefined"),
            }
        }
    }
}

#[test]
fn check_fails_when_an_expected_value_moves_beyond_its_tolerance() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let exp = temp("expected");
    for f in std::fs::read_dir(root.join("fixtures/expected")).unwrap() {
        let f = f.unwrap().path();
        std::fs::copy(&f, exp.join(f.file_name().unwrap())).unwrap();
    }
    let run = |exp: &PathBuf| {
        xtask()
            .args(["reproduce", "--quick", "--only", "dof", "--check", "--out"])
            .arg(temp("check-out"))
            .arg("--expected")
            .arg(exp)
            .output()
            .unwrap()
    };
    assert!(
        run(&exp).status.success(),
        "unchanged expectations must pass"
    );
    // Move the expected local rank of the 7-DoF arm from 8 to 9 (tolerance 0).
    let path = exp.join("dof.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let edited = text.replace(
        "{\"name\": \"lwr4.local_rank\", \"value\": 8,",
        "{\"name\": \"lwr4.local_rank\", \"value\": 9,",
    );
    assert_ne!(text, edited, "the edit did not apply");
    std::fs::write(&path, edited).unwrap();
    let o = run(&exp);
    assert!(
        !o.status.success(),
        "a moved expectation must fail the check"
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("lwr4.local_rank"));
}

#[test]
fn the_figure_checker_finds_data_in_a_legend_and_a_label_without_unit() {
    let dir = temp("checker");
    let good = r##"<svg xmlns="http://www.w3.org/2000/svg">
<text x="1" y="1">x displacement (mm)</text>
<text x="1" y="1" transform="rotate(270, 1, 1)">y displacement (mm)</text>
<polyline fill="none" stroke="#1F77B4" points="10,10 50,50 90,90"/>
<rect x="20" y="200" width="100" height="40" fill="none" stroke="#404040"/>
<polyline fill="none" stroke="#1F77B4" points="30,220 60,220"/>
</svg>"##;
    let path = dir.join("good.svg");
    std::fs::write(&path, good).unwrap();
    assert_eq!(figures::svg_problems(&path), Vec::<String>::new());
    let over = good.replace("90,90", "90,90 50,230");
    std::fs::write(&path, over).unwrap();
    let p = figures::svg_problems(&path);
    assert!(p.iter().any(|m| m.contains("legend")), "{p:?}");
    let unitless = good.replace("y displacement (mm)", "y displacement");
    std::fs::write(&path, unitless).unwrap();
    let p = figures::svg_problems(&path);
    assert!(p.iter().any(|m| m.contains("no unit")), "{p:?}");
    let big = dir.join("big.png");
    std::fs::write(&big, vec![0u8; 1 << 20]).unwrap();
    assert_eq!(figures::size_problems(&big).len(), 1);
}
