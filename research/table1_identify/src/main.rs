//! Which scenario gives the paper's Table I? A research search, its own workspace (see README.md):
//!
//!     cargo run --release --manifest-path research/table1_identify/Cargo.toml
//!
//! The paper gives neither the pose nor the desired stiffness of Table I. This task searches the plausible
//! scenario space ([`space`]) for the pose, `K_CD`, joint stiffness range and platform mount whose optimised
//! Table I (both systems with the same pose and `K_CD`) is closest ([`distance`]) to the paper's ten numbers,
//! for each stiffness map the paper could have optimised ([`maps`]). Not part of `cargo xtask reproduce`:
//! its result is committed as `fixtures/identify/table1_identify.json` (and the closest scenario as
//! `fixtures/scenarios/table1_identified_{7,10}dof.toml`), which the reproduction report cites.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use clap::Parser;

mod boxqp;
/// The distance to the paper's Table I: the reproduction's copy.
#[path = "../../../xtask/src/experiments/table1/distance.rs"]
mod distance;
/// The result document: the reproduction's types.
#[path = "../../../xtask/src/experiments/identified/document.rs"]
mod document;
mod evaluate;
mod maps;
mod output;
mod search;
mod space;

use evaluate::{Effort, Systems};
use maps::StiffnessMap;
use search::SearchOptions;

/// Search the plausible scenario space for the set-up of the paper's Table I; writes
/// fixtures/identify/table1_identify.json and the closest scenario's files.
#[derive(Parser, Debug, Clone)]
#[command(name = "table1-identify")]
pub struct Options {
    /// Random scenarios screened per stiffness map.
    #[arg(long, default_value_t = 1200)]
    pub screen: usize,
    /// Nelder-Mead runs per stiffness map (from the best screened scenarios).
    #[arg(long, default_value_t = 10)]
    pub starts: usize,
    /// Iteration cap of each Nelder-Mead run.
    #[arg(long, default_value_t = 200)]
    pub iterations: u64,
    /// Seed of the screening and of the posture searches.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Only these stiffness maps (default: all), by name: exact, compliance-fit, pseudoinverse-reported,
    /// pseudoinverse-actual.
    #[arg(long, value_delimiter = ',')]
    pub maps: Vec<String>,
    /// Write the result here instead of fixtures/identify/table1_identify.json (and no scenario files).
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
}

/// Where the result is committed (relative to the repository root).
pub const DOCUMENT: &str = "fixtures/identify/table1_identify.json";

/// The posture-search effort inside the search and when confirming its results.
const SEARCH_EFFORT: Effort = Effort {
    dof7: 8,
    dof10: 16,
    seed: 1,
};
const CONFIRM_EFFORT: Effort = Effort {
    dof7: 100,
    dof10: 100,
    seed: 1,
};

fn main() -> Result<()> {
    let opts = Options::parse();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    run(&root, &opts)
}

/// Runs the identification and writes its documents.
fn run(root: &Path, opts: &Options) -> Result<()> {
    let systems = Systems::load(root)?;
    let maps = selected_maps(&opts.maps)?;
    let t = Instant::now();
    let search = SearchOptions {
        screen: opts.screen,
        starts: opts.starts,
        iterations: opts.iterations,
        simplex: 0.15,
        effort: Effort {
            seed: opts.seed,
            ..SEARCH_EFFORT
        },
        seed: opts.seed,
    };
    let mut results = Vec::new();
    for map in maps {
        eprintln!("identify: {} ...", map.name());
        let found = search::search(&systems, map, &search)?;
        let r = output::confirm(&systems, map, &found, &search, &CONFIRM_EFFORT)?;
        eprintln!(
            "identify: {} best distance {:.3} ({}), {:.0} s so far",
            map.name(),
            r.best.first().map_or(f64::NAN, |b| b.distance),
            r.best.first().map_or("none", |b| b.verdict.as_str()),
            t.elapsed().as_secs_f64()
        );
        results.push(r);
    }
    let default = output::default_scenario(&systems, &CONFIRM_EFFORT)?;
    let doc = output::document(opts, &search, results, default, t.elapsed().as_secs_f64());
    let path = opts.out.clone().unwrap_or_else(|| root.join(DOCUMENT));
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&path, serde_json::to_string_pretty(&doc)? + "\n")?;
    eprintln!("identify: wrote {}", path.display());
    if opts.out.is_none() {
        output::write_scenarios(root, &systems, &doc)?;
    }
    Ok(())
}

fn selected_maps(names: &[String]) -> Result<Vec<StiffnessMap>> {
    if names.is_empty() {
        return Ok(StiffnessMap::ALL.to_vec());
    }
    names
        .iter()
        .map(|n| {
            StiffnessMap::ALL
                .into_iter()
                .find(|m| m.name() == n)
                .ok_or_else(|| {
                    let all: Vec<&str> = StiffnessMap::ALL.iter().map(|m| m.name()).collect();
                    anyhow::anyhow!("unknown stiffness map '{n}' (one of: {})", all.join(", "))
                })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_are_selected_by_name_and_unknown_names_are_refused() {
        assert_eq!(selected_maps(&[]).expect("all"), StiffnessMap::ALL.to_vec());
        let two = selected_maps(&["compliance-fit".into(), "exact".into()]).expect("two");
        assert_eq!(two, vec![StiffnessMap::ComplianceFit, StiffnessMap::Exact]);
        let err = selected_maps(&["eq4".into()]).expect_err("unknown");
        assert!(
            err.to_string().contains("unknown stiffness map 'eq4'"),
            "{err}"
        );
        assert!(err.to_string().contains("pseudoinverse-actual"), "{err}");
    }
}
