//! "Which scenario gives Table I?": the result of the identification search in `research/table1_identify`
//! (committed as `fixtures/identify/table1_identify.json`, not recomputed here: the search takes minutes),
//! and our optimiser run on the identified scenario files the way Table I runs its scenarios, beside the
//! default scenario's and the paper's rows.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context as _, Result};

use crate::experiment::{Context, Experiment, Value, val};
use crate::experiments::table1::distance::{PAPER, distance, entry_errors, verdict};
use crate::experiments::table1::{self, row};
use crate::scenario;

pub mod document;

use document::{Candidate, Document};

/// Where the result is committed (relative to the repository root).
pub const DOCUMENT: &str = "fixtures/identify/table1_identify.json";
/// The map whose closest scenario becomes the identified scenario files: the paper's exact stiffness map
/// (the one our optimiser minimises).
const EXACT: &str = "exact";
/// The command that regenerates the document.
const REGENERATE: &str = "cargo run --release --manifest-path research/table1_identify/Cargo.toml";

/// The experiment's name.
pub const NAME: &str = "identify";

/// The committed identification and this run's Table I rows of the identified scenario.
pub struct IdentifiedData {
    doc: Document,
    /// Our optimiser on `table1_identified_{7,10}dof.toml` (if the files exist).
    rows: Option<[IdentifiedRow; 2]>,
}

/// Our optimiser on one identified scenario file.
#[derive(Debug, Clone, Copy)]
struct IdentifiedRow {
    /// Table I's five numbers at the best posture ([`row`]).
    row: [f64; 5],
    /// `B / ||K_CD||_G`.
    relative_objective: f64,
}

/// The experiment.
pub struct Identified;

fn identified_rows(ctx: &Context<'_>) -> Result<Option<[IdentifiedRow; 2]>> {
    let mut rows = Vec::new();
    for dof in [7, 10] {
        let file = format!("table1_identified_{dof}dof");
        if !ctx
            .root
            .join(format!("fixtures/scenarios/{file}.toml"))
            .exists()
        {
            return Ok(None);
        }
        let sc = scenario::load(ctx.root, &file, ctx.mode)?;
        let (ours, errors) = table1::search(&sc)?;
        rows.push(IdentifiedRow {
            row: row(&errors),
            relative_objective: ours.best.objective / sc.scale()?,
        });
    }
    let [a, b]: [IdentifiedRow; 2] = rows.try_into().map_err(|_| anyhow::anyhow!("two rows"))?;
    Ok(Some([a, b]))
}

fn cell(v: Option<f64>, unit: &str) -> String {
    match v {
        Some(x) if unit == "deg" => format!("{x:.2} deg"),
        Some(x) if unit == "%" => format!("{x:.3} %"),
        Some(x) => format!("{x:.3}"),
        None => "undefined".into(),
    }
}

fn row_cells(r: &[Option<f64>; 5]) -> String {
    let units = ["deg", "deg", "%", "%", ""];
    r.iter()
        .zip(units)
        .map(|(v, u)| cell(*v, u))
        .collect::<Vec<_>>()
        .join(" | ")
}

fn opt(r: [f64; 5]) -> [Option<f64>; 5] {
    r.map(|v| v.is_finite().then_some(v))
}

impl Experiment for Identified {
    type Data = IdentifiedData;

    fn compute(ctx: &Context<'_>) -> Result<IdentifiedData> {
        let path = ctx.root.join(DOCUMENT);
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        let doc: Document =
            serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
        check_document(&doc).with_context(|| format!("checking {}", path.display()))?;
        Ok(IdentifiedData {
            doc,
            rows: identified_rows(ctx)?,
        })
    }

    fn write_data(_: &IdentifiedData, _: &Path) -> Result<Vec<PathBuf>> {
        Ok(Vec::new())
    }

    fn plot(_: &IdentifiedData, _: &Path) -> Result<Vec<PathBuf>> {
        Ok(Vec::new())
    }

    fn prose(d: &IdentifiedData) -> String {
        prose(d)
    }

