//! # vsa
//!
//! The command a robotics researcher or variable-stiffness-actuator designer runs on their own robot:
//! "what Cartesian stiffness can this arm give me here?". Readable tables by default, stable JSON with
//! `--json`. Bad input exits with code 2 and one line on stderr naming the file, field or value; internal
//! failures exit with 1. See `docs/CLI.md`.
//!
//! Subcommands: `fk`, `stiffness`, `optimize`, `analyze`, `finger`, `batch`.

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
    /// Posture and joint stiffness for the task's pose (nullspace search over representatives).
    ///
    /// Example: vsa optimize --urdf robot.urdf --tip tool0 --task task.toml --representatives 50
    Optimize {
        #[command(flatten)]
        chain: ChainArgs,
        /// Task file with [pose] and [stiffness] (TOML, see docs/TASKS.md).
        #[arg(long)]
        task: PathBuf,
        /// A posture to start from as well (comma-separated; projected onto the pose).
        #[arg(long, allow_hyphen_values = true)]
        q0: Option<String>,
        /// Number of representatives N of the self-motion manifold (local searches).
        #[arg(long, default_value_t = 20)]
        representatives: usize,
        /// Local search: paper (finite differences, every representative to convergence) or analytic (exact
        /// gradient, screening).
        #[arg(long, default_value = "analytic")]
        method: String,
        /// Seed of the manifold sampling.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// JSON lines of tasks on stdin, JSON lines of results on stdout (input order, parallel inside).
    ///
    /// Each line is an object {"id", "command": optimize|stiffness|fk, "urdf", "base", "tip", "task" or
    /// "task_toml", "q", "q0", "representatives", "method", "seed", "starts", "frame"}; each output line is
    /// {"line", "id", "ok", "result"} or {"line", "id", "ok": false, "error"}. Exit code 2 if any line failed.
    ///
    /// Example: cat tasks.jsonl | vsa batch > results.jsonl
    Batch {
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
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
    load_urdf(&args.urdf, args.base.as_deref(), &args.tip)
}

/// Loads the chain; every error names the URDF file (the parser's messages already do, the chain errors
/// such as an unknown link get it prefixed).
fn load_urdf(path: &std::path::Path, base: Option<&str>, tip: &str) -> CliResult<Chain> {
    Chain::from_urdf_file(path, base, tip).map_err(|e| {
        let msg = e.to_string();
        let file = path.display().to_string();
        if msg.contains(&file) {
            CliError::Input(msg)
        } else {
            CliError::Input(format!("{file}: {msg}"))
        }
    })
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

fn frame_arg_name(frame: FrameArg) -> &'static str {
    match frame {
        FrameArg::World => "world",
        FrameArg::WorldAligned => "world-aligned",
        FrameArg::Tool => "tool",
    }
}

/// The result of `vsa fk` as JSON.
fn fk_value(chain: &Chain, q: &[f64], frame: FrameArg) -> CliResult<Value> {
    check_q(chain, q)?;
    let jf = match frame {
        FrameArg::World => JacobianFrame::World,
        FrameArg::WorldAligned => JacobianFrame::WorldAligned,
        FrameArg::Tool => JacobianFrame::Tool,
    };
    let mut data = chain.new_data();
    let j = vsa_kinematics::compute_jacobian(chain, &mut data, q, jf)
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
    Ok(json!({
        "position": [p.x, p.y, p.z],
        "rotation": rot,
        "jacobian": jac,
        "frame": frame_arg_name(frame),
        "joint_names": chain.joint_names(),
    }))
}

fn fk(chain_args: &ChainArgs, q: &str, frame: FrameArg, json_out: bool) -> CliResult<()> {
    let chain = load_chain(chain_args)?;
    let q = parse_list("q", q)?;
    let v = fk_value(&chain, &q, frame)?;
    if json_out {
        print_json(&v);
    } else {
        println!(
            "chain {} ({} joints): {}",
            chain.name(),
            chain.dof(),
            chain.joint_names().join(", ")
        );
        println!("tool position (m): {}", fmt_row(&f64s(&v["position"])));
        println!("tool rotation (columns = tool axes in base coordinates):");
        for row in v["rotation"].as_array().into_iter().flatten() {
            println!("  {}", fmt_row(&f64s(row)));
        }
        println!(
            "Jacobian ({} frame, rows vx vy vz wx wy wz):",
            frame_arg_name(frame)
        );
        for row in v["jacobian"].as_array().into_iter().flatten() {
            println!("  {}", fmt_row(&f64s(row)));
        }
    }
    Ok(())
}

/// One line of `vsa batch` input.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct BatchLine {
    /// Echoed in the result record.
    #[serde(default)]
    id: Value,
    /// `optimize` (default), `stiffness` or `fk`.
    #[serde(default = "default_command")]
    command: String,
    urdf: PathBuf,
    #[serde(default)]
    base: Option<String>,
    tip: String,
    /// Task file path (relative to the working directory) ...
    #[serde(default)]
    task: Option<PathBuf>,
    /// ... or the task file's TOML text inline.
    #[serde(default)]
    task_toml: Option<String>,
    #[serde(default)]
    q: Option<Vec<f64>>,
    #[serde(default)]
    q0: Option<Vec<f64>>,
    #[serde(default = "default_representatives")]
    representatives: usize,
    #[serde(default = "default_method")]
    method: String,
    #[serde(default)]
    seed: u64,
    #[serde(default)]
    starts: usize,
    #[serde(default)]
    frame: Option<String>,
}

