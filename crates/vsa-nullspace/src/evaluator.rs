//! The evaluator of `B(q)` and of its envelope-theorem gradient, one per worker.

use nalgebra::{DMatrix, Matrix6, Matrix6xX, Vector6};
use vsa_kinematics::{
    Chain, JacobianFrame, KinematicsData, TaskSpace, compute_jacobian, compute_jacobian_derivative,
};
use vsa_stiffness::{SolveMethod, SolveOptions, StiffnessSolution, TrackingSolver};

use crate::error::{NullspaceError, Result};
use crate::task::{StiffnessFrame, StiffnessTask};

/// Evaluates `B(q) = ||K_C^best(q) - K_CD||_G`, reusing kinematics data, the stiffness solver and the last
/// optimal stiffness (warm starts) between calls. One evaluator per thread. Once the first evaluation has
/// sized the inner stiffness solve's buffers, [`Evaluator::objective`] and
/// [`Evaluator::objective_and_gradient`] allocate nothing, warm or cold (also after
/// [`Evaluator::set_task`], [`Evaluator::reset_warm_start`] and [`Evaluator::set_warm_stiffness`]).
#[derive(Debug)]
pub struct Evaluator<'a> {
    chain: &'a Chain,
    task: &'a StiffnessTask,
    data: KinematicsData,
    /// The task Jacobian (6 x n) at the last evaluated posture.
    jt: DMatrix<f64>,
    /// `M J_i` for every joint `i` (gradient scratch, 6 x n).
    mj: Matrix6xX<f64>,
    tracking: TrackingSolver,
    evaluations: usize,
}

impl<'a> Evaluator<'a> {
    /// An evaluator for `task` on `chain`. Errors if the bounds do not fit the chain.
    pub fn new(chain: &'a Chain, task: &'a StiffnessTask) -> Result<Self> {
        task.check(chain)?;
        let n = chain.dof();
        Ok(Evaluator {
            chain,
            task,
            data: chain.new_data(),
            jt: DMatrix::zeros(6, n),
            mj: Matrix6xX::zeros(n),
            tracking: TrackingSolver::new(SolveOptions {
                error_vector: false,
                ..SolveOptions::default()
            }),
            evaluations: 0,
        })
    }

    /// The Jacobian frame of the task's stiffness.
    fn frame(&self) -> JacobianFrame {
        match self.task.frame {
            StiffnessFrame::Tool => JacobianFrame::Tool,
            StiffnessFrame::World => JacobianFrame::WorldAligned,
        }
    }

    /// The task Jacobian at `q` (in the task's frame) into `self.jt`.
    fn load_jacobian(&mut self, q: &[f64]) -> Result<()> {
        let frame = self.frame();
        let j = compute_jacobian(self.chain, &mut self.data, q, frame)?;
        TaskSpace::SPATIAL.select_jacobian(j, &mut self.jt);
        Ok(())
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
        task.check(self.chain)?;
        self.task = task;
        Ok(())
    }

    /// The algorithm of the inner stiffness solve on a cold start (the first evaluation and the first after
    /// [`Evaluator::reset_warm_start`]); default [`SolveMethod::Global`] (the multi-start global mode of
    /// `vsa-stiffness`). [`SolveMethod::Local`] (one solve from the compliance fit, about 8x cheaper) is what
    /// the screening phase of the full optimisation uses.
    pub fn set_cold_solve_method(&mut self, method: SolveMethod) {
        self.tracking.options.method = method;
    }

    /// Forgets the warm start: the next evaluation runs the cold (by default global) stiffness solve.
    pub fn reset_warm_start(&mut self) {
        self.tracking.reset();
    }

    /// `B(q)`. The first call (and the first after [`Evaluator::reset_warm_start`]) runs the global stiffness
    /// solve, later calls warm-start from the previous optimum.
    pub fn objective(&mut self, q: &[f64]) -> Result<f64> {
        self.load_jacobian(q)?;
        self.solve_loaded()
    }

    /// The inner stiffness solve for the Jacobian in `self.jt`; counts one evaluation.
    fn solve_loaded(&mut self) -> Result<f64> {
        self.evaluations += 1;
        let t = self.task;
        let sol = self
            .tracking
            .solve(&self.jt, &t.stiffness, &t.weights, &t.bounds)?;
        Ok(sol.objective)
    }

