//! Every robot fixture loaded from URDF and checked against the independent Pinocchio values in
//! `fixtures/reference/`, with its DoF, task dimension and the Jacobian singular values at a reference
//! posture: the foundation every figure stands on.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use serde::Deserialize;
use vsa_kinematics::{
    Chain, JacobianFrame, SvdWorkspace, TaskSpace, compute_jacobian, jacobian_time_derivative,
};

use crate::experiment::{Context, Experiment, Value, val};

/// The experiment's name.
pub const NAME: &str = "kinematics";

/// Robot fixtures: (name, tip link, task space).
const ROBOTS: &[(&str, &str, TaskSpace)] = &[
    ("planar2", "tip", TaskSpace::PLANAR_XY),
    ("ur5", "ur_tool", TaskSpace::SPATIAL),
    ("lwr4", "lwr_flange", TaskSpace::SPATIAL),
    ("panda", "panda_flange", TaskSpace::SPATIAL),
    ("lwr4_on_base", "lwr_flange", TaskSpace::SPATIAL),
    ("lwr4x2", "b_lwr_flange", TaskSpace::SPATIAL),
];

#[derive(Deserialize)]
struct RefFrames {
    world: Vec<Vec<f64>>,
    world_aligned: Vec<Vec<f64>>,
    tool: Vec<Vec<f64>>,
}

#[derive(Deserialize)]
struct RefCase {
    q: Vec<f64>,
    qdot: Vec<f64>,
    position: Vec<f64>,
    jacobian: RefFrames,
    jacobian_dot: RefFrames,
}

#[derive(Deserialize)]
struct Reference {
    tip: String,
    cases: Vec<RefCase>,
}

/// One robot's row.
pub struct Row {
    name: &'static str,
    dof: usize,
    task_dim: usize,
    /// Reference cases compared (0: no reference file).
    cases: usize,
    e_fk: f64,
    e_j: f64,
    e_jd: f64,
    sigma_min: f64,
    sigma_max: f64,
}

/// The experiment.
pub struct Kinematics;

fn max_abs_diff(a: &nalgebra::Matrix6xX<f64>, b: &[Vec<f64>]) -> f64 {
    let mut d: f64 = 0.0;
    for (r, row) in b.iter().enumerate() {
        for (c, x) in row.iter().enumerate() {
            d = d.max((a[(r, c)] - x).abs());
        }
    }
    d
}

/// Largest FK, Jacobian and J_dot errors over the reference cases: (cases, fk, J, J_dot).
fn against_reference(chain: &Chain, reference: &Reference) -> Result<(usize, f64, f64, f64)> {
    let mut data = chain.new_data();
    let (mut e_fk, mut e_j, mut e_jd) = (0.0f64, 0.0f64, 0.0f64);
    let mut jdot = nalgebra::Matrix6xX::zeros(chain.dof());
    for case in &reference.cases {
        for (frame, jr, jdr) in [
            (
                JacobianFrame::World,
                &case.jacobian.world,
                &case.jacobian_dot.world,
            ),
            (
                JacobianFrame::WorldAligned,
                &case.jacobian.world_aligned,
                &case.jacobian_dot.world_aligned,
            ),
            (
                JacobianFrame::Tool,
                &case.jacobian.tool,
                &case.jacobian_dot.tool,
            ),
        ] {
            let j = compute_jacobian(chain, &mut data, &case.q, frame)?;
            e_j = e_j.max(max_abs_diff(j, jr));
            let p = data.tool_pose().translation.vector;
            for k in 0..3 {
                e_fk = e_fk.max((p[k] - case.position[k]).abs());
            }
            jacobian_time_derivative(chain, &mut data, &case.q, &case.qdot, frame, &mut jdot)?;
            e_jd = e_jd.max(max_abs_diff(&jdot, jdr));
        }
    }
    Ok((reference.cases.len(), e_fk, e_j, e_jd))
}

/// Smallest and largest singular value of the task Jacobian at 40 % of the way from the lower to the upper
/// limit (capped at +-pi).
fn sigma_at_reference(chain: &Chain, task: TaskSpace) -> Result<(f64, f64)> {
    let mut data = chain.new_data();
    let q: Vec<f64> = chain
        .lower_limits()
        .iter()
        .zip(chain.upper_limits())
        .map(|(l, u)| {
            let (l, u) = (l.max(-std::f64::consts::PI), u.min(std::f64::consts::PI));
            l + 0.4 * (u - l)
        })
        .collect();
    let j = compute_jacobian(chain, &mut data, &q, JacobianFrame::WorldAligned)?;
    let jt = task.jacobian(j);
    let mut ws = SvdWorkspace::new(jt.nrows(), chain.dof());
    ws.decompose(&jt)?;
    let sv = ws.singular_values();
    Ok((
        sv.last().copied().unwrap_or(0.0),
        sv.first().copied().unwrap_or(0.0),
    ))
}

