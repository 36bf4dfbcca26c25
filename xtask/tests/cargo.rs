//! What the tests that ask cargo about the workspace share: cargo run from the workspace root.

/// The standard output of `cargo <args>` run from the workspace root; fails the test, with cargo's message,
/// when cargo fails.
pub fn cargo_stdout(args: &[&str]) -> Vec<u8> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let out = std::process::Command::new(cargo)
        .current_dir(root)
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "cargo {args:?}: {stderr}");
    out.stdout
}
