//! Fig. 6: hand pushes on the simulated VSA robot. The x-y displacement under eq. (13) and the two-layer
//! controller beside the ideal K_C^-1 f, the stiffness error versus deflection from static equilibria, and the
//! work over a closed force loop. The protocols (`setup`, `run`, `experiments`, `ablation`) are the
//! reproduction's: vsa-plant gives the plant and the closed loop of a controller on it.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Result;
use vsa_kinematics::{Chain, JacobianFrame, TaskSpace, compute_jacobian, forward_kinematics};
use vsa_stiffness::{JointStiffnessBounds, cartesian_stiffness};

mod ablation;
mod experiments;
mod run;
mod setup;
#[cfg(test)]
mod tests;
mod trace;

use ablation::{AblationRow, ablation};
use experiments::{
    ForceLoop, PushResult, Staircase, StaircasePoints, loop_experiment, push_experiment,
    staircase_experiment,
};
use setup::{ControllerKind, PushOptions, Scenario};
use trace::PushTrace;

use crate::experiment::{Context, Experiment, Published, Value, bar, val};
use crate::plot::{self, Chart, Kind, Series};

/// The experiment's name.
pub const NAME: &str = "fig6";

/// The posture held.
const Q0: [f64; 7] = [0.0, 0.6, 0.0, -1.6, 0.0, 0.9, 0.0];
/// The joint springs whose Cartesian stiffness at `Q0` is the target (soft base joint).
const K_DESIGN: [f64; 7] = [60.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0];

/// What Fig. 6 computes.
pub struct Fig6Data {
    opts: PushOptions,
    /// The pushes: every direction with eq. (13), then every direction with the two-layer controller.
    pushes: PushResult,
    /// The closed force loop, one trace per controller.
    loops: Vec<PushTrace>,
    /// The force levels of the staircases (N).
    levels: Vec<f64>,
    /// Per direction (deg), the static equilibria of each controller.
    stairs: Vec<(f64, Vec<StaircasePoints>)>,
    /// The terms of eq. (16) one by one: a push along the soft direction and the closed force loop.
    ablation: Vec<AblationRow>,
}

/// The experiment.
pub struct Fig6;

/// What Fig. 6 publishes for the conclusions: the worst stiffness error at the peak of the pushes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evidence {
    /// Worst relative stiffness error of eq. (13).
    pub eq13_worst_error: f64,
    /// Worst relative stiffness error of the two-layer controller.
    pub two_layer_worst_error: f64,
}

fn color(kind: ControllerKind) -> usize {
    match kind {
        ControllerKind::JointStiffness => 1,
        ControllerKind::TwoLayer => 0,
    }
}

impl Fig6Data {
    /// Worst error of eq. (13) and of the two-layer controller over the pushes.
    fn worst(&self) -> (f64, f64) {
        let (mut worst13, mut worst2) = (0.0f64, 0.0f64);
        for t in &self.pushes.traces {
            match t.controller {
                ControllerKind::JointStiffness => worst13 = worst13.max(t.peak_error()),
                ControllerKind::TwoLayer => worst2 = worst2.max(t.peak_error()),
            }
        }
        (worst13, worst2)
    }
}

impl Experiment for Fig6 {
    type Data = Fig6Data;

    fn compute(ctx: &Context<'_>) -> Result<Fig6Data> {
        let quick = ctx.mode;
        let chain = Chain::from_urdf_file(
            ctx.root.join("fixtures/robots/lwr4.urdf"),
            None,
            "lwr_flange",
        )?;
        let mut data = chain.new_data();
        let x_d = *forward_kinematics(&chain, &mut data, &Q0)?;
        let j = compute_jacobian(&chain, &mut data, &Q0, JacobianFrame::WorldAligned)?;
        let desired = cartesian_stiffness(&TaskSpace::SPATIAL.jacobian(j), &K_DESIGN)?;
        let bounds = JointStiffnessBounds::uniform(7, 10.0, 5000.0)?;
        let opts = PushOptions {
            directions: quick.pick(8, 4),
            peak_force: 15.0,
            ramp: quick.pick(3.0, 2.0),
            hold: 1.0,
            params: vsa_plant::ActuatorParams {
                link_damping: 10.0,
                ..Default::default()
            },
            ..PushOptions::default()
        };
        let scenario = Scenario {
            chain: &chain,
            x_d,
            desired,
            bounds,
            q_seed: Q0.to_vec(),
        };
        let pb = bar(3, "fig6: pushes");
        let pushes = push_experiment(&scenario, &opts)?;
        pb.inc(1);
        let turn = ForceLoop {
            from_deg: 0.0,
            to_deg: 90.0,
        };
        let loops = loop_experiment(&scenario, &turn, &opts)?;
        let levels = quick.pick(
            vec![0.5, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0, 18.0],
            vec![1.0, 5.0, 10.0, 15.0],
        );
        let mut stairs = Vec::new();
        for dir in quick.pick(vec![90.0, 45.0], vec![90.0]) {
            let stairs_at = Staircase {
                direction_deg: dir,
                levels: levels.clone(),
            };
            let st = staircase_experiment(&scenario, &stairs_at, &opts)?;
            stairs.push((dir, st));
        }
        pb.inc(1);
        let ablation = ablation(&scenario, 90.0, &turn, &opts)?;
        pb.finish_and_clear();
        Ok(Fig6Data {
            opts,
            pushes,
            loops,
            levels,
            stairs,
            ablation,
        })
    }

