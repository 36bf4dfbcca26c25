//! Section III.A: the 2-DoF finger. The surface (lambda_1, lambda_2, theta) reachable over k1, k2 (the data of
//! Fig. 1 and 2) and a search for finger geometries and postures that reproduce the caption of Fig. 2.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Result;
use vsa_stiffness::finger_stiffness;

use crate::experiment::{Context, Experiment, Value, val};
use crate::plot::{self, Chart, Kind, Series};

/// The experiment's name.
pub const NAME: &str = "finger";

/// The caption of Fig. 2: beta = k2/k1 = 1 gives theta = 27.6713 deg and lambda_2/lambda_1 = 2.6283.
const THETA_CAPTION: f64 = 27.6713;
const RATIO_CAPTION: f64 = 2.6283;
/// The surface spans k1, k2 in (0, K_MAX].
const K_MAX: f64 = 10.0;

/// A finger posture that reproduces the caption: q1, q2 (rad), theta (deg), ratio.
type CaptionPosture = (f64, f64, f64, f64);

/// One point of the surface.
pub struct SurfacePoint {
    k1: f64,
    k2: f64,
    beta: f64,
    lambda_1: f64,
    lambda_2: f64,
    theta_deg: f64,
}

/// What the finger experiment computes.
pub struct FingerData {
    /// Per l2 (l1 = 1): the caption posture, or `None` if the ratio is not reachable.
    captions: Vec<(f64, Option<CaptionPosture>)>,
    /// The surface over the k grid at the unit-link caption posture, k1-major.
    surface: Vec<SurfacePoint>,
    /// Largest deviation of a theta-slice from a ray.
    worst_ray: f64,
}

/// The experiment.
pub struct Finger;

