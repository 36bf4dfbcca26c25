//! Table I and Fig. 7, 8: the five errors of eq. (11) for the 7-DoF and 10-DoF scenarios, our analytic search
//! and the paper's finite-difference search beside the paper's numbers, and the desired and obtained
//! principal axes scaled by their eigenvalues.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use nalgebra::Matrix3;
use vsa_nullspace::{OptimizeOptions, OptimizeResult, StiffnessTask, optimize};
use vsa_stiffness::{CartesianStiffness, ErrorVector, error_vector, principal_axes};

use crate::experiment::{Context, Experiment, Mode, Published, Value, bar, val};
use crate::plot::{self, Aspect, Chart, Kind, Note, Series};
use crate::scenario::{self, Scenario};

/// The experiment's name.
pub const NAME: &str = "table1";

pub mod distance;
mod rows;

/// The paper's Table I rows ([`distance::PAPER`]), for the report.
fn paper_rows() -> String {
    let mut s = String::new();
    for (label, r) in ["7 DoF", "10 DoF"].iter().zip(distance::PAPER) {
        let _ = writeln!(
            s,
            "| {label} | paper (Table I) | {} deg | {} deg | {} % | {} % | {} | | |",
            r[0], r[1], r[2], r[3], r[4]
        );
    }
    s
}

/// One scenario searched by both methods.
pub struct ScenarioRun {
    sc: Scenario,
    ours: OptimizeResult,
    /// Wall time of our search in this run (s, all threads).
    ours_time: f64,
    paper: OptimizeResult,
    paper_time: f64,
    /// The errors of eq. (11) at the best posture of ours and of the paper's search.
    errors: [ErrorVector; 2],
    /// ||K_CD||_G.
    scale: f64,
}

/// What Table I computes: the 7-DoF and the 10-DoF scenario.
pub struct Table1Data {
    runs: [(&'static str, ScenarioRun); 2],
}

/// The experiment.
pub struct Table1;

/// What Table I publishes for the conclusions, per system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evidence {
    /// The 7-DoF scenario.
    pub dof7: SystemEvidence,
    /// The 10-DoF scenario.
    pub dof10: SystemEvidence,
}

/// One system's numbers in [`Evidence`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SystemEvidence {
    /// Our search's `B / ||K_CD||_G`.
    pub relative_b: f64,
    /// Wall time of our search in this run (s, all threads).
    pub search_time: f64,
    /// Its representatives.
    pub representatives: usize,
}

impl ScenarioRun {
    fn evidence(&self) -> SystemEvidence {
        SystemEvidence {
            relative_b: self.relative_b(),
            search_time: self.ours_time,
            representatives: self.sc.representatives,
        }
    }
}

/// Our search of a scenario (the default search with the scenario's representatives and seed), as Table I
/// runs it, and the errors of eq. (11) at its best posture.
pub fn search(sc: &Scenario) -> Result<(OptimizeResult, ErrorVector)> {
    let ours = optimize(
        &sc.chain,
        &sc.task,
        &OptimizeOptions {
            representatives: sc.representatives,
            seed: sc.seed,
            ..OptimizeOptions::default()
        },
    )?;
    let errors = errors_of(&ours, &sc.task)?;
    Ok((ours, errors))
}

/// Table I's five numbers of `e`, as [`distance::PAPER`] has them: the axis errors (deg; NaN if undefined),
/// the eigenvalue errors (%) and the coupling.
pub fn row(e: &ErrorVector) -> [f64; 5] {
    let deg = |a: &vsa_stiffness::AxisError| a.angle_deg.unwrap_or(f64::NAN);
    [
        deg(&e.axis_t),
        deg(&e.axis_r),
        100.0 * e.rel_t,
        100.0 * e.rel_r,
        e.coupling,
    ]
}

fn run_scenario(root: &Path, file: &str, mode: Mode) -> Result<ScenarioRun> {
    let sc = scenario::load(root, file, mode)?;
    let t = Instant::now();
    let (ours, ours_errors) = search(&sc)?;
    let ours_time = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let paper = optimize(
        &sc.chain,
        &sc.task,
        &OptimizeOptions {
            seed: sc.seed,
            ..OptimizeOptions::paper(sc.representatives)
        },
    )?;
    let paper_time = t.elapsed().as_secs_f64();
    Ok(ScenarioRun {
        errors: [ours_errors, errors_of(&paper, &sc.task)?],
        scale: sc.scale()?,
        sc,
        ours,
        ours_time,
        paper,
        paper_time,
    })
}

