//! The integration tests of `xtask` in one binary (one link): each file of `tests/` is a module.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod figures;

mod alias;
mod cargo;
mod features;
mod msrv;
mod reproduce;

/// Every `tests/*.rs` file is a module of this binary: Cargo builds `tests/main.rs` only (`autotests = false`),
/// so a file left out would never run.
#[test]
fn every_test_file_is_a_module() {
    let main = include_str!("main.rs");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "rs") {
            let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
            assert!(
                stem == "main" || main.contains(&format!("\nmod {stem};")),
                "tests/{stem}.rs is not a module of tests/main.rs"
            );
        }
    }
}
