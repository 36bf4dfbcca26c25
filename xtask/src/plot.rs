//! Figures with plotters: every chart is written as SVG and PNG (same drawing code, two backends). Text uses
//! the DejaVu Sans font embedded in the binary (`xtask/assets`, Bitstream Vera / public-domain license), so no
//! system font is needed.

use std::path::{Path, PathBuf};

use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Title size (px).
const TITLE: f64 = 20.0;
/// Size of tick labels, axis descriptions and legend text (px).
const LABEL: f64 = 14.0;
/// Every text size the charts use. plotters' bitmap text places each glyph at `(size / 2 + top) as i32`,
/// which truncates towards zero: at an odd size the digits move down half a pixel more than the decimal
/// point, which then looks like a raised middle dot ("2·6"). Even sizes place every glyph exactly
/// (`tests::the_png_decimal_point_sits_on_the_baseline`).
#[cfg(test)]
const TEXT_SIZES: [f64; 2] = [TITLE, LABEL];

/// Registers the embedded font once.
fn font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// A polyline through the points.
    Line,
    /// Dots.
    Points,
    /// Large circles (marked points).
    Markers,
    /// Independent segments: points 0-1, 2-3, ...
    Segments,
    /// A dashed-looking thin line (drawn lighter).
    Thin,
}

/// One data series.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend label (empty: no legend entry).
    pub label: String,
    /// The points.
    pub points: Vec<(f64, f64)>,
    /// How to draw it.
    pub kind: Kind,
    /// Palette index.
    pub color: usize,
}

impl Series {
    /// A series.
    pub fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        kind: Kind,
        color: usize,
    ) -> Self {
        Series {
            label: label.into(),
            points,
            kind,
            color,
        }
    }
}

/// A chart: title, axis labels, series, optional log scale on y and fixed ranges.
#[derive(Clone, Debug, Default)]
pub struct Chart {
    /// Title.
    pub title: String,
    /// x label.
    pub x_label: String,
    /// y label.
    pub y_label: String,
    /// Series.
    pub series: Vec<Series>,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// Equal scaling of x and y (for displacement and frame plots).
    pub equal: bool,
}

fn palette(i: usize) -> RGBColor {
    const P: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(0, 0, 0),
        RGBColor(127, 127, 127),
    ];
    P[i % P.len()]
}

fn ranges(c: &Chart) -> Result<((f64, f64), (f64, f64))> {
    let pts = c
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite() && (!c.log_y || p.1 > 0.0));
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in pts {
        x0 = x0.min(p.0);
        x1 = x1.max(p.0);
        y0 = y0.min(p.1);
        y1 = y1.max(p.1);
    }
    if !x0.is_finite() {
        return Err(anyhow!("chart '{}' has no finite points", c.title));
    }
    let pad = |a: f64, b: f64| {
        let d = (b - a).abs().max(1e-12 * a.abs().max(1.0));
        (a - 0.05 * d, b + 0.05 * d)
    };
    let (mut xr, mut yr) = (
        pad(x0, x1),
        if c.log_y {
            (y0 / 1.5, y1 * 1.5)
        } else {
            pad(y0, y1)
        },
    );
    if c.equal {
        let (dx, dy) = (xr.1 - xr.0, yr.1 - yr.0);
        let d = dx.max(dy);
        let (cx, cy) = (0.5 * (xr.0 + xr.1), 0.5 * (yr.0 + yr.1));
        xr = (cx - 0.5 * d, cx + 0.5 * d);
        yr = (cy - 0.5 * d, cy + 0.5 * d);
    }
    Ok((xr, yr))
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, c: &Chart) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (xr, yr) = ranges(c)?;
    root.fill(&WHITE).map_err(|e| anyhow!("{e:?}"))?;
    let mut b = ChartBuilder::on(root);
    b.caption(&c.title, ("sans-serif", TITLE))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70);
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(c.x_label.as_str())
                .y_desc(c.y_label.as_str())
                .label_style(("sans-serif", LABEL))
                .draw()
                .map_err(|e| anyhow!("{e:?}"))?;
            let mut any_label = false;
            for s in &c.series {
                let col = palette(s.color);
                let pts: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|p| p.0.is_finite() && p.1.is_finite() && (!c.log_y || p.1 > 0.0))
                    .collect();
                let anno = match s.kind {
                    Kind::Line => chart
                        .draw_series(LineSeries::new(pts, col.stroke_width(2)))
                        .map_err(|e| anyhow!("{e:?}"))?,
                    Kind::Thin => chart
                        .draw_series(LineSeries::new(pts, col.mix(0.5).stroke_width(1)))
                        .map_err(|e| anyhow!("{e:?}"))?,
                    Kind::Points => chart
                        .draw_series(pts.into_iter().map(|p| Circle::new(p, 2, col.filled())))
                        .map_err(|e| anyhow!("{e:?}"))?,
                    Kind::Markers => chart
                        .draw_series(
                            pts.into_iter()
                                .map(|p| Circle::new(p, 6, col.stroke_width(2))),
                        )
                        .map_err(|e| anyhow!("{e:?}"))?,
                    Kind::Segments => chart
                        .draw_series(
                            pts.chunks(2)
                                .filter(|w| w.len() == 2)
                                .map(|w| PathElement::new(vec![w[0], w[1]], col.stroke_width(3))),
                        )
                        .map_err(|e| anyhow!("{e:?}"))?,
                };
                if !s.label.is_empty() {
                    any_label = true;
                    anno.label(s.label.as_str()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(3))
                    });
                }
            }
            if any_label {
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .label_font(("sans-serif", LABEL))
                    .draw()
                    .map_err(|e| anyhow!("{e:?}"))?;
            }
        }};
    }
    if c.log_y {
        body!(
            b.build_cartesian_2d(xr.0..xr.1, (yr.0..yr.1).log_scale())
                .map_err(|e| anyhow!("{e:?}"))?
        );
    } else {
        body!(
            b.build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
                .map_err(|e| anyhow!("{e:?}"))?
        );
    }
    root.present().map_err(|e| anyhow!("{e:?}"))?;
    Ok(())
}

