//! The identification's result document (`fixtures/identify/table1_identify.json`) and the scenario files of
//! the closest scenario found.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;
use nalgebra::Vector3;

use super::Options;
use super::distance::{PAPER, distance, entry_errors, verdict};
use super::document::{Candidate, DefaultRow, Document, MapResult, ScenarioDoc, SystemDoc};
use super::evaluate::{Effort, Outcome, SystemResult, Systems, run};
use super::maps::StiffnessMap;
use super::search::{Found, Objective, SearchOptions};
use super::space::{DIM, Scenario, decode};

/// Distinct results kept per map.
const KEEP: usize = 3;
/// Two results closer than this in box coordinates (max norm) are the same.
const SAME: f64 = 0.02;
/// Box-coordinate perturbation of the sensitivity study.
const PERTURB: f64 = 0.02;
/// The command that writes the document (its `generated_by`).
const GENERATED_BY: &str =
    "cargo run --release --manifest-path research/table1_identify/Cargo.toml";

impl From<&Scenario> for ScenarioDoc {
    fn from(s: &Scenario) -> Self {
        let deg = |r: [f64; 3]| r.map(f64::to_degrees);
        ScenarioDoc {
            position: [s.position.x, s.position.y, s.position.z],
            tool_rpy_deg: deg(s.tool_rpy),
            axes_rpy_deg: deg(s.axes_rpy),
            eigenvalues: s.eigenvalues,
            k_min: s.k_min,
            k_max: s.k_max,
            mount_offset: s.mount_offset,
        }
    }
}

impl From<&SystemResult> for SystemDoc {
    fn from(r: &SystemResult) -> Self {
        SystemDoc {
            row: r.row.map(|v| v.is_finite().then_some(v)),
            relative_objective: r.relative_objective,
            q: r.q.clone(),
            k: r.k.clone(),
        }
    }
}

fn candidate(f: &Found, o: &Outcome) -> Candidate {
    let (x, search_distance) = (&f.x[..], f.distance);
    let rows = [o.dof7.row, o.dof10.row];
    Candidate {
        distance: distance(&rows),
        search_distance,
        evaluations: f.evaluations,
        verdict: verdict(&rows).name().to_string(),
        entry_errors: entry_errors(&rows),
        x: x.to_vec(),
        scenario: ScenarioDoc::from(&decode(x)),
        dof7: SystemDoc::from(&o.dof7),
        dof10: SystemDoc::from(&o.dof10),
    }
}

/// Re-evaluates the distinct best results of a search at `confirm` effort and measures the sensitivity
/// around the best.
pub fn confirm(
    systems: &Systems,
    map: StiffnessMap,
    found: &[Found],
    search: &SearchOptions,
    confirm: &Effort,
) -> Result<MapResult> {
    let mut distinct: Vec<&Found> = Vec::new();
    for f in found {
        let same = |g: &&Found| g.x.iter().zip(&f.x).all(|(a, b)| (a - b).abs() < SAME);
        if !distinct.iter().any(same) && distinct.len() < KEEP {
            distinct.push(f);
        }
    }
    let mut best = Vec::new();
    for f in distinct {
        if let Ok(o) = run(systems, &decode(&f.x), map, confirm) {
            best.push(candidate(f, &o));
        }
    }
    best.sort_by(|a, b| a.distance.total_cmp(&b.distance));
    let count = std::sync::atomic::AtomicU64::new(0);
    let objective = Objective {
        systems,
        map,
        effort: search.effort,
        evaluations: &count,
    };
    let sensitivity = match best.first() {
        Some(b) => (0..DIM)
            .map(|i| {
                [-PERTURB, PERTURB]
                    .iter()
                    .map(|d| {
                        let mut x = b.x.clone();
                        x[i] = (x[i] + d).clamp(0.0, 1.0);
                        objective.value(&x)
                    })
                    .fold(0.0f64, f64::max)
            })
            .collect(),
        None => Vec::new(),
    };
    Ok(MapResult {
        map: map.name().to_string(),
        description: map.describe().to_string(),
        best,
        sensitivity,
    })
}

/// Our default scenario through every map.
pub fn default_scenario(systems: &Systems, effort: &Effort) -> Result<Vec<DefaultRow>> {
    let sc = Scenario {
        position: Vector3::new(0.45, 0.15, 0.45),
        tool_rpy: [180f64.to_radians(), 0.0, 30f64.to_radians()],
        axes_rpy: [
            20f64.to_radians(),
            (-30f64).to_radians(),
            45f64.to_radians(),
        ],
        eigenvalues: [2.0, 5.0, 10.0],
        k_min: 0.01,
        k_max: 100.0,
        mount_offset: 0.2,
    };
    let mut rows = Vec::new();
    for map in StiffnessMap::ALL {
        let o = run(systems, &sc, map, effort)?;
        let opt = |r: [f64; 5]| r.map(|v| v.is_finite().then_some(v));
        rows.push(DefaultRow {
            map: map.name().to_string(),
            distance: distance(&[o.dof7.row, o.dof10.row]),
            dof7: opt(o.dof7.row),
            dof10: opt(o.dof10.row),
        });
    }
    Ok(rows)
}

