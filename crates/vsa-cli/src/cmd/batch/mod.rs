//! `vsa batch`: JSON lines of tasks on stdin, JSON lines of results on stdout, in input order.

use std::io::{BufRead, Write};
use std::path::PathBuf;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use vsa_io::names::{FkFrame, SearchMethodName};
use vsa_io::{
    FkDocument, LimitPolicy, OptimizeDocument, OptimizeRun, StiffnessDocument, StiffnessRun, Task,
    TaskFile, check_joint_values_hinted, to_json_line,
};
use vsa_kinematics::Chain;

use crate::args::load_urdf;
use crate::cmd::optimize::{optimize_document, with_threads};
use crate::error::{CliError, CliResult};
use crate::progress::Progress;

/// Arguments of `vsa batch`.
#[derive(clap::Args, Debug)]
pub struct BatchArgs {
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
}

/// The command of a batch line.
#[derive(Deserialize, Debug, Clone, Copy, Default)]
#[serde(rename_all = "kebab-case")]
enum BatchCommand {
    #[default]
    Optimize,
    Stiffness,
    Fk,
}

/// One line of `vsa batch` input.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BatchLine {
    /// Echoed in the result record.
    #[serde(default)]
    id: Value,
    #[serde(default)]
    command: BatchCommand,
    urdf: PathBuf,
    #[serde(default)]
    base: Option<String>,
    tip: String,
    /// Task file path (relative to the working directory) ...
    #[serde(default)]
    task: Option<PathBuf>,
    /// ... or the task file's TOML text inline.
    #[serde(default)]
    task_toml: Option<String>,
    #[serde(default)]
    q: Option<Vec<f64>>,
    #[serde(default)]
    q0: Option<Vec<f64>>,
    #[serde(default = "default_representatives")]
    representatives: usize,
    #[serde(default)]
    method: SearchMethodName,
    #[serde(default)]
    seed: u64,
    #[serde(default)]
    patience: Option<usize>,
    #[serde(default)]
    starts: usize,
    #[serde(default)]
    frame: FkFrame,
    /// Accept "q" / "q0" outside the joint limits (with a warning in the record).
    #[serde(default)]
    allow_outside_limits: bool,
}

fn default_representatives() -> usize {
    vsa_io::DEFAULT_REPRESENTATIVES
}

/// The result of one line: the document of its command.
#[derive(Serialize)]
#[serde(untagged)]
enum BatchResult {
    Fk(FkDocument),
    Stiffness(Box<StiffnessDocument>),
    Optimize(Box<OptimizeDocument>),
}

/// One output record.
#[derive(Serialize)]
struct Record {
    line: usize,
    id: Value,
    ok: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    result: Option<BatchResult>,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
    /// Values that are probably a mistake but were accepted (see `vsa_io::check_joint_values`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    warnings: Vec<String>,
}

impl BatchLine {
    fn task(&self) -> CliResult<TaskFile> {
        match (&self.task, &self.task_toml) {
            (Some(p), None) => Ok(TaskFile::load(p)?),
            (None, Some(text)) => Ok(TaskFile::parse(text, "task_toml")?),
            (Some(_), Some(_)) => Err(CliError::Input(
                "give either \"task\" or \"task_toml\", not both".into(),
            )),
            (None, None) => Err(CliError::Input(format!(
                "command '{:?}' needs \"task\" (a file) or \"task_toml\"",
                self.command
            ))),
        }
    }

    fn q(&self) -> CliResult<&[f64]> {
        self.q
            .as_deref()
            .ok_or_else(|| CliError::Input("this command needs \"q\"".into()))
    }
}

/// Checks "q" and "q0" of a line (length, magnitude, limits) and clamps an allowed "q0" outside the limits
/// into them (the search runs inside); returns the warnings.
fn check_values(chain: &Chain, line: &mut BatchLine) -> CliResult<Vec<String>> {
    let policy = if line.allow_outside_limits {
        LimitPolicy::Allow
    } else {
        LimitPolicy::Refuse
    };
    let mut warnings = Vec::new();
    for (what, v) in [("\"q\"", &line.q), ("\"q0\"", &line.q0)] {
        if let Some(v) = v {
            let allow = "set \"allow_outside_limits\": true in the line";
            warnings.extend(check_joint_values_hinted(chain, v, what, policy, allow)?);
        }
    }
    if let Some(q0) = line.q0.as_mut() {
        warnings.extend(vsa_io::clamp_start(chain, q0, "\"q0\""));
    }
    Ok(warnings)
}

type LineResult = (Value, BatchResult, Vec<String>);

/// Keys every line may have.
const COMMON_KEYS: [&str; 6] = [
    "id",
    "command",
    "urdf",
    "base",
    "tip",
    "allow_outside_limits",
];

/// The keys of one command's line beyond [`COMMON_KEYS`] (`None` for a command that is not known).
fn command_keys(command: &str) -> Option<&'static [&'static str]> {
    match command {
        "optimize" => Some(&[
            "task",
            "task_toml",
            "q0",
            "representatives",
            "method",
            "seed",
            "patience",
        ]),
        "stiffness" => Some(&["task", "task_toml", "q", "starts", "seed"]),
        "fk" => Some(&["q", "frame"]),
        _ => None,
    }
}