    fn write_data(d: &Fig6Data, out: &Path) -> Result<Vec<PathBuf>> {
        let mut csv = String::from("controller,direction_deg,t,fx,fy,dx,dy,ideal_dx,ideal_dy\n");
        for t in &d.pushes.traces {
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
        }
        let path = out.join("fig6.csv");
        std::fs::write(&path, csv)?;
        Ok(vec![path])
    }

    fn plot(d: &Fig6Data, out: &Path) -> Result<Vec<PathBuf>> {
        plot::write_pair(out, "fig6", &displacement_chart(d), &error_chart(d))
    }

    fn prose(d: &Fig6Data) -> String {
        let (worst13, worst2) = d.worst();
        format!(
            "## Fig. 6: hand pushes, joint stiffness control (eq. 13) vs the two-layer controller\n\n\
             The LWR4 fixture on the simulated VSA plant (RK4, dt = 0.1 ms, no gravity: ideally compensated, link \
             damping 10 Nms/rad, 30 Hz motor servo, stiffness lag 50 ms) holds the pose of q_d = {Q0:?} with the \
             stiffness of joint springs k = {K_DESIGN:?} (soft base joint: low stiffness along y, high along x and \
             z; exactly realisable at q_d, so that only the large-deflection effect is compared). A force ramps to \
             15 N in {} s, is held for 1 s and released, in {} directions of the x-y plane; the two-layer \
             controller runs at a 3 ms Cartesian period. Errors at the end of the hold, relative to the ideal \
             linear Cartesian spring K_C^-1 f:\n\n{}\n\
             Stiffness error versus deflection from static equilibria (force stepped through {:?} N, each \
             held): \n\n{}\n\
             Worst error: eq. (13) {:.2} %, two-layer {:.3} %. With deflections of several centimetres eq. (13) \
             drifts by up to {:.0} % (its stiffness turns with the arm), the two-layer controller keeps the desired \
             stiffness to a fraction of a percent: the paper's claim 4 is reproduced.\n\n\
             Work over a closed force loop (ramp along x, turn to y at constant magnitude, release; {} s ramps): \
             {}. Eq. (13) is a potential field (remainder ~0). The two-layer controller never generates energy; it \
             absorbs a little more than the damping, and that remainder falls in proportion to the speed of the loop \
             (the motor servo lags behind the moving spring equilibrium q_C, which acts as extra damping), so it is \
             conservative in the quasi-static limit (`cargo test -p vsa-plant` checks the scaling).\n\n\
             Ablation of eq. (16) (the two-layer controller; a push along 90 deg, the soft direction, and the \
             closed force loop above). Term 1 alone commands the springs to their lowest stiffness (10 Nm/rad); \
             term 2 is the bounded optimum in the springs about q_C; term 3 is the software stiffness \
             dq_J^T dJ^T/dq K_C dx_C at the joint rate; the last row realises term 2 as the full J^T K_C J, \
             its diagonal in the springs and its off-diagonal part in software:\n\n{}\n\
             Term 1 (the Cartesian loop) is what holds the stiffness at large deflection. Term 1 alone is \
             conservative; with the springs of term 2 the loop absorbs energy through the motor servo's lag. \
             Term 3 acts on dq_J = q_C - q, which stays of the order of qd T_C on a slowly pushed arm: on this \
             plant it changes the remainder by less than 1 % of itself, so it is not what makes the mapping \
             conservative here (`cargo test -p vsa-plant` checks these three statements).\n\n\
             ![Fig. 6](fig6.png)\n\n",
            d.opts.ramp,
            d.opts.directions,
            push_table(d),
            d.levels,
            staircase_table(d),
            100.0 * worst13,
            100.0 * worst2,
            100.0 * worst13,
            d.opts.ramp,
            loop_work(d),
            ablation_table(d)
        )
    }

    fn publish(d: &Fig6Data, to: &mut Published) {
        let (eq13_worst_error, two_layer_worst_error) = d.worst();
        to.put(Evidence {
            eq13_worst_error,
            two_layer_worst_error,
        });
    }