fn default_command() -> String {
    "optimize".into()
}
fn default_representatives() -> usize {
    20
}
fn default_method() -> String {
    "analytic".into()
}

fn batch_task(line: &BatchLine) -> CliResult<(task::TaskFile, String)> {
    match (&line.task, &line.task_toml) {
        (Some(p), None) => load_task(p),
        (None, Some(text)) => {
            let src = "task_toml".to_string();
            let t = task::TaskFile::parse(text, &src).map_err(|e| CliError::Input(e.0))?;
            Ok((t, src))
        }
        (Some(_), Some(_)) => Err(CliError::Input(
            "give either \"task\" or \"task_toml\", not both".into(),
        )),
        (None, None) => Err(CliError::Input(format!(
            "command '{}' needs \"task\" (a file) or \"task_toml\"",
            line.command
        ))),
    }
}

fn batch_one(text: &str) -> CliResult<(Value, Value)> {
    let line: BatchLine = serde_json::from_str(text)
        .map_err(|e| CliError::Input(format!("not a valid task line: {e}")))?;
    let id = line.id.clone();
    let finite = |what: &str, v: &Option<Vec<f64>>| -> CliResult<()> {
        match v {
            Some(v) if v.iter().any(|x| !x.is_finite()) => Err(CliError::Input(format!(
                "\"{what}\" contains a non-finite value"
            ))),
            _ => Ok(()),
        }
    };
    finite("q", &line.q)?;
    finite("q0", &line.q0)?;
    let chain = load_urdf(&line.urdf, line.base.as_deref(), &line.tip)?;
    let need_q = || {
        line.q
            .clone()
            .ok_or_else(|| CliError::Input(format!("command '{}' needs \"q\"", line.command)))
    };
    let v = match line.command.as_str() {
        "optimize" => {
            let (task, src) = batch_task(&line)?;
            let args = OptimizeArgs {
                q0: line.q0.clone(),
                representatives: line.representatives,
                method: parse_method(&line.method)?,
                seed: line.seed,
            };
            optimize_value(&chain, &task, &src, &args, false)?
        }
        "stiffness" => {
            let (task, src) = batch_task(&line)?;
            stiffness_value(&chain, &need_q()?, &task, &src, line.starts, line.seed)?
        }
        "fk" => {
            let frame = match line.frame.as_deref().unwrap_or("world-aligned") {
                "world" => FrameArg::World,
                "world-aligned" => FrameArg::WorldAligned,
                "tool" => FrameArg::Tool,
                other => {
                    return Err(CliError::Input(format!(
                        "frame '{other}' is not one of world, world-aligned, tool"
                    )));
                }
            };
            fk_value(&chain, &need_q()?, frame)?
        }
        other => {
            return Err(CliError::Input(format!(
                "command '{other}' is not one of optimize, stiffness, fk"
            )));
        }
    };
    Ok((id, v))
}

