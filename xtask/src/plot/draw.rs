//! Drawing one [`Chart`] into an area: ranges, mesh, series and notes, with the legend below.

use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use super::{Aspect, Chart, Kind, LABEL, Scale, TITLE, legend, palette};

type Range = (f64, f64);

fn usable(c: &Chart, p: &(f64, f64)) -> bool {
    p.0.is_finite()
        && p.1.is_finite()
        && (c.x_scale == Scale::Linear || p.0 > 0.0)
        && (c.y_scale == Scale::Linear || p.1 > 0.0)
}

fn pad(a: f64, b: f64, scale: Scale) -> Range {
    match scale {
        Scale::Linear => {
            let d = (b - a).abs().max(1e-12 * a.abs().max(1.0));
            (a - 0.05 * d, b + 0.05 * d)
        }
        Scale::Log => (a / 1.3, b * 1.3),
    }
}

/// The x and y ranges of the chart's data (with notes), padded, squared for [`Aspect::Equal`].
fn ranges(c: &Chart) -> Result<(Range, Range)> {
    let notes = c.notes.iter().map(|n| n.at);
    let pts = c
        .series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .chain(notes);
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in pts.filter(|p| usable(c, p)) {
        x0 = x0.min(p.0);
        x1 = x1.max(p.0);
        y0 = y0.min(p.1);
        y1 = y1.max(p.1);
    }
    if !x0.is_finite() {
        return Err(anyhow!("chart '{}' has no finite points", c.title));
    }
    let (mut xr, mut yr) = (pad(x0, x1, c.x_scale), pad(y0, y1, c.y_scale));
    if c.aspect == Aspect::Equal {
        let d = (xr.1 - xr.0).max(yr.1 - yr.0);
        let (cx, cy) = (0.5 * (xr.0 + xr.1), 0.5 * (yr.0 + yr.1));
        xr = (cx - 0.5 * d, cx + 0.5 * d);
        yr = (cy - 0.5 * d, cy + 0.5 * d);
    }
    Ok((xr, yr))
}

/// Draws `c` into `area`: title, plotting area with mesh and series, legend below.
pub fn chart<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, c: &Chart) -> Result<()>
where
    DB::ErrorType: 'static,
{
    area.fill(&WHITE).map_err(|e| anyhow!("{e:?}"))?;
    let (xr, yr) = ranges(c)?;
    let (plot_area, legend_area) = legend::split(area, c);
    let mut b = ChartBuilder::on(&plot_area);
    b.caption(&c.title, ("sans-serif", TITLE))
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(80);
    let x = |r: Range| r.0..r.1;
    match (c.x_scale, c.y_scale) {
        (Scale::Linear, Scale::Linear) => body(&mut b, x(xr), x(yr), c)?,
        (Scale::Log, Scale::Linear) => body(&mut b, x(xr).log_scale(), x(yr), c)?,
        (Scale::Linear, Scale::Log) => body(&mut b, x(xr), x(yr).log_scale(), c)?,
        (Scale::Log, Scale::Log) => body(&mut b, x(xr).log_scale(), x(yr).log_scale(), c)?,
    }
    legend::draw(&legend_area, c)
}

fn body<DB, X, Y>(b: &mut ChartBuilder<'_, '_, DB>, xr: X, yr: Y, c: &Chart) -> Result<()>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut chart = b.build_cartesian_2d(xr, yr).map_err(|e| anyhow!("{e:?}"))?;
    chart
        .configure_mesh()
        .x_desc(c.x_label.as_str())
        .y_desc(c.y_label.as_str())
        .label_style(("sans-serif", LABEL))
        .axis_desc_style(("sans-serif", LABEL))
        .light_line_style(RGBColor(235, 235, 235))
        .x_label_formatter(&|v| tick(*v, c.x_scale))
        .y_label_formatter(&|v| tick(*v, c.y_scale))
        .draw()
        .map_err(|e| anyhow!("{e:?}"))?;
    // Bands first, dashed overlays last, so that nothing hides the thinner lines.
    let order = |k: Kind| match k {
        Kind::Band => 0,
        Kind::DashedSegments => 2,
        _ => 1,
    };
    for pass in 0..3 {
        for s in c.series.iter().filter(|s| order(s.kind) == pass) {
            let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(|p| usable(c, p)).collect();
            series(&mut chart, s.kind, pts, palette(s.color))?;
        }
    }
    for n in &c.notes {
        chart
            .draw_series(std::iter::once(Text::new(
                n.text.clone(),
                n.at,
                ("sans-serif", LABEL),
            )))
            .map_err(|e| anyhow!("{e:?}"))?;
    }
    Ok(())
}

/// A tick label: plotters' own on a linear axis, only 1, 2 and 5 times a power of ten on a log axis (the
/// others stay unlabelled, so that the labels never run into each other).
fn tick(v: f64, scale: Scale) -> String {
    match scale {
        Scale::Linear => {
            let s = format!("{v:.6}");
            let s = s.trim_end_matches('0');
            let s = s
                .strip_suffix('.')
                .map(|t| format!("{t}.0"))
                .unwrap_or_else(|| s.to_string());
            if s == "-0.0" { "0.0".into() } else { s }
        }
        Scale::Log => {
            let m = v / 10f64.powf(v.log10().floor());
            if [1.0, 2.0, 5.0].iter().any(|k| (m - k).abs() < 1e-6) {
                format!("{v}")
            } else {
                String::new()
            }
        }
    }
}

type Ctx<'a, DB, X, Y> = ChartContext<'a, DB, Cartesian2d<X, Y>>;

fn series<DB, X, Y>(
    chart: &mut Ctx<'_, DB, X, Y>,
    kind: Kind,
    pts: Vec<(f64, f64)>,
    col: RGBColor,
) -> Result<()>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let e = |e| anyhow!("{e:?}");
    let pairs = |pts: &[(f64, f64)]| -> Vec<Vec<(f64, f64)>> {
        pts.chunks(2)
            .filter(|w| w.len() == 2)
            .map(|w| w.to_vec())
            .collect()
    };
    match kind {
        Kind::Line => chart
            .draw_series(LineSeries::new(pts, col.stroke_width(2)))
            .map(|_| ())
            .map_err(e),
        Kind::Dashed => chart
            .draw_series(DashedLineSeries::new(pts, 8, 5, col.stroke_width(2)))
            .map(|_| ())
            .map_err(e),
        Kind::Markers => chart
            .draw_series(
                pts.into_iter()
                    .map(|p| Circle::new(p, 5, col.stroke_width(2))),
            )
            .map(|_| ())
            .map_err(e),
        Kind::Segments => chart
            .draw_series(
                pairs(&pts)
                    .into_iter()
                    .map(|w| PathElement::new(w, col.mix(0.5).stroke_width(6))),
            )
            .map(|_| ())
            .map_err(e),
        Kind::DashedSegments => {
            for w in pairs(&pts) {
                chart
                    .draw_series(DashedLineSeries::new(w, 6, 4, col.stroke_width(2)))
                    .map_err(e)?;
            }
            Ok(())
        }
        Kind::Band => chart
            .draw_series(std::iter::once(Polygon::new(pts, col.mix(0.3).filled())))
            .map(|_| ())
            .map_err(e),
    }
}
