//! The readable tables, printed from the same documents as `--json`.

use vsa_io::names::{JointBound, wire_name};
use vsa_io::{ErrorsDocument, to_json};

use crate::error::{CliError, CliResult};

/// Numbers right-aligned in columns of 12.
pub fn fmt_row(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:>12.6}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Prints a matrix, one indented row per line.
pub fn print_rows(rows: &[Vec<f64>]) {
    for row in rows {
        println!("  {}", fmt_row(row));
    }
}

/// Prints a document as pretty JSON.
pub fn print_json<T: serde::Serialize>(doc: &T) -> CliResult<()> {
    let s = to_json(doc).map_err(|e| CliError::Internal(e.to_string()))?;
    println!("{s}");
    Ok(())
}

/// Prints the warnings of a command's outcome on stderr, and its document as JSON with `--json`: `None`
/// then, else the document, for the command to print as text.
pub fn present<D: serde::Serialize>(
    done: vsa_io::commands::Outcome<D>,
    json: bool,
) -> CliResult<Option<D>> {
    crate::error::print_warnings(&done.warnings);
    if json {
        print_json(&done.document)?;
        return Ok(None);
    }
    Ok(Some(done.document))
}

/// The error vector of eq. (11) on one line.
pub fn print_errors(e: Option<&ErrorsDocument>) {
    let Some(e) = e else { return };
    let a = |x: Option<f64>| x.map_or_else(|| "undefined".into(), |v| format!("{v:.3} deg"));
    println!(
        "errors (eq. 11): axes T {} / R {}, eigenvalues T {:.2} % / R {:.2} %, coupling {:.4}",
        a(e.axis_t_deg),
        a(e.axis_r_deg),
        100.0 * e.rel_t,
        100.0 * e.rel_r,
        e.coupling
    );
}

/// One row per joint: name, posture (if given), stiffness and the bound it sits on.
pub fn print_joint_table(names: &[String], q: Option<&[f64]>, k: &[f64], bounds: &[JointBound]) {
    match q {
        Some(_) => println!("{:<24} {:>12} {:>14}  bound", "joint", "q (rad|m)", "k"),
        None => println!("{:<24} {:>14}  bound", "joint", "k"),
    }
    for (i, n) in names.iter().enumerate() {
        let ki = k.get(i).copied().unwrap_or(f64::INFINITY);
        let b = bounds.get(i).map(wire_name).unwrap_or_default();
        match q {
            Some(q) => println!("{n:<24} {:>12.6} {ki:>14.4}  {b}", q[i]),
            None => println!("{n:<24} {ki:>14.4}  {b}"),
        }
    }
}

/// `n` and the noun, singular (`one`) only when `n` is 1: `count(3, "posture", "postures")` is "3 postures".
pub fn count(n: usize, one: &str, many: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {many}")
    }
}

#[cfg(test)]
mod tests {
    use super::count;

    #[test]
    fn counts_are_singular_only_for_one() {
        assert_eq!(count(1, "posture", "postures"), "1 posture");
        assert_eq!(count(0, "posture", "postures"), "0 postures");
        assert_eq!(
            count(2, "distinct optimum", "distinct optima"),
            "2 distinct optima"
        );
    }
}
