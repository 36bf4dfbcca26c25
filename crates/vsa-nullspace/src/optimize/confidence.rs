//! How sure an optimisation is: the converged searches, the distinct optima among them, how often the best
//! was reached.

/// Why [`optimize`](super::optimize) stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The stopping rule of [`Stopping::Stall`](super::Stopping::Stall): the best `B` stopped improving.
    Stalled,
    /// The rule of [`Stopping::Stall`](super::Stopping::Stall) with `hits`: enough converged searches from
    /// independent starts reached the best `B`.
    Confirmed,
    /// Every representative up to the cap `N` was searched (with [`Stopping::All`](super::Stopping::All),
    /// always).
    Cap,
}

impl StopReason {
    /// The name used on the command line and in documents (`stalled`, `confirmed`, `cap`).
    pub fn name(self) -> &'static str {
        match self {
            StopReason::Stalled => "stalled",
            StopReason::Confirmed => "confirmed",
            StopReason::Cap => "cap",
        }
    }
}

/// How sure an [`OptimizeResult`](crate::OptimizeResult) is, from the searches that ran to convergence (the finalists, or every
/// representative without screening).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Confidence {
    /// Why the search stopped: the stopping rule fired or the cap on representatives was reached.
    pub stop: StopReason,
    /// Representatives searched (screened or to convergence).
    pub representatives: usize,
    /// Searches run to convergence from independent starts.
    pub converged_searches: usize,
    /// Distinct local optima among them: groups of final `B` values more than [`Confidence::SAME_OPTIMUM`]
    /// (relative) apart.
    pub distinct_optima: usize,
    /// Converged searches that ended within [`Confidence::SAME_OPTIMUM`] (relative) of the best `B`.
    pub best_hits: usize,
}

impl Confidence {
    /// Relative tolerance of the searches' final values (they stop when `B` changes by less than 1e-5
    /// relative over 10 iterations): values closer than this are the same number.
    pub const TOLERANCE: f64 = 1e-4;

    /// Relative tolerance under which two final values of `B` count as the same optimum in the report: 0.1 %,
    /// a tenth of the 1 % that counts as the same quality (searches into the same minimum stop up to a few
    /// [`Confidence::TOLERANCE`] apart).
    pub const SAME_OPTIMUM: f64 = 1e-3;

    /// Relative improvement of the best `B` below which a batch counts as no improvement for
    /// [`Stopping::Stall`](super::Stopping::Stall).
    pub const STALL: f64 = 1e-4;

    /// Whether `a` and `c` count as the same optimum (within [`Confidence::SAME_OPTIMUM`], relative).
    pub(crate) fn same_optimum(a: f64, c: f64) -> bool {
        (c - a).abs() <= Self::SAME_OPTIMUM * a.abs().max(c.abs())
    }

    /// The confidence of the final values `b` of converged searches.
    pub(crate) fn of(b: &mut [f64], stop: StopReason, representatives: usize) -> Self {
        b.sort_by(f64::total_cmp);
        let same = Self::same_optimum;
        let distinct =
            b.windows(2).filter(|w| !same(w[0], w[1])).count() + usize::from(!b.is_empty());
        let best_hits = b.iter().filter(|&&x| same(b[0], x)).count();
        Confidence {
            stop,
            representatives,
            converged_searches: b.len(),
            distinct_optima: distinct,
            best_hits,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn confidence_counts_optima_and_hits() {
        let mut b = vec![2.0, 1.0, 1.0 + 1e-6, 3.0, 2.0 * (1.0 + 1e-5)];
        let c = Confidence::of(&mut b, StopReason::Stalled, 7);
        assert_eq!(
            c,
            Confidence {
                stop: StopReason::Stalled,
                representatives: 7,
                converged_searches: 5,
                distinct_optima: 3,
                best_hits: 2,
            }
        );
        // Within 0.1 %: the same optimum; 0.2 % apart: another one.
        let mut b = vec![1.0, 1.0 + 5e-4, 1.002];
        let c = Confidence::of(&mut b, StopReason::Cap, 3);
        assert_eq!((c.distinct_optima, c.best_hits), (2, 2));
    }
}
