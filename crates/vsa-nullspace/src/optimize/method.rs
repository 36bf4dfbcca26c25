//! [`SearchMethod`]: which local search runs from each start, with its options.

use crate::error::Result;
use crate::evaluator::Evaluator;
use crate::report::LocalSearchResult;
use crate::search::{
    AnalyticSearchOptions, PaperSearchOptions, local_search_analytic, local_search_paper,
};

/// Which local posture search to run from each representative, with its options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SearchMethod {
    /// The paper's finite-difference gradient along the nullspace basis ([`local_search_paper`]).
    Paper(PaperSearchOptions),
    /// The exact envelope-theorem gradient with tangent-space BFGS and Armijo backtracking
    /// ([`local_search_analytic`], the default).
    Analytic(AnalyticSearchOptions),
}

impl Default for SearchMethod {
    fn default() -> Self {
        SearchMethod::Analytic(AnalyticSearchOptions::default())
    }
}

impl SearchMethod {
    /// The paper's search with its default options.
    pub fn paper() -> Self {
        SearchMethod::Paper(PaperSearchOptions::default())
    }

    /// The method's name as used on the command line and in reports (`paper`, `analytic`).
    pub fn name(&self) -> &'static str {
        match self {
            SearchMethod::Paper(_) => "paper",
            SearchMethod::Analytic(_) => "analytic",
        }
    }

    /// The same method with its iteration cap lowered to at most `cap`.
    pub(crate) fn capped(mut self, cap: usize) -> Self {
        match &mut self {
            SearchMethod::Paper(o) => o.max_iterations = o.max_iterations.min(cap),
            SearchMethod::Analytic(o) => o.max_iterations = o.max_iterations.min(cap),
        }
        self
    }

    /// Runs the search from `q0` with a fresh (cold) inner stiffness solve.
    pub(crate) fn run(&self, eval: &mut Evaluator<'_>, q0: &[f64]) -> Result<LocalSearchResult> {
        use crate::search::StiffnessStart::Global;
        match self {
            SearchMethod::Paper(o) => local_search_paper(
                eval,
                q0,
                &PaperSearchOptions {
                    stiffness_start: Global,
                    ..*o
                },
            ),
            SearchMethod::Analytic(o) => local_search_analytic(
                eval,
                q0,
                &AnalyticSearchOptions {
                    stiffness_start: Global,
                    ..*o
                },
            ),
        }
    }

    /// The projection options of the search.
    pub(crate) fn projection(&self) -> &vsa_kinematics::IkOptions {
        match self {
            SearchMethod::Paper(o) => &o.projection,
            SearchMethod::Analytic(o) => &o.projection,
        }
    }
}
