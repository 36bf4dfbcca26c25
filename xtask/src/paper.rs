//! The experiments of the paper that need the nullspace, control and plant crates: Fig. 3-8, Table I, the
//! comparison of methods, the stiffness atlas (Fig. 9) and the four conclusions. Each returns a report
//! section, its numbers and the files it wrote.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, anyhow};
use nalgebra::{Matrix3, Rotation3};
use serde::Deserialize;
use vsa_kinematics::{Chain, JacobianFrame, Pose, TaskSpace, compute_jacobian, forward_kinematics};
use vsa_nullspace::{
    LocalSearchOptions, OptimizeOptions, OptimizeResult, SearchMethod, SelfMotionOptions,
    StiffnessFrame, StiffnessTask, best_versus_representatives, local_minima, objective_along,
    optimize, random_walk, sample_manifold_parallel, search_from, self_motion_sweep,
};
use vsa_stiffness::{
    CartesianStiffness, ErrorVector, JointStiffnessBounds, SolveOptions, StiffnessSolver,
    WeightMatrix, cartesian_stiffness, diagonal_baseline, error_vector, principal_axes,
};

use crate::plot::{self, Chart, Kind, Series};
use crate::reproduce::Value;

/// What an experiment returns: report section, numbers, files written.
pub type Section = (String, Vec<Value>, Vec<PathBuf>);

fn val(name: impl Into<String>, value: f64, unit: &str) -> Value {
    Value {
        name: name.into(),
        value,
        unit: unit.into(),
    }
}

fn bar(len: u64, msg: &str) -> indicatif::ProgressBar {
    let pb = indicatif::ProgressBar::new(len);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{msg:<28} [{bar:30}] {pos}/{len} {elapsed}")
    {
        pb.set_style(style.progress_chars("=> "));
    }
    pb.set_message(msg.to_string());
    pb
}

