//! One scenario through both systems: the optimised Table I row of the 7-DoF arm and of the same arm on its
//! x-y-yaw platform, for one stiffness map.

use std::path::Path;

use anyhow::{Context, Result};
use nalgebra::{Translation3, Vector3};
use vsa_kinematics::random::SplitMix64;
use vsa_kinematics::{Chain, JacobianFrame, Pose, TaskSpace, compute_jacobian, rotation_from_rpy};
use vsa_nullspace::{
    OptimizeOptions, SelfMotionOptions, StiffnessFrame, StiffnessTask, nullspace_step, optimize,
    sample_manifold,
};
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, WeightMatrix, error_vector};

use super::maps::{Inner, StiffnessMap, Target, inner};
use super::space::Scenario;

/// The arm's mount on the platform at zero offset: 0.4 m above the floor (fixtures/robots/generate.py).
const MOUNT_HEIGHT: f64 = 0.4;
/// The mount origin as written in fixtures/robots/lwr4_on_base.urdf (replaced by the scenario's offset).
const MOUNT_ORIGIN: &str = "<origin xyz=\"0.2 0.0 0.4\" rpy=\"0.0 0.0 0.0\"/>";

/// The two robots of Table I.
pub struct Systems {
    /// The 7-DoF arm (fixtures/robots/lwr4.urdf).
    pub arm: Chain,
    /// The URDF text of the arm on its platform, with the mount origin to be replaced.
    platform_urdf: String,
}

impl Systems {
    /// Loads both fixtures from the repository root.
    pub fn load(root: &Path) -> Result<Self> {
        let arm =
            Chain::from_urdf_file(root.join("fixtures/robots/lwr4.urdf"), None, "lwr_flange")?;
        let path = root.join("fixtures/robots/lwr4_on_base.urdf");
        let platform_urdf = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        anyhow::ensure!(
            platform_urdf.contains(MOUNT_ORIGIN),
            "{}: the arm_mount origin is not `{MOUNT_ORIGIN}`",
            path.display()
        );
        Ok(Systems { arm, platform_urdf })
    }

    /// The platform URDF with the arm mounted `offset` m from the yaw axis.
    pub fn platform_urdf(&self, offset: f64) -> String {
        let origin =
            format!("<origin xyz=\"{offset:.6} 0.0 {MOUNT_HEIGHT}\" rpy=\"0.0 0.0 0.0\"/>");
        self.platform_urdf.replacen(MOUNT_ORIGIN, &origin, 1)
    }

    /// The 10-DoF chain with the arm mounted `offset` m from the yaw axis.
    pub fn platform(&self, offset: f64) -> Result<Chain> {
        Ok(Chain::from_urdf_str(
            &self.platform_urdf(offset),
            None,
            "lwr_flange",
        )?)
    }
}

/// How hard each system's posture search works.
#[derive(Debug, Clone, Copy)]
pub struct Effort {
    /// Representatives (exact map) or manifold samples (other maps) of the 7-DoF search.
    pub dof7: usize,
    /// The same for the 10-DoF search.
    pub dof10: usize,
    /// Seed of the manifold sampling.
    pub seed: u64,
}

/// One system's optimised result.
#[derive(Debug, Clone)]
pub struct SystemResult {
    /// Posture.
    pub q: Vec<f64>,
    /// Joint stiffness.
    pub k: Vec<f64>,
    /// Table I's five numbers: axis errors (deg; NaN if undefined), eigenvalue errors (%), coupling.
    pub row: [f64; 5],
    /// The map's objective relative to `||K_CD||_G`.
    pub relative_objective: f64,
}

/// Both systems' results.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The 7-DoF arm.
    pub dof7: SystemResult,
    /// The arm on its platform.
    pub dof10: SystemResult,
}

/// The tasks of the two systems: the same tool pose relative to the arm's base, `K_CD`, `G` and bounds.
pub fn tasks(sc: &Scenario, platform_dof: usize) -> Result<(StiffnessTask, StiffnessTask)> {
    let rot = rotation_from_rpy(sc.tool_rpy);
    let stiffness = CartesianStiffness::from_principal_axes(
        &rotation_from_rpy(sc.axes_rpy),
        sc.eigenvalues,
        sc.eigenvalues,
    )?;
    let task = |position: Vector3<f64>, n: usize| -> Result<StiffnessTask> {
        Ok(StiffnessTask {
            pose: Pose::from_parts(Translation3::from(position), rot),
            stiffness: stiffness.clone(),
            frame: StiffnessFrame::Tool,
            weights: WeightMatrix::paper_eq17(),
            bounds: JointStiffnessBounds::uniform(n, sc.k_min, sc.k_max)?,
        })
    };
    let mount = Vector3::new(sc.mount_offset, 0.0, MOUNT_HEIGHT);
    Ok((
        task(sc.position, 7)?,
        task(sc.position + mount, platform_dof)?,
    ))
}

