//! The workspace's `rust-version` is true: no dependency in `Cargo.lock` that a build on this machine compiles
//! needs a newer Rust. (A CI step with the old toolchain itself is not available here; clippy's
//! `incompatible_msrv` lint, part of `-D warnings`, checks the standard-library APIs our own code uses against
//! the same number.)
//!
//! The check reads `cargo metadata --offline` filtered to the host platform (`rustc -vV`): a build downloads
//! only the crates of its own platform, so an unfiltered `cargo metadata --offline` fails on a fresh cargo home
//! for want of Windows-only crates (`anstyle-wincon`, `windows-sys`) that no build here ever fetched.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

/// `major.minor.patch` as numbers (a missing patch is 0: "1.89" is "1.89.0").
fn version(v: &str) -> [u64; 3] {
    let mut out = [0; 3];
    for (slot, part) in out.iter_mut().zip(v.split(['.', '-'])) {
        *slot = part.parse().unwrap_or(0);
    }
    out
}

/// The host's target triple, as `rustc -vV` prints it (`host: x86_64-unknown-linux-gnu`).
fn host_triple() -> String {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = std::process::Command::new(rustc)
        .arg("-vV")
        .output()
        .unwrap();
    assert!(out.status.success(), "rustc -vV failed");
    let text = String::from_utf8(out.stdout).unwrap();
    text.lines()
        .find_map(|l| l.strip_prefix("host: "))
        .unwrap_or_else(|| panic!("no `host:` line in rustc -vV:\n{text}"))
        .trim()
        .to_string()
}

#[test]
fn no_locked_dependency_needs_a_newer_rust_than_the_declared_one() {
    let host = host_triple();
    let stdout = crate::cargo::cargo_stdout(&[
        "metadata",
        "--format-version",
        "1",
        "--locked",
        "--offline",
        "--filter-platform",
        &host,
    ]);
    let meta: serde_json::Value = serde_json::from_slice(&stdout).unwrap();
    let members: Vec<&str> = meta["workspace_members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap())
        .collect();
    let packages = meta["packages"].as_array().unwrap();
    // The filter keeps what a build here compiles (the libraries' dependencies are all there) and drops
    // what only another platform's build would fetch.
    let names: Vec<&str> = packages
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    for needed in [
        "faer", "nalgebra", "clap", "pyo3", "serde", "rayon", "plotters",
    ] {
        assert!(
            names.contains(&needed),
            "{needed} missing from the {host} packages"
        );
    }
    if !host.contains("windows") {
        assert!(
            !names.contains(&"anstyle-wincon"),
            "a Windows-only crate is in the {host} packages"
        );
    }
    let declared: Vec<String> = packages
        .iter()
        .filter(|p| members.contains(&p["id"].as_str().unwrap()))
        .map(|p| p["rust_version"].as_str().unwrap_or("none").to_string())
        .collect();
    assert!(
        declared.iter().all(|d| d == &declared[0]),
        "members disagree: {declared:?}"
    );
    let msrv = version(&declared[0]);
    let too_new: Vec<String> = packages
        .iter()
        .filter(|p| !members.contains(&p["id"].as_str().unwrap()))
        .filter_map(|p| {
            let rv = p["rust_version"].as_str()?;
            (version(rv) > msrv).then(|| format!("{} {} needs {rv}", p["name"], p["version"]))
        })
        .collect();
    assert!(
        too_new.is_empty(),
        "declared rust-version {} but {too_new:?}",
        declared[0]
    );
}
