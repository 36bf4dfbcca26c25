//! [`TrackingSolver`]: a cold solve once, warm re-solves from the previous optimum afterwards.

use nalgebra::DMatrix;

use super::{SolveOptions, StiffnessSolution, StiffnessSolver, WarmStart};
use crate::error::Result;
use crate::types::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};

/// A bounded stiffness solve that follows a slowly changing problem (a moving posture or target): the first
/// solve, and the first after [`TrackingSolver::reset`], uses `options` as given (by default the global
/// multi-start for n > m); later solves warm-start from the previous optimum
/// ([`StiffnessSolver::solve_warm_into`]). What a posture search or a Cartesian control loop calls at every
/// step; allocates nothing after the first solve.
#[derive(Debug)]
pub struct TrackingSolver {
    /// The solver and its workspaces.
    solver: StiffnessSolver,
    /// The last solution; its `k` is the warm start of the next solve.
    solution: StiffnessSolution,
    /// The warm start of the solve under way (a copy of `solution.k`, which the solve overwrites), kept
    /// between solves so that its capacity is reused.
    k0: Vec<f64>,
    /// Whether the next solve is warm.
    warm: bool,
    /// Options of every solve (the cold one uses `options.method`).
    pub options: SolveOptions,
}

impl TrackingSolver {
    /// A tracking solver with these options.
    pub fn new(options: SolveOptions) -> Self {
        TrackingSolver {
            solver: StiffnessSolver::new(),
            solution: StiffnessSolution::default(),
            k0: Vec::new(),
            warm: false,
            options,
        }
    }

    /// Solves for `j` and `target`: cold the first time, warm afterwards. On an error of a warm solve the
    /// previous warm start is kept.
    pub fn solve(
        &mut self,
        j: &DMatrix<f64>,
        target: &CartesianStiffness,
        weights: &WeightMatrix,
        bounds: &JointStiffnessBounds,
    ) -> Result<&StiffnessSolution> {
        if self.warm {
            self.k0.clear();
            self.k0.extend_from_slice(&self.solution.k);
            let r = self.solver.solve_warm_into(
                j,
                target,
                weights,
                bounds,
                WarmStart {
                    k0: &self.k0,
                    options: &self.options,
                },
                &mut self.solution,
            );
            if r.is_err() {
                self.solution.k.clear();
                self.solution.k.extend_from_slice(&self.k0);
            }
            r?;
        } else {
            self.solver.solve_into(
                j,
                target,
                weights,
                bounds,
                &self.options,
                &mut self.solution,
            )?;
            // The warm start's buffer gets its capacity now, so no later solve allocates it.
            self.k0.clear();
            self.k0.reserve(self.solution.k.len());
            self.warm = true;
        }
        Ok(&self.solution)
    }

    /// A fresh solve with other options that leaves the tracked state alone (e.g. a global solve with the
    /// error vector for reporting).
    pub fn solve_fresh(
        &mut self,
        j: &DMatrix<f64>,
        target: &CartesianStiffness,
        weights: &WeightMatrix,
        bounds: &JointStiffnessBounds,
        options: &SolveOptions,
    ) -> Result<StiffnessSolution> {
        self.solver.solve(j, target, weights, bounds, options)
    }

    /// Forgets the warm start: the next solve is cold.
    pub fn reset(&mut self) {
        self.warm = false;
    }

    /// Makes `k` the warm start of the next solve (without solving).
    pub fn set_warm_start(&mut self, k: &[f64]) {
        self.solution.k.clear();
        self.solution.k.extend_from_slice(k);
        self.warm = true;
    }

    /// The last solution.
    pub fn solution(&self) -> &StiffnessSolution {
        &self.solution
    }
}
