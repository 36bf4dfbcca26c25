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
    // Optimised: the reproduction's searches run in seconds only with optimisation.
    let profile = words
        .windows(2)
        .find(|w| w[0] == "--profile")
        .map(|w| w[1])
        .unwrap_or_else(|| panic!("the alias names no --profile: {alias}"));
    let profiles: toml::Table =
        toml::from_str(&std::fs::read_to_string(root.join("Cargo.toml")).unwrap()).unwrap();
    let chosen = &profiles["profile"][profile];
    assert_eq!(chosen["inherits"].as_str(), Some("release"), "{chosen}");
    for hiding in ["--quiet", "-q"] {
        assert!(
            !words.contains(&hiding),
            "the alias hides the build: {alias}"
        );
    }
}
