//! `cargo xtask reproduce --quick` end to end: every listed file exists and is non-empty, every PNG decodes,
//! the report has Table I with both rows, and `--check` fails when an expected value is moved beyond its
//! tolerance.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::PathBuf;
use std::process::Command;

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
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## Table I"));
    assert!(report.contains("| 7 DoF | paper (Table I) |"));
    assert!(report.contains("| 10 DoF | paper (Table I) |"));
    assert!(report.contains("| 7 DoF | ours (analytic, screened) |"));
    assert!(report.contains("| 10 DoF | ours (analytic, screened) |"));
    assert!(report.contains("four conclusions"));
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
