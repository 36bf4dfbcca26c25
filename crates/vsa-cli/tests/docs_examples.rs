//! Every example in docs/CLI.md (a code block that starts with `$ vsa ...`) prints what the document shows.
//! Timings (`in 0.009 s`, `"elapsed_s": ...`) are compared as placeholders, and a line `...` in a block stands
//! for output left out (the lines before it must start the output, those after it end it). After a deliberate change of
//! output, `VSA_BLESS_DOCS=1 cargo test -p vsa-cli --test main docs_examples` rewrites the blocks.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// One example: the byte range of its output in the document, the command line and the documented output.
struct Example {
    output_range: std::ops::Range<usize>,
    command: String,
    output: String,
}

fn examples(doc: &str) -> Vec<Example> {
    let mut found = Vec::new();
    let mut at = 0;
    while let Some(start) = doc[at..].find("```\n$ vsa ") {
        let cmd_start = at + start + 4;
        let cmd_end = cmd_start + doc[cmd_start..].find('\n').unwrap();
        let out_start = cmd_end + 1;
        let out_end = out_start + doc[out_start..].find("```").unwrap();
        found.push(Example {
            output_range: out_start..out_end,
            command: doc[cmd_start + 2..cmd_end].to_string(),
            output: doc[out_start..out_end].to_string(),
        });
        at = out_end + 3;
    }
    found
}

/// Output with timings replaced, so that examples compare across machines.
fn normalised(text: &str) -> String {
    text.lines()
        .map(|l| {
            if let Some(i) = l.find("\"elapsed_s\": ") {
                format!("{}\"elapsed_s\": T", &l[..i])
            } else if let (Some(i), Some(j)) = (l.find(" in "), l.find(" s,")) {
                if i < j && l[i + 4..j].parse::<f64>().is_ok() {
                    format!("{} in T{}", &l[..i], &l[j..])
                } else {
                    l.to_string()
                }
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Whether `actual` is what `documented` shows (with `...` eliding lines), after [`normalised`].
fn matches(documented: &str, actual: &str) -> bool {
    let doc = normalised(documented);
    let act = normalised(actual);
    let doc: Vec<&str> = doc.trim_end().lines().collect();
    let act: Vec<&str> = act.trim_end().lines().collect();
    match doc.iter().position(|l| *l == "...") {
        None => doc == act,
        Some(i) => {
            let (head, tail) = (&doc[..i], &doc[i + 1..]);
            act.len() >= head.len() + tail.len() && act.starts_with(head) && act.ends_with(tail)
        }
    }
}

/// The text to write for `actual`, keeping the document's elision (as many lines before and after `...`).
fn blessed_output(documented: &str, actual: &str) -> String {
    let doc: Vec<&str> = documented.trim_end().lines().collect();
    let act: Vec<&str> = actual.trim_end().lines().collect();
    match doc.iter().position(|l| *l == "...") {
        Some(i) if act.len() > doc.len() => {
            let tail = doc.len() - i - 1;
            let mut lines = act[..i].to_vec();
            lines.push("...");
            lines.extend_from_slice(&act[act.len() - tail..]);
            lines.join("\n") + "\n"
        }
        _ => actual.to_string(),
    }
}

fn run(command: &str) -> String {
    let args: Vec<&str> = command.split_whitespace().skip(1).collect();
    let out = assert_cmd::Command::cargo_bin("vsa")
        .unwrap()
        .current_dir(root())
        .args(&args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "docs/CLI.md example `{command}` failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn every_example_in_the_cli_document_prints_what_it_shows() {
    let path = root().join("docs/CLI.md");
    let doc = std::fs::read_to_string(&path).unwrap();
    let found = examples(&doc);
    assert!(found.len() >= 5, "only {} examples found", found.len());
    let bless = std::env::var_os("VSA_BLESS_DOCS").is_some();
    let mut blessed = doc.clone();
    let mut stale = Vec::new();
    for ex in found.iter().rev() {
        let actual = run(&ex.command);
        if !matches(&ex.output, &actual) {
            stale.push(ex.command.clone());
            blessed.replace_range(
                ex.output_range.clone(),
                &blessed_output(&ex.output, &actual),
            );
        }
    }
    if bless {
        std::fs::write(&path, blessed).unwrap();
    } else {
        assert!(
            stale.is_empty(),
            "docs/CLI.md examples print something else now: {stale:?} (rerun with VSA_BLESS_DOCS=1 after checking the change)"
        );
    }
}