/// `vsa batch`: JSON lines in, JSON lines out in input order; returns whether every line succeeded.
fn batch(threads: Option<usize>) -> CliResult<bool> {
    use rayon::prelude::*;
    use std::io::BufRead;
    let lines: Vec<String> = std::io::stdin()
        .lock()
        .lines()
        .collect::<Result<_, _>>()
        .map_err(|e| CliError::Input(format!("cannot read stdin: {e}")))?;
    let work: Vec<(usize, &String)> = lines
        .iter()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| (i + 1, l))
        .collect();
    let records: Vec<(bool, Value)> = with_threads(threads, || {
        Ok(work
            .par_iter()
            .map(|(n, text)| match batch_one(text) {
                Ok((id, v)) => (true, json!({"line": n, "id": id, "ok": true, "result": v})),
                Err(CliError::Input(msg)) | Err(CliError::Internal(msg)) => {
                    let id = serde_json::from_str::<Value>(text)
                        .ok()
                        .and_then(|v| v.get("id").cloned())
                        .unwrap_or(Value::Null);
                    (
                        false,
                        json!({"line": n, "id": id, "ok": false, "error": msg.replace('\n', " ")}),
                    )
                }
            })
            .collect())
    })?;
    let mut all_ok = true;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    for (ok, r) in records {
        all_ok &= ok;
        use std::io::Write;
        writeln!(out, "{r}")
            .map_err(|e| CliError::Internal(format!("cannot write stdout: {e}")))?;
    }
    Ok(all_ok)
}

fn print_json(v: &Value) {
    match serde_json::to_string_pretty(v) {
        Ok(s) => println!("{s}"),
        Err(e) => eprintln!("vsa: cannot format JSON: {e}"),
    }
}

/// Reads and parses a task file.
fn load_task(path: &std::path::Path) -> CliResult<(task::TaskFile, String)> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("cannot read task file {}: {e}", path.display())))?;
    let src = path.display().to_string();
    let task = task::TaskFile::parse(&text, &src).map_err(|e| CliError::Input(e.0))?;
    Ok((task, src))
}

/// The validated pieces of a task file: desired stiffness, task space, weights and bounds for `chain`.
struct TaskParts {
    desired: vsa_stiffness::CartesianStiffness,
    space: TaskSpace,
    weights: vsa_stiffness::WeightMatrix,
    bounds: vsa_stiffness::JointStiffnessBounds,
    frame: task::FrameSpec,
}

fn task_parts(chain: &Chain, task: &task::TaskFile, src: &str) -> CliResult<TaskParts> {
    let at = |e: task::TaskError| CliError::Input(format!("{src}: {}", e.0));
    let desired = task.desired().map_err(at)?;
    let space = task.stiffness.task_space.task();
    let weights = task.weights(space.dim()).map_err(at)?;
    let bounds = task.bounds(&chain.joint_names()).map_err(at)?;
    Ok(TaskParts {
        desired,
        space,
        weights,
        bounds,
        frame: task.stiffness.frame,
    })
}

fn frame_name(f: task::FrameSpec) -> &'static str {
    match f {
        task::FrameSpec::Tool => "tool",
        task::FrameSpec::World => "world",
    }
}

fn errors_json(e: &Option<vsa_stiffness::ErrorVector>) -> Value {
    match e {
        Some(e) => json!({
            "axis_t_deg": e.axis_t.angle_deg,
            "axis_r_deg": e.axis_r.angle_deg,
            "axis_t_defined": format!("{:?}", e.axis_t.definition).to_lowercase(),
            "axis_r_defined": format!("{:?}", e.axis_r.definition).to_lowercase(),
            "rel_t": e.rel_t,
            "rel_r": e.rel_r,
            "coupling": e.coupling,
        }),
        None => Value::Null,
    }
}

fn k_json(k: &[f64]) -> Vec<Value> {
    k.iter()
        .map(|k| if k.is_finite() { json!(k) } else { Value::Null })
        .collect()
}

