//! The stiffness-DoF study of section III.B.2: the local rank of the map (self-motion, k) -> K_C for
//! n = 6, 7, 10, 14 beside the count 2n - 6, and a degenerate model (arm on the yaw axis).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Result;
use vsa_kinematics::{
    Chain, JacobianFrame, RankTolerance, SvdWorkspace, TaskSpace, compute_jacobian_derivative,
};
use vsa_stiffness::{local_stiffness_rank, stiffness_dof_count};

use crate::experiment::{Context, Experiment, Value, val};

/// The experiment's name.
pub const NAME: &str = "dof";

/// One model's row.
pub struct Row {
    name: &'static str,
    n: usize,
    count_2n_minus_6: usize,
    parameters: usize,
    max_rank: usize,
    local_rank: usize,
    smallest_nonzero_sv: f64,
}

/// The experiment.
pub struct Dof;

/// The models and their postures.
fn cases(root: &Path) -> Result<Vec<(&'static str, Chain, Vec<f64>)>> {
    let load = |name: &str, tip: &str| {
        Chain::from_urdf_file(root.join(format!("fixtures/robots/{name}.urdf")), None, tip)
    };
    let q7 = [0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];
    let q10 = [0.2, -0.1, 0.4, 0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];
    let q14 = [
        0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2, 0.4, -0.6, 0.3, 1.1, -0.5, 0.7, 0.2,
    ];
    Ok(vec![
        (
            "ur5",
            load("ur5", "ur_tool")?,
            vec![0.3, -1.2, 1.4, -0.8, 1.2, 0.4],
        ),
        ("lwr4", load("lwr4", "lwr_flange")?, q7.to_vec()),
        (
            "lwr4_on_base",
            load("lwr4_on_base", "lwr_flange")?,
            q10.to_vec(),
        ),
        ("lwr4x2", load("lwr4x2", "b_lwr_flange")?, q14.to_vec()),
        // The arm on the yaw axis of its base (joint 1 collinear with the yaw joint): a degenerate model.
        (
            "lwr4_on_yaw_axis",
            load("lwr4_on_yaw_axis", "lwr_flange")?,
            q10.to_vec(),
        ),
    ])
}

fn row(name: &'static str, chain: &Chain, q: &[f64]) -> Result<Row> {
    let n = chain.dof();
    let mut data = chain.new_data();
    compute_jacobian_derivative(chain, &mut data, q, JacobianFrame::Tool)?;
    let j = TaskSpace::SPATIAL.jacobian(data.jacobian());
    let mut ws = SvdWorkspace::new(6, n);
    ws.decompose(&j)?;
    let nb = ws.nullspace(RankTolerance::Default);
    let k: Vec<f64> = (0..n).map(|i| 100.0 + 37.0 * i as f64).collect();
    let r = local_stiffness_rank(&j, data.dj_dq_tensor(), &TaskSpace::SPATIAL, &nb, &k)?;
    let c = stiffness_dof_count(n, 6);
    Ok(Row {
        name,
        n,
        count_2n_minus_6: c.stiffness_dof,
        parameters: c.parameters,
        max_rank: c.max_rank,
        local_rank: r.rank,
        smallest_nonzero_sv: r
            .singular_values
            .get(r.rank.saturating_sub(1))
            .copied()
            .unwrap_or(0.0),
    })
}

impl Experiment for Dof {
    type Data = Vec<Row>;

    fn compute(ctx: &Context<'_>) -> Result<Vec<Row>> {
        cases(ctx.root)?
            .iter()
            .map(|(name, chain, q)| row(name, chain, q))
            .collect()
    }

    fn write_data(rows: &Vec<Row>, out: &Path) -> Result<Vec<PathBuf>> {
        let mut csv = String::from(
            "robot,n,count_2n_minus_6,parameters,max_rank,local_rank,smallest_nonzero_sv\n",
        );
        for r in rows {
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{:e}",
                r.name,
                r.n,
                r.count_2n_minus_6,
                r.parameters,
                r.max_rank,
                r.local_rank,
                r.smallest_nonzero_sv
            );
        }
        let path = out.join("dof.csv");
        std::fs::write(&path, csv)?;
        Ok(vec![path])
    }

    fn plot(_: &Vec<Row>, _: &Path) -> Result<Vec<PathBuf>> {
        Ok(Vec::new())
    }

    fn prose(rows: &Vec<Row>) -> String {
        let mut table = String::from(
            "| robot | n | 2n - 6 | parameters | max rank (tr C_TR = 0) | local rank |\n|---|---|---|---|---|---|\n",
        );
        for r in rows {
            let _ = writeln!(
                table,
                "| {} | {} | {} | {} | {} | {} |",
                r.name, r.n, r.count_2n_minus_6, r.parameters, r.max_rank, r.local_rank
            );
        }
        format!(
            "## The stiffness-DoF question (section III.B.2)\n\n\
             The paper counts 2n - 6 stiffness degrees of freedom (n - 6 self-motion coordinates plus n joint \
             stiffnesses) against the 21 parameters of a 6 x 6 stiffness, so 14 joints would be needed, and notes \
             that surjectivity is not guaranteed. We measure the rank of the map (self-motion coordinates, ln k) -> \
             upper triangle of K_C at one posture from its analytic Jacobian (tool frame, k_i = 100 + 37 i).\n\n{table}\n\
             **Finding beyond the paper:** 21 is never reached. Revolute and prismatic columns are screws of pitch 0 \
             or infinity (v . w = 0), so the Cartesian compliance always satisfies tr(C_TR) = 0, one equation on the \
             21 entries for every posture and stiffness. The 14-DoF chain therefore reaches rank 20, not 21. The \
             degenerate model (arm joint 1 on the base's yaw axis, `fixtures/robots/lwr4_on_yaw_axis.urdf`) loses \
             2: the two equal Jacobian columns share one compliance and their opposite rotation is a self-motion \
             that changes nothing. Data: `dof.csv`.\n\n"
        )
    }

    fn values(rows: &Vec<Row>) -> Vec<Value> {
        rows.iter()
            .flat_map(|r| {
                [
                    val(format!("{}.local_rank", r.name), r.local_rank as f64, ""),
                    val(
                        format!("{}.count_2n_minus_6", r.name),
                        r.count_2n_minus_6 as f64,
                        "",
                    ),
                ]
            })
            .collect()
    }
}