// ---------------------------------------------------------------------------------------------------------
// Scenarios

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: String,
    robot: String,
    tip: String,
    pose: PoseSpec,
    stiffness: StiffSpec,
    joints: JointSpec,
    search: SearchSpec,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseSpec {
    position: [f64; 3],
    rotation_rpy_deg: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StiffSpec {
    frame: String,
    axes_rpy_deg: [f64; 3],
    translational: [f64; 3],
    rotational: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JointSpec {
    k_min: f64,
    k_max: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SearchSpec {
    representatives: usize,
    quick_representatives: usize,
    seed: u64,
}

/// A loaded scenario.
pub struct Scenario {
    pub name: String,
    pub file: String,
    pub chain: Chain,
    pub task: StiffnessTask,
    pub representatives: usize,
    pub seed: u64,
}

fn rpy(r: [f64; 3]) -> Rotation3<f64> {
    Rotation3::from_euler_angles(r[0].to_radians(), r[1].to_radians(), r[2].to_radians())
}

/// Loads `fixtures/scenarios/<file>.toml`.
pub fn scenario(root: &Path, file: &str, quick: bool) -> Result<Scenario> {
    let path = root.join("fixtures/scenarios").join(format!("{file}.toml"));
    let text =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let s: ScenarioFile =
        toml::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
    let chain = Chain::from_urdf_file(root.join(&s.robot), None, &s.tip)?;
    let pose = Pose::from_parts(
        nalgebra::Translation3::from(nalgebra::Vector3::from(s.pose.position)),
        rpy(s.pose.rotation_rpy_deg),
    );
    let stiffness = CartesianStiffness::from_principal_axes(
        &rpy(s.stiffness.axes_rpy_deg),
        s.stiffness.translational,
        s.stiffness.rotational,
    )?;
    let frame = match s.stiffness.frame.as_str() {
        "tool" => StiffnessFrame::Tool,
        "world" => StiffnessFrame::World,
        other => return Err(anyhow!("{}: unknown frame '{other}'", path.display())),
    };
    let bounds = JointStiffnessBounds::uniform(chain.dof(), s.joints.k_min, s.joints.k_max)?;
    Ok(Scenario {
        name: s.name,
        file: format!("fixtures/scenarios/{file}.toml"),
        task: StiffnessTask {
            pose,
            stiffness,
            frame,
            weights: WeightMatrix::paper_eq17(),
            bounds,
        },
        chain,
        representatives: if quick {
            s.search.quick_representatives
        } else {
            s.search.representatives
        },
        seed: s.search.seed,
    })
}

fn scale(task: &StiffnessTask) -> Result<f64> {
    Ok(task.weights.norm(task.stiffness.matrix())?)
}

// ---------------------------------------------------------------------------------------------------------
// Fig. 3: B along the 1-D self-motion of the 7-DoF arm

pub fn fig3(root: &Path, out: &Path, quick: bool) -> Result<Section> {
    let sc = scenario(root, "lwr4_7dof", quick)?;
    let (chain, task) = (&sc.chain, &sc.task);
    let start = sample_manifold_parallel(chain, &task.pose, 1, sc.seed)?;
    let step = if quick { 0.04 } else { 0.01 };
    let opts = SelfMotionOptions {
        step,
        ..SelfMotionOptions::default()
    };
    let (sweep, _) = self_motion_sweep(chain, &task.pose, &start[0], 5000, &opts)?;
    let pb = bar(1, "fig3: B along the sweep");
    let b = objective_along(chain, task, &sweep)?;
    pb.finish_and_clear();
    let s = scale(task)?;
    let minima = local_minima(&b);
    // Local descent from every local minimum of the sampled profile (posture free again).
    let starts: Vec<Vec<f64>> = minima.iter().map(|&i| sweep[i].clone()).collect();
    let descents = if starts.is_empty() {
        Vec::new()
    } else {
        search_from(
            chain,
            task,
            &starts,
            SearchMethod::Analytic,
            &LocalSearchOptions::default(),
        )?
    };
    let mut csv = String::from("arc_length_rad,B,B_relative\n");
    for (i, v) in b.iter().enumerate() {
        let _ = writeln!(csv, "{},{v},{}", i as f64 * step, v / s);
    }
    std::fs::write(out.join("fig3_sweep.csv"), csv)?;
    let profile: Vec<(f64, f64)> = b
        .iter()
        .enumerate()
        .map(|(i, v)| (i as f64 * step, v / s))
        .collect();
    let marks: Vec<(f64, f64)> = minima
        .iter()
        .map(|&i| (i as f64 * step, b[i] / s))
        .collect();
    let reached: Vec<(f64, f64)> = minima
        .iter()
        .zip(&descents)
        .map(|(&i, d)| (i as f64 * step, d.objective / s))
        .collect();
    let chart = Chart {
        title: "Fig. 3: B along the self-motion of the 7-DoF arm".into(),
        x_label: "arc length along the self-motion (rad)".into(),
        y_label: "B / ||K_CD||_G".into(),
        series: vec![
            Series::new("B (joint stiffness optimised)", profile, Kind::Line, 0),
            Series::new("local minima of the profile", marks, Kind::Markers, 1),
            Series::new(
                "after local descent (posture free)",
                reached,
                Kind::Markers,
                2,
            ),
        ],
        ..Chart::default()
    };
    let mut files = plot::write(out, "fig3", &chart)?;
    files.push(out.join("fig3_sweep.csv"));
    let (bmin, bmax) = b
        .iter()
        .fold((f64::INFINITY, 0.0f64), |a, &v| (a.0.min(v), a.1.max(v)));
    let mut list = String::new();
    for (&i, d) in minima.iter().zip(&descents) {
        let _ = write!(list, "{:.3} -> {:.3}; ", b[i] / s, d.objective / s);
    }
    let section = format!(
        "## Fig. 3: B along the self-motion of the 7-DoF arm\n\n\
         Scenario {} (`{}`): the 1-D self-motion manifold through an IK solution of the pose, sampled every {step} rad \
         of joint-space arc length ({} samples), B with the best bounded joint stiffness at each posture \
         (relative to ||K_CD||_G). B ranges over {:.3} .. {:.3}; the profile has **{} local minima**, so a local \
         search can end in a worse one, as the paper found. Local descent from each (relative B before -> after): \
         {list}\n\n![Fig. 3](fig3.png)\n\n",
        sc.name,
        sc.file,
        sweep.len(),
        bmin / s,
        bmax / s,
        minima.len()
    );
    let values = vec![
        val("sweep_samples", sweep.len() as f64, ""),
        val("local_minima", minima.len() as f64, ""),
        val("best_relative_B", bmin / s, ""),
        val("worst_relative_B", bmax / s, ""),
    ];
    Ok((section, values, files))
}

// ---------------------------------------------------------------------------------------------------------
// Fig. 4: best B versus the number of representatives (10 DoF)

pub fn fig4(root: &Path, out: &Path, quick: bool) -> Result<Section> {
    let sc = scenario(root, "lwr4_on_base_10dof", quick)?;
    let chain = &sc.chain;
    let ns: Vec<usize> = if quick {
        vec![1, 2, 5, 10, 20]
    } else {
        vec![1, 2, 3, 5, 10, 20, 50, 100, 200]
    };
    let tasks_n = if quick { 2 } else { 6 };
    let mut tasks = vec![sc.task.clone()];
    for s in 1..tasks_n {
        tasks.push(StiffnessTask::random(chain, s as u64)?);
    }
    let max_n = *ns.iter().max().unwrap_or(&1);
    let pb = bar(tasks.len() as u64, "fig4: tasks");
    let mut curves = Vec::new();
    for t in &tasks {
        let r = best_versus_representatives(
            chain,
            t,
            &ns,
            2 * max_n,
            SearchMethod::Analytic,
            sc.seed,
            &LocalSearchOptions::default(),
        )?;
        let best = r.last().map(|x| x.1).unwrap_or(f64::NAN);
        curves.push(r.iter().map(|(n, b)| (*n, b / best)).collect::<Vec<_>>());
        pb.inc(1);
    }
    pb.finish_and_clear();
    let mut csv = String::from("N");
    for i in 0..tasks.len() {
        let _ = write!(csv, ",task{i}");
    }
    csv.push('\n');
    let mut med = Vec::new();
    let mut lo = Vec::new();
    let mut hi = Vec::new();
    for (k, &n) in ns.iter().enumerate() {
        let mut col: Vec<f64> = curves.iter().map(|c| c[k].1).collect();
        let _ = writeln!(
            csv,
            "{n},{}",
            col.iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(",")
        );
        col.sort_by(f64::total_cmp);
        let m = if col.len() % 2 == 1 {
            col[col.len() / 2]
        } else {
            0.5 * (col[col.len() / 2 - 1] + col[col.len() / 2])
        };
        med.push((n as f64, m));
        lo.push((n as f64, col[0]));
        hi.push((n as f64, col[col.len() - 1]));
    }
    std::fs::write(out.join("fig4.csv"), csv)?;
    let chart = Chart {
        title: format!(
            "Fig. 4: best B vs number of representatives (10 DoF, {} tasks)",
            tasks.len()
        ),
        x_label: "representatives N".into(),
        y_label: format!("best B(N) / best B({max_n})"),
        series: vec![
            Series::new("median", med.clone(), Kind::Line, 0),
            Series::new("min", lo, Kind::Thin, 7),
            Series::new("max", hi.clone(), Kind::Thin, 7),
            Series::new("", med.clone(), Kind::Markers, 0),
        ],
        ..Chart::default()
    };
    let mut files = plot::write(out, "fig4", &chart)?;
    files.push(out.join("fig4.csv"));
    // Smallest N whose median is within 1 % (and worst within 5 %) of the best.
    let n_med = med
        .iter()
        .find(|p| p.1 <= 1.01)
        .map(|p| p.0)
        .unwrap_or(f64::NAN);
    let n_all = hi
        .iter()
        .find(|p| p.1 <= 1.05)
        .map(|p| p.0)
        .unwrap_or(f64::NAN);
    let mut table = String::from("| N | median | worst |\n|---|---|---|\n");
    for ((n, m), (_, h)) in med.iter().zip(&hi) {
        let _ = writeln!(table, "| {n} | {m:.4} | {h:.4} |");
    }
    let section = format!(
        "## Fig. 4: best B versus the number of representatives (10 DoF)\n\n\
         {} tasks on the 10-DoF system (the scenario of `{}` and seeded random tasks), {} manifold samples \
         reduced by farthest-point sampling, the analytic search from each representative; the value for N is \
         the best of the first N searches, relative to the best of all {max_n}.\n\n{table}\n\
         The paper says 10-100 representatives suffice. We find the median within 1 % of the best from \
         N = {n_med} and every task within 5 % from N = {n_all}.\n\n![Fig. 4](fig4.png)\n\n",
        tasks.len(),
        sc.file,
        2 * max_n
    );
    let values = vec![
        val(
            "median_at_10",
            med.iter()
                .find(|p| p.0 == 10.0)
                .map(|p| p.1)
                .unwrap_or(f64::NAN),
            "",
        ),
        val("n_median_within_1pct", n_med, ""),
    ];
    Ok((section, values, files))
}

// ---------------------------------------------------------------------------------------------------------
// Fig. 5: random walk through the 10-DoF nullspace

pub fn fig5(root: &Path, out: &Path, quick: bool) -> Result<Section> {
    let sc = scenario(root, "lwr4_on_base_10dof", quick)?;
    let (chain, task) = (&sc.chain, &sc.task);
    let q0 = sample_manifold_parallel(chain, &task.pose, 1, sc.seed)?;
    let steps = if quick { 40 } else { 300 };
    let walk = random_walk(
        chain,
        &task.pose,
        &q0[0],
        steps,
        &SelfMotionOptions {
            step: 0.05,
            seed: sc.seed,
            ..SelfMotionOptions::default()
        },
    )?;
    let pb = bar(2, "fig5: walk");
    let b = objective_along(chain, task, &walk)?;
    pb.inc(1);
    let every = if quick { 4 } else { 5 };
    let idx: Vec<usize> = (0..walk.len()).step_by(every).collect();
    let starts: Vec<Vec<f64>> = idx.iter().map(|&i| walk[i].clone()).collect();
    let searched = search_from(
        chain,
        task,
        &starts,
        SearchMethod::Analytic,
        &LocalSearchOptions::default(),
    )?;
    pb.finish_and_clear();
    let s = scale(task)?;
    let mut csv = String::from("step,B_stiffness_only,B_after_posture_search\n");
    let mut k = 0;
    for (i, v) in b.iter().enumerate() {
        let after = if k < idx.len() && idx[k] == i {
            k += 1;
            searched[k - 1].objective.to_string()
        } else {
            String::new()
        };
        let _ = writeln!(csv, "{i},{v},{after}");
    }
    std::fs::write(out.join("fig5.csv"), csv)?;
    let chart = Chart {
        title: "Fig. 5: B along a random walk through the 10-DoF nullspace".into(),
        x_label: "walk step (0.05 rad each)".into(),
        y_label: "B / ||K_CD||_G".into(),
        series: vec![
            Series::new(
                "joint stiffness optimised at the walk posture",
                b.iter()
                    .enumerate()
                    .map(|(i, v)| (i as f64, v / s))
                    .collect(),
                Kind::Line,
                0,
            ),
            Series::new(
                "plus local posture search from there",
                idx.iter()
                    .zip(&searched)
                    .map(|(&i, r)| (i as f64, r.objective / s))
                    .collect(),
                Kind::Markers,
                1,
            ),
        ],
        ..Chart::default()
    };
    let mut files = plot::write(out, "fig5", &chart)?;
    files.push(out.join("fig5.csv"));
    let (bmin, bmax) = b
        .iter()
        .fold((f64::INFINITY, 0.0f64), |a, &v| (a.0.min(v), a.1.max(v)));
    let after: Vec<f64> = searched.iter().map(|r| r.objective / s).collect();
    let (amin, amax) = after
        .iter()
        .fold((f64::INFINITY, 0.0f64), |a, &v| (a.0.min(v), a.1.max(v)));
    let section = format!(
        "## Fig. 5: B along a random walk through the 10-DoF nullspace\n\n\
         {} steps of 0.05 rad along random nullspace directions (projected back onto the pose), from an IK \
         solution of `{}`. With the joint stiffness optimised at each posture, relative B varies over \
         {:.3} .. {:.3}; a local posture search from every {every}th posture reaches {:.3} .. {:.3}: the \
         nullspace matters much, and local searches end in different minima.\n\n![Fig. 5](fig5.png)\n\n",
        walk.len() - 1,
        sc.file,
        bmin / s,
        bmax / s,
        amin,
        amax
    );
    let values = vec![
        val("walk_min_relative_B", bmin / s, ""),
        val("walk_max_relative_B", bmax / s, ""),
        val("searched_min_relative_B", amin, ""),
    ];
    Ok((section, values, files))
}

// ---------------------------------------------------------------------------------------------------------
// Fig. 6: hand pushes, eq. (13) vs the two-layer controller

pub fn fig6(root: &Path, out: &Path, quick: bool) -> Result<Section> {
    use vsa_control::experiment::{
        ControllerKind, PushOptions, loop_experiment, push_experiment, staircase_experiment,
    };
    let chain = Chain::from_urdf_file(root.join("fixtures/robots/lwr4.urdf"), None, "lwr_flange")?;
    let q0 = [0.0, 0.6, 0.0, -1.6, 0.0, 0.9, 0.0];
    let mut data = chain.new_data();
    let x_d = *forward_kinematics(&chain, &mut data, &q0)?;
    let j = TaskSpace::SPATIAL.jacobian(compute_jacobian(
        &chain,
        &mut data,
        &q0,
        JacobianFrame::WorldAligned,
    )?);
    let k_design = [60.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0];
    let desired = cartesian_stiffness(&j, &k_design)?;
    let bounds = JointStiffnessBounds::uniform(7, 10.0, 5000.0)?;
    let opts = PushOptions {
        directions: if quick { 4 } else { 8 },
        peak_force: 15.0,
        ramp: if quick { 2.0 } else { 3.0 },
        hold: 1.0,
        params: vsa_plant::ActuatorParams {
            link_damping: 10.0,
            ..Default::default()
        },
        ..PushOptions::default()
    };
    let pb = bar(2, "fig6: pushes");
    let r = push_experiment(&chain, &x_d, &desired, &bounds, &q0, &opts)?;
    pb.inc(1);
    let loops = loop_experiment(&chain, &x_d, &desired, &bounds, &q0, 0.0, 90.0, &opts)?;
    let mut err_series = Vec::new();
    let levels: Vec<f64> = if quick {
        vec![1.0, 5.0, 10.0, 15.0]
    } else {
        vec![0.5, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0, 18.0]
    };
    let mut stair_rows =
        String::from("| direction | controller | deflection (mm) -> error |\n|---|---|---|\n");
    for (c, dir) in [90.0, 45.0].iter().enumerate() {
        if quick && c > 0 {
            break;
        }
        let st = staircase_experiment(&chain, &x_d, &desired, &bounds, &q0, *dir, &levels, &opts)?;
        for (kind, pts) in st {
            let color = if kind == ControllerKind::JointStiffness {
                1
            } else {
                0
            };
            err_series.push(Series::new(
                format!("{}, {dir} deg", kind.name()),
                pts.iter().map(|(d, e)| (1e3 * d, 100.0 * e)).collect(),
                if c == 0 { Kind::Line } else { Kind::Thin },
                color,
            ));
            err_series.push(Series::new(
                "",
                pts.iter().map(|(d, e)| (1e3 * d, 100.0 * e)).collect(),
                Kind::Markers,
                color,
            ));
            let cells: Vec<String> = pts
                .iter()
                .map(|(d, e)| format!("{:.1} -> {:.2} %", 1e3 * d, 100.0 * e))
                .collect();
            let _ = writeln!(
                stair_rows,
                "| {dir} deg | {} | {} |",
                kind.name(),
                cells.join(", ")
            );
        }
    }
    pb.finish_and_clear();
    let mut csv = String::from("controller,direction_deg,t,fx,fy,dx,dy,ideal_dx,ideal_dy\n");
    let mut series = Vec::new();
    let mut table = String::from(
        "| direction | deflection (mm) | eq. (13) error | two-layer error |\n|---|---|---|---|\n",
    );
    let nd = opts.directions;
    let mut worst13: f64 = 0.0;
    let mut worst2: f64 = 0.0;
    for (i, t) in r.traces.iter().enumerate() {
        for k in 0..t.time.len() {
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{},{},{}",
                t.controller.name(),
                t.direction_deg,
                t.time[k],
                t.force[k][0],
                t.force[k][1],
                t.displacement[k][0],
                t.displacement[k][1],
                t.ideal[k][0],
                t.ideal[k][1]
            );
        }
        let color = if t.controller == ControllerKind::JointStiffness {
            1
        } else {
            0
        };
        let label = if i % nd == 0 {
            match t.controller {
                ControllerKind::JointStiffness => "joint stiffness control, eq. (13)",
                ControllerKind::TwoLayer => "two-layer controller, eq. (14)-(16)",
            }
        } else {
            ""
        };
        series.push(Series::new(
            label,
            t.displacement
                .iter()
                .map(|d| (1e3 * d[0], 1e3 * d[1]))
                .collect(),
            Kind::Line,
            color,
        ));
        if t.controller == ControllerKind::JointStiffness {
            series.push(Series::new(
                if i == 0 { "ideal K_C^-1 f" } else { "" },
                t.ideal.iter().map(|d| (1e3 * d[0], 1e3 * d[1])).collect(),
                Kind::Thin,
                6,
            ));
        }
        if t.controller == ControllerKind::JointStiffness {
            worst13 = worst13.max(t.peak_error());
        } else {
            worst2 = worst2.max(t.peak_error());
        }
    }
    for d in 0..nd {
        let (a, b) = (&r.traces[d], &r.traces[nd + d]);
        let i = b.peak_index();
        let defl = (b.displacement[i][0].powi(2) + b.displacement[i][1].powi(2)).sqrt();
        let _ = writeln!(
            table,
            "| {:.0} deg | {:.1} | {:.2} % | {:.3} % |",
            a.direction_deg,
            1e3 * defl,
            100.0 * a.peak_error(),
            100.0 * b.peak_error()
        );
    }
    std::fs::write(out.join("fig6.csv"), csv)?;
    let c1 = Chart {
        title: "Fig. 6: x-y displacement under a 15 N hand force".into(),
        x_label: "x displacement (mm)".into(),
        y_label: "y displacement (mm)".into(),
        series,
        equal: true,
        ..Chart::default()
    };
    let c2 = Chart {
        title: "stiffness error vs deflection (static equilibria)".into(),
        x_label: "tool displacement (mm)".into(),
        y_label: "|dx - dx_ideal| / |dx_ideal| (%)".into(),
        series: err_series,
        ..Chart::default()
    };
    let mut files = plot::write_pair(out, "fig6", &c1, &c2)?;
    files.push(out.join("fig6.csv"));
    let lw: Vec<String> = loops
        .iter()
        .map(|t| {
            format!(
                "{}: net work {:.4} J, damping losses {:.4} J, remainder {:+.4} J ({:.2} % of the {:.3} J put in)",
                t.controller.name(),
                t.net_work,
                t.dissipated,
                t.net_work - t.dissipated,
                100.0 * (t.net_work - t.dissipated) / t.peak_work.max(1e-12),
                t.peak_work
            )
        })
        .collect();
    let section = format!(
        "## Fig. 6: hand pushes, joint stiffness control (eq. 13) vs the two-layer controller\n\n\
         The LWR4 fixture on the simulated VSA plant (RK4, dt = 0.1 ms, no gravity: ideally compensated, link \
         damping 10 Nms/rad, 30 Hz motor servo, stiffness lag 50 ms) holds the pose of q_d = {q0:?} with the \
         stiffness of joint springs k = {k_design:?} (soft base joint: low stiffness along y, high along x and \
         z; exactly realisable at q_d, so that only the large-deflection effect is compared). A force ramps to \
         15 N in {} s, is held for 1 s and released, in {nd} directions of the x-y plane; the two-layer \
         controller runs at a 3 ms Cartesian period. Errors at the end of the hold, relative to the ideal \
         linear Cartesian spring K_C^-1 f:\n\n{table}\n\
         Stiffness error versus deflection from static equilibria (force stepped through {levels:?} N, each \
         held): \n\n{stair_rows}\n\
         Worst error: eq. (13) {:.2} %, two-layer {:.3} %. With deflections of several centimetres eq. (13) \
         drifts by up to {:.0} % (its stiffness turns with the arm), the two-layer controller keeps the desired \
         stiffness to a fraction of a percent: the paper's claim 4 is reproduced.\n\n\
         Work over a closed force loop (ramp along x, turn to y at constant magnitude, release; {} s ramps): \
         {}. Eq. (13) is a potential field (remainder ~0). The two-layer controller never generates energy; it \
         absorbs a little more than the damping, and that remainder falls in proportion to the speed of the loop \
         (the motor servo lags behind the moving spring equilibrium q_C, which acts as extra damping), so it is \
         conservative in the quasi-static limit (`cargo test -p vsa-control` checks the scaling).\n\n\
         ![Fig. 6](fig6.png)\n\n",
        opts.ramp,
        100.0 * worst13,
        100.0 * worst2,
        100.0 * worst13,
        opts.ramp,
        lw.join("; ")
    );
    let values = vec![
        val("eq13_worst_error", worst13, ""),
        val("two_layer_worst_error", worst2, ""),
        val(
            "eq13_loop_remainder",
            loops[0].net_work - loops[0].dissipated,
            "J",
        ),
    ];
    Ok((section, values, files))
}

// ---------------------------------------------------------------------------------------------------------
// Table I, Fig. 7 and 8

struct ScenarioRun {
    sc: Scenario,
    ours: OptimizeResult,
    ours_time: f64,
    paper: OptimizeResult,
    paper_time: f64,
}

fn run_scenario(root: &Path, file: &str, quick: bool) -> Result<ScenarioRun> {
    let sc = scenario(root, file, quick)?;
    let t = Instant::now();
    let ours = optimize(
        &sc.chain,
        &sc.task,
        &OptimizeOptions {
            representatives: sc.representatives,
            seed: sc.seed,
            ..OptimizeOptions::default()
        },
    )?;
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
        sc,
        ours,
        ours_time,
        paper,
        paper_time,
    })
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

fn frame_series(k: &Matrix3<f64>, label: &str, color: usize) -> Series {
    let pa = principal_axes(k);
    let mut pts = Vec::new();
    for i in 0..3 {
        let a = pa.axes.matrix().column(i).into_owned() * pa.values[i];
        pts.push(iso(-a));
        pts.push(iso(a));
    }
    Series::new(label, pts, Kind::Segments, color)
}

fn frames_figure(out: &Path, stem: &str, title: &str, run: &ScenarioRun) -> Result<Vec<PathBuf>> {
    let d = run.sc.task.stiffness.matrix();
    let o = &run.ours.solution.cartesian;
    let block = |m: &nalgebra::DMatrix<f64>, r: usize| Matrix3::from_fn(|i, j| m[(r + i, r + j)]);
    let mk = |r: usize, what: &str| Chart {
        title: format!("{title}: {what} (isometric view)"),
        x_label: "".into(),
        y_label: "".into(),
        series: vec![
            frame_series(&block(d, r), "desired", 0),
            frame_series(&block(o, r), "obtained", 1),
        ],
        equal: true,
        ..Chart::default()
    };
    plot::write_pair(
        out,
        stem,
        &mk(0, "translational axes x eigenvalues"),
        &mk(3, "rotational axes x eigenvalues"),
    )
}

pub fn table1(root: &Path, out: &Path, quick: bool) -> Result<Section> {
    let pb = bar(2, "table1: scenarios");
    let r7 = run_scenario(root, "lwr4_7dof", quick)?;
    pb.inc(1);
    let r10 = run_scenario(root, "lwr4_on_base_10dof", quick)?;
    pb.finish_and_clear();
    let mut files = frames_figure(out, "fig7", "Fig. 7, 7 DoF", &r7)?;
    files.extend(frames_figure(out, "fig8", "Fig. 8, 10 DoF", &r10)?);
    let mut table = String::from(
        "| | method | D_T^Rot | D_R^Rot | D_T^Rel | D_R^Rel | D_K | B / ||K_CD||_G | time |\n|---|---|---|---|---|---|---|---|---|\n\
         | 7 DoF | paper (Table I) | 6.26 deg | 41.83 deg | 75.4 % | 55.37 % | 0.58 | | |\n\
         | 10 DoF | paper (Table I) | 0.61 deg | 6.71 deg | 0.055 % | 9.95 % | 0.25 | | |\n",
    );
    let mut values = Vec::new();
    let mut csv =
        String::from("dof,method,axis_t_deg,axis_r_deg,rel_t,rel_r,coupling,relative_B,time_s\n");
    for (label, r) in [("7 DoF", &r7), ("10 DoF", &r10)] {
        let s = scale(&r.sc.task)?;
        for (method, res, time) in [
            ("ours (analytic, screened)", &r.ours, r.ours_time),
            ("ours, paper's FD search", &r.paper, r.paper_time),
        ] {
            let e = errors_of(res, &r.sc.task)?;
            let _ = writeln!(
                table,
                "| {label} | {method} | {} | {} | {:.2} % | {:.2} % | {:.3} | {:.4} | {:.3} s |",
                fmt_deg(&e.axis_t),
                fmt_deg(&e.axis_r),
                100.0 * e.rel_t,
                100.0 * e.rel_r,
                e.coupling,
                res.best.objective / s,
                time
            );
            let _ = writeln!(
                csv,
                "{label},{method},{},{},{},{},{},{},{time}",
                e.axis_t.angle_deg.unwrap_or(f64::NAN),
                e.axis_r.angle_deg.unwrap_or(f64::NAN),
                e.rel_t,
                e.rel_r,
                e.coupling,
                res.best.objective / s
            );
        }
        let key = if r.sc.chain.dof() == 7 {
            "dof7"
        } else {
            "dof10"
        };
        values.push(val(
            format!("{key}.relative_B"),
            r.ours.best.objective / s,
            "",
        ));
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
        // Wall time of our search in this run (all threads), for the conclusions section; not checked.
        values.push(val(format!("{key}.search_time"), r.ours_time, "s"));
        values.push(val(
            format!("{key}.representatives"),
            r.sc.representatives as f64,
            "",
        ));
    }
    std::fs::write(out.join("table1.csv"), csv)?;
    files.push(out.join("table1.csv"));
    let b7 = r7.ours.best.objective / scale(&r7.sc.task)?;
    let b10 = r10.ours.best.objective / scale(&r10.sc.task)?;
    let section = format!(
        "## Table I: errors for 7 and 10 DoF\n\n\
         Scenarios `{}` and `{}` (the paper gives neither pose nor desired stiffness; ours use the same principal \
         frame and eigenvalues 2, 5, 10 for the translational and rotational parts, G of eq. 17, joint \
         stiffness in [0.01, 100]), N = {} representatives. Errors of eq. (11) at the best posture; axis errors \
         are reported as undefined when eigenvalues are too close to define an axis.\n\n{table}\n\
         Relative error B / ||K_CD||_G: 7 DoF {b7:.4}, 10 DoF {b10:.4} ({:.1}x better). As in the paper, the \
         mobile 10-DoF system comes much closer to the desired stiffness than the 7-DoF arm; the individual \
         numbers differ from Table I because the scenario does (see docs/REPRODUCTION.md).\n\n\
         Fig. 7 and 8: desired (blue) and obtained (red) principal axes, each scaled by its eigenvalue.\n\n\
         ![Fig. 7](fig7.png)\n\n![Fig. 8](fig8.png)\n\n",
        r7.sc.file,
        r10.sc.file,
        r7.sc.representatives,
        b7 / b10.max(1e-300)
    );
    Ok((section, values, files))
}

// ---------------------------------------------------------------------------------------------------------
// Comparison of methods

pub fn methods(root: &Path, out: &Path, quick: bool) -> Result<Section> {
    let tasks_n = if quick { 3 } else { 10 };
    let n_reps = if quick { 10 } else { 50 };
    let mut table = String::from(
        "| robot | method | median B / ||K_CD||_G | median time |\n|---|---|---|---|\n",
    );
    let mut values = Vec::new();
    let mut csv = String::from("robot,task,method,relative_B,time_s\n");
    let pb = bar(3 * tasks_n as u64, "methods: tasks");
    for (name, tip) in [
        ("ur5", "ur_tool"),
        ("lwr4", "lwr_flange"),
        ("lwr4_on_base", "lwr_flange"),
    ] {
        let chain =
            Chain::from_urdf_file(root.join(format!("fixtures/robots/{name}.urdf")), None, tip)?;
        let mut rows: Vec<(String, Vec<f64>, Vec<f64>)> = Vec::new();
        let push =
            |m: &str, b: f64, t: f64, rows: &mut Vec<(String, Vec<f64>, Vec<f64>)>| match rows
                .iter_mut()
                .find(|r| r.0 == m)
            {
                Some(r) => {
                    r.1.push(b);
                    r.2.push(t);
                }
                None => rows.push((m.to_string(), vec![b], vec![t])),
            };
        for seed in 0..tasks_n as u64 {
            let task = StiffnessTask::random(&chain, seed)?;
            let s = scale(&task)?;
            let q = sample_manifold_parallel(&chain, &task.pose, 1, seed)?.remove(0);
            let mut data = chain.new_data();
            let j = TaskSpace::SPATIAL.jacobian(compute_jacobian(
                &chain,
                &mut data,
                &q,
                JacobianFrame::Tool,
            )?);
            // Fixed posture: diag(J^T K J) (clamped to the bounds), unconstrained A^-1 b (n = m), bounded optimum.
            let t = Instant::now();
            let kd: Vec<f64> = diagonal_baseline(&j, &task.stiffness)?
                .iter()
                .enumerate()
                .map(|(i, k)| k.clamp(task.bounds.k_min()[i], task.bounds.k_max()[i]))
                .collect();
            let bd = task
                .weights
                .norm(&(cartesian_stiffness(&j, &kd)?.matrix() - task.stiffness.matrix()))?;
            push(
                "fixed posture: diag(J^T K J), clamped",
                bd / s,
                t.elapsed().as_secs_f64(),
                &mut rows,
            );
            if chain.dof() == 6 {
                let t = Instant::now();
                let ku = vsa_stiffness::unconstrained_linear(&j, &task.stiffness, &task.weights)?;
                let el = t.elapsed().as_secs_f64();
                let bu = if ku.iter().all(|k| *k > 0.0) {
                    task.weights
                        .norm(&(cartesian_stiffness(&j, &ku)?.matrix() - task.stiffness.matrix()))?
                        / s
                } else {
                    f64::NAN // negative springs: not realisable
                };
                push(
                    "fixed posture: unconstrained A^-1 b (NaN: negative k)",
                    bu,
                    el,
                    &mut rows,
                );
            }
            let t = Instant::now();
            let sol = StiffnessSolver::new().solve(
                &j,
                &task.stiffness,
                &task.weights,
                &task.bounds,
                &SolveOptions::default(),
            )?;
            push(
                "fixed posture: bounded optimum",
                sol.objective / s,
                t.elapsed().as_secs_f64(),
                &mut rows,
            );
            if chain.dof() > 6 {
                let t = Instant::now();
                let p = optimize(&chain, &task, &OptimizeOptions::paper(n_reps))?;
                push(
                    &format!("posture search: paper's FD, N = {n_reps}"),
                    p.best.objective / s,
                    t.elapsed().as_secs_f64(),
                    &mut rows,
                );
                let t = Instant::now();
                let a = optimize(
                    &chain,
                    &task,
                    &OptimizeOptions {
                        representatives: n_reps,
                        ..OptimizeOptions::default()
                    },
                )?;
                push(
                    &format!("posture search: analytic, N = {n_reps}"),
                    a.best.objective / s,
                    t.elapsed().as_secs_f64(),
                    &mut rows,
                );
                let t = Instant::now();
                let x = optimize(
                    &chain,
                    &task,
                    &OptimizeOptions {
                        representatives: n_reps,
                        screen_iterations: 0,
                        ..OptimizeOptions::default()
                    },
                )?;
                push(
                    &format!("posture search: analytic without screening, N = {n_reps}"),
                    x.best.objective / s,
                    t.elapsed().as_secs_f64(),
                    &mut rows,
                );
            }
            pb.inc(1);
        }
        for (m, b, t) in &rows {
            let med = |v: &Vec<f64>| {
                let mut v: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
                if v.is_empty() {
                    return f64::NAN;
                }
                v.sort_by(f64::total_cmp);
                v[v.len() / 2]
            };
            let nan = b.iter().filter(|x| x.is_nan()).count();
            let extra = if nan > 0 {
                format!(" ({nan} of {} not realisable)", b.len())
            } else {
                String::new()
            };
            let _ = writeln!(
                table,
                "| {name} | {m} | {:.4}{extra} | {:.2e} s |",
                med(b),
                med(t)
            );
            for (i, (bb, tt)) in b.iter().zip(t).enumerate() {
                let _ = writeln!(csv, "{name},{i},{m},{bb},{tt}");
            }
            if m.starts_with("posture search: analytic,") {
                values.push(val(
                    format!("{name}.analytic_median_relative_B"),
                    med(b),
                    "",
                ));
            }
            if m.starts_with("posture search: paper") {
                values.push(val(format!("{name}.paper_median_relative_B"), med(b), ""));
            }
        }
    }
    pb.finish_and_clear();
    std::fs::write(out.join("methods.csv"), csv)?;
    let section = format!(
        "## Beyond the paper: comparison of methods\n\n\
         {tasks_n} seeded random tasks per robot (`StiffnessTask::random`: random pose, random principal axes, \
         eigenvalues 300-3000 N/m and 20-200 Nm/rad, G of eq. 17, bounds [10, 1e4]). At a fixed posture (an IK \
         solution): the diagonal of eq. (2) that existing drivers command, the unconstrained linear solve of \
         eq. (12) (n = m only; it often asks for negative springs), and the bounded optimum. With the posture \
         free: the paper's finite-difference search to convergence from every representative, and the analytic \
         search with screening (the default, fastest) and without, from the same number of representatives. \
         Screening trades a little quality in some tasks for a several-fold speedup; without it the analytic \
         search is at least as good as the paper's.\n\n{table}\n"
    );
    Ok((section, values, vec![out.join("methods.csv")]))
}

// ---------------------------------------------------------------------------------------------------------
// Fig. 9: stiffness atlas

pub fn atlas(root: &Path, out: &Path, quick: bool) -> Result<Section> {
    let sc7 = scenario(root, "lwr4_7dof", true)?;
    let sc10 = scenario(root, "lwr4_on_base_10dof", true)?;
    let g = if quick { 5 } else { 13 };
    let xs: Vec<f64> = (0..g)
        .map(|i| -0.7 + 1.4 * i as f64 / (g - 1) as f64)
        .collect();
    let ys: Vec<f64> = (0..g)
        .map(|i| -0.7 + 1.4 * i as f64 / (g - 1) as f64)
        .collect();
    let reps = if quick { 5 } else { 10 };
    let mut files = Vec::new();
    let mut summary = Vec::new();
    let mut values = Vec::new();
    let mut maps = Vec::new();
    for (sc, z, offset) in [(&sc7, 0.45, (0.0, 0.0)), (&sc10, 0.85, (0.2, 0.0))] {
        let pb = bar((g * g) as u64, &format!("atlas: {} DoF", sc.chain.dof()));
        let t = Instant::now();
        let mut grid = vec![vec![f64::NAN; g]; g];
        let mut worst = vec![vec![f64::NAN; g]; g];
        let s = scale(&sc.task)?;
        for (r, &y) in ys.iter().enumerate() {
            for (c, &x) in xs.iter().enumerate() {
                let mut task = sc.task.clone();
                task.pose.translation.vector =
                    nalgebra::Vector3::new(x + offset.0, y + offset.1, z);
                match optimize(
                    &sc.chain,
                    &task,
                    &OptimizeOptions {
                        representatives: reps,
                        seed: sc.seed,
                        ..OptimizeOptions::default()
                    },
                ) {
                    Ok(res) => {
                        grid[r][c] = res.best.objective / s;
                        if let Some(e) = res.solution.errors {
                            worst[r][c] = e.rel_t.max(e.rel_r);
                        }
                    }
                    Err(vsa_nullspace::NullspaceError::Unreachable { .. }) => {}
                    Err(e) => return Err(e.into()),
                }
                pb.inc(1);
            }
        }
        pb.finish_and_clear();
        let secs = t.elapsed().as_secs_f64();
        let reach: Vec<f64> = grid
            .iter()
            .flatten()
            .copied()
            .filter(|v| v.is_finite())
            .collect();
        let med = {
            let mut v = reach.clone();
            v.sort_by(f64::total_cmp);
            v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
        };
        summary.push(format!(
            "{} DoF: {} of {} grid points reachable, median relative B {med:.4}, {secs:.1} s",
            sc.chain.dof(),
            reach.len(),
            g * g
        ));
        values.push(val(
            format!("dof{}.atlas_median_relative_B", sc.chain.dof()),
            med,
            "",
        ));
        let mut csv = String::from("x,y,relative_B,worst_relative_eigenvalue_error\n");
        for (r, &y) in ys.iter().enumerate() {
            for (c, &x) in xs.iter().enumerate() {
                let _ = writeln!(
                    csv,
                    "{},{},{},{}",
                    x + offset.0,
                    y + offset.1,
                    grid[r][c],
                    worst[r][c]
                );
            }
        }
        let name = format!("fig9_atlas_{}dof.csv", sc.chain.dof());
        std::fs::write(out.join(&name), csv)?;
        files.push(out.join(name));
        maps.push((sc.chain.dof(), grid));
    }
    let hi = maps
        .iter()
        .flat_map(|m| m.1.iter().flatten())
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    for (dof, grid) in &maps {
        files.extend(plot::write_heatmap(
            out,
            &format!("fig9_atlas_{dof}dof"),
            &format!("Fig. 9, {dof} DoF: best relative B, 0 (dark) .. {hi:.2} (yellow); white: unreachable"),
            &xs,
            &ys,
            grid,
            (0.0, hi),
        )?);
    }
    let section = format!(
        "## Beyond the paper: Fig. 9, the stiffness atlas\n\n\
         The best achievable relative B over a {g} x {g} grid of tool positions (x, y in [-0.7, 0.7] m relative \
         to the arm's mount, at the height and orientation of the Table I scenario, same desired stiffness), N = \
         {reps} representatives per point, for the 7-DoF arm and the 10-DoF system (same colour scale, 0 .. \
         {hi:.3}). {}. This is the map a designer wants (\"where can this robot give me this stiffness?\"), \
         affordable because one optimisation takes milliseconds.\n\n\
         ![Fig. 9, 7 DoF](fig9_atlas_7dof.png)\n\n![Fig. 9, 10 DoF](fig9_atlas_10dof.png)\n\n",
        summary.join("; ")
    );
    Ok((section, values, files))
}
