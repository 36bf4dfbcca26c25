//! `vsa view`: one self-contained HTML page with the robot and the desired and obtained stiffness in 3-D, at a
//! given posture (`--q`) or at the best posture of the nullspace search (the options of `vsa optimize`), with
//! sliders over the searches' local optima and, for 7-joint arms, along the self-motion.

use std::path::PathBuf;

use vsa_io::names::SearchMethodName;
use vsa_io::{OptimizeDocument, OptimizeRun, StiffnessDocument, StiffnessRun, Task, TaskFile};
use vsa_kinematics::{Chain, Pose, forward_kinematics};
use vsa_nullspace::StiffnessTask;
use vsa_view::{MeshOptions, OptimizeSceneOptions, Scene, SelfMotion, ViewError};

use crate::args::{ChainArgs, LimitArgs, joint_values, start_values};
use crate::cmd::optimize::with_threads;
use crate::cmd::stiffness::{load_task, resolve_task};
use crate::error::{CliError, CliResult};
use crate::text::count;

/// Arguments of `vsa view`.
#[derive(clap::Args, Debug)]
pub struct ViewArgs {
    #[command(flatten)]
    chain: ChainArgs,
    /// Task file (TOML, see docs/TASKS.md); without --q it needs [pose] too.
    #[arg(long)]
    task: PathBuf,
    /// Show this posture (comma-separated) with its best joint stiffness instead of searching for one.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "q0")]
    q: Option<String>,
    /// With --q: starts of the global stiffness search for redundant robots (0 = automatic).
    #[arg(long, default_value_t = 0, requires = "q")]
    starts: usize,
    /// Search: a posture to start from as well (comma-separated; projected onto the pose).
    #[arg(long, allow_hyphen_values = true)]
    q0: Option<String>,
    #[command(flatten)]
    limits: LimitArgs,
    /// Search: most representatives N of the self-motion manifold (as `vsa optimize`).
    #[arg(long, default_value_t = vsa_io::DEFAULT_REPRESENTATIVES, conflicts_with = "q")]
    representatives: usize,
    /// Search: posture search method.
    #[arg(long, value_enum, default_value_t = SearchMethodName::Analytic, conflicts_with = "q")]
    method: SearchMethodName,
    /// Search: batches without improvement before the analytic search stops (as `vsa optimize`).
    #[arg(long, conflicts_with = "q")]
    patience: Option<usize>,
    /// Seed of the manifold sampling (search) or of the random starts (--q).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Search: worker threads (default: all cores).
    #[arg(long, conflicts_with = "q")]
    threads: Option<usize>,
    /// Search, 7-joint arms: self-motion samples on each side of the best posture (0: no self-motion slider).
    #[arg(long, default_value_t = 120, conflicts_with = "q")]
    sweep_samples: usize,
    /// Search, 7-joint arms: joint-space step between self-motion samples (rad).
    #[arg(long, default_value_t = 0.05, conflicts_with = "q")]
    sweep_step: f64,
    /// Draw the URDF's STL meshes on the links (files that do not resolve are skipped with a note).
    #[arg(long)]
    meshes: bool,
    /// With --meshes: a folder holding ROS packages, for `package://` file names (repeatable; the URDF's
    /// folder, its parents and $ROS_PACKAGE_PATH are searched too).
    #[arg(long, requires = "meshes")]
    package_dir: Vec<PathBuf>,
    /// The page to write.
    #[arg(long, default_value = "view.html")]
    out: PathBuf,
}

/// `--meshes`: the mesh options from `--package-dir` and `$ROS_PACKAGE_PATH`.
fn mesh_options(a: &ViewArgs) -> MeshOptions {
    MeshOptions::from_front_end(
        a.package_dir.clone(),
        std::env::var_os("ROS_PACKAGE_PATH"),
        "--package-dir",
    )
}

fn view_error(e: ViewError) -> CliError {
    match e {
        ViewError::Json(_) | ViewError::Vendor { .. } => CliError::Internal(e.to_string()),
        // Everything else is traceable to the input (posture, task, options).
        _ => CliError::Input(e.to_string()),
    }
}

