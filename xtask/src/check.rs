//! `--check`: compares the values of an experiment with `fixtures/expected/<experiment>.json`.

use std::path::Path;

use anyhow::{Context as _, Result, bail};
use serde::Deserialize;

use crate::experiment::{Mode, Value};

/// A committed expectation: `value` within `tolerance` (absolute), or `min` / `max` bounds.
#[derive(Deserialize, Debug)]
struct Expected {
    name: String,
    #[serde(default)]
    value: Option<f64>,
    #[serde(default)]
    tolerance: Option<f64>,
    #[serde(default)]
    max: Option<f64>,
    #[serde(default)]
    min: Option<f64>,
    /// `"quick"` or `"full"`: checked only in that mode (sample counts differ); absent: both.
    #[serde(default)]
    mode: Option<String>,
}

/// Whether an experiment must have an expected file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Expectations {
    /// `<name>.json` must exist.
    Required,
    /// The experiment only summarises others; a missing file means nothing to check.
    Optional,
}

/// The failures of `values` against `<dir>/<name>.json` (empty: all within range).
pub fn check(
    dir: &Path,
    name: &str,
    values: &[Value],
    mode: Mode,
    expectations: Expectations,
) -> Result<Vec<String>> {
    let path = dir.join(format!("{name}.json"));
    if !path.exists() && expectations == Expectations::Optional {
        return Ok(Vec::new());
    }
    let text =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let expected: Vec<Expected> =
        serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
    let mut bad = Vec::new();
    for e in expected {
        match e.mode.as_deref() {
            None => {}
            Some(m) if m == mode.name() => {}
            Some("quick" | "full") => continue,
            Some(other) => bail!(
                "{}: entry '{}' has mode '{other}' (expected \"quick\" or \"full\")",
                path.display(),
                e.name
            ),
        }
        let Some(v) = values.iter().find(|v| v.name == e.name) else {
            bad.push(format!("{name}: value '{}' was not produced", e.name));
            continue;
        };
        bad.extend(failures(name, &e, v));
    }
    Ok(bad)
}

fn failures(name: &str, e: &Expected, v: &Value) -> Vec<String> {
    let mut bad = Vec::new();
    if let (Some(x), Some(tol)) = (e.value, e.tolerance)
        && (v.value - x).abs() > tol
    {
        bad.push(format!(
            "{name}: {} = {} {} (expected {x} +- {tol})",
            e.name, v.value, v.unit
        ));
    }
    if let Some(m) = e.min
        && (v.value < m || v.value.is_nan())
    {
        bad.push(format!(
            "{name}: {} = {} {} (expected at least {m})",
            e.name, v.value, v.unit
        ));
    }
    if let Some(m) = e.max
        && (v.value > m || v.value.is_nan())
    {
        bad.push(format!(
            "{name}: {} = {} {} (expected at most {m})",
            e.name, v.value, v.unit
        ));
    }
    bad
}
