//! The task (pose + desired stiffness) and the evaluator of `B(q)`.

use nalgebra::DMatrix;
use vsa_kinematics::{
    Chain, JacobianFrame, KinematicsData, Pose, TaskSpace, compute_jacobian,
    compute_jacobian_derivative,
};
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, SolveMethod, SolveOptions, StiffnessSolution,
    TrackingSolver, WeightMatrix,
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
    tracking: TrackingSolver,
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

    /// The algorithm of the inner stiffness solve on a cold start (the first evaluation and the first after
    /// [`Evaluator::reset_warm_start`]); default [`SolveMethod::Global`] (the multi-start global mode of
    /// `vsa-stiffness`). [`SolveMethod::Local`] (one solve from the compliance fit, about 8x cheaper) is what the
    /// screening phase of [`crate::optimize`] uses.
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

    /// `B(q)` and its gradient with respect to all joints, by the envelope theorem: at the inner optimum
    /// `k*(q)` (KKT: free joints have zero gradient, joints on a bound keep their value under small posture
    /// changes), `dB/dq_l = (1 / 2B) d f / dq_l` at fixed `k*`, with `f = ||K_C - K_CD||_G^2`,
    /// `dK_C/dq_l = -K_C (sum_i c_i (dJ_i/dq_l J_i^T + J_i dJ_i/dq_l^T)) K_C` from the closed-form dJ/dq.
    /// The inner solve follows [`Evaluator::objective`] (global first, then warm).
    pub fn objective_and_gradient(&mut self, q: &[f64]) -> Result<(f64, Vec<f64>)> {
        // One kinematics pass: the derivative tensor call fills the Jacobian too.
        let frame = self.frame();
        compute_jacobian_derivative(self.chain, &mut self.data, q, frame)?;
        TaskSpace::SPATIAL.select_jacobian(self.data.jacobian(), &mut self.jt);
        let b = self.solve_loaded()?;
        let n = self.chain.dof();
        let sol = self.tracking.solution();
        let kc = &sol.cartesian;
        let e = (kc - self.task.stiffness.matrix()).component_mul(self.task.weights.matrix());
        let c: Vec<f64> = sol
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

    /// Makes `k` the warm start of the next evaluation (e.g. the stiffness of the last accepted posture after a
    /// rejected trial), without an evaluation. Ignored if `k` has the wrong length.
    pub fn set_warm_stiffness(&mut self, k: &[f64]) {
        if k.len() == self.chain.dof() {
            self.tracking.set_warm_start(k);
        }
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

impl StiffnessTask {
    /// A seeded random task on `chain`, the benchmark set of the tests, benches and the method comparison: the
    /// pose of a uniform random configuration inside the limits (capped at +-pi, joints 2 and 4 of the chain
    /// kept 0.3 rad away from zero so that the pose is not at a stretched-arm singularity), desired principal
    /// axes uniformly random (a random unit quaternion), translational eigenvalues log-uniform in
    /// [300, 3000] N/m and rotational ones in [20, 200] Nm/rad, tool frame, the weights of eq. (17) and bounds
    /// [10, 1e4] for every joint.
    pub fn random(chain: &Chain, seed: u64) -> Result<Self> {
        use nalgebra::{Quaternion, Rotation3, UnitQuaternion};
        let mut rng = seed ^ 0x7A5C_0000_0000_0017;
        let mut u = || crate::manifold::uniform(&mut rng);
        let q: Vec<f64> = chain
            .lower_limits()
            .iter()
            .zip(chain.upper_limits())
            .enumerate()
            .map(|(i, (l, h))| {
                let (l, h) = (l.max(-std::f64::consts::PI), h.min(std::f64::consts::PI));
                let x = l + (h - l) * u();
                if (i == 1 || i == 3) && x.abs() < 0.3 {
                    if x < 0.0 {
                        (x - 0.3).max(l)
                    } else {
                        (x + 0.3).min(h)
                    }
                } else {
                    x
                }
            })
            .collect();
        let mut data = chain.new_data();
        let pose = *vsa_kinematics::forward_kinematics(chain, &mut data, &q)?;
        let g: Vec<f64> = (0..4)
            .map(|_| {
                let (a, b) = (u().max(1e-300), u());
                (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
            })
            .collect();
        let axes: Rotation3<f64> =
            UnitQuaternion::from_quaternion(Quaternion::new(g[0], g[1], g[2], g[3]))
                .to_rotation_matrix();
        let mut logu = |lo: f64, hi: f64| (lo.ln() + (hi.ln() - lo.ln()) * u()).exp();
        let lt = [
            logu(300.0, 3000.0),
            logu(300.0, 3000.0),
            logu(300.0, 3000.0),
        ];
        let lr = [logu(20.0, 200.0), logu(20.0, 200.0), logu(20.0, 200.0)];
        Ok(StiffnessTask {
            pose,
            stiffness: CartesianStiffness::from_principal_axes(&axes, lt, lr)?,
            frame: StiffnessFrame::Tool,
            weights: WeightMatrix::paper_eq17(),
            bounds: JointStiffnessBounds::uniform(chain.dof(), 10.0, 1e4)?,
        })
    }
}
