//! `vsa optimize`: posture and joint stiffness for the task's pose (nullspace search over representatives).

use std::path::PathBuf;

use vsa_io::OptimizeRun;
use vsa_io::commands::{OptimizeRequest, Optimized, optimize};
use vsa_io::names::{SearchMethodName, wire_name};
use vsa_kinematics::Chain;

use crate::args::{ChainArgs, LimitArgs, parse_list};
use crate::error::{CliResult, print_warnings};
use crate::progress::Progress;
use crate::text::{count, print_errors, print_joint_table, print_json};

/// Arguments of `vsa optimize`.
#[derive(clap::Args, Debug)]
pub struct OptimizeArgs {
    #[command(flatten)]
    chain: ChainArgs,
    /// Task file with [pose] and [stiffness] (TOML, see docs/TASKS.md).
    #[arg(long)]
    task: PathBuf,
    /// A posture to start from as well (comma-separated; projected onto the pose).
    #[arg(long, allow_hyphen_values = true)]
    q0: Option<String>,
    #[command(flatten)]
    limits: LimitArgs,
    /// Most representatives N of the self-motion manifold (local searches): the analytic search adds them
    /// in batches of 50 until the best stops improving, the paper's and the exhaustive search run all N.
    #[arg(long, default_value_t = vsa_io::DEFAULT_REPRESENTATIVES)]
    representatives: usize,
    /// Posture search.
    #[arg(long, value_enum, default_value_t = SearchMethodName::Analytic)]
    method: SearchMethodName,
    /// Analytic search: batches of 50 without improvement of the best before it stops (default 2). More
    /// patience searches more representatives (up to N) and never ends worse; where the confidence line says
    /// one search alone reached the best, `--method exhaustive` is what finds the rarer, better optima.
    #[arg(long)]
    patience: Option<usize>,
    /// Seed of the manifold sampling.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Report progress on stderr when it is not a terminal too (a line every 2 s with an ETA; on a terminal
    /// a progress bar is always shown).
    #[arg(long)]
    progress: bool,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

impl OptimizeArgs {
    /// The request of these arguments (the task read and resolved against `chain`).
    pub fn request(&self, chain: &Chain) -> CliResult<OptimizeRequest> {
        let run = search_run(
            self.q0.as_deref(),
            self.representatives,
            self.method,
            self.seed,
            self.patience,
        )?;
        let task = crate::common::task(&self.task, chain)?;
        Ok(OptimizeRequest::new(
            task,
            run,
            self.limits.policy(),
            self.threads,
        ))
    }
}

/// The search of `--q0`, `--representatives`, `--method`, `--seed` and `--patience` (of `vsa optimize` and
/// `vsa view`).
pub fn search_run(
    q0: Option<&str>,
    representatives: usize,
    method: SearchMethodName,
    seed: u64,
    patience: Option<usize>,
) -> CliResult<OptimizeRun> {
    Ok(OptimizeRun {
        q0: q0.map(|s| parse_list("q0", s)).transpose()?,
        representatives,
        method,
        seed,
        patience,
    })
}

/// Runs the optimize run of `request`, reporting progress on stderr as `progress` says.
pub fn optimize_with(
    chain: &Chain,
    mut request: OptimizeRequest,
    progress: Progress,
) -> CliResult<Optimized> {
    let what = format!(
        "optimize ({}, {} search)",
        count(
            request.run.representatives,
            "representative",
            "representatives"
        ),
        wire_name(&request.run.method)
    );
    let (hook, bar) = progress.hook(what);
    request.progress = hook;
    let done = optimize(chain, &request);
    if let Some(pb) = bar {
        pb.finish_and_clear();
    }
    let done = done?;
    print_warnings(&done.warnings);
    for w in &done.document.warnings {
        eprintln!("vsa: warning: {w}");
    }
    Ok(done)
}

/// Runs `vsa optimize`.
pub fn run(a: &OptimizeArgs) -> CliResult<()> {
    let chain = a.chain.load()?;
    let request = a.request(&chain)?;
    let doc = optimize_with(&chain, request, Progress::choose(a.progress))?.document;
    if a.json {
        return print_json(&doc);
    }
    println!(
        "{} search from {}{} ({} manifold samples) in {:.3} s, stopped: {}",
        wire_name(&doc.method),
        count(doc.representatives, "representative", "representatives"),
        if doc.representatives < a.representatives {
            format!(" of at most {}", a.representatives)
        } else {
            String::new()
        },
        doc.samples,
        doc.elapsed_s,
        wire_name(&doc.stopped_because)
    );
    println!("objective ||K_C - K_CD||_G = {:.6}", doc.objective);
    println!(
        "pose error {:.2e} m / {:.2e} rad",
        doc.pose_error.position_m, doc.pose_error.rotation_rad
    );
    print_joint_table(&doc.joint_names, Some(&doc.q), &doc.k, &doc.active_bounds);
    print_errors(doc.errors.as_ref());
    let c = &doc.confidence;
    println!(
        "confidence: {} of {} reached the best, {}; {}, stopped: {}",
        c.best_hits,
        count(
            c.converged_searches,
            "converged search",
            "converged searches"
        ),
        count(c.distinct_optima, "distinct optimum", "distinct optima"),
        count(c.representatives, "representative", "representatives"),
        c.stop
    );
    if let Some(note) = longer_search_note(
        c.best_hits,
        c.converged_searches,
        a.method,
        a.representatives,
    ) {
        println!("{note}");
    }
    Ok(())
}

/// The note after a result that one search alone reached (a better posture may exist): the exhaustive
/// search from at least 1000 representatives, and after an exhaustive search from at least twice as many.
fn longer_search_note(
    best_hits: usize,
    converged: usize,
    method: SearchMethodName,
    representatives: usize,
) -> Option<String> {
    if best_hits != 1 || converged < 2 {
        return None;
    }
    let n = match method {
        SearchMethodName::Exhaustive => (2 * representatives).max(1000),
        SearchMethodName::Analytic | SearchMethodName::Paper => representatives.max(1000),
    };
    Some(format!(
        "note: one search alone reached this optimum, so a better posture may exist; the exhaustive search \
         (--method exhaustive --representatives {n}) searches every representative to convergence and finds \
         rare optima more often, at many times the cost"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The note appears only when one of several converged searches reached the best, and names the
    /// exhaustive search with at least 1000 representatives, or twice the N of an exhaustive search.
    #[test]
    fn the_note_names_the_longer_exhaustive_search() {
        let note = |hits, converged, method, n| longer_search_note(hits, converged, method, n);
        let has = |s: Option<String>, n: &str| {
            s.is_some_and(|s| s.contains(&format!("--method exhaustive --representatives {n})")))
        };
        assert!(has(note(1, 5, SearchMethodName::Analytic, 400), "1000"));
        assert!(has(note(1, 5, SearchMethodName::Analytic, 3000), "3000"));
        assert!(has(note(1, 5, SearchMethodName::Paper, 100), "1000"));
        assert!(has(note(1, 5, SearchMethodName::Exhaustive, 1000), "2000"));
        assert!(has(note(1, 5, SearchMethodName::Exhaustive, 50), "1000"));
        assert_eq!(note(2, 5, SearchMethodName::Analytic, 400), None);
        assert_eq!(note(1, 1, SearchMethodName::Exhaustive, 400), None);
    }
}
