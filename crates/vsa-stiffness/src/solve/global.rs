//! The global mode for n > m: several starts (the compliance fit, exact fits on m-joint subsets, seeded
//! log-uniform random starts), a few iterations from each, the most promising half continued, the best
//! polished to full convergence (successive halving).

use vsa_kinematics::random::SplitMix64;

use super::fit::FitSpace;
use super::local::{LAMBDA_WARM, LocalSettings};
use super::solver::StiffnessSolver;
use super::{MethodUsed, SolveOptions, StiffnessSolution};
use crate::error::Result;

/// Records of the global mode's starts.
#[derive(Debug, Clone, Default)]
pub(super) struct GlobalWorkspace {
    /// Random-start baseline: `ln` of `diag(J^T K_CD J)` clamped into the bounds (n).
    base: Vec<f64>,
    /// Objective after the probe iterations of every start that could be evaluated (one per start).
    probe_f: Vec<f64>,
    /// Whether that start already converged (one per start).
    probe_converged: Vec<bool>,
    /// Its end point in log-stiffness (n per start, start after start).
    probe_u: Vec<f64>,
    /// The starts sorted by `probe_f` (ties in start order).
    probe_order: Vec<usize>,
    /// The best continued end point (n).
    best: Vec<f64>,
}

impl GlobalWorkspace {
    /// Buffers for n joints (the per-start records grow to the number of starts on the first solve).
    pub(super) fn sized(n: usize) -> Self {
        GlobalWorkspace {
            base: vec![0.0; n],
            best: vec![0.0; n],
            ..GlobalWorkspace::default()
        }
    }
}

/// Position (among `len` compliant joints) of the dropped window of the global mode's `c`-th subset candidate:
/// the first `budget` candidates spread over the chain (`s * len / budget`), then every other position in
/// order.
fn window_start(c: usize, len: usize, budget: usize) -> usize {
    if c < budget {
        return (c * len) / budget;
    }
    let spread = |p: usize| (0..budget).any(|s| (s * len) / budget == p);
    (0..len)
        .filter(|&p| !spread(p))
        .nth(c - budget)
        .unwrap_or(0)
}

impl StiffnessSolver {
    /// The global mode on the prepared problem, into `out`.
    pub(super) fn global(
        &mut self,
        options: &SolveOptions,
        out: &mut StiffnessSolution,
    ) -> Result<()> {
        let (m, n) = (self.problem.m, self.problem.n);
        let starts = if options.starts == 0 {
            8 + 2 * (n - m)
        } else {
            options.starts
        };
        let settings = |max_iterations| LocalSettings {
            max_iterations,
            kkt_tolerance: options.kkt_tolerance,
            lambda0: LAMBDA_WARM,
            hessian: options.hessian,
        };
        let mut total_its =
            self.probe_starts(starts, options.seed, &settings(options.probe_iterations))?;
        let (best_f, its) = self.continue_best_half(&settings(options.start_iterations))?;
        total_its += its;
        if !best_f.is_finite() {
            return Err(self.problem.rank_error());
        }
        self.u.copy_from_slice(&self.global.best);
        let run = self.lm.run(
            &self.problem,
            &mut self.eval,
            &mut self.u,
            &settings(options.max_iterations),
        )?;
        total_its += run.iterations;
        let report = super::solver::Report {
            method: MethodUsed::Global,
            iterations: total_its,
            starts,
            stop: run.stop,
        };
        self.finish(&report, options.error_vector, out)
    }

    /// Phase 1: `starts` starts, each scaled to the target and run for a few iterations; the end points go
    /// into the workspace's probe records. Returns the iterations.
    fn probe_starts(&mut self, starts: usize, seed: u64, probe: &LocalSettings) -> Result<usize> {
        let (m, n) = (self.problem.m, self.problem.n);
        let mut rng = SplitMix64::new(seed ^ 0x5EED_0F57_1FF0_0000);
        let mut total_its = 0;
        for i in 0..n {
            self.global.base[i] = self.problem.log_baseline(i);
        }
        // Exact subset solves: m compliant joints, the others (nearly) rigid. Candidates drop a window of
        // (compliant - m) consecutive joints at every position, the first ones spread over the chain;
        // singular subsets are skipped.
        let compliant = self.problem.compliant;
        let subset_budget = if n > m { ((starts - 1) / 3).min(3) } else { 0 };
        let candidates = if subset_budget > 0 && compliant > m {
            compliant
        } else {
            0
        };
        // Capacity for every start (allocates only when the number of starts grows).
        let g = &mut self.global;
        g.probe_f.clear();
        g.probe_f.reserve(starts);
        g.probe_converged.clear();
        g.probe_converged.reserve(starts);
        g.probe_u.clear();
        g.probe_u.reserve(starts * n);
        g.probe_order.clear();
        g.probe_order.reserve(starts);
        let (mut next_candidate, mut subsets_used) = (0, 0);
        for s in 0..starts {
            let mut started = false;
            if s == 0 {
                total_its += self
                    .fits
                    .fit(&self.problem, FitSpace::Compliance, &mut self.u);
                started = true;
            }
            while !started && subsets_used < subset_budget && next_candidate < candidates {
                let startpos = window_start(next_candidate, compliant, subset_budget);
                next_candidate += 1;
                if self.fits.subset_fit(&self.problem, startpos, &mut self.u) {
                    subsets_used += 1;
                    started = true;
                }
            }
            if !started {
                let p = &self.problem;
                for i in 0..n {
                    let r = rng.uniform() * 2.0 - 1.0;
                    self.u[i] =
                        (self.global.base[i] + r * 30f64.ln() * 1.5).clamp(p.lo[i], p.hi[i]);
                }
            }
            if !self.eval.scale_start(&self.problem, &mut self.u) {
                continue;
            }
            let run = self
                .lm
                .run(&self.problem, &mut self.eval, &mut self.u, probe)?;
            total_its += run.iterations;
            let g = &mut self.global;
            g.probe_f.push(run.f);
            g.probe_converged
                .push(run.stop == super::StopReason::Converged);
            g.probe_u.extend_from_slice(&self.u);
        }
        Ok(total_its)
    }

    /// Phase 2 (successive halving): continues the most promising half of the probes (at least 2) to the
    /// iteration cap of a start and keeps the best end point in the workspace. Returns its objective (infinite
    /// if no start could be evaluated) and the iterations.
    fn continue_best_half(&mut self, cont: &LocalSettings) -> Result<(f64, usize)> {
        let n = self.problem.n;
        let g = &mut self.global;
        let probes = g.probe_f.len();
        g.probe_order.clear();
        g.probe_order.extend(0..probes);
        let pf = &g.probe_f;
        g.probe_order
            .sort_unstable_by(|&a, &b| pf[a].total_cmp(&pf[b]).then(a.cmp(&b)));
        let keep = probes.div_ceil(2).max(2).min(probes);
        let (mut best_f, mut total_its) = (f64::INFINITY, 0);
        for rank in 0..keep {
            let at = self.global.probe_order[rank];
            self.u
                .copy_from_slice(&self.global.probe_u[at * n..(at + 1) * n]);
            let f = if self.global.probe_converged[at] {
                self.global.probe_f[at]
            } else {
                let run = self
                    .lm
                    .run(&self.problem, &mut self.eval, &mut self.u, cont)?;
                total_its += run.iterations;
                run.f
            };
            if f < best_f {
                best_f = f;
                self.global.best.copy_from_slice(&self.u);
            }
        }
        Ok((best_f, total_its))
    }
}