    fn values(d: &IdentifiedData) -> Vec<Value> {
        let mut v = Vec::new();
        if let Some(b) = best(&d.doc) {
            v.push(val("best_distance", b.distance, ""));
        }
        if let Some([r7, r10]) = &d.rows {
            v.push(val("identified.dof7.relative_B", r7.relative_objective, ""));
            v.push(val(
                "identified.dof10.relative_B",
                r10.relative_objective,
                "",
            ));
            v.push(val("identified.distance", distance(&[r7.row, r10.row]), ""));
        }
        v
    }
}

/// The closest scenario over every map.
fn best(doc: &Document) -> Option<&Candidate> {
    doc.maps
        .iter()
        .filter_map(|m| m.best.first())
        .min_by(|a, b| a.distance.total_cmp(&b.distance))
}

fn prose(d: &IdentifiedData) -> String {
    let doc = &d.doc;
    let mut s = String::from("## Which scenario gives Table I?\n\n");
    let _ = writeln!(
        s,
        "The paper gives neither the pose nor the desired stiffness of Table I. The search in `research/table1_identify` \
         looked over the plausible scenario space for the set-up whose optimised Table I is closest to the paper's ten numbers, \
         with the same pose, `K_CD` (one principal frame and one eigenvalue triple for the translational and the \
         rotational part), G of eq. (17) and joint stiffness range for both systems. The space ({} coordinates, \
         defined in `research/table1_identify/src/space.rs`): the tool position over the arm's workspace and the tool \
         orientation; the principal frame; the eigenvalues over four decades; the joint stiffness range relative to \
         them; the platform's mount offset from its yaw axis (0 .. 0.3 m); and four stiffness maps the paper could \
         have optimised. Distance: each entry's error in units of 1 deg (axes) or 10 % of the paper's value \
         (eigenvalue errors, coupling), root mean square over the ten; *reproduced* means every entry within one \
         unit, *close* within three. Search: {} random scenarios per map, then Nelder-Mead (argmin) from the best \
         {} (at most {} iterations), posture searches with {} / {} representatives (7 / 10 DoF), the best three \
         re-evaluated with {} / {}; {:.0} s on this machine. The result is `{DOCUMENT}` (seed {}; \
         regenerate it with `{REGENERATE}`).\n",
        COORDINATES.len(),
        doc.screen,
        doc.starts,
        doc.iterations,
        doc.search_effort[0],
        doc.search_effort[1],
        doc.confirm_effort[0],
        doc.confirm_effort[1],
        doc.elapsed_s,
        doc.seed
    );
    s.push_str("| map | best distance | verdict | 2nd | 3rd | default scenario |\n|---|---|---|---|---|---|\n");
    for m in &doc.maps {
        let at = |i: usize| {
            m.best
                .get(i)
                .map_or("-".to_string(), |b| format!("{:.2}", b.distance))
        };
        let def = doc
            .default_scenario
            .iter()
            .find(|r| r.map == m.map)
            .map_or(f64::NAN, |r| r.distance);
        let _ = writeln!(
            s,
            "| {} ({}) | {} | {} | {} | {} | {def:.1} |",
            m.map,
            m.description,
            at(0),
            m.best.first().map_or("-", |b| b.verdict.as_str()),
            at(1),
            at(2)
        );
    }
    s.push('\n');
    s.push_str(&table(d));
    s.push_str(&conclusion(d));
    s
}

fn table(d: &IdentifiedData) -> String {
    let mut s = String::from(
        "| | row | D_T^Rot | D_R^Rot | D_T^Rel | D_R^Rel | D_K |\n|---|---|---|---|---|---|---|\n",
    );
    for (i, label) in ["7 DoF", "10 DoF"].iter().enumerate() {
        let _ = writeln!(
            s,
            "| {label} | paper (Table I) | {} |",
            row_cells(&PAPER[i].map(Some))
        );
        if let Some(def) = d.doc.default_scenario.iter().find(|r| r.map == EXACT) {
            let r = if i == 0 { &def.dof7 } else { &def.dof10 };
            let _ = writeln!(s, "| {label} | our default scenario | {} |", row_cells(r));
        }
        for m in &d.doc.maps {
            for (rank, b) in m.best.iter().enumerate() {
                // The runners-up only for the map with the closest scenario.
                if rank > 0 && !best(&d.doc).is_some_and(|o| std::ptr::eq(o, &m.best[0])) {
                    break;
                }
                let r = if i == 0 { &b.dof7.row } else { &b.dof10.row };
                let what = ["closest found", "2nd closest", "3rd closest"][rank.min(2)];
                let _ = writeln!(
                    s,
                    "| {label} | {what}, map {} (distance {:.2}) | {} |",
                    m.map,
                    b.distance,
                    row_cells(r)
                );
            }
        }
        if let Some(rows) = &d.rows {
            let _ = writeln!(
                s,
                "| {label} | identified scenario file, this run | {} |",
                row_cells(&opt(rows[i].row))
            );
        }
    }
    s.push('\n');
    s
}

