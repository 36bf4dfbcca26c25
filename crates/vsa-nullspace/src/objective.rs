//! The problem interface of the local optimisers (argmin style: the cost and its derivatives apart from the
//! solver), so that the solvers run on the posture objective and, in the tests, on toy functions.

use crate::error::Result;

/// A smooth function on a feasible set embedded in `R^n` (the self-motion manifold inside the joint limits,
/// or all of `R^n` for a toy problem), as the BFGS search sees it.
pub(crate) trait Objective {
    /// `f(x)`, with the ambient gradient written into `grad` (length n).
    fn value_gradient(&mut self, x: &[f64], grad: &mut [f64]) -> Result<f64>;
    /// Moves a trial point onto the feasible set in place; `Ok(false)` if that fails (the trial is rejected).
    fn retract(&mut self, x: &mut [f64]) -> Result<bool>;
    /// Projects the motion `v` onto the tangent cone of the feasible set at `x` (a feasible point), in place:
    /// the tangent space of the manifold, without the components that would push joints at their limits out
    /// of them.
    fn project(&mut self, x: &[f64], v: &mut [f64]) -> Result<()>;
    /// The last evaluated trial was accepted: it is the new iterate.
    fn accepted(&mut self) {}
    /// The last evaluated trial was rejected: state that belongs to the iterate (warm starts) is restored.
    fn rejected(&mut self) -> Result<()> {
        Ok(())
    }
}
