//! The legend of a chart, in its own band below the plotting area (never over the data): one swatch per
//! labelled series, drawn in the series' own style, in up to two columns.

use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Chart, Kind, LABEL, LEGEND_FRAME, Series, palette};

const ROW: u32 = 22;

fn entries(c: &Chart) -> Vec<&Series> {
    c.series.iter().filter(|s| !s.label.is_empty()).collect()
}

fn columns(n: usize) -> usize {
    if n > 3 { 2 } else { 1 }
}

/// Splits `area` into the plotting area and the legend band below it (empty if nothing is labelled).
pub fn split<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &Chart,
) -> (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>) {
    let n = entries(c).len();
    let rows = n.div_ceil(columns(n).max(1)) as u32;
    let height = if n == 0 { 0 } else { rows * ROW + 16 };
    let (_, h) = area.dim_in_pixel();
    area.split_vertically(h.saturating_sub(height))
}

fn swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &Series,
    (x, y): (i32, i32),
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let col = palette(s.color);
    let e = |e| anyhow!("{e:?}");
    let line = |style: ShapeStyle| PathElement::new(vec![(x, y), (x + 30, y)], style);
    match s.kind {
        Kind::Line => area.draw(&line(col.stroke_width(2))).map_err(e),
        Kind::Segments => area.draw(&line(col.mix(0.5).stroke_width(6))).map_err(e),
        Kind::Dashed | Kind::DashedSegments => {
            for k in 0..3 {
                let x0 = x + 11 * k;
                area.draw(&PathElement::new(
                    vec![(x0, y), (x0 + 7, y)],
                    col.stroke_width(2),
                ))
                .map_err(e)?;
            }
            Ok(())
        }
        Kind::Markers => area
            .draw(&Circle::new((x + 15, y), 5, col.stroke_width(2)))
            .map_err(e),
        Kind::Band => area
            .draw(&Rectangle::new(
                [(x, y - 6), (x + 30, y + 6)],
                col.mix(0.3).filled(),
            ))
            .map_err(e),
    }
}

/// Draws the legend of `c` into `area` (from [`split`]).
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, c: &Chart) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let items = entries(c);
    if items.is_empty() {
        return Ok(());
    }
    let (w, h) = area.dim_in_pixel();
    let cols = columns(items.len());
    let (left, right) = (20i32, w as i32 - 20);
    let frame = Rectangle::new(
        [(left, 4), (right, h as i32 - 6)],
        LEGEND_FRAME.stroke_width(1),
    );
    area.draw(&frame).map_err(|e| anyhow!("{e:?}"))?;
    let col_w = (right - left) / cols as i32;
    let rows = items.len().div_ceil(cols);
    for (i, s) in items.iter().enumerate() {
        let (col, row) = (i / rows, i % rows);
        let x = left + 10 + col as i32 * col_w;
        let y = 4 + 8 + ROW as i32 / 2 + row as i32 * ROW as i32;
        swatch(area, s, (x, y))?;
        let style = TextStyle::from(("sans-serif", LABEL).into_font()).pos(
            plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Left,
                plotters::style::text_anchor::VPos::Center,
            ),
        );
        area.draw_text(&s.label, &style, (x + 40, y))
            .map_err(|e| anyhow!("{e:?}"))?;
    }
    Ok(())
}
