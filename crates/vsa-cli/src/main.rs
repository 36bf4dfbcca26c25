//! # vsa
//!
//! The command a robotics researcher or variable-stiffness-actuator designer runs on their own robot:
//! "what Cartesian stiffness can this arm give me here?". Readable tables by default, stable JSON with
//! `--json`. Bad input exits with code 2 and one line on stderr naming the file, field or value; internal
//! failures exit with 1. See `docs/CLI.md`.
//!
//! Implemented: `fk`, `stiffness`, `finger`, `analyze`. Planned (they need the nullspace crate): `optimize`,
//! `batch`.

mod task;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use serde_json::{Value, json};
use vsa_kinematics::{Chain, JacobianFrame, RankTolerance, SvdWorkspace, TaskSpace};

/// Exit codes: 2 for bad input, 1 for internal failures.
enum CliError {
    Input(String),
    Internal(String),
}

type CliResult<T> = Result<T, CliError>;

fn input<E: std::fmt::Display>(e: E) -> CliError {
    CliError::Input(e.to_string())
}

#[derive(Parser)]
#[command(
    name = "vsa",
    version,
    about = "Cartesian stiffness of robots with passively compliant, uncoupled joints"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum FrameArg {
    /// Base axes, base origin (spatial Jacobian).
    World,
    /// Base axes, tool origin.
    WorldAligned,
    /// Tool axes, tool origin (body Jacobian).
    Tool,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum TaskSpaceArg {
    Spatial,
    PlanarXy,
    PlanarXyYaw,
}

#[derive(clap::Args)]
struct ChainArgs {
    /// URDF file of the robot.
    #[arg(long)]
    urdf: PathBuf,
    /// Base link (default: the URDF's root link).
    #[arg(long)]
    base: Option<String>,
    /// Tip link; the chain is the path from the base to it.
    #[arg(long)]
    tip: String,
}

#[derive(Subcommand)]
enum Command {
    /// Tool pose and 6 x n Jacobian at a configuration.
    ///
    /// Example: vsa fk --urdf robot.urdf --tip tool0 --q 0,-1.2,1.4,0,0.5,0 --frame tool
    Fk {
        #[command(flatten)]
        chain: ChainArgs,
        /// Joint values, comma-separated, rad or m, in the chain's joint order.
        #[arg(long, allow_hyphen_values = true)]
        q: String,
        /// Jacobian frame.
        #[arg(long, value_enum, default_value = "world-aligned")]
        frame: FrameArg,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Best joint stiffness at a fixed posture for the task's desired stiffness.
    ///
    /// Example: vsa stiffness --urdf robot.urdf --tip tool0 --q 0,-1.2,1.4,0,0.5,0 --task task.toml
    Stiffness {
        #[command(flatten)]
        chain: ChainArgs,
        /// Joint values, comma-separated.
        #[arg(long, allow_hyphen_values = true)]
        q: String,
        /// Task file (TOML, see docs/TASKS.md).
        #[arg(long)]
        task: PathBuf,
        /// Starts of the global search for redundant robots (0 = automatic).
        #[arg(long, default_value_t = 0)]
        starts: usize,
        /// Seed of the random starts.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// The planar 2-DoF finger of the paper's section III.A.
    ///
    /// Example: vsa finger --l1 1 --l2 1 --q1 0.3 --q2 1.1 --k1 2 --k2 5
    Finger {
        /// Length of link 1 (m).
        #[arg(long, allow_hyphen_values = true)]
        l1: f64,
        /// Length of link 2 (m).
        #[arg(long, allow_hyphen_values = true)]
        l2: f64,
        /// Joint 1 angle (rad).
        #[arg(long, allow_hyphen_values = true)]
        q1: f64,
        /// Joint 2 angle (rad).
        #[arg(long, allow_hyphen_values = true)]
        q2: f64,
        /// Joint 1 stiffness (Nm/rad).
        #[arg(long, allow_hyphen_values = true)]
        k1: f64,
        /// Joint 2 stiffness (Nm/rad).
        #[arg(long, allow_hyphen_values = true)]
        k2: f64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// DoF, stiffness DoF, local rank of the stiffness map, singular values, limits and warnings.
    ///
    /// Example: vsa analyze --urdf robot.urdf --tip tool0 --q 0,-1.2,1.4,0,0.5,0
    Analyze {
        #[command(flatten)]
        chain: ChainArgs,
        /// Joint values (default: the middle of each joint's range).
        #[arg(long, allow_hyphen_values = true)]
        q: Option<String>,
        /// Joint stiffnesses for the local rank (default: 100 for every joint).
        #[arg(long, allow_hyphen_values = true)]
        k: Option<String>,
        /// Task space.
        #[arg(long, value_enum, default_value = "spatial")]
        task_space: TaskSpaceArg,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

fn parse_list(what: &str, s: &str) -> CliResult<Vec<f64>> {
    s.split(',')
        .map(|t| t.trim())
        .enumerate()
        .map(|(i, t)| {
            let v: f64 = t.parse().map_err(|_| {
                CliError::Input(format!("--{what}: entry {i} '{t}' is not a number"))
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(CliError::Input(format!(
                    "--{what}: entry {i} is {t}, not a finite number"
                )))
            }
        })
        .collect()
}

fn load_chain(args: &ChainArgs) -> CliResult<Chain> {
    Chain::from_urdf_file(&args.urdf, args.base.as_deref(), &args.tip).map_err(input)
}

fn check_q(chain: &Chain, q: &[f64]) -> CliResult<()> {
    if q.len() != chain.dof() {
        return Err(CliError::Input(format!(
            "--q has {} values but the chain has {} joints ({})",
            q.len(),
            chain.dof(),
            chain.joint_names().join(", ")
        )));
    }
    Ok(())
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|r| (0..m.ncols()).map(|c| m[(r, c)]).collect())
        .collect()
}

fn fmt_row(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:>12.6}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn fk(chain_args: &ChainArgs, q: &str, frame: FrameArg, json_out: bool) -> CliResult<()> {
    let chain = load_chain(chain_args)?;
    let q = parse_list("q", q)?;
    check_q(&chain, &q)?;
    let jf = match frame {
        FrameArg::World => JacobianFrame::World,
        FrameArg::WorldAligned => JacobianFrame::WorldAligned,
        FrameArg::Tool => JacobianFrame::Tool,
    };
    let mut data = chain.new_data();
    let j = vsa_kinematics::compute_jacobian(&chain, &mut data, &q, jf)
        .map_err(input)?
        .clone();
    let tool = data.tool_pose();
    let p = tool.translation.vector;
    let r = tool.rotation.matrix();
    let rot: Vec<Vec<f64>> = (0..3)
        .map(|i| (0..3).map(|k| r[(i, k)]).collect())
        .collect();
    let jac: Vec<Vec<f64>> = (0..6)
        .map(|i| (0..chain.dof()).map(|k| j[(i, k)]).collect())
        .collect();
    let frame_name = match frame {
        FrameArg::World => "world",
        FrameArg::WorldAligned => "world-aligned",
        FrameArg::Tool => "tool",
    };
    if json_out {
        print_json(&json!({
            "position": [p.x, p.y, p.z],
            "rotation": rot,
            "jacobian": jac,
            "frame": frame_name,
            "joint_names": chain.joint_names(),
        }));
    } else {
        println!(
            "chain {} ({} joints): {}",
            chain.name(),
            chain.dof(),
            chain.joint_names().join(", ")
        );
        println!("tool position (m): {}", fmt_row(&[p.x, p.y, p.z]));
        println!("tool rotation (columns = tool axes in base coordinates):");
        for row in &rot {
            println!("  {}", fmt_row(row));
        }
        println!("Jacobian ({frame_name} frame, rows vx vy vz wx wy wz):");
        for row in &jac {
            println!("  {}", fmt_row(row));
        }
    }
    Ok(())
}

fn print_json(v: &Value) {
    match serde_json::to_string_pretty(v) {
        Ok(s) => println!("{s}"),
        Err(e) => eprintln!("vsa: cannot format JSON: {e}"),
    }
}

#[allow(clippy::too_many_arguments)]
fn stiffness(
    chain_args: &ChainArgs,
    q: &str,
    task_path: &PathBuf,
    starts: usize,
    seed: u64,
    json_out: bool,
) -> CliResult<()> {
    let chain = load_chain(chain_args)?;
    let q = parse_list("q", q)?;
    check_q(&chain, &q)?;
    let text = std::fs::read_to_string(task_path).map_err(|e| {
        CliError::Input(format!(
            "cannot read task file {}: {e}",
            task_path.display()
        ))
    })?;
    let src = task_path.display().to_string();
    let task = task::TaskFile::parse(&text, &src).map_err(|e| CliError::Input(e.0))?;
    let desired = task
        .desired()
        .map_err(|e| CliError::Input(format!("{src}: {}", e.0)))?;
    let ts = task.stiffness.task_space.task();
    let weights = task
        .weights(ts.dim())
        .map_err(|e| CliError::Input(format!("{src}: {}", e.0)))?;
    let names = chain.joint_names();
    let bounds = task
        .bounds(&names)
        .map_err(|e| CliError::Input(format!("{src}: {}", e.0)))?;
    let frame = match task.stiffness.frame {
        task::FrameSpec::Tool => JacobianFrame::Tool,
        task::FrameSpec::World => JacobianFrame::WorldAligned,
    };
    let mut data = chain.new_data();
    let j6 = vsa_kinematics::compute_jacobian(&chain, &mut data, &q, frame).map_err(input)?;
    let j = ts.jacobian(j6);
    let opts = vsa_stiffness::SolveOptions {
        starts,
        seed,
        ..Default::default()
    };
    let sol = vsa_stiffness::StiffnessSolver::new()
        .solve(&j, &desired, &weights, &bounds, &opts)
        .map_err(input)?;
    let method = match sol.method {
        vsa_stiffness::MethodUsed::ExactLinear => "exact-linear",
        vsa_stiffness::MethodUsed::ComplianceFit => "compliance-fit",
        vsa_stiffness::MethodUsed::Local => "stiffness-space-local",
        vsa_stiffness::MethodUsed::Global => "stiffness-space-global",
        vsa_stiffness::MethodUsed::Warm => "stiffness-space-warm",
    };
    let active: Vec<&str> = sol
        .bounds
        .iter()
        .map(|b| match b {
            vsa_stiffness::BoundState::Free => "free",
            vsa_stiffness::BoundState::Lower => "k_min",
            vsa_stiffness::BoundState::Upper => "k_max",
            vsa_stiffness::BoundState::Rigid => "rigid",
        })
        .collect();
    let errors = sol.errors.map(|e| {
        json!({
            "axis_t_deg": e.axis_t.angle_deg,
            "axis_r_deg": e.axis_r.angle_deg,
            "axis_t_defined": format!("{:?}", e.axis_t.definition).to_lowercase(),
            "axis_r_defined": format!("{:?}", e.axis_r.definition).to_lowercase(),
            "rel_t": e.rel_t,
            "rel_r": e.rel_r,
            "coupling": e.coupling,
        })
    });
    let k_json: Vec<Value> = sol
        .k
        .iter()
        .map(|k| if k.is_finite() { json!(k) } else { Value::Null })
        .collect();
    if json_out {
        print_json(&json!({
            "k": k_json,
            "joint_names": names,
            "objective": sol.objective,
            "cartesian_stiffness": rows(&sol.cartesian),
            "errors": errors,
            "method": method,
            "active_bounds": active,
            "starts": sol.starts,
            "iterations": sol.iterations,
            "stopped_because": format!("{:?}", sol.stop).to_lowercase(),
            "kkt_residual": sol.kkt_residual,
            "frame": match task.stiffness.frame { task::FrameSpec::Tool => "tool", task::FrameSpec::World => "world" },
        }));
    } else {
        println!(
            "method {method} ({} starts, {} iterations, stopped: {:?})",
            sol.starts, sol.iterations, sol.stop
        );
        println!("objective ||K_C - K_CD||_G = {:.6}", sol.objective);
        println!("{:<24} {:>14}  bound", "joint", "k");
        for ((n, k), b) in names.iter().zip(&sol.k).zip(&active) {
            println!("{n:<24} {k:>14.4}  {b}");
        }
        if let Some(e) = sol.errors {
            let a = |x: Option<f64>| {
                x.map(|v| format!("{v:.3} deg"))
                    .unwrap_or_else(|| "undefined".into())
            };
            println!(
                "errors (eq. 11): axes T {} / R {}, eigenvalues T {:.2} % / R {:.2} %, coupling {:.4}",
                a(e.axis_t.angle_deg),
                a(e.axis_r.angle_deg),
                100.0 * e.rel_t,
                100.0 * e.rel_r,
                e.coupling
            );
        }
        println!("obtained Cartesian stiffness:");
        for row in rows(&sol.cartesian) {
            println!("  {}", fmt_row(&row));
        }
    }
    Ok(())
}

fn finger(l1: f64, l2: f64, q1: f64, q2: f64, k1: f64, k2: f64, json_out: bool) -> CliResult<()> {
    let f = vsa_stiffness::finger_stiffness(l1, l2, q1, q2, k1, k2).map_err(input)?;
    let kc: Vec<Vec<f64>> = (0..2)
        .map(|r| (0..2).map(|c| f.matrix[(r, c)]).collect())
        .collect();
    if json_out {
        print_json(&json!({
            "eigenvalues": f.eigenvalues,
            "theta_deg": f.theta_deg,
            "ratio": f.ratio,
            "cartesian_stiffness": kc,
        }));
    } else {
        println!(
            "eigenvalues (N/m): {:.6} {:.6}",
            f.eigenvalues[0], f.eigenvalues[1]
        );
        println!(
            "principal angle of the smaller eigenvalue: {:.4} deg from base x",
            f.theta_deg
        );
        println!("lambda_2 / lambda_1 = {:.6}", f.ratio);
        for row in &kc {
            println!("  {}", fmt_row(row));
        }
    }
    Ok(())
}

fn analyze(
    chain_args: &ChainArgs,
    q: Option<&str>,
    k: Option<&str>,
    task_space: TaskSpaceArg,
    json_out: bool,
) -> CliResult<()> {
    let chain = load_chain(chain_args)?;
    let n = chain.dof();
    let q = match q {
        Some(s) => parse_list("q", s)?,
        None => chain.neutral_configuration(),
    };
    check_q(&chain, &q)?;
    let k = match k {
        Some(s) => parse_list("k", s)?,
        None => vec![100.0; n],
    };
    if k.len() != n || k.iter().any(|x| *x <= 0.0) {
        return Err(CliError::Input(format!("--k needs {n} positive values")));
    }
    let ts = match task_space {
        TaskSpaceArg::Spatial => TaskSpace::SPATIAL,
        TaskSpaceArg::PlanarXy => TaskSpace::PLANAR_XY,
        TaskSpaceArg::PlanarXyYaw => TaskSpace::PLANAR_XY_YAW,
    };
    let m = ts.dim();
    let mut data = chain.new_data();
    vsa_kinematics::compute_jacobian_derivative(&chain, &mut data, &q, JacobianFrame::Tool)
        .map_err(input)?;
    let j = ts.jacobian(data.jacobian());
    let mut ws = SvdWorkspace::new(m, n);
    ws.decompose(&j)
        .map_err(|e| CliError::Internal(e.to_string()))?;
    let sv = ws.singular_values().to_vec();
    let rank = ws.rank(RankTolerance::Relative(1e-9));
    let count = vsa_stiffness::stiffness_dof_count(n, m);
    let mut warnings: Vec<String> = Vec::new();
    let local_rank = if rank == m {
        let nb = ws.nullspace(RankTolerance::Relative(1e-9));
        match vsa_stiffness::local_stiffness_rank(&j, data.dj_dq_tensor(), &ts, &nb, &k) {
            Ok(r) => Some(r.rank),
            Err(e) => {
                warnings.push(format!("local rank not computed: {e}"));
                None
            }
        }
    } else {
        warnings.push(format!(
            "singular posture: Jacobian rank {rank} < {m}; the Cartesian stiffness is unbounded"
        ));
        None
    };
    // Degenerate models: two revolute joints on the same line for all postures (checked at this posture).
    vsa_kinematics::forward_kinematics(&chain, &mut data, &q).map_err(input)?;
    let names = chain.joint_names();
    for a in 0..n {
        for b in a + 1..n {
            if !(chain.joints()[a].kind.is_rotational() && chain.joints()[b].kind.is_rotational()) {
                continue;
            }
            let (Some(za), Some(zb), Some(pa), Some(pb)) = (
                data.joint_axis(a),
                data.joint_axis(b),
                data.joint_origin(a),
                data.joint_origin(b),
            ) else {
                continue;
            };
            if za.cross(&zb).norm() < 1e-9 && (pb - pa).cross(&za).norm() < 1e-9 {
                warnings.push(format!(
                    "joints '{}' and '{}' have collinear axes here: their Jacobian columns are equal, only the sum of their compliances matters",
                    names[a], names[b]
                ));
            }
        }
    }
    let mut limits = Vec::new();
    for (i, jt) in chain.joints().iter().enumerate() {
        let (l, u) = (jt.limits.lower, jt.limits.upper);
        let d = (q[i] - l).min(u - q[i]);
        limits.push(if d.is_finite() { json!(d) } else { Value::Null });
        if d.is_finite() && d < 0.05 * (u - l) {
            warnings.push(format!(
                "joint '{}' is within 5 % of its limit ({d:.4} from it)",
                names[i]
            ));
        }
    }
    let manip = ws.manipulability();
    if json_out {
        print_json(&json!({
            "dof": n,
            "task_dim": m,
            "stiffness_dof": count.stiffness_dof,
            "parameters": count.parameters,
            "max_rank": count.max_rank,
            "local_rank": local_rank,
            "jacobian_singular_values": sv,
            "manipulability": manip,
            "distance_to_limits": limits,
            "joint_names": names,
            "warnings": warnings,
        }));
    } else {
        println!("{}: {n} joints, task dimension {m}", chain.name());
        println!(
            "stiffness DoF 2n - m = {} for {} parameters (at most {} reachable: tr(C_TR) = 0 for revolute/prismatic joints)",
            count.stiffness_dof, count.parameters, count.max_rank
        );
        match local_rank {
            Some(r) => println!("local rank of the stiffness map here: {r}"),
            None => println!("local rank of the stiffness map here: not defined"),
        }
        println!("Jacobian singular values: {}", fmt_row(&sv));
        println!("manipulability: {manip:.6}");
        for w in &warnings {
            println!("warning: {w}");
        }
    }
    Ok(())
}

fn run(cli: Cli) -> CliResult<()> {
    match &cli.command {
        Command::Fk {
            chain,
            q,
            frame,
            json,
        } => fk(chain, q, *frame, *json),
        Command::Stiffness {
            chain,
            q,
            task,
            starts,
            seed,
            json,
        } => stiffness(chain, q, task, *starts, *seed, *json),
        Command::Finger {
            l1,
            l2,
            q1,
            q2,
            k1,
            k2,
            json,
        } => finger(*l1, *l2, *q1, *q2, *k1, *k2, *json),
        Command::Analyze {
            chain,
            q,
            k,
            task_space,
            json,
        } => analyze(chain, q.as_deref(), k.as_deref(), *task_space, *json),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Input(msg)) => {
            eprintln!("vsa: {}", msg.replace('\n', " "));
            ExitCode::from(2)
        }
        Err(CliError::Internal(msg)) => {
            eprintln!("vsa: internal error: {}", msg.replace('\n', " "));
            ExitCode::from(1)
        }
    }
}