/// The coordinates of the scenario space, for the sensitivity sentence (the table in
/// `research/table1_identify/src/space.rs`); every candidate's box coordinates `x` have one per entry.
const COORDINATES: [&str; 14] = [
    "the tool's distance from the shoulder",
    "the tool's elevation",
    "the tool's roll",
    "the tool's pitch",
    "the tool's yaw",
    "the principal frame's roll",
    "the principal frame's pitch",
    "the principal frame's yaw",
    "the smallest eigenvalue",
    "the ratio of the 2nd to the 1st eigenvalue",
    "the ratio of the 3rd to the 2nd eigenvalue",
    "k_max relative to the eigenvalues",
    "k_max / k_min",
    "the mount offset",
];

/// How the search's measure changes around the closest scenario when one coordinate moves by 2 % of its range
/// (`around[i]`: the worse of the two moves of coordinate i; `at`: the measure at the scenario).
fn sensitivity(around: &[f64], at: f64) -> String {
    let values = || around.iter().copied().enumerate();
    let (Some((lo_i, lo)), Some((hi_i, hi))) = (
        values().min_by(|a, b| a.1.total_cmp(&b.1)),
        values().max_by(|a, b| a.1.total_cmp(&b.1)),
    ) else {
        return String::new();
    };
    let name = |i: usize| COORDINATES.get(i).copied().unwrap_or("?");
    // `around` keeps the worse of the two moves of each coordinate: it can show that the scenario is not a
    // local minimum (both moves of some coordinate are no worse), never that it is one.
    let minimum = if lo > at {
        "each value is the worse of a coordinate's two moves, so whether the other move improves it is not known"
    } else {
        "both moves of that coordinate are no worse: not a local minimum at this step"
    };
    format!(
        " How sensitive the numbers are around it: the search's measure (the root mean square of ln(1 + e) over \
         the ten normalised entry errors e, at the search's effort) is {at:.2} there and {lo:.2} ({}) to {hi:.2} \
         ({}) when one of the {} coordinates moves by 2 % of its range; {minimum}.",
        name(lo_i),
        name(hi_i),
        around.len()
    )
}

/// The committed document is self-consistent: it was made against the paper's Table I of [`PAPER`], every
/// candidate's distance, entry errors and verdict follow from its ten numbers ([`distance`], [`entry_errors`],
/// [`verdict`]: the same code as this report), candidates are sorted by distance, each has one box
/// coordinate per entry of [`COORDINATES`] and a posture and stiffness per joint of its system.
fn check_document(doc: &Document) -> Result<()> {
    anyhow::ensure!(
        doc.paper == PAPER,
        "made against another Table I ({:?}); regenerate it with `{REGENERATE}` ({})",
        doc.paper,
        doc.generated_by
    );
    for m in &doc.maps {
        anyhow::ensure!(!m.best.is_empty(), "map {}: no candidate", m.map);
        anyhow::ensure!(
            m.best.windows(2).all(|w| w[0].distance <= w[1].distance),
            "map {}: candidates not sorted by distance",
            m.map
        );
        for c in &m.best {
            let rows = [
                c.dof7.row.map(|v| v.unwrap_or(f64::NAN)),
                c.dof10.row.map(|v| v.unwrap_or(f64::NAN)),
            ];
            let consistent = (distance(&rows) - c.distance).abs() <= 1e-9 * c.distance.max(1.0)
                && entry_errors(&rows) == c.entry_errors
                && verdict(&rows).name() == c.verdict;
            anyhow::ensure!(
                consistent,
                "map {}: a candidate's distance {}, entry errors or verdict '{}' do not follow from its rows",
                m.map,
                c.distance,
                c.verdict
            );
            let sizes = [
                c.x.len(),
                c.dof7.q.len(),
                c.dof7.k.len(),
                c.dof10.q.len(),
                c.dof10.k.len(),
            ];
            anyhow::ensure!(
                sizes == [COORDINATES.len(), 7, 7, 10, 10],
                "map {}: a candidate has {sizes:?} coordinates, 7-DoF q and k, 10-DoF q and k",
                m.map
            );
        }
    }
    Ok(())
}