/// Both systems for `sc` and `map`.
pub fn run(
    systems: &Systems,
    sc: &Scenario,
    map: StiffnessMap,
    effort: &Effort,
) -> Result<Outcome> {
    let platform = systems.platform(sc.mount_offset)?;
    let (t7, t10) = tasks(sc, platform.dof())?;
    Ok(Outcome {
        dof7: system(&systems.arm, &t7, map, effort.dof7, effort.seed)?,
        dof10: system(&platform, &t10, map, effort.dof10, effort.seed)?,
    })
}

/// One system: the posture search of `map` and Table I's row at its result.
pub fn system(
    chain: &Chain,
    task: &StiffnessTask,
    map: StiffnessMap,
    effort: usize,
    seed: u64,
) -> Result<SystemResult> {
    let scale = task.weights.norm(task.stiffness.matrix())?;
    let (q, found) = match map {
        StiffnessMap::Exact => {
            let opts = OptimizeOptions {
                representatives: effort,
                seed,
                ..OptimizeOptions::default()
            };
            let r = optimize(chain, task, &opts)?;
            let reported = CartesianStiffness::new(r.solution.cartesian.clone())?;
            let inner = Inner {
                objective: r.solution.objective,
                k: r.solution.k.clone(),
                reported,
            };
            (r.best.q, inner)
        }
        _ => derivative_free(chain, task, map, effort, seed)?,
    };
    let e = error_vector(&task.stiffness, &found.reported)?;
    let deg = |a: &vsa_stiffness::AxisError| a.angle_deg.unwrap_or(f64::NAN);
    Ok(SystemResult {
        q,
        k: found.k,
        row: [
            deg(&e.axis_t),
            deg(&e.axis_r),
            100.0 * e.rel_t,
            100.0 * e.rel_r,
            e.coupling,
        ],
        relative_objective: found.objective / scale,
    })
}

/// The inner solve of `map` at posture `q`.
fn at(chain: &Chain, task: &StiffnessTask, map: StiffnessMap, q: &[f64]) -> Result<Inner> {
    let mut data = chain.new_data();
    let j = compute_jacobian(chain, &mut data, q, JacobianFrame::Tool)?;
    let j = TaskSpace::SPATIAL.jacobian(j);
    let target = Target {
        stiffness: &task.stiffness,
        weights: &task.weights,
        bounds: &task.bounds,
    };
    inner(map, &j, &target)
}

/// Posture search for a map without gradients: the best of `samples` manifold samples, then a (1+1)
/// evolution strategy along random nullspace directions (each step projected back onto the pose) with the
/// one-fifth step rule, 60 steps.
fn derivative_free(
    chain: &Chain,
    task: &StiffnessTask,
    map: StiffnessMap,
    samples: usize,
    seed: u64,
) -> Result<(Vec<f64>, Inner)> {
    let qs = sample_manifold(chain, &task.pose, samples, seed)?;
    let mut best: Option<(Vec<f64>, Inner)> = None;
    for q in qs {
        if let Ok(v) = at(chain, task, map, &q)
            && best.as_ref().is_none_or(|(_, b)| v.objective < b.objective)
        {
            best = Some((q, v));
        }
    }
    let (mut q, mut cur) =
        best.ok_or_else(|| anyhow::anyhow!("no manifold sample could be evaluated"))?;
    let dim = chain.dof().saturating_sub(6);
    let mut rng = SplitMix64::new(seed ^ 0xD1B5_4A32_D192_ED03);
    let mut step = 0.2;
    for _ in 0..60 {
        let d: Vec<f64> = (0..dim).map(|_| rng.uniform() - 0.5).collect();
        let opts = SelfMotionOptions {
            step,
            ..SelfMotionOptions::default()
        };
        let trial = nullspace_step(chain, &task.pose, &q, &d, &opts)
            .ok()
            .and_then(|qn| at(chain, task, map, &qn).ok().map(|v| (qn, v)));
        match trial {
            Some((qn, v)) if v.objective < cur.objective => {
                q = qn;
                cur = v;
                step *= 1.5;
            }
            _ => step *= 0.85,
        }
        if step < 1e-3 {
            break;
        }
    }
    Ok((q, cur))
}