/// Collects the parts of the document.
pub fn document(
    opts: &Options,
    search: &SearchOptions,
    maps: Vec<MapResult>,
    default_scenario: Vec<DefaultRow>,
    elapsed_s: f64,
) -> Document {
    Document {
        generated_by: GENERATED_BY.to_string(),
        paper: PAPER,
        screen: opts.screen,
        starts: opts.starts,
        iterations: opts.iterations,
        seed: opts.seed,
        search_effort: [search.effort.dof7, search.effort.dof10],
        confirm_effort: [super::CONFIRM_EFFORT.dof7, super::CONFIRM_EFFORT.dof10],
        elapsed_s,
        maps,
        default_scenario,
    }
}

/// Writes the exact map's closest scenario as `fixtures/scenarios/table1_identified_{7,10}dof.toml` (and the
/// platform URDF with its mount offset), marked as identified.
pub fn write_scenarios(root: &Path, systems: &Systems, doc: &Document) -> Result<()> {
    let Some(best) = doc
        .maps
        .iter()
        .find(|m| m.map == StiffnessMap::Exact.name())
        .and_then(|m| m.best.first())
    else {
        return Ok(());
    };
    let s = &best.scenario;
    let urdf = "fixtures/robots/lwr4_on_base_identified.urdf";
    let header = format!(
        "<!-- Written by research/table1_identify: fixtures/robots/lwr4_on_base.urdf with the arm mounted {:.4} m \
         from the yaw axis (the mount offset of the scenario closest to the paper's Table I). -->\n",
        s.mount_offset
    );
    let text = systems.platform_urdf(s.mount_offset);
    // The comment goes after the XML declaration, which must come first.
    let text = match text.split_once('\n') {
        Some((decl, rest)) if decl.starts_with("<?xml") => format!("{decl}\n{header}{rest}"),
        _ => header + &text,
    };
    std::fs::write(root.join(urdf), text)?;
    let mount = [s.mount_offset, 0.0, 0.4];
    for (dof, robot, pos) in [
        (7, "fixtures/robots/lwr4.urdf", s.position),
        (
            10,
            urdf,
            [
                s.position[0] + mount[0],
                s.position[1],
                s.position[2] + mount[2],
            ],
        ),
    ] {
        let mut t = String::new();
        let _ = writeln!(
            t,
            "# IDENTIFIED, not given by the paper: the scenario closest to the paper's Table I that \
             research/table1_identify found\n# (distance {:.3}, verdict: {}; see fixtures/identify/table1_identify.json).",
            best.distance, best.verdict
        );
        let _ = writeln!(t, "name = \"{dof} DoF, identified scenario\"");
        let _ = writeln!(t, "robot = \"{robot}\"\ntip = \"lwr_flange\"\n");
        let _ = writeln!(
            t,
            "[pose]\nposition = {pos:?}\nrotation_rpy_deg = {:?}\n",
            s.tool_rpy_deg
        );
        let _ = writeln!(
            t,
            "[stiffness]\nframe = \"tool\"\naxes_rpy_deg = {:?}\ntranslational = {:?}\nrotational = {:?}\n",
            s.axes_rpy_deg, s.eigenvalues, s.eigenvalues
        );
        let _ = writeln!(
            t,
            "[joints]\nk_min = {:?}\nk_max = {:?}\n",
            s.k_min, s.k_max
        );
        let _ = writeln!(
            t,
            "[search]\nrepresentatives = 100\nquick_representatives = 20\nseed = 1"
        );
        std::fs::write(
            root.join(format!(
                "fixtures/scenarios/table1_identified_{dof}dof.toml"
            )),
            t,
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every committed candidate's scenario is what its box coordinates decode to.
    #[test]
    fn the_committed_scenarios_decode_from_their_box_coordinates() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let text = std::fs::read_to_string(root.join(super::super::DOCUMENT)).expect("committed");
        let doc: Document = serde_json::from_str(&text).expect("parses");
        for m in &doc.maps {
            for c in &m.best {
                assert_eq!(c.x.len(), DIM);
                let sc = ScenarioDoc::from(&decode(&c.x));
                assert!((sc.mount_offset - c.scenario.mount_offset).abs() < 1e-12);
                assert!((sc.k_max - c.scenario.k_max).abs() <= 1e-12 * sc.k_max);
                assert_eq!(c.dof7.q.len(), 7);
                assert_eq!(c.dof10.k.len(), 10);
            }
        }
    }
}
