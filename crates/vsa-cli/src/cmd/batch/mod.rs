//! `vsa batch`: JSON lines of tasks on stdin, JSON lines of results on stdout, in input order. Each line is
//! parsed into the request of its command ([`line`]) and run by the same library function as the command
//! itself ([`run`]), so a line gives the document `vsa <command> --json` prints for the same input.

use std::io::{BufRead, Write};

use rayon::prelude::*;
use serde::Serialize;
use serde_json::Value;
use vsa_io::{to_json_line, with_threads};

use crate::error::{CliError, CliResult};

mod line;
mod run;

use run::{BatchResult, Done};

/// Arguments of `vsa batch`.
#[derive(clap::Args, Debug)]
pub struct BatchArgs {
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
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
    /// Values that are probably a mistake but were accepted, and notes on the task.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    warnings: Vec<String>,
}

fn record(n: usize, text: &str) -> Record {
    match run::run(text) {
        Ok(Done {
            id,
            result: doc,
            warnings,
        }) => Record {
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
