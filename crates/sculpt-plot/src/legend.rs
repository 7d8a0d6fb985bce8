//! The legend: a centred, wrapping row of keys and labels below a figure.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use crate::canvas::{
    Area, DrawResult, FAINT_OPACITY, INK, LEGEND_SIZE, PAD, text_style, text_width, to_px,
};
use crate::markers::{draw_arrow, draw_start, draw_target, draw_tick, draw_up_arrow, draw_via_dot};

const LEGEND_ROW_H: u32 = 26;
const LEGEND_KEY_W: u32 = 32;
/// Space between two entries of a row.
const GAP: f64 = 24.0;

/// What is drawn before a legend label.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Key {
    /// A line, as a path or a chart series is drawn.
    Line {
        color: RGBColor,
        dashed: bool,
        faint: bool,
    },
    /// A via point.
    Dot,
    /// The start.
    Circle,
    /// The target.
    Cross,
    /// An advised pair.
    Arrow,
    /// A censoring mark.
    Tick,
    /// A median dot on its quartile whisker.
    Whisker(RGBColor),
    /// "Not reached": an arrow up.
    UpArrow,
}

pub(crate) struct LegendEntry {
    pub(crate) label: String,
    pub(crate) key: Key,
}

impl LegendEntry {
    pub(crate) fn new(label: &str, key: Key) -> LegendEntry {
        LegendEntry {
            label: label.to_owned(),
            key,
        }
    }
}

/// Entry positions `(x, row)` relative to the legend's left edge, and the
/// number of rows, for a legend `width` pixels wide.
pub(crate) fn legend_layout(entries: &[LegendEntry], width: u32) -> (Vec<(f64, u32)>, u32) {
    let avail = f64::from(width.saturating_sub(2 * PAD));
    let widths: Vec<f64> = entries
        .iter()
        .map(|e| f64::from(LEGEND_KEY_W) + 8.0 + text_width(&e.label, LEGEND_SIZE))
        .collect();
    let rows = greedy_rows(&widths, avail);
    let mut positions = vec![(0.0, 0); entries.len()];
    for (r, row) in rows.iter().enumerate() {
        let row_w: f64 = row.iter().map(|&i| widths[i]).sum::<f64>() + GAP * (row.len() - 1) as f64;
        let mut x = ((f64::from(width) - row_w) / 2.0).max(f64::from(PAD));
        for &i in row {
            positions[i] = (x, r as u32);
            x += widths[i] + GAP;
        }
    }
    (positions, rows.len() as u32)
}

/// Entries assigned to rows greedily, in order; every row is non-empty.
fn greedy_rows(widths: &[f64], avail: f64) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = 0.0;
    for (i, &w) in widths.iter().enumerate() {
        match rows.last_mut() {
            Some(row) if used + GAP + w <= avail => {
                row.push(i);
                used += GAP + w;
            }
            _ => {
                rows.push(vec![i]);
                used = w;
            }
        }
    }
    rows
}

/// Height of the legend, padding included; 0 without entries.
pub(crate) fn legend_height(entries: &[LegendEntry], width: u32) -> u32 {
    let (_, rows) = legend_layout(entries, width);
    if rows == 0 {
        0
    } else {
        rows * LEGEND_ROW_H + PAD
    }
}

/// Draws the legend with its top edge at `top`.
pub(crate) fn draw_legend(
    root: &Area<'_>,
    entries: &[LegendEntry],
    top: u32,
    width: u32,
) -> DrawResult {
    let (positions, _) = legend_layout(entries, width);
    for (entry, &(x, row)) in entries.iter().zip(&positions) {
        let y = f64::from(top + row * LEGEND_ROW_H) + f64::from(LEGEND_ROW_H) / 2.0;
        let x1 = x + f64::from(LEGEND_KEY_W);
        draw_key(root, entry.key, (x, x1), y)?;
        root.draw(&Text::new(
            entry.label.clone(),
            to_px((x1 + 8.0, y)),
            text_style(LEGEND_SIZE, &INK, HPos::Left, VPos::Center),
        ))?;
    }
    Ok(())
}

/// Draws `key` between `x0` and `x1` on the line `y`.
fn draw_key(root: &Area<'_>, key: Key, (x0, x1): (f64, f64), y: f64) -> DrawResult {
    let mid = to_px(((x0 + x1) / 2.0, y));
    match key {
        Key::Line {
            color,
            dashed,
            faint,
        } => {
            let line = [to_px((x0, y)), to_px((x1, y))];
            let style = line_style(color, faint, 3);
            if dashed {
                root.draw(&DashedPathElement::new(line, 7, 4, style))?;
            } else {
                root.draw(&PathElement::new(line, style))?;
            }
        }
        Key::Dot => draw_via_dot(root, mid)?,
        Key::Circle => draw_start(root, mid, 7)?,
        Key::Cross => draw_target(root, mid, 7)?,
        Key::Arrow => draw_arrow(root, (x0 + 2.0, y), (x1 - 2.0, y))?,
        Key::Tick => draw_tick(root, mid, INK)?,
        Key::Whisker(color) => {
            draw_tick(root, mid, color)?;
            root.draw(&Circle::new(mid, 4, color.filled()))?;
        }
        Key::UpArrow => draw_up_arrow(root, mid.0, mid.1 + 9, mid.1 - 9, INK)?,
    }
    Ok(())
}

/// The stroke of a line `width` pixels wide, or of a faint one: thinner and
/// translucent.
pub(crate) fn line_style(color: RGBColor, faint: bool, width: u32) -> ShapeStyle {
    if faint {
        color
            .mix(FAINT_OPACITY)
            .stroke_width(width.saturating_sub(1).max(1))
    } else {
        color.stroke_width(width)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(label: &str) -> LegendEntry {
        LegendEntry::new(label, Key::Dot)
    }

    #[test]
    fn legend_wraps_and_centres_rows() {
        assert_eq!(legend_layout(&[], 400), (vec![], 0));
        assert_eq!(legend_height(&[], 400), 0);
        // Each entry: 32 + 8 + 10 × 17 × 0.5 = 125 pixels wide.
        let ten = "abcdefghij";
        let entries = [entry(ten), entry(ten), entry(ten)];
        // Two fit in 400 - 28 = 372 (125 + 24 + 125 = 274), the third wraps.
        let (positions, rows) = legend_layout(&entries, 400);
        assert_eq!(rows, 2);
        assert_eq!(positions[0], (63.0, 0), "(400 - 274) / 2");
        assert_eq!(positions[1], (63.0 + 149.0, 0));
        assert_eq!(positions[2], (137.5, 1), "(400 - 125) / 2");
        assert_eq!(legend_height(&entries, 400), 2 * LEGEND_ROW_H + PAD);
    }

    #[test]
    fn a_too_wide_entry_gets_its_own_row_at_the_margin() {
        let long = "x".repeat(100);
        let entries = [entry("a"), entry(&long), entry("b")];
        let (positions, rows) = legend_layout(&entries, 300);
        assert_eq!(rows, 3);
        assert_eq!(positions[1], (f64::from(PAD), 1));
    }
}