fn bound_names(b: &[vsa_stiffness::BoundState]) -> Vec<&'static str> {
    b.iter()
        .map(|b| match b {
            vsa_stiffness::BoundState::Free => "free",
            vsa_stiffness::BoundState::Lower => "k_min",
            vsa_stiffness::BoundState::Upper => "k_max",
            vsa_stiffness::BoundState::Rigid => "rigid",
        })
        .collect()
}

/// The result of `vsa stiffness` as JSON.
fn stiffness_value(
    chain: &Chain,
    q: &[f64],
    task: &task::TaskFile,
    src: &str,
    starts: usize,
    seed: u64,
) -> CliResult<Value> {
    check_q(chain, q)?;
    let t = task_parts(chain, task, src)?;
    let frame = match t.frame {
        task::FrameSpec::Tool => JacobianFrame::Tool,
        task::FrameSpec::World => JacobianFrame::WorldAligned,
    };
    let mut data = chain.new_data();
    let j6 = vsa_kinematics::compute_jacobian(chain, &mut data, q, frame).map_err(input)?;
    let j = t.space.jacobian(j6);
    let opts = vsa_stiffness::SolveOptions {
        starts,
        seed,
        ..Default::default()
    };
    let sol = vsa_stiffness::StiffnessSolver::new()
        .solve(&j, &t.desired, &t.weights, &t.bounds, &opts)
        .map_err(input)?;
    let method = match sol.method {
        vsa_stiffness::MethodUsed::ExactLinear => "exact-linear",
        vsa_stiffness::MethodUsed::ComplianceFit => "compliance-fit",
        vsa_stiffness::MethodUsed::Local => "stiffness-space-local",
        vsa_stiffness::MethodUsed::Global => "stiffness-space-global",
        vsa_stiffness::MethodUsed::Warm => "stiffness-space-warm",
    };
    Ok(json!({
        "k": k_json(&sol.k),
        "joint_names": chain.joint_names(),
        "objective": sol.objective,
        "cartesian_stiffness": rows(&sol.cartesian),
        "errors": errors_json(&sol.errors),
        "method": method,
        "active_bounds": bound_names(&sol.bounds),
        "starts": sol.starts,
        "iterations": sol.iterations,
        "stopped_because": format!("{:?}", sol.stop).to_lowercase(),
        "kkt_residual": sol.kkt_residual,
        "frame": frame_name(t.frame),
    }))
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .map(|a| {
            a.iter()
                .map(|x| x.as_f64().unwrap_or(f64::INFINITY))
                .collect()
        })
        .unwrap_or_default()
}

fn print_errors(e: &Value) {
    if e.is_null() {
        return;
    }
    let a = |x: &Value| {
        x.as_f64()
            .map(|v| format!("{v:.3} deg"))
            .unwrap_or_else(|| "undefined".into())
    };
    let f = |x: &Value| x.as_f64().unwrap_or(f64::NAN);
    println!(
        "errors (eq. 11): axes T {} / R {}, eigenvalues T {:.2} % / R {:.2} %, coupling {:.4}",
        a(&e["axis_t_deg"]),
        a(&e["axis_r_deg"]),
        100.0 * f(&e["rel_t"]),
        100.0 * f(&e["rel_r"]),
        f(&e["coupling"])
    );
}

fn print_joint_table(v: &Value) {
    let names: Vec<String> = v["joint_names"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|x| x.as_str().unwrap_or("").to_string())
                .collect()
        })
        .unwrap_or_default();
    let k = f64s(&v["k"]);
    let bounds: Vec<String> = v["active_bounds"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|x| x.as_str().unwrap_or("").to_string())
                .collect()
        })
        .unwrap_or_else(|| vec![String::new(); names.len()]);
    let q = f64s(&v["q"]);
    if q.is_empty() {
        println!("{:<24} {:>14}  bound", "joint", "k");
    } else {
        println!("{:<24} {:>12} {:>14}", "joint", "q (rad|m)", "k");
    }
    for (i, n) in names.iter().enumerate() {
        let ki = k.get(i).copied().unwrap_or(f64::INFINITY);
        if q.is_empty() {
            println!("{n:<24} {ki:>14.4}  {}", bounds.get(i).map_or("", |s| s));
        } else {
            println!("{n:<24} {:>12.6} {ki:>14.4}", q[i]);
        }
    }
}

