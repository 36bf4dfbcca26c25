//! What several commands share: reading a task file (its warnings and notes on stderr), the progress bar
//! over points and the files written whole.

use std::path::Path;

use vsa_io::{Task, TaskFile};
use vsa_kinematics::Chain;

use crate::error::{CliError, CliResult};

/// Reads a task file, prints its warnings on stderr and resolves it against the chain, printing on stderr
/// which task space was chosen when the file names none and the chain spans fewer than six directions.
pub fn task(path: &Path, chain: &Chain) -> CliResult<Task> {
    let file = TaskFile::load(path)?;
    for w in file.warnings() {
        eprintln!("vsa: warning: {w}");
    }
    let task = file.resolve(chain)?;
    if let Some(note) = &task.task_space_note {
        eprintln!("vsa: note: {note}");
    }
    Ok(task)
}

/// A progress bar with an ETA on stderr (only on a terminal).
pub struct Bar(pub indicatif::ProgressBar);

impl Bar {
    /// A bar over `len` points when stderr is a terminal.
    pub fn on_terminal(len: usize, what: &str) -> Option<Bar> {
        if !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            return None;
        }
        let pb = indicatif::ProgressBar::new(len as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{msg} {wide_bar} {pos}/{len} points, {per_sec}, ETA {eta}",
        ) {
            pb.set_style(style);
        }
        pb.set_message(what.to_string());
        Some(Bar(pb))
    }
}

impl vsa_atlas::Progress for Bar {
    fn advance(&self, points: usize) {
        self.0.inc(points as u64);
    }
}

/// Runs `f` with the bar of `bar` as its progress (or none), and clears the bar after.
pub fn with_bar<T>(bar: Option<Bar>, f: impl FnOnce(&dyn vsa_atlas::Progress) -> T) -> T {
    let out = match &bar {
        Some(b) => f(b),
        None => f(&()),
    };
    if let Some(b) = bar {
        b.0.finish_and_clear();
    }
    out
}

/// Writes `text` to `path` through a temporary file beside it, renamed at the end: an error never leaves a
/// partial file.
pub fn write_whole(path: &Path, text: &[u8]) -> CliResult<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.partial-{}", std::process::id()));
    let result = std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, path));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(CliError::Input(format!(
            "cannot write {}: {e}",
            path.display()
        )));
    }
    Ok(())
}

/// Errors for an `--out` whose extension is not a table format this build writes.
pub fn check_format(path: &Path) -> CliResult<()> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("csv") | None => Ok(()),
        Some(other) => Err(CliError::Input(format!(
            "--out {}: unknown table format '.{other}' (use .csv)",
            path.display()
        ))),
    }
}
