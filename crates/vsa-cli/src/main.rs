//! # vsa (planned)
//!
//! The `vsa` command answers "what stiffness can this arm give me here?" for a user's own URDF: `fk`,
//! `stiffness`, `optimize`, `analyze`, `finger` and `batch` subcommands with readable tables and stable JSON
//! (see the CLI issue, 7). Until those land the binary only reports that it has no subcommands yet.

fn main() -> std::process::ExitCode {
    eprintln!(
        "vsa {}: no subcommands are implemented yet (planned: fk, stiffness, optimize, analyze, finger, batch)",
        env!("CARGO_PKG_VERSION")
    );
    std::process::ExitCode::from(2)
}