/// The library's task for `vsa-view` (the pose is the task's, or the tool pose at `--q`).
fn stiffness_task(task: &Task, pose: Pose) -> StiffnessTask {
    StiffnessTask {
        pose,
        stiffness: task.desired.clone(),
        frame: task.frame.stiffness_frame(),
        weights: task.weights.clone(),
        bounds: task.bounds.clone(),
    }
}

/// The scene of `--q`: the posture with the joint stiffness of `vsa stiffness`.
fn posture(a: &ViewArgs, chain: &Chain, task: &Task, q: &str) -> CliResult<Scene> {
    let q = joint_values(chain, q, "q", a.limits)?;
    let run = StiffnessRun {
        starts: a.starts,
        seed: a.seed,
    };
    let doc = StiffnessDocument::compute(chain, &q, task, run)?;
    let mut data = chain.new_data();
    let pose = *forward_kinematics(chain, &mut data, &q).map_err(crate::error::input)?;
    vsa_view::posture_scene(chain, &stiffness_task(task, pose), &q, &doc.k).map_err(view_error)
}

/// The scene of the search: the result of `vsa optimize` with the same options.
fn search(a: &ViewArgs, chain: &Chain, file: &TaskFile, task: &Task) -> CliResult<Scene> {
    let q0 =
        a.q0.as_deref()
            .map(|s| start_values(chain, s, a.limits))
            .transpose()?;
    let run = OptimizeRun {
        q0,
        representatives: a.representatives,
        method: a.method,
        seed: a.seed,
        patience: a.patience,
    };
    let options = OptimizeDocument::options(&run)?;
    let pose = file.pose()?;
    let ns_task = stiffness_task(task, pose);
    let self_motion = match a.sweep_samples {
        0 => SelfMotion::Skip,
        n => SelfMotion::Sweep {
            step: a.sweep_step,
            max_samples_per_side: n,
        },
    };
    with_threads(a.threads, || {
        let result = vsa_nullspace::optimize(chain, &ns_task, &options)
            .map_err(|e| vsa_io::search_error(e, task, &pose))?;
        if let Some(w) = result.start.warning("--q0") {
            eprintln!("vsa: warning: {w}");
        }
        vsa_view::optimize_scene(
            chain,
            &ns_task,
            &result,
            &OptimizeSceneOptions { self_motion },
        )
        .map_err(view_error)
    })
}

/// Runs `vsa view`.
pub fn run(a: &ViewArgs) -> CliResult<()> {
    let chain = a.chain.load()?;
    let file = load_task(&a.task)?;
    let task = resolve_task(&file, &chain)?;
    if task.space.dim() != 6 {
        return Err(CliError::Input(format!(
            "{}: view needs a spatial (6 x 6) task; task_space has dimension {}",
            task.source,
            task.space.dim()
        )));
    }
    let mut scene = match &a.q {
        Some(q) => posture(a, &chain, &task, q)?,
        None => search(a, &chain, &file, &task)?,
    };
    if a.meshes {
        vsa_view::attach_meshes(&mut scene, &chain, &a.chain.urdf, &mesh_options(a))
            .map_err(view_error)?;
        let said = |n: &str| n.contains("not drawn") || n == vsa_view::NO_MESH_NOTE;
        for note in scene.notes.iter().filter(|n| said(n)) {
            eprintln!("vsa: note: {note}");
        }
    }
    let html = vsa_view::render_html(&scene).map_err(view_error)?;
    std::fs::write(&a.out, html)
        .map_err(|e| CliError::Input(format!("cannot write {}: {e}", a.out.display())))?;
    let best = &scene.states[scene.initial];
    let sliders: Vec<String> = scene
        .sliders
        .iter()
        .map(|s| {
            let n = count(s.states.len(), "position", "positions");
            format!("{} ({n})", s.label)
        })
        .collect();
    let meshes = match scene.meshes.len() {
        0 => String::new(),
        n => format!(", {}", count(n, "mesh", "meshes")),
    };
    println!(
        "wrote {}: B = {:.6} (B / ||K_CD||_G = {:.4}), {}{meshes}{}",
        a.out.display(),
        best.b,
        best.b_relative,
        count(scene.states.len(), "posture", "postures"),
        if sliders.is_empty() {
            String::new()
        } else {
            format!("; sliders: {}", sliders.join(", "))
        }
    );
    Ok(())
}