/// Writes `<stem>.svg` and `<stem>.png` (800 x 600) into `out`; returns both paths.
pub fn write(out: &Path, stem: &str, c: &Chart) -> Result<Vec<PathBuf>> {
    font();
    let svg = out.join(format!("{stem}.svg"));
    let png = out.join(format!("{stem}.png"));
    {
        let root = SVGBackend::new(&svg, (800, 600)).into_drawing_area();
        draw(&root, c)?;
    }
    {
        let root = BitMapBackend::new(&png, (800, 600)).into_drawing_area();
        draw(&root, c)?;
    }
    Ok(vec![svg, png])
}

/// Two charts side by side in one figure (e.g. two projections), 1200 x 560.
pub fn write_pair(out: &Path, stem: &str, a: &Chart, b: &Chart) -> Result<Vec<PathBuf>> {
    font();
    let svg = out.join(format!("{stem}.svg"));
    let png = out.join(format!("{stem}.png"));
    {
        let root = SVGBackend::new(&svg, (1200, 560)).into_drawing_area();
        let (l, r) = root.split_horizontally(600);
        draw(&l, a)?;
        draw(&r, b)?;
    }
    {
        let root = BitMapBackend::new(&png, (1200, 560)).into_drawing_area();
        let (l, r) = root.split_horizontally(600);
        draw(&l, a)?;
        draw(&r, b)?;
    }
    Ok(vec![svg, png])
}

