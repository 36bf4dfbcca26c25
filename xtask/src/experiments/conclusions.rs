//! The paper's four conclusions (section VII), each with our evidence and a verdict, from the typed values
//! that the experiments which ran before published in the same reproduction ([`table1::Evidence`],
//! [`atlas::Evidence`], [`fig6::Evidence`]). Each verdict is computed from its evidence against the
//! thresholds of [`THRESHOLDS`], written once here and quoted in the report; a conclusion whose evidence did
//! not run is "not run".

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Result;

use super::{atlas, fig6, table1};
use crate::experiment::{Context, Experiment, Value};

/// The experiment's name.
pub const NAME: &str = "conclusions";

/// The thresholds of the verdicts.
pub struct Thresholds {
    /// Conclusion 1, "severe limitations" of a 7-DoF arm: its best relative error `B / ||K_CD||_G`, in the
    /// Table I scenario and as the atlas median, is at least this.
    pub severe_relative_b: f64,
    /// Conclusion 2, "considerably better" on a vehicle: the 10-DoF relative error is at most this fraction
    /// of the 7-DoF one, in the scenario and as the atlas median.
    pub mobile_fraction: f64,
    /// Conclusion 3, "only offline": our full posture search (Table I, both systems) takes less than this
    /// many seconds of wall time, so the conclusion differs.
    pub online_search_s: f64,
    /// Conclusion 4, "keeps the stiffness for large displacements": eq. (13) drifts by at least this
    /// (relative stiffness error at the peak of the pushes) ...
    pub eq13_drift: f64,
    /// ... while the two-layer controller stays within this.
    pub two_layer_error: f64,
}

/// The thresholds of the four verdicts.
pub const THRESHOLDS: Thresholds = Thresholds {
    severe_relative_b: 0.3,
    mobile_fraction: 0.5,
    online_search_s: 1.0,
    eq13_drift: 0.02,
    two_layer_error: 0.005,
};

/// A conclusion's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Our evidence supports the paper's conclusion.
    Reproduced,
    /// Our evidence contradicts it (`differs`, with why).
    Differs(&'static str),
    /// The evidence ran but does not meet the threshold.
    NotShown,
    /// The experiments that give the evidence did not run.
    NotRun,
}

impl Verdict {
    /// The verdict for `evidence`: `None` (not run), or whether it meets its thresholds (`when_met`:
    /// reproduced, or differs for a conclusion our evidence contradicts).
    fn of(evidence: Option<bool>, when_met: Verdict) -> Verdict {
        match evidence {
            None => Verdict::NotRun,
            Some(true) => when_met,
            Some(false) => Verdict::NotShown,
        }
    }

    fn text(self) -> String {
        match self {
            Verdict::Reproduced => "reproduced".into(),
            Verdict::Differs(why) => format!("differs ({why})"),
            Verdict::NotShown => "not shown by this run".into(),
            Verdict::NotRun => "not run".into(),
        }
    }
}

/// The numbers the conclusions cite (`None`: the experiment did not run).
pub struct Evidence {
    table1: Option<table1::Evidence>,
    atlas: Option<atlas::Evidence>,
    fig6: Option<fig6::Evidence>,
}

/// The four verdicts of `e` against `t`.
pub fn verdicts(e: &Evidence, t: &Thresholds) -> [Verdict; 4] {
    let b7 = e.table1.map(|x| x.dof7.relative_b);
    let b10 = e.table1.map(|x| x.dof10.relative_b);
    let a7 = e.atlas.and_then(|x| x.dof7_median_relative_b);
    let a10 = e.atlas.and_then(|x| x.dof10_median_relative_b);
    let both = |a: Option<f64>, b: Option<f64>, f: &dyn Fn(f64, f64) -> bool| {
        a.zip(b).map(|(a, b)| f(a, b))
    };
    let all = |v: [Option<bool>; 2]| v[0].zip(v[1]).map(|(a, b)| a && b);
    let severe = all([
        b7.map(|b| b >= t.severe_relative_b),
        a7.map(|b| b >= t.severe_relative_b),
    ]);
    let mobile = all([
        both(b10, b7, &|a, b| a <= t.mobile_fraction * b),
        both(a10, a7, &|a, b| a <= t.mobile_fraction * b),
    ]);
    let online = e
        .table1
        .map(|x| x.dof7.search_time < t.online_search_s && x.dof10.search_time < t.online_search_s);
    let large = e.fig6.map(|x| {
        x.eq13_worst_error >= t.eq13_drift && x.two_layer_worst_error <= t.two_layer_error
    });
    [
        Verdict::of(severe, Verdict::Reproduced),
        Verdict::of(mobile, Verdict::Reproduced),
        Verdict::of(
            online,
            Verdict::Differs("faster than the paper thought possible"),
        ),
        Verdict::of(large, Verdict::Reproduced),
    ]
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
        Ok(Evidence {
            table1: ctx.earlier.get::<table1::Evidence>().copied(),
            atlas: ctx.earlier.get::<atlas::Evidence>().copied(),
            fig6: ctx.earlier.get::<fig6::Evidence>().copied(),
        })
    }

    fn write_data(_: &Evidence, _: &Path) -> Result<Vec<PathBuf>> {
        Ok(Vec::new())
    }

    fn plot(_: &Evidence, _: &Path) -> Result<Vec<PathBuf>> {
        Ok(Vec::new())
    }

    fn prose(e: &Evidence) -> String {
        prose(e, &THRESHOLDS)
    }

    fn values(_: &Evidence) -> Vec<Value> {
        Vec::new()
    }
}