    fn values(d: &Fig6Data) -> Vec<Value> {
        let (worst13, worst2) = d.worst();
        let remainder = d
            .loops
            .first()
            .map(|t| t.net_work - t.dissipated)
            .unwrap_or(f64::NAN);
        let mut v = vec![
            val("eq13_worst_error", worst13, ""),
            val("two_layer_worst_error", worst2, ""),
            val("eq13_loop_remainder", remainder, "J"),
        ];
        for r in &d.ablation {
            let name = r.variant.name().replace('+', "_");
            v.push(val(format!("ablation_{name}_peak_error"), r.peak_error, ""));
            v.push(val(
                format!("ablation_{name}_loop_remainder_relative"),
                r.loop_remainder / r.loop_work,
                "",
            ));
        }
        v
    }
}

/// Left panel: the x-y displacement of every push, with the ideal K_C^-1 f under the eq. (13) traces.
fn displacement_chart(d: &Fig6Data) -> Chart {
    let nd = d.opts.directions;
    let mut series = Vec::new();
    let mm = |v: &[[f64; 3]]| {
        v.iter()
            .map(|p| (1e3 * p[0], 1e3 * p[1]))
            .collect::<Vec<_>>()
    };
    for (i, t) in d.pushes.traces.iter().enumerate() {
        let label = match (i % nd == 0, t.controller) {
            (false, _) => "",
            (true, ControllerKind::JointStiffness) => "joint stiffness control, eq. (13)",
            (true, ControllerKind::TwoLayer) => "two-layer controller, eq. (14)-(16)",
        };
        series.push(Series::new(
            label,
            mm(&t.displacement),
            Kind::Line,
            color(t.controller),
        ));
        if t.controller == ControllerKind::JointStiffness {
            let label = if i == 0 {
                "ideal linear spring K_C^-1 f"
            } else {
                ""
            };
            series.push(Series::new(label, mm(&t.ideal), Kind::Dashed, 6));
        }
    }
    Chart {
        title: "Fig. 6: tool displacement under a 15 N hand force".into(),
        x_label: "x displacement (mm)".into(),
        y_label: "y displacement (mm)".into(),
        series,
        // Free aspect: the traces run mostly along the soft y direction; equal axes would squeeze them.
        ..Chart::default()
    }
}

/// Right panel: the stiffness error versus deflection of the staircases.
fn error_chart(d: &Fig6Data) -> Chart {
    let mut series = Vec::new();
    for (c, (dir, st)) in d.stairs.iter().enumerate() {
        for (kind, pts) in st {
            let pts: Vec<(f64, f64)> = pts.iter().map(|(d, e)| (1e3 * d, 100.0 * e)).collect();
            let kind_line = if c == 0 { Kind::Line } else { Kind::Dashed };
            let label = format!("{}, {dir} deg", kind.name());
            series.push(Series::new(label, pts.clone(), kind_line, color(*kind)));
            series.push(Series::new("", pts, Kind::Markers, color(*kind)));
        }
    }
    Chart {
        title: "stiffness error vs deflection (static equilibria)".into(),
        x_label: "tool deflection |dx| (mm)".into(),
        y_label: "stiffness error |dx - dx_ideal| / |dx_ideal| (%)".into(),
        series,
        ..Chart::default()
    }
}

/// Per direction: the deflection and both controllers' errors at the end of the hold.
fn push_table(d: &Fig6Data) -> String {
    let nd = d.opts.directions;
    let mut table = String::from(
        "| direction | deflection (mm) | eq. (13) error | two-layer error |\n|---|---|---|---|\n",
    );
    let traces = &d.pushes.traces;
    for (a, b) in traces.iter().take(nd).zip(traces.iter().skip(nd)) {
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
    table
}

fn staircase_table(d: &Fig6Data) -> String {
    let mut rows =
        String::from("| direction | controller | deflection (mm) -> error |\n|---|---|---|\n");
    for (dir, st) in &d.stairs {
        for (kind, pts) in st {
            let cells: Vec<String> = pts
                .iter()
                .map(|(d, e)| format!("{:.1} -> {:.2} %", 1e3 * d, 100.0 * e))
                .collect();
            let _ = writeln!(
                rows,
                "| {dir} deg | {} | {} |",
                kind.name(),
                cells.join(", ")
            );
        }
    }
    rows
}

fn loop_work(d: &Fig6Data) -> String {
    let lw: Vec<String> = d
        .loops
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
    lw.join("; ")
}

/// The ablation of eq. (16): per variant the deflection and error at the peak of the push, and the energy
/// remainder of the closed force loop.
fn ablation_table(d: &Fig6Data) -> String {
    let mut t = String::from(
        "| terms | deflection (mm) | stiffness error | loop remainder (J) | of the work put in |\n|---|---|---|---|---|\n",
    );
    for r in &d.ablation {
        let _ = writeln!(
            t,
            "| {} | {:.1} | {:.3} % | {:+.2e} | {:+.2} % |",
            r.variant.name(),
            1e3 * r.deflection,
            100.0 * r.peak_error,
            r.loop_remainder,
            100.0 * r.loop_remainder / r.loop_work
        );
    }
    t
}
