//! Tangent-space BFGS with Armijo backtracking on an [`Objective`]: the engine of the analytic posture
//! search, written against the problem trait so that it is tested on toy functions (Rosenbrock) as well.

use std::collections::VecDeque;

use nalgebra::DMatrix;

use crate::error::Result;
use crate::objective::Objective;
use crate::report::SearchStop;

/// Parameters of one BFGS run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bfgs {
    /// Length of a steepest-descent step (and a quarter of the step cap).
    pub initial_step: f64,
    /// Stop when a step shorter than this is needed.
    pub min_step: f64,
    /// Iteration cap.
    pub max_iterations: usize,
}

/// How a run ended: `x` holds the final iterate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BfgsEnd {
    /// `f` at the start.
    pub start: f64,
    /// `f` at the final iterate.
    pub value: f64,
    /// Iterations made.
    pub iterations: usize,
    /// Why it stopped.
    pub stop: SearchStop,
}

/// The buffers of one run, sized once.
struct Work {
    g: Vec<f64>,
    p: Vec<f64>,
    d: Vec<f64>,
    xn: Vec<f64>,
    pn: Vec<f64>,
    s: Vec<f64>,
    y: Vec<f64>,
    hy: Vec<f64>,
    /// Inverse-Hessian approximation in the ambient space, acting on tangent vectors.
    h: DMatrix<f64>,
    /// False while `h` holds no curvature information (steepest descent).
    curved: bool,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

impl Work {
    fn new(n: usize) -> Self {
        Work {
            g: vec![0.0; n],
            p: vec![0.0; n],
            d: vec![0.0; n],
            xn: vec![0.0; n],
            pn: vec![0.0; n],
            s: vec![0.0; n],
            y: vec![0.0; n],
            hy: vec![0.0; n],
            h: DMatrix::zeros(n, n),
            curved: false,
        }
    }

    /// `out = H v`.
    fn h_times(h: &DMatrix<f64>, v: &[f64], out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = (0..v.len()).map(|j| h[(i, j)] * v[j]).sum();
        }
    }

    /// The BFGS update of `h` with `s = xn - x` and `y = pn - p` (skipped without positive curvature).
    fn update(&mut self, x: &[f64]) {
        for i in 0..x.len() {
            self.s[i] = self.xn[i] - x[i];
            self.y[i] = self.pn[i] - self.p[i];
        }
        let (sy, ss, yy) = (
            dot(&self.s, &self.y),
            dot(&self.s, &self.s),
            dot(&self.y, &self.y),
        );
        if sy <= 1e-10 * (ss * yy).sqrt() {
            return;
        }
        if !self.curved {
            // Initial scaling sy / yy (Nocedal-Wright 6.20).
            self.h.fill(0.0);
            self.h.fill_diagonal(sy / yy);
            self.curved = true;
        }
        let rho = 1.0 / sy;
        Self::h_times(&self.h, &self.y, &mut self.hy);
        let yhy = dot(&self.y, &self.hy);
        // H+ = H - rho (s (Hy)^T + Hy s^T) + (rho^2 y^T H y + rho) s s^T
        let c = rho * rho * yhy + rho;
        let (s, hy) = (&self.s, &self.hy);
        for j in 0..s.len() {
            for i in 0..s.len() {
                self.h[(i, j)] -= rho * (s[i] * hy[j] + hy[i] * s[j]);
                self.h[(i, j)] += c * (s[i] * s[j]);
            }
        }
    }

    /// The search direction into `d` and its slope `d . p`: `-H p` projected on the tangent space, or a
    /// steepest-descent step of length `step` when there is no curvature yet or `-H p` is not a descent one.
    fn direction(&mut self, f: &mut impl Objective, x: &[f64], step: f64) -> Result<f64> {
        let pn = norm(&self.p);
        if self.curved {
            Self::h_times(&self.h, &self.p, &mut self.d);
            self.d.iter_mut().for_each(|v| *v = -*v);
            f.project(x, &mut self.d)?;
            let slope = dot(&self.d, &self.p);
            if !(slope.is_nan() || slope >= 0.0) {
                return Ok(slope);
            }
            self.curved = false;
        }
        for (d, p) in self.d.iter_mut().zip(&self.p) {
            *d = -step * p / pn;
        }
        Ok(-step * pn)
    }
}