fn prose(e: &Evidence, t: &Thresholds) -> String {
    let v = verdicts(e, t).map(Verdict::text);
    let b7 = e.table1.map(|x| x.dof7.relative_b);
    let b10 = e.table1.map(|x| x.dof10.relative_b);
    let a7 = e.atlas.and_then(|x| x.dof7_median_relative_b);
    let a10 = e.atlas.and_then(|x| x.dof10_median_relative_b);
    let mut s = String::from("## The paper's four conclusions, with our evidence\n\n");
    let _ = writeln!(
        s,
        "1. **Severe limitations for a usual 6/7-DoF arm with diagonal joint stiffness.** The stiffness map has \
         at most 2n - 6 = 8 DoF for 7 joints against 21 parameters (section `dof`); the best relative error for \
         the Table I scenario is {} for 7 DoF, and over the atlas grid the median is {} (severe: both at least \
         {}). Verdict: **{}**.\n",
        f(b7, 4),
        f(a7, 4),
        t.severe_relative_b,
        v[0]
    );
    let _ = writeln!(
        s,
        "2. **A mobile system (arm on a vehicle) performs considerably better.** Relative error {} for 10 DoF vs \
         {} for 7 DoF in the scenario, atlas median {} vs {} (considerably: at most {} times the 7-DoF value in \
         both); the local rank reaches 2n - 6 = 14 (section `dof`) once the arm is mounted off the yaw axis (on \
         the axis it is 12: a degenerate model). Verdict: **{}**.\n",
        f(b10, 4),
        f(b7, 4),
        f(a10, 4),
        f(a7, 4),
        t.mobile_fraction,
        v[1]
    );
    let in_this_run = match e.table1 {
        Some(x) => format!(
            "in this run the Table I searches (N = {}) took {:.0} ms (7 DoF) and {:.0} ms (10 DoF) of wall time \
             (online: both under {} s); ",
            x.dof7.representatives,
            1e3 * x.dof7.search_time,
            1e3 * x.dof10.search_time,
            t.online_search_s
        ),
        None => String::new(),
    };
    let _ = writeln!(
        s,
        "3. **Fast (linear) optimisation over joint stiffness, slow (nonlinear) nullspace optimisation that can \
         only run offline.** The stiffness part is not linear for n > m (eq. 12 is exact only for n = m) and is \
         not convex (the global multi-start of `vsa-stiffness`); and the nullspace part is not offline-only: \
         {in_this_run}the criterion benches (`cargo bench -p vsa-benches --bench nullspace`, with the measured \
         times in docs/PERFORMANCE.md) time the full search and a tracking update after a small change of the \
         target, which fits a 1 ms Cartesian cycle. Verdict: **{}**.\n",
        v[2]
    );
    let _ = writeln!(
        s,
        "4. **Joint stiffness inside a Cartesian control scheme keeps the desired stiffness also for large \
         displacements.** In simulation (Fig. 6): worst stiffness error at several centimetres {} for eq. (13) \
         vs {} for the two-layer controller (shown: eq. (13) drifts by at least {}, the two-layer controller \
         stays within {}). Verdict: **{}**.\n",
        percent(e.fig6.map(|x| x.eq13_worst_error), 1),
        percent(e.fig6.map(|x| x.two_layer_worst_error), 3),
        percent(Some(t.eq13_drift), 0),
        percent(Some(t.two_layer_error), 1),
        v[3]
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn system(relative_b: f64, search_time: f64) -> table1::SystemEvidence {
        table1::SystemEvidence {
            relative_b,
            search_time,
            representatives: 20,
        }
    }

    fn evidence() -> Evidence {
        Evidence {
            table1: Some(table1::Evidence {
                dof7: system(0.8, 0.05),
                dof10: system(0.2, 0.2),
            }),
            atlas: Some(atlas::Evidence {
                dof7_median_relative_b: Some(0.8),
                dof10_median_relative_b: Some(0.25),
            }),
            fig6: Some(fig6::Evidence {
                eq13_worst_error: 0.08,
                two_layer_worst_error: 0.0005,
            }),
        }
    }

    #[test]
    fn verdicts_follow_the_evidence_and_the_thresholds() {
        let t = &THRESHOLDS;
        let differs = Verdict::Differs("faster than the paper thought possible");
        let mut e = evidence();
        assert_eq!(
            verdicts(&e, t),
            [
                Verdict::Reproduced,
                Verdict::Reproduced,
                differs,
                Verdict::Reproduced
            ]
        );
        // A scenario that the 7-DoF arm fits well is no evidence of severe limitations, nor of a gain.
        e.table1 = Some(table1::Evidence {
            dof7: system(0.1, 0.05),
            dof10: system(0.09, 3.0),
        });
        let v = verdicts(&e, t);
        assert_eq!(v[..3], [Verdict::NotShown; 3]);
        // A two-layer controller that drifts too breaks conclusion 4.
        e.fig6 = Some(fig6::Evidence {
            eq13_worst_error: 0.08,
            two_layer_worst_error: 0.01,
        });
        assert_eq!(verdicts(&e, t)[3], Verdict::NotShown);
        assert!(prose(&e, t).contains("Verdict: **not shown by this run**"));
    }

    #[test]
    fn a_conclusion_whose_evidence_did_not_run_is_not_run() {
        let mut e = evidence();
        e.atlas = None;
        let v = verdicts(&e, &THRESHOLDS);
        assert_eq!(v[0], Verdict::NotRun);
        assert_eq!(v[1], Verdict::NotRun);
        assert_eq!(v[3], Verdict::Reproduced);
        let none = Evidence {
            table1: None,
            atlas: None,
            fig6: None,
        };
        assert_eq!(verdicts(&none, &THRESHOLDS), [Verdict::NotRun; 4]);
        let text = prose(&none, &THRESHOLDS);
        assert_eq!(text.matches("Verdict: **not run**").count(), 4, "{text}");
        assert!(!text.contains("reproduced"), "{text}");
    }
}