impl ScenarioRun {
    /// The two methods: (label, result, errors, wall time).
    pub fn methods(&self) -> [(&'static str, &OptimizeResult, &ErrorVector, f64); 2] {
        [
            (
                "ours (analytic, screened)",
                &self.ours,
                &self.errors[0],
                self.ours_time,
            ),
            (
                "ours, paper's FD search",
                &self.paper,
                &self.errors[1],
                self.paper_time,
            ),
        ]
    }

    /// The scenario searched.
    pub fn scenario(&self) -> &Scenario {
        &self.sc
    }

    fn relative_b(&self) -> f64 {
        self.ours.best.objective / self.scale
    }

    fn key(&self) -> &'static str {
        if self.sc.chain.dof() == 7 {
            "dof7"
        } else {
            "dof10"
        }
    }
}

fn errors_of(r: &OptimizeResult, task: &StiffnessTask) -> Result<ErrorVector> {
    match r.solution.errors {
        Some(e) => Ok(e),
        None => Ok(error_vector(
            &task.stiffness,
            &CartesianStiffness::new(r.solution.cartesian.clone())?,
        )?),
    }
}

fn fmt_deg(a: &vsa_stiffness::AxisError) -> String {
    a.angle_deg
        .map(|d| format!("{d:.2} deg"))
        .unwrap_or_else(|| "undefined".into())
}

/// Isometric projection of a 3-D point.
fn iso(p: nalgebra::Vector3<f64>) -> (f64, f64) {
    let c = 30f64.to_radians().cos();
    let s = 30f64.to_radians().sin();
    ((p.x - p.y) * c, p.z + (p.x + p.y) * s)
}

/// The principal axes of `k`, each scaled by its eigenvalue, as segments through the origin.
fn frame_series(k: &Matrix3<f64>, label: &str, kind: Kind, color: usize) -> Series {
    let pa = principal_axes(k);
    let mut pts = Vec::new();
    for i in 0..3 {
        let a = pa.axes.matrix().column(i).into_owned() * pa.values[i];
        pts.push(iso(-a));
        pts.push(iso(a));
    }
    Series::new(label, pts, kind, color)
}

/// An x/y/z triad of the task frame in a corner beyond the axes of size `r`, with its labels.
fn triad(r: f64) -> (Series, Vec<Note>) {
    let origin = nalgebra::Vector3::new(-0.9 * r, -0.9 * r, -1.2 * r);
    let len = 0.35 * r;
    let mut pts = Vec::new();
    let mut notes = Vec::new();
    for (i, name) in ["x", "y", "z"].iter().enumerate() {
        let tip = origin + nalgebra::Vector3::ith(i, len);
        pts.push(iso(origin));
        pts.push(iso(tip));
        let at = iso(origin + nalgebra::Vector3::ith(i, 1.3 * len));
        notes.push(Note {
            at,
            text: name.to_string(),
        });
    }
    (
        Series::new("tool frame x, y, z", pts, Kind::Segments, 7),
        notes,
    )
}

fn frames_figure(out: &Path, stem: &str, title: &str, run: &ScenarioRun) -> Result<Vec<PathBuf>> {
    let d = run.sc.task.stiffness.matrix();
    let o = &run.ours.solution.cartesian;
    let block = |m: &nalgebra::DMatrix<f64>, r: usize| Matrix3::from_fn(|i, j| m[(r + i, r + j)]);
    let mk = |r: usize, what: &str, unit: &str| {
        let (kd, ko) = (block(d, r), block(o, r));
        let size = principal_axes(&kd)
            .values
            .iter()
            .chain(principal_axes(&ko).values.iter())
            .fold(0.0f64, |a, v| a.max(v.abs()));
        let (axes, notes) = triad(size);
        Chart {
            title: format!("{title}: {what}"),
            x_label: format!("isometric projection, horizontal ({unit})"),
            y_label: format!("isometric projection, vertical ({unit})"),
            series: vec![
                frame_series(
                    &kd,
                    "desired principal axes x eigenvalue",
                    Kind::Segments,
                    0,
                ),
                frame_series(
                    &ko,
                    "obtained principal axes x eigenvalue",
                    Kind::DashedSegments,
                    1,
                ),
                axes,
            ],
            aspect: Aspect::Equal,
            notes,
            ..Chart::default()
        }
    };
    plot::write_pair(
        out,
        stem,
        &mk(0, "translational stiffness", "N/m"),
        &mk(3, "rotational stiffness", "Nm/rad"),
    )
}

impl Experiment for Table1 {
    type Data = Table1Data;