fn stiffness(
    chain_args: &ChainArgs,
    q: &str,
    task_path: &std::path::Path,
    starts: usize,
    seed: u64,
    json_out: bool,
) -> CliResult<()> {
    let chain = load_chain(chain_args)?;
    let q = parse_list("q", q)?;
    let (task, src) = load_task(task_path)?;
    let v = stiffness_value(&chain, &q, &task, &src, starts, seed)?;
    if json_out {
        print_json(&v);
    } else {
        println!(
            "method {} ({} starts, {} iterations, stopped: {})",
            v["method"].as_str().unwrap_or(""),
            v["starts"],
            v["iterations"],
            v["stopped_because"].as_str().unwrap_or("")
        );
        println!(
            "objective ||K_C - K_CD||_G = {:.6}",
            v["objective"].as_f64().unwrap_or(f64::NAN)
        );
        print_joint_table(&v);
        print_errors(&v["errors"]);
        println!(
            "obtained Cartesian stiffness ({} frame):",
            frame_name(task.stiffness.frame)
        );
        if let Some(rows) = v["cartesian_stiffness"].as_array() {
            for row in rows {
                println!("  {}", fmt_row(&f64s(row)));
            }
        }
    }
    Ok(())
}

/// Options of `vsa optimize` (also the fields of a batch line).
struct OptimizeArgs {
    q0: Option<Vec<f64>>,
    representatives: usize,
    method: vsa_nullspace::SearchMethod,
    seed: u64,
}

fn nullspace_error(e: vsa_nullspace::NullspaceError) -> CliError {
    // Every failure of the optimiser is traceable to the input (pose, limits, bounds, options).
    CliError::Input(e.to_string())
}

/// The result of `vsa optimize` as JSON.
fn optimize_value(
    chain: &Chain,
    task: &task::TaskFile,
    src: &str,
    args: &OptimizeArgs,
    progress: bool,
) -> CliResult<Value> {
    let t = task_parts(chain, task, src)?;
    if t.space.dim() != 6 {
        return Err(CliError::Input(format!(
            "{src}: optimize needs a spatial (6 x 6) task; task_space has dimension {}",
            t.space.dim()
        )));
    }
    let pose = task
        .pose()
        .map_err(|e| CliError::Input(format!("{src}: {}", e.0)))?;
    if let Some(q0) = &args.q0 {
        check_q(chain, q0)?;
    }
    let ns_task = vsa_nullspace::StiffnessTask {
        pose,
        stiffness: t.desired,
        frame: match t.frame {
            task::FrameSpec::Tool => vsa_nullspace::StiffnessFrame::Tool,
            task::FrameSpec::World => vsa_nullspace::StiffnessFrame::World,
        },
        weights: t.weights,
        bounds: t.bounds,
    };
    let opts = vsa_nullspace::OptimizeOptions {
        representatives: args.representatives,
        method: args.method,
        seed: args.seed,
        q0: args.q0.clone(),
        screen_iterations: match args.method {
            vsa_nullspace::SearchMethod::Paper(_) => 0,
            vsa_nullspace::SearchMethod::Analytic(_) => 5,
        },
        ..Default::default()
    };
    let spinner = progress.then(|| {
        let pb = indicatif::ProgressBar::new_spinner();
        pb.set_message(format!(
            "optimising posture and stiffness: {} representatives, {} search",
            args.representatives,
            args.method.name()
        ));
        pb.enable_steady_tick(std::time::Duration::from_millis(100));
        pb
    });
    let start = std::time::Instant::now();
    let result = vsa_nullspace::optimize(chain, &ns_task, &opts);
    let elapsed = start.elapsed().as_secs_f64();
    if let Some(pb) = spinner {
        pb.finish_and_clear();
    }
    let r = result.map_err(nullspace_error)?;
    let stop = match r.best.stop {
        vsa_nullspace::SearchStop::StepTooSmall => "step-too-small",
        vsa_nullspace::SearchStop::MaxIterations => "max-iterations",
        vsa_nullspace::SearchStop::NoNullspace => "no-nullspace",
        vsa_nullspace::SearchStop::Converged => "converged",
    };
    Ok(json!({
        "q": r.best.q,
        "k": k_json(&r.best.k),
        "joint_names": chain.joint_names(),
        "objective": r.best.objective,
        "errors": errors_json(&r.solution.errors),
        "cartesian_stiffness": rows(&r.solution.cartesian),
        "active_bounds": bound_names(&r.solution.bounds),
        "pose_error": {"position_m": r.best.position_error, "rotation_rad": r.best.rotation_error},
        "stopped_because": stop,
        "method": args.method.name(),
        "representatives": r.representatives.len(),
        "samples": r.samples,
        "iterations": r.best.iterations,
        "evaluations": r.searches.iter().map(|s| s.evaluations).sum::<usize>(),
        "seed": args.seed,
        "elapsed_s": elapsed,
        "frame": frame_name(t.frame),
    }))
}