/// Refuses a known key that the line's command does not read (it would be ignored: `"q"` on an optimize
/// line, where the start posture is `"q0"`). Unknown keys and commands are left to the parser, which names
/// them.
fn check_keys(value: &Value) -> CliResult<()> {
    let Some(obj) = value.as_object() else {
        return Ok(());
    };
    let command = match obj.get("command") {
        None => "optimize",
        Some(Value::String(c)) => c.as_str(),
        // Not a name: the parser says what is wrong with it.
        Some(_) => return Ok(()),
    };
    let Some(own) = command_keys(command) else {
        return Ok(());
    };
    let known = |k: &str| {
        ["optimize", "stiffness", "fk"]
            .iter()
            .filter_map(|c| command_keys(c))
            .any(|keys| keys.contains(&k))
    };
    for key in obj.keys().map(String::as_str) {
        if !COMMON_KEYS.contains(&key) && !own.contains(&key) && known(key) {
            return Err(CliError::Input(format!(
                "\"{key}\" does not apply to the {command} command (its keys: {}, {})",
                COMMON_KEYS.join(", "),
                own.join(", ")
            )));
        }
    }
    Ok(())
}

fn batch_one(text: &str) -> CliResult<LineResult> {
    let value: Value = serde_json::from_str(text).map_err(|e| {
        // The record names the input line; serde's position is within it.
        let e = e.to_string().replace(" at line 1 column ", " at column ");
        CliError::Input(format!("not a valid task line: {e}"))
    })?;
    check_keys(&value)?;
    let mut line: BatchLine = serde_json::from_value(value)
        .map_err(|e| CliError::Input(format!("not a valid task line: {e}")))?;
    let chain = load_urdf(&line.urdf, line.base.as_deref(), &line.tip)?;
    let mut warnings = check_values(&chain, &mut line)?;
    let mut resolve = |file: &TaskFile| -> CliResult<Task> {
        let task = file.resolve(&chain)?;
        warnings.extend(task.task_space_note.clone());
        Ok(task)
    };
    let result = match line.command {
        BatchCommand::Optimize => {
            let run = OptimizeRun {
                q0: line.q0.clone(),
                representatives: line.representatives,
                method: line.method,
                seed: line.seed,
                patience: line.patience,
            };
            let file = line.task()?;
            let task = resolve(&file)?;
            let doc = optimize_document(&chain, &task, file.pose()?, &run, Progress::Off)?;
            warnings.extend(doc.warnings.iter().cloned());
            BatchResult::Optimize(Box::new(doc))
        }
        BatchCommand::Stiffness => {
            let task = resolve(&line.task()?)?;
            let run = StiffnessRun {
                starts: line.starts,
                seed: line.seed,
            };
            let doc = StiffnessDocument::compute(&chain, line.q()?, &task, run)?;
            BatchResult::Stiffness(Box::new(doc))
        }
        BatchCommand::Fk => BatchResult::Fk(FkDocument::compute(&chain, line.q()?, line.frame)?),
    };
    Ok((line.id, result, warnings))
}

fn record(n: usize, text: &str) -> Record {
    match batch_one(text) {
        Ok((id, doc, warnings)) => Record {
            line: n,
            id,
            ok: true,
            result: Some(doc),
            error: None,
            warnings,
        },
        Err(e) => Record {
            line: n,
            id: line_id(text),
            ok: false,
            result: None,
            error: Some(e.message().replace('\n', " ")),
            warnings: Vec::new(),
        },
    }
}

/// The line's `id` (`null` if it has none or is not JSON).
fn line_id(text: &str) -> Value {
    serde_json::from_str::<Value>(text)
        .ok()
        .and_then(|v| v.get("id").cloned())
        .unwrap_or(Value::Null)
}

/// Runs `vsa batch`; returns whether every line succeeded.
pub fn run(a: &BatchArgs) -> CliResult<bool> {
    let lines: Vec<String> = std::io::stdin()
        .lock()
        .lines()
        .collect::<Result<_, _>>()
        .map_err(|e| CliError::Input(format!("cannot read stdin: {e}")))?;
    let work: Vec<(usize, &String)> = lines
        .iter()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| (i + 1, l))
        .collect();
    let records: Vec<Record> = with_threads(a.threads, || {
        Ok(work.par_iter().map(|(n, t)| record(*n, t)).collect())
    })?;
    let mut out = std::io::stdout().lock();
    let mut all_ok = true;
    for r in &records {
        all_ok &= r.ok;
        let line = to_json_line(r).map_err(|e| CliError::Internal(e.to_string()))?;
        match writeln!(out, "{line}") {
            Ok(()) => {}
            // The reader went away (`vsa batch | head`): stop quietly, as the other commands do.
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => return Ok(true),
            Err(e) => return Err(CliError::Internal(format!("cannot write stdout: {e}"))),
        }
    }
    Ok(all_ok)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    /// The key lists of [`check_keys`] are exactly the fields of [`BatchLine`]: the parser's error for an
    /// unknown key lists every field it reads.
    #[test]
    fn the_key_lists_are_the_lines_fields() {
        let Err(e) = serde_json::from_str::<BatchLine>(r#"{"no_such_key": 1}"#) else {
            panic!("an unknown key was accepted");
        };
        let e = e.to_string();
        let listed = e.split("expected one of ").nth(1).expect(&e);
        let mut fields: Vec<&str> = listed
            .split(", ")
            .map(|f| f.split('`').nth(1).expect(&e))
            .collect();
        fields.sort_unstable();
        let mut keys: Vec<&str> = COMMON_KEYS.to_vec();
        for c in ["optimize", "stiffness", "fk"] {
            keys.extend(command_keys(c).unwrap());
        }
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys, fields);
    }
}