/// The posture of the finger with links 1 and `l2` that gives the caption's theta and ratio at beta = 1.
fn caption_posture(l2: f64) -> Result<Option<CaptionPosture>> {
    let ratio_at = |q2: f64| finger_stiffness(1.0, l2, 0.0, q2, 1.0, 1.0).map(|f| f.ratio);
    // The ratio falls monotonically from infinity (stretched) to its minimum at q2 = pi/2 for unit-ish links;
    // bisect on (0.01, q2_min] where q2_min minimises the ratio.
    let grid: Vec<f64> = (1..=400)
        .map(|i| i as f64 * std::f64::consts::PI / 401.0)
        .collect();
    let mut qmin = grid[0];
    let mut rmin = f64::INFINITY;
    for &q in &grid {
        let r = ratio_at(q)?;
        if r < rmin {
            rmin = r;
            qmin = q;
        }
    }
    if rmin > RATIO_CAPTION {
        return Ok(None);
    }
    let (mut a, mut b) = (1e-3, qmin);
    for _ in 0..200 {
        let mid = 0.5 * (a + b);
        if ratio_at(mid)? > RATIO_CAPTION {
            a = mid
        } else {
            b = mid
        }
    }
    let q2 = 0.5 * (a + b);
    let theta0 = finger_stiffness(1.0, l2, 0.0, q2, 1.0, 1.0)?.theta_deg;
    let mut q1 = (THETA_CAPTION - theta0).to_radians();
    q1 = (q1 + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
    let f = finger_stiffness(1.0, l2, q1, q2, 1.0, 1.0)?;
    Ok(Some((q1, q2, f.theta_deg, f.ratio)))
}

/// The surface over a `steps` x `steps` grid at posture (q1, q2), and the largest deviation of a theta-slice
/// from a ray (same beta at unit k1: same theta, eigenvalues scaled by k1).
fn surface(q1: f64, q2: f64, steps: usize) -> Result<(Vec<SurfacePoint>, f64)> {
    let mut points = Vec::with_capacity(steps * steps);
    let mut worst_ray: f64 = 0.0;
    for a in 1..=steps {
        let k1 = K_MAX * a as f64 / steps as f64;
        for b in 1..=steps {
            let k2 = K_MAX * b as f64 / steps as f64;
            let f = finger_stiffness(1.0, 1.0, q1, q2, k1, k2)?;
            let g = finger_stiffness(1.0, 1.0, q1, q2, 1.0, k2 / k1)?;
            worst_ray = worst_ray
                .max((f.theta_deg - g.theta_deg).abs())
                .max((f.eigenvalues[1] / k1 - g.eigenvalues[1]).abs() / g.eigenvalues[1]);
            points.push(SurfacePoint {
                k1,
                k2,
                beta: k2 / k1,
                lambda_1: f.eigenvalues[0],
                lambda_2: f.eigenvalues[1],
                theta_deg: f.theta_deg,
            });
        }
    }
    Ok((points, worst_ray))
}

fn is_unit(l2: f64) -> bool {
    (l2 - 1.0).abs() < 1e-12
}

/// Fig. 1: for a few betas, the ray (lambda_1, lambda_2) as alpha = k1 grows; theta is constant on it.
fn fig1(data: &FingerData) -> Chart {
    let mut series = Vec::new();
    for (c, beta) in [0.1f64, 0.3, 1.0, 3.0, 10.0].iter().enumerate() {
        let mut pts: Vec<&SurfacePoint> = data
            .surface
            .iter()
            .filter(|p| (p.beta / beta - 1.0).abs() < 1e-9)
            .collect();
        pts.sort_by(|a, b| a.lambda_1.total_cmp(&b.lambda_1));
        if let Some(p) = pts.first() {
            series.push(Series::new(
                format!("beta = {beta}: theta = {:.1} deg", p.theta_deg),
                pts.iter().map(|p| (p.lambda_1, p.lambda_2)).collect(),
                Kind::Line,
                c,
            ));
        }
    }
    Chart {
        title: "Fig. 1: theta-slices of the reachable surface (2-DoF finger)".into(),
        x_label: "lambda_1 (N/m)".into(),
        y_label: "lambda_2 (N/m)".into(),
        series,
        ..Chart::default()
    }
}

/// The reachable range of one eigenvalue versus theta as a band polygon: the largest value per theta bin
/// (upper edge, left to right), then the smallest (lower edge, right to left).
fn band(points: &[SurfacePoint], value: impl Fn(&SurfacePoint) -> f64) -> Vec<(f64, f64)> {
    const BINS: usize = 60;
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(p.theta_deg), a.1.max(p.theta_deg))
        });
    let width = (hi - lo).max(1e-12) / BINS as f64;
    let mut range = vec![(f64::INFINITY, f64::NEG_INFINITY); BINS];
    for p in points {
        let b = (((p.theta_deg - lo) / width) as usize).min(BINS - 1);
        let v = value(p);
        range[b] = (range[b].0.min(v), range[b].1.max(v));
    }
    let centre = |b: usize| lo + (b as f64 + 0.5) * width;
    let filled: Vec<usize> = (0..BINS).filter(|&b| range[b].0.is_finite()).collect();
    let upper = filled.iter().map(|&b| (centre(b), range[b].1));
    let lower = filled.iter().rev().map(|&b| (centre(b), range[b].0));
    upper.chain(lower).collect()
}

/// Fig. 2: the reachable eigenvalues versus theta (bands over k in (0, 10]^2), with the caption case
/// beta = 1 (k1 = k2 = 10).
fn fig2(data: &FingerData) -> Chart {
    let s = &data.surface;
    let is_caption = |p: &&SurfacePoint| (p.k1 - 10.0).abs() < 1e-9 && (p.k2 - 10.0).abs() < 1e-9;
    let caption: Vec<(f64, f64)> = s
        .iter()
        .filter(is_caption)
        .flat_map(|p| [(p.theta_deg, p.lambda_1), (p.theta_deg, p.lambda_2)])
        .collect();
    let caption_label = s
        .iter()
        .find(is_caption)
        .map(|p| {
            format!(
                "caption case beta = 1: theta = {:.4} deg, lambda_2/lambda_1 = {:.4}",
                p.theta_deg,
                p.lambda_2 / p.lambda_1
            )
        })
        .unwrap_or_default();
    Chart {
        title: "Fig. 2: reachable eigenvalues vs principal angle, k in (0, 10]^2".into(),
        x_label: "principal angle theta (deg)".into(),
        y_label: "eigenvalue (N/m)".into(),
        series: vec![
            Series::new(
                "lambda_1: reachable range",
                band(s, |p| p.lambda_1),
                Kind::Band,
                0,
            ),
            Series::new(
                "lambda_2: reachable range",
                band(s, |p| p.lambda_2),
                Kind::Band,
                1,
            ),
            Series::new(caption_label, caption, Kind::Markers, 6),
        ],
        ..Chart::default()
    }
}