    /// The full stiffness solution at `q` with the global solve and the error vector (for reporting).
    pub fn solve_full(&mut self, q: &[f64]) -> Result<StiffnessSolution> {
        self.load_jacobian(q)?;
        let t = self.task;
        Ok(self.tracking.solve_fresh(
            &self.jt,
            &t.stiffness,
            &t.weights,
            &t.bounds,
            &SolveOptions::default(),
        )?)
    }

    /// `B(q)`, with its gradient with respect to all joints written into `grad` (length n), by the envelope
    /// theorem: at the inner optimum `k*(q)` (KKT: free joints have zero gradient, joints on a bound keep their
    /// value under small posture changes), `dB/dq_l = (1 / 2B) d f / dq_l` at fixed `k*`, with
    /// `f = ||K_C - K_CD||_G^2`, `dK_C/dq_l = -K_C (sum_i c_i (dJ_i/dq_l J_i^T + J_i dJ_i/dq_l^T)) K_C` from
    /// the closed-form dJ/dq. The inner solve follows [`Evaluator::objective`] (global first, then warm).
    pub fn objective_and_gradient(&mut self, q: &[f64], grad: &mut [f64]) -> Result<f64> {
        let n = self.chain.dof();
        if grad.len() != n {
            return Err(NullspaceError::Kinematics(
                vsa_kinematics::KinematicsError::DimensionMismatch {
                    what: "gradient buffer (one entry per joint)",
                    expected: n,
                    got: grad.len(),
                },
            ));
        }
        // One kinematics pass: the derivative tensor call fills the Jacobian too.
        let frame = self.frame();
        compute_jacobian_derivative(self.chain, &mut self.data, q, frame)?;
        TaskSpace::SPATIAL.select_jacobian(self.data.jacobian(), &mut self.jt);
        let b = self.solve_loaded()?;
        let sol = self.tracking.solution();
        let kc = Matrix6::from_fn(|r, c| sol.cartesian[(r, c)]);
        let (kd, w) = (self.task.stiffness.matrix(), self.task.weights.matrix());
        let e = Matrix6::from_fn(|r, c| (kc[(r, c)] - kd[(r, c)]) * w[(r, c)]);
        // <E, -K dC K> = -<K E K, dC> (K symmetric); with M = K E K: <M, dC> = 2 sum_i c_i dJ_i^T M J_i.
        let m = kc * e * kc;
        let mm = 0.5 * (m + m.transpose());
        for i in 0..n {
            let ji = Vector6::from_fn(|r, _| self.jt[(r, i)]);
            self.mj.set_column(i, &(mm * ji));
        }
        let tensor = self.data.dj_dq_tensor();
        for (l, gl) in grad.iter_mut().enumerate() {
            let mut s = 0.0;
            for (i, k) in sol.k.iter().enumerate() {
                // Rigid joints (infinite stiffness) have zero compliance.
                if !k.is_finite() {
                    continue;
                }
                let dji = tensor.column(l * n + i);
                s += 2.0 * (1.0 / k) * dji.dot(&self.mj.column(i));
            }
            // df/dq_l = 2 <E, dK/dq_l> = -2 <M, dC/dq_l>.
            let df = -2.0 * s;
            *gl = if b > 0.0 { df / (2.0 * b) } else { 0.0 };
        }
        Ok(b)
    }

    /// Makes `k` the warm start of the next evaluation (e.g. the stiffness of the last accepted posture after
    /// a rejected trial), without an evaluation. Errors if `k` does not have one entry per joint.
    pub fn set_warm_stiffness(&mut self, k: &[f64]) -> Result<()> {
        if k.len() != self.chain.dof() {
            return Err(NullspaceError::Kinematics(
                vsa_kinematics::KinematicsError::DimensionMismatch {
                    what: "warm-start joint stiffness (one entry per joint)",
                    expected: self.chain.dof(),
                    got: k.len(),
                },
            ));
        }
        self.tracking.set_warm_start(k);
        Ok(())
    }

    /// The error vector of eq. (11) of the stiffness `k` at posture `q` against the task's desired stiffness.
    pub fn error_vector_at(&mut self, q: &[f64], k: &[f64]) -> Result<vsa_stiffness::ErrorVector> {
        self.load_jacobian(q)?;
        let kc = vsa_stiffness::cartesian_stiffness(&self.jt, k)?;
        Ok(vsa_stiffness::error_vector(&self.task.stiffness, &kc)?)
    }

    /// The last optimal joint stiffness.
    pub fn last_stiffness(&self) -> &[f64] {
        &self.tracking.solution().k
    }
}
