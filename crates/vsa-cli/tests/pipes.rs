//! Output into a pipe whose reader goes away (`vsa ... | head -1`): a quiet stop, not a panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::io::{BufRead, BufReader, Write};
use std::process::Stdio;

use crate::common::fixture;

/// A command that prints with the standard library's `println!` (`vsa info`), into a pipe closed before it
/// writes: status 0, nothing on stderr (the panic hook of `main.rs`).
#[test]
fn a_closed_pipe_stops_a_printing_command_quietly() {
    let urdf = fixture("robots/humanoid13.urdf");
    for _ in 0..3 {
        let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("vsa"))
            .args(["info", "--urdf", &urdf])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.is_empty(), "{err}");
        assert_eq!(out.status.code(), Some(0), "{err}");
    }
}

/// More output than a pipe holds, and the reader closes after one line: `vsa` stops with status 0 and says
/// nothing on stderr.
#[test]
fn a_reader_that_goes_away_stops_vsa_quietly() {
    let urdf = fixture("robots/lwr4.urdf");
    let line = format!(
        r#"{{"command": "fk", "urdf": "{urdf}", "tip": "lwr_flange", "q": [0, 0.3, 0, -0.5, 0, 1, 0]}}"#
    );
    let input: String = (0..4000).map(|_| format!("{line}\n")).collect();
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("vsa"))
        .args(["batch", "--threads", "1"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || {
        // The writer may see the pipe close too once vsa has stopped.
        let _ = stdin.write_all(input.as_bytes());
    });
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.contains("\"ok\":true"), "{first}");
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked") && err.is_empty(), "{err}");
    assert_eq!(out.status.code(), Some(0), "{err}");
}
