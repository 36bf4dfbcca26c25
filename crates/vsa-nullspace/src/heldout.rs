//! The held-out quality set of the posture search (enabled by the `bench-support` feature; not part of the
//! stable API): tasks the default search was **not** tuned on, to measure it and its confidence report
//! honestly. The tuning set is `bench_support::random_task(chain, 0..10)` (seed stream
//! `seed ^ 0x7A5C_0000_0000_0017`); this set draws from its own stream ([`HELDOUT_STREAM`]` + index`), on four
//! systems (the 7- and 10-DoF LWR4 fixtures, the 13-DoF chain and the Panda on an x-y-yaw base), with
//! [`TASKS`] tasks each of three kinds ([`TaskKind`]) and two weightings ([`Weights`]).
//!
//! Do not tune the search on these tasks: choose options and thresholds on the tuning set, then measure here.
//! The best known values are in `fixtures/quality/` (see the README there for the command that made them).

use nalgebra::{Quaternion, Rotation3, UnitQuaternion};
use vsa_kinematics::Chain;
use vsa_kinematics::random::SplitMix64;
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};

use crate::error::Result;
use crate::task::{StiffnessFrame, StiffnessTask};

/// Tasks per system.
pub const TASKS: usize = 30;

/// Sampling seeds ([`crate::OptimizeOptions::seed`]) every held-out task is measured with.
pub const SEARCH_SEEDS: [u64; 5] = [0, 1, 2, 3, 4];

/// Sampling seeds of the long reference runs (distinct from [`SEARCH_SEEDS`], so that the reference does not
/// share representatives with the runs it judges).
pub const REFERENCE_SEEDS: [u64; 3] = [1000, 1001, 1002];

/// Start of the seed stream of the held-out tasks: task `i` draws from `SplitMix64::new(HELDOUT_STREAM + i)`.
pub const HELDOUT_STREAM: u64 = 0x4E1D_0000_0000_2800;

/// A system of the held-out set.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldOutSystem {
    /// Short name (the fixture's file stem).
    pub name: &'static str,
    /// The URDF, relative to the repository root.
    pub urdf: &'static str,
    /// The tip link.
    pub tip: &'static str,
    /// The home (nominal) posture, inside the limits and away from singularities.
    pub home: Vec<f64>,
    /// Index of the elbow joint of the arm (the fourth joint of its 7-joint arm).
    pub elbow: usize,
}

/// The LWR4's home posture used here: elbow bent, not a manufacturer's value (`q = 0`, the stretched arm
/// pointing up, is singular).
const LWR_HOME: [f64; 7] = [0.0, 0.5, 0.0, -1.5, 0.0, 0.6, 0.0];

/// The Panda's "ready" posture of Franka's examples (libfranka, franka_ros): `[0, -pi/4, 0, -3pi/4, 0, pi/2,
/// pi/4]`.
const PANDA_HOME: [f64; 7] = [
    0.0,
    -std::f64::consts::FRAC_PI_4,
    0.0,
    -3.0 * std::f64::consts::FRAC_PI_4,
    0.0,
    std::f64::consts::FRAC_PI_2,
    std::f64::consts::FRAC_PI_4,
];

/// The four systems of the held-out set: `lwr4` (7 DoF), `lwr4_on_base` (10), `panda_on_base` (10) and
/// `humanoid13` (13). The home of a platform is at the origin (x = y = yaw = 0); the 13-DoF chain's torso is
/// at mid-lift (0.25 m), pitch and yaw 0.
pub fn systems() -> Vec<HeldOutSystem> {
    let on_base = |arm: &[f64; 7]| [&[0.0, 0.0, 0.0][..], &arm[..]].concat();
    vec![
        HeldOutSystem {
            name: "lwr4",
            urdf: "fixtures/robots/lwr4.urdf",
            tip: "lwr_flange",
            home: LWR_HOME.to_vec(),
            elbow: 3,
        },
        HeldOutSystem {
            name: "lwr4_on_base",
            urdf: "fixtures/robots/lwr4_on_base.urdf",
            tip: "lwr_flange",
            home: on_base(&LWR_HOME),
            elbow: 6,
        },
        HeldOutSystem {
            name: "panda_on_base",
            urdf: "fixtures/robots/panda_on_base.urdf",
            tip: "panda_flange",
            home: on_base(&PANDA_HOME),
            elbow: 6,
        },
        HeldOutSystem {
            name: "humanoid13",
            urdf: "fixtures/robots/humanoid13.urdf",
            tip: "r_lwr_flange",
            home: [&[0.0, 0.0, 0.0, 0.25, 0.0, 0.0][..], &LWR_HOME[..]].concat(),
            elbow: 9,
        },
    ]
}

/// Where a held-out task's pose comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskKind {
    /// The pose of the home posture (every third task, from 0).
    Home,
    /// Near the outer workspace boundary: a random posture with the elbow 0.15 to 0.35 rad from the value
    /// closest to straight (0, or the limit nearest to 0) (tasks 1, 4, ...).
    Boundary,
    /// A uniform random posture inside the limits (capped at +-pi) (tasks 2, 5, ...).
    Interior,
}

/// The weights of a held-out task.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Weights {
    /// The paper's eq. (17).
    Paper,
    /// All weights 1.
    Uniform,
}

impl TaskKind {
    /// `home`, `boundary` or `interior`.
    pub fn name(self) -> &'static str {
        match self {
            TaskKind::Home => "home",
            TaskKind::Boundary => "boundary",
            TaskKind::Interior => "interior",
        }
    }
}

