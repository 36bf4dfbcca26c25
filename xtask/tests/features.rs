//! On the host platform (`cargo tree`'s default), `cargo build -p vsa-cli` (the `vsa` binary of the Python
//! tests) and `maturin develop` (the Python package, `-p vsa-py`) enable the same features of every
//! dependency as `cargo test --workspace`, so that on a fresh machine they reuse the crates the test build
//! compiled (crates/vsa-workspace-hack asks for the union).
//! When this fails, add the named features to crates/vsa-workspace-hack/Cargo.toml.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::{BTreeMap, BTreeSet};

/// Each package of a `cargo tree` (one resolve, so one feature set per package) with its features.
fn tree(args: &[&str]) -> BTreeMap<String, BTreeSet<String>> {
    let mut all = vec![
        "tree",
        "--locked",
        "--offline",
        "--prefix",
        "none",
        "-f",
        "{p}|{f}",
    ];
    all.extend_from_slice(args);
    let stdout = crate::cargo::cargo_stdout(&all);
    let mut packages = BTreeMap::new();
    for line in String::from_utf8(stdout).unwrap().lines() {
        let line = line.replace(" (*)", "");
        if let Some((package, features)) = line.trim().split_once('|') {
            let set = features
                .split(',')
                .filter(|f| !f.is_empty())
                .map(str::to_string)
                .collect();
            packages.insert(package.trim().to_string(), set);
        }
    }
    packages
}

#[test]
fn the_binary_and_the_python_package_use_the_test_builds_dependency_features() {
    let tests = tree(&["--workspace", "-e", "normal,build,dev"]);
    assert!(tests.keys().any(|p| p.starts_with("faer ")), "{tests:?}");
    let mut differences = Vec::new();
    for member in ["vsa-cli", "vsa-py"] {
        for (package, features) in tree(&["-p", member, "-e", "normal,build"]) {
            if let Some(unified) = tests.get(&package).filter(|u| **u != features) {
                differences.push(format!(
                    "{member}: {package} lacks {:?}, adds {:?}",
                    unified.difference(&features).collect::<Vec<_>>(),
                    features.difference(unified).collect::<Vec<_>>()
                ));
            }
        }
    }
    assert!(differences.is_empty(), "{differences:#?}");
}