impl Experiment for Finger {
    type Data = FingerData;

    fn compute(ctx: &Context<'_>) -> Result<FingerData> {
        let captions = [0.5, 0.8, 1.0, 1.25, 2.0]
            .into_iter()
            .map(|l2| Ok((l2, caption_posture(l2)?)))
            .collect::<Result<Vec<_>>>()?;
        let (q1u, q2u) = captions
            .iter()
            .find(|(l2, _)| is_unit(*l2))
            .and_then(|(_, r)| r.map(|(a, b, _, _)| (a, b)))
            .unwrap_or((0.3, 1.2));
        let (surface, worst_ray) = surface(q1u, q2u, ctx.mode.pick(200, 40))?;
        Ok(FingerData {
            captions,
            surface,
            worst_ray,
        })
    }

    fn write_data(data: &FingerData, out: &Path) -> Result<Vec<PathBuf>> {
        let mut csv = String::from("k1,k2,beta,lambda_1,lambda_2,theta_deg\n");
        for p in &data.surface {
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{}",
                p.k1, p.k2, p.beta, p.lambda_1, p.lambda_2, p.theta_deg
            );
        }
        let path = out.join("finger_surface.csv");
        std::fs::write(&path, csv)?;
        Ok(vec![path])
    }

    fn plot(data: &FingerData, out: &Path) -> Result<Vec<PathBuf>> {
        let mut files = plot::write(out, "fig1", &fig1(data))?;
        files.extend(plot::write(out, "fig2", &fig2(data))?);
        Ok(files)
    }

    fn prose(data: &FingerData) -> String {
        let mut table = String::from(
            "| l1 | l2 | q1 (deg) | q2 (deg) | theta (deg) | lambda_2/lambda_1 |\n|---|---|---|---|---|---|\n",
        );
        for (l2, r) in &data.captions {
            let _ = match r {
                Some((q1, q2, th, ra)) => writeln!(
                    table,
                    "| 1 | {l2} | {:.4} | {:.4} | {th:.4} | {ra:.4} |",
                    q1.to_degrees(),
                    q2.to_degrees()
                ),
                None => writeln!(
                    table,
                    "| 1 | {l2} | - | - | - | (ratio 2.6283 not reachable) |"
                ),
            };
        }
        format!(
            "## The 2-DoF finger (section III.A, Fig. 1 and 2)\n\n\
             The paper gives neither link lengths nor posture. With beta = k2/k1 = 1 the stiffness is k (J J^T)^-1: \
             the eigenvalue ratio is the squared condition number of J (set by l2/l1 and q2 alone) and the principal \
             angle turns one to one with q1. So the caption of Fig. 2 (beta = 1, theta = {THETA_CAPTION} deg, \
             lambda_2/lambda_1 = {RATIO_CAPTION}) fixes q2 for a given l2/l1 and then q1; it is reproduced by a \
             one-parameter family of fingers (and the mirror posture -q2), not by a unique one:\n\n{table}\n\
             `finger_surface.csv` holds (lambda_1, lambda_2, theta) over k1, k2 in (0, {K_MAX}] at the unit-link \
             caption posture. Every theta-slice is a ray from the origin (Fig. 1): theta depends on beta only and \
             alpha = k1 scales both eigenvalues (largest deviation over the grid: {:.1e}). Fig. 2 shows the \
             reachable eigenvalues versus theta.\n\n![Fig. 1](fig1.png)\n\n![Fig. 2](fig2.png)\n\n",
            data.worst_ray
        )
    }

    fn values(data: &FingerData) -> Vec<Value> {
        let mut values = Vec::new();
        for (l2, r) in &data.captions {
            if let (true, Some((_, q2, th, ra))) = (is_unit(*l2), r) {
                values.push(val("unit_links.q2_deg", q2.to_degrees(), "deg"));
                values.push(val("unit_links.theta_deg", *th, "deg"));
                values.push(val("unit_links.ratio", *ra, ""));
            }
        }
        values.push(val("theta_slice_ray_deviation", data.worst_ray, ""));
        values
    }
}
