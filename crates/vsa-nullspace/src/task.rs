//! The task (pose + desired stiffness) and the evaluator of `B(q)`.

use nalgebra::DMatrix;
use vsa_kinematics::{
    Chain, JacobianFrame, KinematicsData, Pose, TaskSpace, compute_jacobian,
    compute_jacobian_derivative,
};
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, SolveOptions, StiffnessSolution, StiffnessSolver,
    WeightMatrix,
};

use crate::error::{NullspaceError, Result};

/// The frame the desired stiffness is given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StiffnessFrame {
    /// Tool axes at the tool point.
    #[default]
    Tool,
    /// Base axes at the tool point.
    World,
}

/// What a posture search is asked: a tool pose and a desired stiffness with its weights and joint bounds.
#[derive(Debug, Clone)]
pub struct StiffnessTask {
    /// Desired tool pose (base frame).
    pub pose: Pose,
    /// Desired stiffness (6 x 6), in `frame`.
    pub stiffness: CartesianStiffness,
    /// Frame of `stiffness`.
    pub frame: StiffnessFrame,
    /// Weights of the Frobenius norm.
    pub weights: WeightMatrix,
    /// Joint stiffness bounds.
    pub bounds: JointStiffnessBounds,
}

/// Evaluates `B(q) = ||K_C^best(q) - K_CD||_G`, reusing kinematics data, the stiffness solver and the last
/// optimal stiffness (warm starts) between calls. One evaluator per thread.
#[derive(Debug)]
pub struct Evaluator<'a> {
    chain: &'a Chain,
    task: &'a StiffnessTask,
    data: KinematicsData,
    jt: DMatrix<f64>,
    solver: StiffnessSolver,
    solution: StiffnessSolution,
    warm: bool,
    options: SolveOptions,
    evaluations: usize,
}

impl<'a> Evaluator<'a> {
    /// An evaluator for `task` on `chain`.
    pub fn new(chain: &'a Chain, task: &'a StiffnessTask) -> Result<Self> {
        if task.bounds.len() != chain.dof() {
            return Err(NullspaceError::Stiffness(
                vsa_stiffness::StiffnessError::DimensionMismatch {
                    what: "joint stiffness bounds (one per joint)",
                    expected: chain.dof().to_string(),
                    got: task.bounds.len().to_string(),
                },
            ));
        }
        let mut data = chain.new_data();
        let q0 = chain.neutral_configuration();
        let j = compute_jacobian(chain, &mut data, &q0, JacobianFrame::Tool)?;
        let jt = TaskSpace::SPATIAL.jacobian(j);
        Ok(Evaluator {
            chain,
            task,
            data,
            jt,
            solver: StiffnessSolver::new(),
            solution: StiffnessSolution {
                k: Vec::new(),
                objective: f64::INFINITY,
                cartesian: DMatrix::zeros(0, 0),
                bounds: Vec::new(),
                method: vsa_stiffness::MethodUsed::Global,
                iterations: 0,
                evaluations: 0,
                starts: 0,
                stop: vsa_stiffness::StopReason::MaxIterations,
                kkt_residual: f64::INFINITY,
                errors: None,
            },
            warm: false,
            options: SolveOptions {
                error_vector: false,
                ..SolveOptions::default()
            },
            evaluations: 0,
        })
    }

