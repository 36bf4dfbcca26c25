//! How sure an optimisation is: the converged searches, the distinct optima among them, how often the best
//! was reached.

/// How sure an [`OptimizeResult`] is, from the searches that ran to convergence (the finalists, or every
/// representative without screening).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Confidence {
    /// Searches run to convergence from independent starts.
    pub converged_searches: usize,
    /// Distinct local optima among them: groups of final `B` values more than [`Confidence::TOLERANCE`]
    /// (relative) apart.
    pub distinct_optima: usize,
    /// Converged searches that ended within [`Confidence::TOLERANCE`] (relative) of the best `B`.
    pub best_hits: usize,
}

impl Confidence {
    /// Relative tolerance under which two final values of `B` count as the same optimum (the searches stop
    /// when `B` changes by less than 1e-5 relative over 10 iterations).
    pub const TOLERANCE: f64 = 1e-4;

    /// The confidence of the final values `b` of converged searches.
    pub(crate) fn of(b: &mut [f64]) -> Self {
        b.sort_by(f64::total_cmp);
        let same = |a: f64, c: f64| (c - a).abs() <= Self::TOLERANCE * a.abs().max(c.abs());
        let distinct =
            b.windows(2).filter(|w| !same(w[0], w[1])).count() + usize::from(!b.is_empty());
        let best_hits = b.iter().filter(|&&x| same(b[0], x)).count();
        Confidence {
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
        let c = Confidence::of(&mut b);
        assert_eq!(
            c,
            Confidence {
                converged_searches: 5,
                distinct_optima: 3,
                best_hits: 2,
            }
        );
    }
}