/// Projects the gradient `g` as the motion `-g` of steepest descent (the feasible set may depend on the
/// direction of motion, e.g. at a joint limit), in place.
fn project_gradient(f: &mut impl Objective, x: &[f64], g: &mut [f64]) -> Result<()> {
    g.iter_mut().for_each(|v| *v = -*v);
    f.project(x, g)?;
    g.iter_mut().for_each(|v| *v = -*v);
    Ok(())
}

impl Bfgs {
    /// Minimises `f` from the feasible point `x` (overwritten with the final iterate). Stops when the
    /// projected gradient is below `1e-9 f` (or `f` decreased by less than `1e-5 f` over 10 iterations), when
    /// no step of at least `min_step` gives Armijo decrease even from steepest descent, or at the cap. Steps
    /// are capped at `4 initial_step`; the value never increases.
    pub(crate) fn minimize(&self, f: &mut impl Objective, x: &mut [f64]) -> Result<BfgsEnd> {
        let mut w = Work::new(x.len());
        let mut b = f.value_gradient(x, &mut w.g)?;
        let start = b;
        w.p.copy_from_slice(&w.g);
        project_gradient(f, x, &mut w.p)?;
        let mut history: VecDeque<f64> = VecDeque::with_capacity(11);
        let mut iterations = 0;
        let mut stop = SearchStop::MaxIterations;
        while iterations < self.max_iterations {
            iterations += 1;
            if history.len() > 10 {
                history.pop_front();
            }
            history.push_back(b);
            let pn = norm(&w.p);
            if pn.is_nan()
                || pn <= 1e-9 * b.max(f64::MIN_POSITIVE)
                || (history.len() > 10 && history[0] - b < 1e-5 * b)
            {
                stop = SearchStop::Converged;
                break;
            }
            match self.line_search(f, &mut w, x, b)? {
                Some(bn) => b = bn,
                // The quasi-Newton model misled (kinks where the inner active set changes): retry with
                // steepest descent before giving up.
                None if w.curved => w.curved = false,
                None => {
                    stop = SearchStop::StepTooSmall;
                    break;
                }
            }
        }
        Ok(BfgsEnd {
            start,
            value: b,
            iterations,
            stop,
        })
    }

