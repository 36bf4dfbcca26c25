//! No front end reads another layer's message text: the libraries pass typed values (error variants with
//! fields, `Input`, note kinds) and each front end renders them. This test reads the sources of the front
//! ends (the CLI, the Python package, xtask) outside their tests and refuses text matching on messages:
//! `.to_string()` followed by a text search or rewrite, or a text search on a value named like a message.
//! The few places that must read text of code that is not ours are listed in [`ALLOWED`] with the reason.

use std::path::{Path, PathBuf};

/// Text searches, and rewrites of a text (not of a character: `replace('\n', " ")` puts a message on one
/// line).
const SEARCHES: [&str; 9] = [
    "contains(",
    "starts_with(",
    "ends_with(",
    "split_once(",
    "rsplit_once(",
    "find(",
    "strip_prefix(",
    "strip_suffix(",
    "replace(\"",
];

/// Names of values that hold a message.
const MESSAGE_NAMES: [&str; 7] = ["msg", "message", "note", "err", "e", "what", "reason"];

/// Places allowed to read message text: (file, the text of the line, why).
const ALLOWED: [(&str, &str, &str); 2] = [
    (
        "crates/vsa-cli/src/main.rs",
        "message.contains(\"Broken pipe\")",
        "the standard library's panic of print! on a closed pipe has no typed form",
    ),
    (
        "crates/vsa-cli/src/cmd/batch/line.rs",
        "e.to_string().replace(\" at line 1 column \", \" at column \")",
        "serde_json gives its message only with the position, which a batch record gives per line",
    ),
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Whether `line` searches or rewrites message text.
fn reads_message_text(line: &str) -> bool {
    SEARCHES.iter().any(|s| {
        line.contains(&format!("to_string().{s}"))
            || MESSAGE_NAMES.iter().any(|n| {
                line.match_indices(&format!("{n}.{s}")).any(|(i, _)| {
                    let before = line[..i].chars().next_back();
                    !before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '.')
                })
            })
    })
}

/// The lines of `text`, trimmed, with a method chain continued on the next lines (`message` then
/// `.split_once(..)`) joined to its first line: (line number from 1, text).
fn statements(text: &str) -> Vec<(usize, String)> {
    let mut out: Vec<(usize, String)> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let code = line.trim();
        match out.last_mut() {
            Some((_, last)) if code.starts_with('.') && !last.starts_with("//") => {
                last.push_str(code)
            }
            _ => out.push((n + 1, code.to_string())),
        }
    }
    out
}

/// The lines of the front ends' code (not their tests) that read message text: (file, line number, text).
fn findings() -> Vec<(String, usize, String)> {
    let mut files = Vec::new();
    for dir in ["crates/vsa-cli/src", "crates/vsa-py/src", "xtask/src"] {
        sources(&root().join(dir), &mut files);
    }
    let mut found = Vec::new();
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        let name = file.strip_prefix(root()).unwrap().display().to_string();
        let name = name.trim_start_matches("./").to_string();
        for (n, code) in statements(&text) {
            if code.starts_with("#[cfg(test)]") {
                break;
            }
            if !code.starts_with("//") && reads_message_text(&code) {
                found.push((name.clone(), n, code));
            }
        }
    }
    found
}

#[test]
fn no_front_end_reads_message_text() {
    let found = findings();
    let allowed = |(file, _, code): &(String, usize, String)| {
        ALLOWED
            .iter()
            .any(|(f, text, _)| file.ends_with(f) && code.contains(text))
    };
    let wrong: Vec<String> = found
        .iter()
        .filter(|f| !allowed(f))
        .map(|(file, n, code)| format!("{file}:{n}: {code}"))
        .collect();
    assert!(
        wrong.is_empty(),
        "front-end code that reads message text (pass a typed value instead):\n{}",
        wrong.join("\n")
    );
    // Every allowed place is still there (a fixed one leaves the list).
    for (file, text, why) in ALLOWED {
        assert!(
            found
                .iter()
                .any(|(f, _, c)| f.ends_with(file) && c.contains(text)),
            "{file}: `{text}` ({why}) is gone: remove it from ALLOWED"
        );
    }
}

/// The check finds what it is meant to find.
#[test]
fn the_check_sees_message_matching() {
    assert!(reads_message_text(
        "if e.to_string().contains(\"not drawn\") {"
    ));
    assert!(reads_message_text(
        "let said = |n: &str| note.contains(\"not drawn\");"
    ));
    assert!(reads_message_text("msg.split_once(\": \")"));
    let chained = statements("let what = message\n    .split_once(\": \")\n    .map(f);");
    assert_eq!(chained.len(), 1, "{chained:?}");
    assert!(reads_message_text(&chained[0].1));
    assert!(!reads_message_text("if COMMON_KEYS.contains(&key) {"));
    assert!(!reads_message_text(
        "row.chars().all(|c| \"|-: \".contains(c))"
    ));
    assert!(!reads_message_text("let time = e.elapsed();"));
}