impl Weights {
    /// `paper` or `uniform`.
    pub fn name(self) -> &'static str {
        match self {
            Weights::Paper => "paper",
            Weights::Uniform => "uniform",
        }
    }
}

/// Kind and weights of task `index`: kinds cycle home, boundary, interior; weights alternate per block of
/// three tasks (paper for blocks 0, 2, 4, ..., uniform for 1, 3, ...), so each kind has both weightings.
pub fn kind_of(index: usize) -> (TaskKind, Weights) {
    let kind = [TaskKind::Home, TaskKind::Boundary, TaskKind::Interior][index % 3];
    let weights = if (index / 3).is_multiple_of(2) {
        Weights::Paper
    } else {
        Weights::Uniform
    };
    (kind, weights)
}

/// Held-out task `index` (0..[`TASKS`]) of `system` (its `chain`): the pose of [`kind_of`]'s posture; desired
/// principal axes aligned with the tool on home tasks with `(index / 6)` even, uniformly random otherwise;
/// translational eigenvalues log-uniform in [200, 5000] N/m, rotational ones in [10, 300] Nm/rad; tool frame;
/// bounds [10, 1e4] for every joint.
pub fn heldout_task(chain: &Chain, system: &HeldOutSystem, index: usize) -> Result<StiffnessTask> {
    let mut rng = SplitMix64::new(HELDOUT_STREAM + index as u64);
    let (kind, weights) = kind_of(index);
    let (lo, hi) = (chain.lower_limits(), chain.upper_limits());
    let pi = std::f64::consts::PI;
    let mut q: Vec<f64> = lo
        .iter()
        .zip(hi)
        .map(|(l, h)| rng.uniform_in(l.max(-pi), h.min(pi)))
        .collect();
    match kind {
        TaskKind::Home => q.clone_from(&system.home),
        TaskKind::Boundary => {
            let e = system.elbow;
            let straight = 0.0f64.clamp(lo[e], hi[e]);
            let off = rng.uniform_in(0.15, 0.35);
            let inward = if straight <= lo[e] {
                off
            } else if straight >= hi[e] || rng.uniform() < 0.5 {
                -off
            } else {
                off
            };
            q[e] = straight + inward;
        }
        TaskKind::Interior => {}
    }
    let mut data = chain.new_data();
    let pose = *vsa_kinematics::forward_kinematics(chain, &mut data, &q)?;
    let g: Vec<f64> = (0..4).map(|_| rng.normal()).collect();
    let axes: Rotation3<f64> = if kind == TaskKind::Home && (index / 6).is_multiple_of(2) {
        Rotation3::identity()
    } else {
        UnitQuaternion::from_quaternion(Quaternion::new(g[0], g[1], g[2], g[3]))
            .to_rotation_matrix()
    };
    let mut logu = |lo: f64, hi: f64| (lo.ln() + (hi.ln() - lo.ln()) * rng.uniform()).exp();
    let lt = [
        logu(200.0, 5000.0),
        logu(200.0, 5000.0),
        logu(200.0, 5000.0),
    ];
    let lr = [logu(10.0, 300.0), logu(10.0, 300.0), logu(10.0, 300.0)];
    Ok(StiffnessTask {
        pose,
        stiffness: CartesianStiffness::from_principal_axes(&axes, lt, lr)?,
        frame: StiffnessFrame::Tool,
        weights: match weights {
            Weights::Paper => WeightMatrix::paper_eq17(),
            Weights::Uniform => WeightMatrix::uniform(6),
        },
        bounds: JointStiffnessBounds::uniform(chain.dof(), 10.0, 1e4)?,
    })
}

/// One row of a best-known file `fixtures/quality/heldout_best_known_<system>.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct BestKnownRow {
    /// Task index.
    pub task: usize,
    /// The best `B` of the reference runs.
    pub best_known: f64,
    /// `(max - min) / min` over the reference seeds.
    pub spread: f64,
}

/// The rows of a best-known file (`text`, its header first). A malformed line gives a message naming the
/// line (1-based) and the field.
pub fn parse_best_known(text: &str) -> std::result::Result<Vec<BestKnownRow>, String> {
    let mut lines = text.lines().enumerate();
    let header: Vec<&str> = match lines.next() {
        Some((_, h)) => h.split(',').collect(),
        None => return Err("empty best-known file".into()),
    };
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or(format!("best-known file: no column '{name}' in line 1"))
    };
    let (t, b, s) = (col("task")?, col("best_known")?, col("spread")?);
    let mut rows = Vec::new();
    for (i, line) in lines.filter(|(_, l)| !l.trim().is_empty()) {
        let f: Vec<&str> = line.split(',').collect();
        let get = |c: usize, name: &str| {
            f.get(c).ok_or(format!(
                "best-known file, line {}: no field '{name}'",
                i + 1
            ))
        };
        let bad = |name: &str, v: &str| format!("best-known file, line {}: {name} = '{v}'", i + 1);
        let task = get(t, "task")?;
        let best = get(b, "best_known")?;
        let spread = get(s, "spread")?;
        rows.push(BestKnownRow {
            task: task.parse().map_err(|_| bad("task", task))?,
            best_known: best.parse().map_err(|_| bad("best_known", best))?,
            spread: spread.parse().map_err(|_| bad("spread", spread))?,
        });
    }
    Ok(rows)
}
