//! The figure checker: every figure has axis labels with units (from the SVG text), no data point inside a
//! legend box (boxes and points from the SVG), PNG under 1 MB and SVG under 2 MB.

use std::path::Path;

/// Stroke of the legend frame (`plot::LEGEND_FRAME`).
const LEGEND_FRAME: &str = "#404040";

type Rect = (f64, f64, f64, f64);

fn num(n: roxmltree::Node<'_, '_>, attr: &str) -> f64 {
    n.attribute(attr)
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::NAN)
}

fn points(n: roxmltree::Node<'_, '_>) -> Vec<(f64, f64)> {
    match n.tag_name().name() {
        "circle" => vec![(num(n, "cx"), num(n, "cy"))],
        "polyline" | "polygon" => n
            .attribute("points")
            .unwrap_or("")
            .split_whitespace()
            .filter_map(|p| {
                let (x, y) = p.split_once(',')?;
                Some((x.parse().ok()?, y.parse().ok()?))
            })
            .collect(),
        _ => Vec::new(),
    }
}

fn inside(r: &Rect, p: (f64, f64)) -> bool {
    p.0 > r.0 && p.0 < r.0 + r.2 && p.1 > r.1 && p.1 < r.1 + r.3
}

/// Ends with a parenthesised unit, e.g. "x displacement (mm)" or "B / ||K_CD||_G (1)".
fn has_unit(label: &str) -> bool {
    let l = label.trim();
    l.ends_with(')') && l.rfind('(').is_some_and(|i| i + 2 < l.len())
}

/// Everything wrong with the SVG at `path` (empty: fine).
pub fn svg_problems(path: &Path) -> Vec<String> {
    let name = path.display();
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let Ok(doc) = roxmltree::Document::parse(&text) else {
        return vec![format!("{name}: not valid SVG")];
    };
    let mut bad = Vec::new();
    let texts: Vec<(String, bool)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| {
            let s: String = n.descendants().filter_map(|d| d.text()).collect();
            let rotated = n
                .attribute("transform")
                .is_some_and(|t| t.contains("rotate"));
            (s.trim().to_string(), rotated)
        })
        .collect();
    let y_labels: Vec<&String> = texts.iter().filter(|t| t.1).map(|t| &t.0).collect();
    if y_labels.is_empty() {
        bad.push(format!("{name}: no y axis label"));
    }
    for l in &y_labels {
        if !has_unit(l) {
            bad.push(format!("{name}: y label '{l}' has no unit"));
        }
    }
    let x_labels = texts.iter().filter(|t| !t.1 && has_unit(&t.0)).count();
    if x_labels < y_labels.len() {
        bad.push(format!(
            "{name}: {x_labels} x labels with units for {} y labels",
            y_labels.len()
        ));
    }
    let legends: Vec<Rect> = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("stroke") == Some(LEGEND_FRAME))
        .map(|n| (num(n, "x"), num(n, "y"), num(n, "width"), num(n, "height")))
        .collect();
    for n in doc.descendants() {
        let pts = points(n);
        for r in &legends {
            // Swatches lie wholly inside their legend; data must not reach into it.
            let within = pts.iter().filter(|p| inside(r, **p)).count();
            if within > 0 && within < pts.len() {
                bad.push(format!(
                    "{name}: a {} reaches into the legend box {r:?}",
                    n.tag_name().name()
                ));
            }
        }
    }
    bad
}

/// Everything wrong with the sizes of the figure files at `path`.
pub fn size_problems(path: &Path) -> Vec<String> {
    let len = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    let limit = match path.extension().and_then(|e| e.to_str()) {
        Some("png") => 1 << 20,
        Some("svg") => 2 << 20,
        _ => return Vec::new(),
    };
    if len >= limit {
        vec![format!("{}: {len} bytes (limit {limit})", path.display())]
    } else {
        Vec::new()
    }
}