    /// One Armijo backtracking line search from `x` (value `b`); on success `x`, `w.p` and `h` are updated and
    /// the new value returned.
    fn line_search(
        &self,
        f: &mut impl Objective,
        w: &mut Work,
        x: &mut [f64],
        b: f64,
    ) -> Result<Option<f64>> {
        let mut slope = w.direction(f, x, self.initial_step)?;
        let dn = norm(&w.d);
        let cap = 4.0 * self.initial_step;
        if dn > cap {
            w.d.iter_mut().for_each(|v| *v *= cap / dn);
            slope *= cap / dn;
        }
        let dn = dn.min(cap);
        let mut alpha = 1.0;
        while alpha * dn >= self.min_step {
            for i in 0..x.len() {
                w.xn[i] = x[i] + alpha * w.d[i];
            }
            if f.retract(&mut w.xn)? {
                // A trial at a singular posture is a rejected step, not the end of the search.
                let bn = match f.value_gradient(&w.xn, &mut w.g) {
                    Ok(bn) => bn,
                    Err(e) if e.is_singular_posture() => f64::INFINITY,
                    Err(e) => return Err(e),
                };
                // Armijo: sufficient decrease along d.
                if bn <= b + 1e-4 * alpha * slope {
                    w.pn.copy_from_slice(&w.g);
                    project_gradient(f, &w.xn, &mut w.pn)?;
                    w.update(x);
                    f.accepted();
                    x.copy_from_slice(&w.xn);
                    std::mem::swap(&mut w.p, &mut w.pn);
                    return Ok(Some(bn));
                }
                f.rejected()?;
            }
            alpha *= 0.5;
        }
        Ok(None)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// Rosenbrock's function on all of `R^n` (no constraint: retraction and projection are the identity).
    struct Rosenbrock {
        evaluations: usize,
    }

    impl Objective for Rosenbrock {
        fn value_gradient(&mut self, x: &[f64], grad: &mut [f64]) -> Result<f64> {
            self.evaluations += 1;
            let n = x.len();
            grad.fill(0.0);
            let mut v = 0.0;
            for i in 0..n - 1 {
                let (a, b) = (1.0 - x[i], x[i + 1] - x[i] * x[i]);
                v += a * a + 100.0 * b * b;
                grad[i] += -2.0 * a - 400.0 * x[i] * b;
                grad[i + 1] += 200.0 * b;
            }
            Ok(v)
        }
        fn retract(&mut self, _x: &mut [f64]) -> Result<bool> {
            Ok(true)
        }
        fn project(&mut self, _x: &[f64], _v: &mut [f64]) -> Result<()> {
            Ok(())
        }
    }

    /// A quadratic restricted to the plane `x_0 + x_1 + x_2 = 1` (retraction: orthogonal projection), whose
    /// constrained minimum is known in closed form.
    struct PlaneQuadratic;

    impl Objective for PlaneQuadratic {
        fn value_gradient(&mut self, x: &[f64], grad: &mut [f64]) -> Result<f64> {
            let w = [1.0, 2.0, 4.0];
            for i in 0..3 {
                grad[i] = 2.0 * w[i] * x[i];
            }
            Ok((0..3).map(|i| w[i] * x[i] * x[i]).sum())
        }
        fn retract(&mut self, x: &mut [f64]) -> Result<bool> {
            let shift = (x.iter().sum::<f64>() - 1.0) / 3.0;
            x.iter_mut().for_each(|v| *v -= shift);
            Ok(true)
        }
        fn project(&mut self, _x: &[f64], v: &mut [f64]) -> Result<()> {
            let mean = v.iter().sum::<f64>() / 3.0;
            v.iter_mut().for_each(|e| *e -= mean);
            Ok(())
        }
    }

    #[test]
    fn bfgs_minimises_rosenbrock() {
        let bfgs = Bfgs {
            initial_step: 0.1,
            min_step: 1e-12,
            max_iterations: 2000,
        };
        let mut f = Rosenbrock { evaluations: 0 };
        let mut x = vec![-1.2, 1.0, -0.5, 0.8];
        let start = f.value_gradient(&x, &mut [0.0; 4]).unwrap();
        let end = bfgs.minimize(&mut f, &mut x).unwrap();
        assert!(end.value <= start);
        for xi in &x {
            assert!((xi - 1.0).abs() < 1e-4, "{x:?} after {end:?}");
        }
        assert!(end.value < 1e-8, "{end:?}");
        // A superlinear method: far fewer iterations than steepest descent would need.
        assert!(end.iterations < 200, "{end:?}");
    }

    #[test]
    fn bfgs_respects_the_iteration_cap_and_the_step_floor() {
        let capped = Bfgs {
            initial_step: 0.1,
            min_step: 1e-12,
            max_iterations: 3,
        };
        let mut x = vec![-1.2, 1.0];
        let end = capped
            .minimize(&mut Rosenbrock { evaluations: 0 }, &mut x)
            .unwrap();
        assert_eq!((end.iterations, end.stop), (3, SearchStop::MaxIterations));
        // A floor above every possible step: no step is accepted.
        let coarse = Bfgs {
            initial_step: 0.1,
            min_step: 1.0,
            max_iterations: 100,
        };
        let mut x = vec![-1.2, 1.0];
        let end = coarse
            .minimize(&mut Rosenbrock { evaluations: 0 }, &mut x)
            .unwrap();
        assert_eq!(end.stop, SearchStop::StepTooSmall);
        assert_eq!(x, vec![-1.2, 1.0]);
    }

    #[test]
    fn bfgs_stays_on_a_constraint_and_finds_its_minimum() {
        let bfgs = Bfgs {
            initial_step: 0.1,
            min_step: 1e-12,
            max_iterations: 200,
        };
        let mut x = vec![1.0, 0.0, 0.0];
        let end = bfgs.minimize(&mut PlaneQuadratic, &mut x).unwrap();
        // Lagrange: w_i x_i = const, sum x_i = 1 -> x = (4, 2, 1) / 7.
        let want = [4.0 / 7.0, 2.0 / 7.0, 1.0 / 7.0];
        for (a, b) in x.iter().zip(want) {
            assert!((a - b).abs() < 1e-6, "{x:?} ({end:?})");
        }
        assert!((x.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(end.stop, SearchStop::Converged);
    }
}
