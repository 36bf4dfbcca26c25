//! Shared by the test binary of every crate (`#[path]` from its `tests/main.rs`): Cargo builds `tests/main.rs`
//! only (`autotests = false`), so a test file left out of it would never run.

/// Every `tests/*.rs` file of the crate being tested is a module of its `tests/main.rs`.
#[test]
fn every_test_file_is_a_module() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let main = std::fs::read_to_string(dir.join("main.rs")).unwrap();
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
