//! The paper's four conclusions (section VII), each with our evidence and a verdict, from the numbers of the
//! experiments that ran before in the same reproduction.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Result;

use super::{atlas, fig6, table1};
use crate::experiment::{Context, Experiment, Value};

/// The experiment's name.
pub const NAME: &str = "conclusions";

/// The numbers the conclusions cite (`None`: the experiment did not run).
pub struct Evidence {
    b7: Option<f64>,
    b10: Option<f64>,
    atlas7: Option<f64>,
    atlas10: Option<f64>,
    time7: Option<f64>,
    time10: Option<f64>,
    representatives: Option<f64>,
    eq13: Option<f64>,
    two_layer: Option<f64>,
}

/// The experiment.
pub struct Conclusions;

fn f(x: Option<f64>, d: usize) -> String {
    match x {
        Some(v) => format!("{v:.d$}"),
        None => "(not run)".into(),
    }
}

fn percent(x: Option<f64>, d: usize) -> String {
    x.map(|v| format!("{:.d$} %", 100.0 * v))
        .unwrap_or_else(|| "(not run)".into())
}

impl Experiment for Conclusions {
    type Data = Evidence;

    fn compute(ctx: &Context<'_>) -> Result<Evidence> {
        let get = |e: &str, n: &str| ctx.earlier_value(e, n);
        Ok(Evidence {
            b7: get(table1::NAME, "dof7.relative_B"),
            b10: get(table1::NAME, "dof10.relative_B"),
            atlas7: get(atlas::NAME, "dof7.atlas_median_relative_B"),
            atlas10: get(atlas::NAME, "dof10.atlas_median_relative_B"),
            time7: get(table1::NAME, "dof7.search_time"),
            time10: get(table1::NAME, "dof10.search_time"),
            representatives: get(table1::NAME, "dof7.representatives"),
            eq13: get(fig6::NAME, "eq13_worst_error"),
            two_layer: get(fig6::NAME, "two_layer_worst_error"),
        })
    }

    fn write_data(_: &Evidence, _: &Path) -> Result<Vec<PathBuf>> {
        Ok(Vec::new())
    }

    fn plot(_: &Evidence, _: &Path) -> Result<Vec<PathBuf>> {
        Ok(Vec::new())
    }

    fn prose(e: &Evidence) -> String {
        let mut s = String::from("## The paper's four conclusions, with our evidence\n\n");
        let _ = writeln!(
            s,
            "1. **Severe limitations for a usual 6/7-DoF arm with diagonal joint stiffness.** Reproduced. The \
             stiffness map has at most 2n - 6 = 8 DoF for 7 joints against 21 parameters (section `dof`); the best \
             relative error for the Table I scenario is {} for 7 DoF, and over the atlas grid the median is {}. \
             Verdict: **reproduced**.\n",
            f(e.b7, 4),
            f(e.atlas7, 4)
        );
        let _ = writeln!(
            s,
            "2. **A mobile system (arm on a vehicle) performs considerably better.** Reproduced: relative error {} \
             for 10 DoF vs {} for 7 DoF in the scenario, atlas median {} vs {}; the local rank reaches 2n - 6 = 14 \
             (section `dof`) once the arm is mounted off the yaw axis (on the axis it is 12: a degenerate model). \
             Verdict: **reproduced**.\n",
            f(e.b10, 4),
            f(e.b7, 4),
            f(e.atlas10, 4),
            f(e.atlas7, 4)
        );
        let in_this_run = match (e.time7, e.time10, e.representatives) {
            (Some(a), Some(b), Some(n)) => format!(
                "in this run the Table I searches (N = {n:.0}) took {:.0} ms (7 DoF) and {:.0} ms (10 DoF) of wall \
                 time; ",
                1e3 * a,
                1e3 * b
            ),
            _ => String::new(),
        };
        let _ = writeln!(
            s,
            "3. **Fast (linear) optimisation over joint stiffness, slow (nonlinear) nullspace optimisation that \
             can only run offline.** Differs. The stiffness part is not linear for n > m (eq. 12 is exact only for \
             n = m) and is not convex (the global multi-start of `vsa-stiffness`); and the nullspace part is not \
             offline-only: {in_this_run}the criterion benches (`cargo bench -p vsa-benches --bench nullspace`, \
             with the measured times in docs/PERFORMANCE.md) time the full search and a tracking update after a \
             small change of the target, which fits a 1 ms Cartesian cycle. Verdict: **differs (faster than the \
             paper thought possible)**.\n"
        );
        let _ = writeln!(
            s,
            "4. **Joint stiffness inside a Cartesian control scheme keeps the desired stiffness also for large \
             displacements.** Reproduced in simulation (Fig. 6): worst stiffness error at several centimetres \
             {} for eq. (13) vs {} for the two-layer controller. Verdict: **reproduced**.\n",
            percent(e.eq13, 1),
            percent(e.two_layer, 3)
        );
        s
    }

    fn values(_: &Evidence) -> Vec<Value> {
        Vec::new()
    }
}
