//! Progress of a long run on stderr: a bar with an ETA on a terminal, a line every few seconds with
//! `--progress` when stderr is a file or a pipe, nothing otherwise.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};
use vsa_nullspace::ProgressHook;

/// Seconds between two progress lines when stderr is not a terminal.
pub const LINE_INTERVAL: Duration = Duration::from_secs(2);

/// How a run reports its progress.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// Nothing.
    Off,
    /// A bar redrawn in place (stderr is a terminal).
    Bar,
    /// A line every [`LINE_INTERVAL`] and one at the end (`--progress` without a terminal).
    Lines,
}

impl Progress {
    /// `Bar` on a terminal, `Lines` when `--progress` is given and stderr is not one, `Off` otherwise.
    pub fn choose(flag: bool) -> Self {
        match (std::io::stderr().is_terminal(), flag) {
            (true, _) => Progress::Bar,
            (false, true) => Progress::Lines,
            (false, false) => Progress::Off,
        }
    }

    /// The hook to give the search, and the bar to clear when it is done (`Bar` only). `what` names the
    /// run in the bar or the lines.
    pub fn hook(self, what: String) -> (ProgressHook, Option<ProgressBar>) {
        match self {
            Progress::Off => (ProgressHook::default(), None),
            Progress::Bar => {
                let pb = ProgressBar::new(0);
                if let Ok(style) = ProgressStyle::with_template(
                    "{msg} [{bar:30}] {pos}/{len} local searches, {elapsed} elapsed, ETA {eta}",
                ) {
                    pb.set_style(style.progress_chars("=> "));
                }
                pb.set_message(what);
                let bar = pb.clone();
                let hook = ProgressHook::new(move |done, total| {
                    bar.set_length(total as u64);
                    bar.set_position(done as u64);
                });
                (hook, Some(pb))
            }
            Progress::Lines => {
                let start = Instant::now();
                // When and at which count the last line was printed.
                let last = Mutex::new(None::<(Instant, usize)>);
                let hook = ProgressHook::new(move |done, total| {
                    let Ok(mut last) = last.lock() else { return };
                    let recent = last.is_some_and(|(t, _)| t.elapsed() < LINE_INTERVAL);
                    let repeated = last.is_some_and(|(_, d)| d == done);
                    if repeated || (done < total && recent) {
                        return;
                    }
                    *last = Some((Instant::now(), done));
                    eprintln!("vsa: {}", line(&what, done, total, start.elapsed()));
                });
                (hook, None)
            }
        }
    }
}

/// `optimize: 40/200 local searches, 3.1 s, ETA 12 s`. The ETA is "unknown" until 2 % of the total is done
/// (the first searches say little about the rest: the first line of a 2000-search run said 886 s for a run of
/// 1.7 s).
pub fn line(what: &str, done: usize, total: usize, elapsed: Duration) -> String {
    let t = elapsed.as_secs_f64();
    let eta = if done == 0 || 50 * done < total {
        "unknown".to_string()
    } else {
        format!(
            "{:.0} s",
            t * (total.saturating_sub(done)) as f64 / done as f64
        )
    };
    format!("{what}: {done}/{total} local searches, {t:.1} s, ETA {eta}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_says_how_far_and_how_long() {
        let l = line("optimize", 40, 200, Duration::from_secs(2));
        assert_eq!(l, "optimize: 40/200 local searches, 2.0 s, ETA 8 s");
        assert!(line("x", 0, 10, Duration::ZERO).ends_with("ETA unknown"));
        assert!(line("x", 10, 10, Duration::from_secs(1)).ends_with("ETA 0 s"));
        // Too little done to tell: 1 of 2000.
        assert!(line("x", 1, 2000, Duration::from_millis(400)).ends_with("ETA unknown"));
        assert!(line("x", 40, 2000, Duration::from_secs(1)).ends_with("ETA 49 s"));
    }

    #[test]
    fn off_has_no_callback_and_the_others_do() {
        assert!(!Progress::Off.hook("x".into()).0.is_set());
        assert!(Progress::Lines.hook("x".into()).0.is_set());
        let (hook, bar) = Progress::Bar.hook("x".into());
        assert!(hook.is_set() && bar.is_some());
    }
}