fn robot_row(root: &Path, name: &'static str, tip: &str, task: TaskSpace) -> Result<Row> {
    let urdf = root.join(format!("fixtures/robots/{name}.urdf"));
    let chain = Chain::from_urdf_file(&urdf, None, tip)?;
    let ref_path = root.join(format!("fixtures/reference/{name}.json"));
    let (cases, e_fk, e_j, e_jd) = if ref_path.exists() {
        let reference: Reference = serde_json::from_str(&std::fs::read_to_string(&ref_path)?)?;
        if reference.tip != tip {
            bail!(
                "{}: reference tip {} differs from {tip}",
                ref_path.display(),
                reference.tip
            );
        }
        against_reference(&chain, &reference)?
    } else {
        (0, 0.0, 0.0, 0.0)
    };
    let (sigma_min, sigma_max) = sigma_at_reference(&chain, task)?;
    Ok(Row {
        name,
        dof: chain.dof(),
        task_dim: task.dim(),
        cases,
        e_fk,
        e_j,
        e_jd,
        sigma_min,
        sigma_max,
    })
}

impl Experiment for Kinematics {
    type Data = Vec<Row>;

    fn compute(ctx: &Context<'_>) -> Result<Vec<Row>> {
        ROBOTS
            .iter()
            .map(|&(name, tip, task)| robot_row(ctx.root, name, tip, task))
            .collect()
    }

    fn write_data(rows: &Vec<Row>, out: &Path) -> Result<Vec<PathBuf>> {
        let mut csv = String::from(
            "robot,dof,task_dim,reference_cases,max_fk_error_m,max_jacobian_error,max_jdot_error,sigma_min,sigma_max\n",
        );
        for r in rows {
            let _ = writeln!(
                csv,
                "{},{},{},{},{:e},{:e},{:e},{},{}",
                r.name, r.dof, r.task_dim, r.cases, r.e_fk, r.e_j, r.e_jd, r.sigma_min, r.sigma_max
            );
        }
        let path = out.join("kinematics.csv");
        std::fs::write(&path, csv)?;
        Ok(vec![path])
    }

    fn plot(_: &Vec<Row>, _: &Path) -> Result<Vec<PathBuf>> {
        Ok(Vec::new())
    }

    fn prose(rows: &Vec<Row>) -> String {
        let mut table = String::from(
            "| robot | DoF | m | Pinocchio cases | max FK error (m) | max J error | max J_dot error | sigma_min / sigma_max at q_ref |\n\
             |---|---|---|---|---|---|---|---|\n",
        );
        for r in rows {
            let refcol = |x: f64| {
                if r.cases > 0 {
                    format!("{x:.1e}")
                } else {
                    "-".to_string()
                }
            };
            let _ = writeln!(
                table,
                "| {} | {} | {} | {} | {} | {} | {} | {:.4} / {:.4} |",
                r.name,
                r.dof,
                r.task_dim,
                r.cases,
                refcol(r.e_fk),
                refcol(r.e_j),
                refcol(r.e_jd),
                r.sigma_min,
                r.sigma_max
            );
        }
        format!(
            "## Kinematics foundation (all fixtures)\n\n\
             Every robot of `fixtures/robots/` loaded from its URDF; forward kinematics, the Jacobian in the \
             world, world-aligned and tool frames and its time derivative (from the closed-form dJ/dq tensor) \
             compared with Pinocchio 4.1 at the configurations stored in `fixtures/reference/` (generated by \
             `fixtures/reference/generate_pinocchio.py`). The paper itself reports no kinematic numbers; this \
             section shows that the figures to come stand on exact kinematics. Data: `kinematics.csv`.\n\n{table}\n"
        )
    }

    fn values(rows: &Vec<Row>) -> Vec<Value> {
        let mut values = Vec::new();
        for r in rows {
            values.push(val(format!("{}.dof", r.name), r.dof as f64, ""));
            if r.cases > 0 {
                values.push(val(format!("{}.max_fk_error", r.name), r.e_fk, "m"));
                values.push(val(
                    format!("{}.max_jacobian_error", r.name),
                    r.e_j,
                    "m/rad",
                ));
                values.push(val(format!("{}.max_jdot_error", r.name), r.e_jd, "m/rad^2"));
            }
            values.push(val(
                format!("{}.sigma_min_at_qref", r.name),
                r.sigma_min,
                "m/rad",
            ));
        }
        values
    }
}