fn parse_method(s: &str) -> CliResult<vsa_nullspace::SearchMethod> {
    match s {
        "paper" => Ok(vsa_nullspace::SearchMethod::paper()),
        "analytic" => Ok(vsa_nullspace::SearchMethod::default()),
        other => Err(CliError::Input(format!(
            "method '{other}' is not one of paper, analytic"
        ))),
    }
}

#[allow(clippy::too_many_arguments)]
fn optimize(
    chain_args: &ChainArgs,
    task_path: &std::path::Path,
    q0: Option<&str>,
    representatives: usize,
    method: &str,
    seed: u64,
    threads: Option<usize>,
    json_out: bool,
) -> CliResult<()> {
    let chain = load_chain(chain_args)?;
    let (task, src) = load_task(task_path)?;
    let q0 = q0.map(|s| parse_list("q0", s)).transpose()?;
    let args = OptimizeArgs {
        q0,
        representatives,
        method: parse_method(method)?,
        seed,
    };
    let progress = !json_out && std::io::IsTerminal::is_terminal(&std::io::stderr());
    let v = with_threads(threads, || {
        optimize_value(&chain, &task, &src, &args, progress)
    })?;
    if json_out {
        print_json(&v);
    } else {
        println!(
            "{} search from {} representatives ({} manifold samples) in {:.3} s, stopped: {}",
            v["method"].as_str().unwrap_or(""),
            v["representatives"],
            v["samples"],
            v["elapsed_s"].as_f64().unwrap_or(f64::NAN),
            v["stopped_because"].as_str().unwrap_or("")
        );
        println!(
            "objective ||K_C - K_CD||_G = {:.6}",
            v["objective"].as_f64().unwrap_or(f64::NAN)
        );
        println!(
            "pose error {:.2e} m / {:.2e} rad",
            v["pose_error"]["position_m"].as_f64().unwrap_or(f64::NAN),
            v["pose_error"]["rotation_rad"].as_f64().unwrap_or(f64::NAN)
        );
        print_joint_table(&v);
        print_errors(&v["errors"]);
    }
    Ok(())
}

/// Runs `f` in a rayon pool of `threads` threads (default: rayon's global pool).
fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> CliResult<T> + Send,
) -> CliResult<T> {
    match threads {
        None => f(),
        Some(0) => Err(CliError::Input("--threads must be at least 1".into())),
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map_err(|e| CliError::Internal(format!("cannot start {t} threads: {e}")))?
            .install(f),
    }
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
        Command::Optimize {
            chain,
            task,
            q0,
            representatives,
            method,
            seed,
            threads,
            json,
        } => optimize(
            chain,
            task,
            q0.as_deref(),
            *representatives,
            method,
            *seed,
            *threads,
            *json,
        ),
        Command::Batch { threads } => {
            if batch(*threads)? {
                Ok(())
            } else {
                Err(CliError::Input(
                    "some batch lines failed (see their error records)".into(),
                ))
            }
        }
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
