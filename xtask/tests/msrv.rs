//! The workspace's `rust-version` is true: no dependency in `Cargo.lock` needs a newer Rust. (A CI step with
//! the old toolchain itself is not available here; clippy's `incompatible_msrv` lint, part of `-D warnings`,
//! checks the standard-library APIs our own code uses against the same number.)
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

/// `major.minor.patch` as numbers (a missing patch is 0: "1.89" is "1.89.0").
fn version(v: &str) -> [u64; 3] {
    let mut out = [0; 3];
    for (slot, part) in out.iter_mut().zip(v.split(['.', '-'])) {
        *slot = part.parse().unwrap_or(0);
    }
    out
}

#[test]
fn no_locked_dependency_needs_a_newer_rust_than_the_declared_one() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let out = std::process::Command::new(cargo)
        .current_dir(root)
        .args(["metadata", "--format-version", "1", "--locked", "--offline"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let members: Vec<&str> = meta["workspace_members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap())
        .collect();
    let packages = meta["packages"].as_array().unwrap();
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
