//! The `cargo xtask` alias shows cargo's build output, so that a cold start (minutes of compilation) is
//! visible as a build and not as a silent hang.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::PathBuf;

#[test]
fn the_xtask_alias_does_not_hide_the_build() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join(".cargo/config.toml")).unwrap();
    let config: toml::Table = toml::from_str(&text).unwrap();
    let alias = config["alias"]["xtask"].as_str().unwrap();
    let words: Vec<&str> = alias.split_whitespace().collect();
    assert_eq!(words.first(), Some(&"run"), "{alias}");
    assert!(words.contains(&"--release"), "{alias}");
    for hiding in ["--quiet", "-q"] {
        assert!(
            !words.contains(&hiding),
            "the alias hides the build: {alias}"
        );
    }
}
