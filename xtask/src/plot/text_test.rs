//! The PNG text test: a rendered number has its decimal point on the baseline.
#![allow(clippy::unwrap_used)]

use plotters::prelude::*;

use super::{LABEL, TITLE, font};

/// Every text size the charts use (see [`super::LABEL`]).
const TEXT_SIZES: [f64; 2] = [TITLE, LABEL];

/// Renders `text` with the bitmap backend and returns the dark-pixel mask, row-major.
fn render(text: &str, size: u32) -> (Vec<bool>, usize, usize) {
    font();
    let (w, h) = (size as usize * 4, size as usize * 2);
    let mut buf = vec![255u8; w * h * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w as u32, h as u32)).into_drawing_area();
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