    fn compute(ctx: &Context<'_>) -> Result<Table1Data> {
        let pb = bar(2, "table1: scenarios");
        let r7 = run_scenario(ctx.root, "lwr4_7dof", ctx.mode)?;
        pb.inc(1);
        let r10 = run_scenario(ctx.root, "lwr4_on_base_10dof", ctx.mode)?;
        pb.finish_and_clear();
        Ok(Table1Data {
            runs: [("7 DoF", r7), ("10 DoF", r10)],
        })
    }

    fn write_data(d: &Table1Data, out: &Path) -> Result<Vec<PathBuf>> {
        let mut csv = String::from(
            "dof,method,axis_t_deg,axis_r_deg,rel_t,rel_r,coupling,relative_B,time_s\n",
        );
        for (label, r) in &d.runs {
            let s = r.scale;
            for (method, res, e, time) in r.methods() {
                let _ = writeln!(
                    csv,
                    // Quoted: a method's name has a comma.
                    "{label},\"{method}\",{},{},{},{},{},{},{time}",
                    e.axis_t.angle_deg.unwrap_or(f64::NAN),
                    e.axis_r.angle_deg.unwrap_or(f64::NAN),
                    e.rel_t,
                    e.rel_r,
                    e.coupling,
                    res.best.objective / s
                );
            }
        }
        let path = out.join("table1.csv");
        std::fs::write(&path, csv)?;
        Ok(vec![path, rows::write(&d.runs, out)?])
    }

    fn plot(d: &Table1Data, out: &Path) -> Result<Vec<PathBuf>> {
        let [(_, r7), (_, r10)] = &d.runs;
        let mut files = frames_figure(out, "fig7", "Fig. 7, 7 DoF", r7)?;
        files.extend(frames_figure(out, "fig8", "Fig. 8, 10 DoF", r10)?);
        Ok(files)
    }

    fn prose(d: &Table1Data) -> String {
        let [(_, r7), (_, r10)] = &d.runs;
        let (b7, b10) = (r7.relative_b(), r10.relative_b());
        format!(
            "## Table I: errors for 7 and 10 DoF\n\n\
             Scenarios `{}` and `{}` (the paper gives neither pose nor desired stiffness; ours use the same principal \
             frame and eigenvalues 2, 5, 10 for the translational and rotational parts, G of eq. 17, joint \
             stiffness in [0.01, 100]), N = {} representatives. Errors of eq. (11) at the best posture; axis errors \
             are reported as undefined when eigenvalues are too close to define an axis.\n\n{}\n\
             Relative error B / ||K_CD||_G: 7 DoF {b7:.4}, 10 DoF {b10:.4} ({:.1}x better). As in the paper, the \
             mobile 10-DoF system comes much closer to the desired stiffness than the 7-DoF arm; the individual \
             numbers differ from Table I because the scenario does (see docs/REPRODUCTION.md).\n\n\
             Fig. 7 and 8: desired (wide blue) and obtained (dashed red) principal axes, each scaled by its eigenvalue, in an isometric view of the tool frame.\n\n\
             ![Fig. 7](fig7.png)\n\n![Fig. 8](fig8.png)\n\n",
            r7.sc.file,
            r10.sc.file,
            r7.sc.representatives,
            table(d),
            b7 / b10.max(1e-300)
        )
    }

    fn publish(d: &Table1Data, to: &mut Published) {
        let [(_, r7), (_, r10)] = &d.runs;
        to.put(Evidence {
            dof7: r7.evidence(),
            dof10: r10.evidence(),
        });
    }

    fn values(d: &Table1Data) -> Vec<Value> {
        let mut values = Vec::new();
        for (_, r) in &d.runs {
            let s = r.scale;
            let key = r.key();
            values.push(val(format!("{key}.relative_B"), r.relative_b(), ""));
            values.push(val(
                format!("{key}.paper_method_relative_B"),
                r.paper.best.objective / s,
                "",
            ));
            values.push(val(
                format!("{key}.pose_error"),
                r.ours.best.position_error,
                "m",
            ));
        }
        values
    }
}

/// The report's Table I: the paper's rows, then ours.
fn table(d: &Table1Data) -> String {
    let mut table = String::from(
        "| | method | D_T^Rot | D_R^Rot | D_T^Rel | D_R^Rel | D_K | B / ||K_CD||_G | time |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    table.push_str(&paper_rows());
    for (label, r) in &d.runs {
        for (method, res, e, time) in r.methods() {
            let _ = writeln!(
                table,
                "| {label} | {method} | {} | {} | {:.2} % | {:.2} % | {:.3} | {:.4} | {:.3} s |",
                fmt_deg(&e.axis_t),
                fmt_deg(&e.axis_r),
                100.0 * e.rel_t,
                100.0 * e.rel_r,
                e.coupling,
                res.best.objective / r.scale,
                time
            );
        }
    }
    table
}