    /// The chain.
    pub fn chain(&self) -> &'a Chain {
        self.chain
    }

    /// The task.
    pub fn task(&self) -> &'a StiffnessTask {
        self.task
    }

    /// Number of `B(q)` evaluations so far.
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// Switches to another task on the same chain (a moved pose or desired stiffness), keeping the warm
    /// start of the inner stiffness solve. Errors if the bounds do not fit the chain.
    pub fn set_task(&mut self, task: &'a StiffnessTask) -> Result<()> {
        if task.bounds.len() != self.chain.dof() {
            return Err(NullspaceError::Stiffness(
                vsa_stiffness::StiffnessError::DimensionMismatch {
                    what: "joint stiffness bounds (one per joint)",
                    expected: self.chain.dof().to_string(),
                    got: task.bounds.len().to_string(),
                },
            ));
        }
        self.task = task;
        Ok(())
    }

    /// Forgets the warm start: the next evaluation runs the global stiffness solve.
    pub fn reset_warm_start(&mut self) {
        self.warm = false;
    }

    /// `B(q)`. The first call (and the first after [`Evaluator::reset_warm_start`]) runs the global stiffness
    /// solve, later calls warm-start from the previous optimum.
    pub fn objective(&mut self, q: &[f64]) -> Result<f64> {
        self.evaluations += 1;
        let frame = match self.task.frame {
            StiffnessFrame::Tool => JacobianFrame::Tool,
            StiffnessFrame::World => JacobianFrame::WorldAligned,
        };
        let j = compute_jacobian(self.chain, &mut self.data, q, frame)?;
        TaskSpace::SPATIAL.select_jacobian(j, &mut self.jt);
        let t = self.task;
        if self.warm {
            let k0 = std::mem::take(&mut self.solution.k);
            let r = self.solver.solve_warm_into(
                &self.jt,
                &t.stiffness,
                &t.weights,
                &t.bounds,
                &k0,
                &self.options,
                &mut self.solution,
            );
            if r.is_err() {
                self.solution.k = k0;
            }
            r?;
        } else {
            self.solver.solve_into(
                &self.jt,
                &t.stiffness,
                &t.weights,
                &t.bounds,
                &self.options,
                &mut self.solution,
            )?;
            self.warm = true;
        }
        Ok(self.solution.objective)
    }

    /// The full stiffness solution at `q` with the global solve and the error vector (for reporting).
    pub fn solve_full(&mut self, q: &[f64]) -> Result<StiffnessSolution> {
        let frame = match self.task.frame {
            StiffnessFrame::Tool => JacobianFrame::Tool,
            StiffnessFrame::World => JacobianFrame::WorldAligned,
        };
        let j = compute_jacobian(self.chain, &mut self.data, q, frame)?;
        TaskSpace::SPATIAL.select_jacobian(j, &mut self.jt);
        let t = self.task;
        Ok(self.solver.solve(
            &self.jt,
            &t.stiffness,
            &t.weights,
            &t.bounds,
            &SolveOptions::default(),
        )?)
    }

    /// `B(q)` and its gradient with respect to all joints, by the envelope theorem: at the inner optimum
    /// `k*(q)` (KKT: free joints have zero gradient, joints on a bound keep their value under small posture
    /// changes), `dB/dq_l = (1 / 2B) d f / dq_l` at fixed `k*`, with `f = ||K_C - K_CD||_G^2`,
    /// `dK_C/dq_l = -K_C (sum_i c_i (dJ_i/dq_l J_i^T + J_i dJ_i/dq_l^T)) K_C` from the closed-form dJ/dq.
    /// The inner solve follows [`Evaluator::objective`] (global first, then warm).
    pub fn objective_and_gradient(&mut self, q: &[f64]) -> Result<(f64, Vec<f64>)> {
        let b = self.objective(q)?;
        let frame = match self.task.frame {
            StiffnessFrame::Tool => JacobianFrame::Tool,
            StiffnessFrame::World => JacobianFrame::WorldAligned,
        };
        compute_jacobian_derivative(self.chain, &mut self.data, q, frame)?;
        let n = self.chain.dof();
        let kc = &self.solution.cartesian;
        let e = (kc - self.task.stiffness.matrix()).component_mul(self.task.weights.matrix());
        let c: Vec<f64> = self
            .solution
            .k
            .iter()
            .map(|k| if k.is_finite() { 1.0 / k } else { 0.0 })
            .collect();
        let tensor = self.data.dj_dq_tensor();
        let mut grad = vec![0.0; n];
        // <E, -K dC K> = -<K E K, dC> (K symmetric); with M = K E K: <M, dC> = 2 sum_i c_i dJ_i^T M J_i.
        let m = kc * &e * kc;
        let mm = 0.5 * (&m + m.transpose());
        for (l, gl) in grad.iter_mut().enumerate() {
            let mut s = 0.0;
            for i in 0..n {
                if c[i] == 0.0 {
                    continue;
                }
                let dji = nalgebra::Vector6::from_fn(|r, _| tensor[(r, l * n + i)]);
                let ji = self.jt.column(i);
                let mj = &mm * ji;
                s += 2.0 * c[i] * dji.dot(&mj);
            }
            // df/dq_l = 2 <E, dK/dq_l> = -2 <M, dC/dq_l>.
            let df = -2.0 * s;
            *gl = if b > 0.0 { df / (2.0 * b) } else { 0.0 };
        }
        Ok((b, grad))
    }

    /// The last optimal joint stiffness.
    pub fn last_stiffness(&self) -> &[f64] {
        &self.solution.k
    }
}