/// A heat map of `values[row][col]` over a grid (`x` per column, `y` per row), written as SVG and PNG, with a
/// viridis colour scale from `lo` (dark blue) to `hi` (yellow) (NaN cells white: unreachable).
pub fn write_heatmap(
    out: &Path,
    stem: &str,
    title: &str,
    x: &[f64],
    y: &[f64],
    values: &[Vec<f64>],
    (lo, hi): (f64, f64),
) -> Result<Vec<PathBuf>> {
    font();
    let svg = out.join(format!("{stem}.svg"));
    let png = out.join(format!("{stem}.png"));
    fn heat<DB: DrawingBackend>(
        root: &DrawingArea<DB, Shift>,
        title: &str,
        x: &[f64],
        y: &[f64],
        values: &[Vec<f64>],
        lo: f64,
        hi: f64,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(|e| anyhow!("{e:?}"))?;
        let dx = if x.len() > 1 { x[1] - x[0] } else { 0.1 };
        let dy = if y.len() > 1 { y[1] - y[0] } else { 0.1 };
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", TITLE))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(
                (x[0] - 0.5 * dx)..(x[x.len() - 1] + 0.5 * dx),
                (y[0] - 0.5 * dy)..(y[y.len() - 1] + 0.5 * dy),
            )
            .map_err(|e| anyhow!("{e:?}"))?;
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .label_style(("sans-serif", LABEL))
            .draw()
            .map_err(|e| anyhow!("{e:?}"))?;
        let mut cells = Vec::new();
        for (r, row) in values.iter().enumerate() {
            for (c, v) in row.iter().enumerate() {
                let col = if v.is_finite() {
                    let t = ((v - lo) / (hi - lo).max(1e-300)).clamp(0.0, 1.0);
                    ViridisRGB.get_color(t as f32)
                } else {
                    WHITE
                };
                cells.push(Rectangle::new(
                    [
                        (x[c] - 0.5 * dx, y[r] - 0.5 * dy),
                        (x[c] + 0.5 * dx, y[r] + 0.5 * dy),
                    ],
                    col.filled(),
                ));
            }
        }
        chart.draw_series(cells).map_err(|e| anyhow!("{e:?}"))?;
        root.present().map_err(|e| anyhow!("{e:?}"))?;
        Ok(())
    }
    {
        let root = SVGBackend::new(&svg, (800, 700)).into_drawing_area();
        heat(&root, title, x, y, values, lo, hi)?;
    }
    {
        let root = BitMapBackend::new(&png, (800, 700)).into_drawing_area();
        heat(&root, title, x, y, values, lo, hi)?;
    }
    Ok(vec![svg, png])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Renders `text` with the bitmap backend and returns the dark-pixel mask, row-major.
    fn render(text: &str, size: u32) -> (Vec<bool>, usize, usize) {
        font();
        let (w, h) = (size as usize * 4, size as usize * 2);
        let mut buf = vec![255u8; w * h * 3];
        {
            let root =
                BitMapBackend::with_buffer(&mut buf, (w as u32, h as u32)).into_drawing_area();
            root.fill(&WHITE).unwrap();
            let style = TextStyle::from(("sans-serif", size as f64).into_font()).pos(
                plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Right,
                    plotters::style::text_anchor::VPos::Center,
                ),
            );
            root.draw_text(text, &style, (w as i32 - 4, size as i32))
                .unwrap();
            root.present().unwrap();
        }
        let mask = (0..w * h).map(|i| buf[3 * i] < 128).collect();
        (mask, w, h)
    }

    fn ascii(mask: &[bool], w: usize) -> String {
        mask.chunks(w)
            .map(|r| {
                r.iter()
                    .map(|&d| if d { '#' } else { '.' })
                    .collect::<String>()
            })
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// Connected groups of dark pixels (8-neighbourhood) as boxes: (pixels, top row, bottom row).
    fn glyph_boxes(mask: &[bool], w: usize, h: usize) -> Vec<(usize, usize, usize)> {
        let mut seen = vec![false; mask.len()];
        let mut boxes = Vec::new();
        for start in 0..mask.len() {
            if !mask[start] || seen[start] {
                continue;
            }
            let (mut stack, mut count, mut top, mut bottom) = (vec![start], 0, h, 0);
            seen[start] = true;
            while let Some(i) = stack.pop() {
                let (x, y) = (i % w, i / w);
                count += 1;
                top = top.min(y);
                bottom = bottom.max(y);
                for (dx, dy) in [
                    (-1i64, -1i64),
                    (0, -1),
                    (1, -1),
                    (-1, 0),
                    (1, 0),
                    (-1, 1),
                    (0, 1),
                    (1, 1),
                ] {
                    let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                    if nx < 0 || ny < 0 || nx >= w as i64 || ny >= h as i64 {
                        continue;
                    }
                    let n = ny as usize * w + nx as usize;
                    if mask[n] && !seen[n] {
                        seen[n] = true;
                        stack.push(n);
                    }
                }
            }
            boxes.push((count, top, bottom));
        }
        boxes.sort();
        boxes
    }

    #[test]
    fn the_png_decimal_point_sits_on_the_baseline() {
        for size in TEXT_SIZES {
            decimal_point_on_baseline(size as u32);
        }
    }

    fn decimal_point_on_baseline(size: u32) {
        let (mask, w, h) = render("0.0", size);
        let boxes = glyph_boxes(&mask, w, h);
        let art = ascii(&mask, w);
        assert_eq!(
            boxes.len(),
            3,
            "size {size}: expected 0 . 0 as three glyphs:\n{art}"
        );
        // Sorted by pixel count: the dot first, then the two zeros.
        let (dot, zero) = (boxes[0], boxes[2]);
        // The dot's bottom is the digits' bottom (within a pixel), and it is in the lower quarter of the digit.
        assert!(
            dot.2 == zero.2,
            "size {size}: dot bottom {} vs digit bottom {}:\n{art}",
            dot.2,
            zero.2
        );
        let quarter = zero.1 + 3 * (zero.2 - zero.1) / 4;
        assert!(
            dot.1 >= quarter,
            "size {size}: dot top {} above the lower quarter {quarter}:\n{art}",
            dot.1
        );
    }
}