fn conclusion(d: &IdentifiedData) -> String {
    let Some(b) = best(&d.doc) else {
        return "No scenario could be evaluated.\n\n".into();
    };
    let map = d
        .doc
        .maps
        .iter()
        .find(|m| m.best.first().is_some_and(|c| std::ptr::eq(c, b)));
    let worst = b.entry_errors.iter().fold(0.0f64, |m, &x| m.max(x));
    let sens = map.map_or(String::new(), |m| {
        sensitivity(&m.sensitivity, b.search_distance)
    });
    let implication = match b.verdict.as_str() {
        "reproduced" => "Every entry of Table I is within 1 deg or 10 % of the paper's: this space contains a set-up \
             that gives the paper's numbers with our optimiser."
            .to_string(),
        "close" => "Every entry is within 3 deg or 30 % of the paper's, not all within 1 deg or 10 %.".to_string(),
        _ => "No scenario found in this space reproduces the paper's ten numbers together: the nearly exact \
             translational fit of the 10-DoF system (0.055 %, 0.61 deg) does not come with the paper's other nine. \
             This suggests that the paper's set-up lies outside the space (another robot model or platform \
             geometry, another weighting, or a posture search that stopped elsewhere), or that its numbers came \
             from a different computation than the one its text describes; a longer search could still find a \
             closer point (the landscape is rough)."
            .to_string(),
    };
    format!(
        "**Conclusion: {}.** The closest scenario found (map `{}`, after {} evaluations of its Nelder-Mead run; \
         the arm mounted {:.3} m from the platform's yaw axis) is at distance {:.2}, its worst entry {:.1} units \
         off.{sens} {implication} The identified scenario (the closest of the exact map) is kept as `fixtures/scenarios/table1_identified_{{7,10}}dof.toml`, \
         labelled as identified; the report's Table I keeps our own default scenario.\n\n",
        b.verdict,
        map.map_or("?", |m| m.map.as_str()),
        b.evaluations,
        b.scenario.mount_offset,
        b.distance,
        worst
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sensitivity_sentence_names_the_extremes_and_claims_no_minimum_it_cannot_show() {
        let mut around = vec![3.0; COORDINATES.len()];
        around[8] = 2.5;
        around[13] = 4.5;
        let s = sensitivity(&around, 2.0);
        assert!(
            s.contains("2.00 there and 2.50 (the smallest eigenvalue) to 4.50 (the mount offset)")
        );
        assert!(
            s.contains("not known") && !s.contains("a local minimum"),
            "{s}"
        );
        let s = sensitivity(&around, 2.6);
        assert!(s.contains("not a local minimum"), "{s}");
        assert_eq!(sensitivity(&[], 1.0), "");
    }

    /// The committed identification is self-consistent (see [`check_document`]), and the check refuses a
    /// candidate whose verdict does not follow from its numbers, or a document made against other numbers.
    #[test]
    fn the_committed_identification_is_consistent_with_its_numbers() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let text = std::fs::read_to_string(root.join(DOCUMENT)).expect("committed document");
        let doc: Document = serde_json::from_str(&text).expect("parses");
        assert_eq!(doc.maps.len(), 4);
        assert!(doc.maps.iter().any(|m| m.map == EXACT));
        check_document(&doc).expect("consistent");
        let mut bad = doc.clone();
        bad.maps[0].best[0].verdict = "reproduced".into();
        let e = check_document(&bad).expect_err("a verdict that does not follow");
        assert!(e.to_string().contains("do not follow"), "{e}");
        let mut bad = doc.clone();
        bad.paper[1][2] = 0.06;
        assert!(check_document(&bad).is_err());
        let mut bad = doc;
        bad.maps[1].best[0].x.pop();
        assert!(check_document(&bad).is_err());
    }
}
