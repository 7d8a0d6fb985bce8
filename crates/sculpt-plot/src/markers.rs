//! Markers, in pixel coordinates of the whole canvas.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use crate::canvas::{Area, DrawResult, INK, MARK_SIZE, bold_text_style, text_width, to_px};

/// Shortest drawn advice arrow, so that an action to a neighbouring cell still
/// reads as an arrow.
const MIN_ARROW_PX: f64 = 26.0;

/// A via point: a dark dot on a white halo.
pub(crate) fn draw_via_dot(root: &Area<'_>, p: (i32, i32)) -> DrawResult {
    root.draw(&Circle::new(p, 4, WHITE.filled()))?;
    root.draw(&Circle::new(p, 3, INK.filled()))?;
    Ok(())
}

/// The start: a ring on a white halo.
pub(crate) fn draw_start(root: &Area<'_>, p: (i32, i32), radius: i32) -> DrawResult {
    root.draw(&Circle::new(p, radius, WHITE.stroke_width(6)))?;
    root.draw(&Circle::new(p, radius, INK.stroke_width(3)))?;
    Ok(())
}

/// The target: a cross on a white halo.
pub(crate) fn draw_target(root: &Area<'_>, p: (i32, i32), half: i32) -> DrawResult {
    for (width, color) in [(7, WHITE), (3, INK)] {
        for (dx, dy) in [(half, half), (half, -half)] {
            root.draw(&PathElement::new(
                [(p.0 - dx, p.1 - dy), (p.0 + dx, p.1 + dy)],
                color.stroke_width(width),
            ))?;
        }
    }
    Ok(())
}

/// A thick arrow from `a` towards `b` on a white halo, at least
/// `MIN_ARROW_PX` long; a ring when `a` and `b` coincide.
pub(crate) fn draw_arrow(root: &Area<'_>, a: (f64, f64), b: (f64, f64)) -> DrawResult {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = dx.hypot(dy);
    if len < 1.0 {
        root.draw(&Circle::new(to_px(b), 8, WHITE.stroke_width(7)))?;
        root.draw(&Circle::new(to_px(b), 8, INK.stroke_width(3)))?;
        return Ok(());
    }
    let (ux, uy) = (dx / len, dy / len);
    let len = len.max(MIN_ARROW_PX);
    let tip = (a.0 + ux * len, a.1 + uy * len);
    let (head, half) = (14.0, 6.0);
    let base = (tip.0 - ux * head, tip.1 - uy * head);
    let shaft = [to_px(a), to_px((base.0 + ux, base.1 + uy))];
    let barb = vec![
        to_px(tip),
        to_px((base.0 - uy * half, base.1 + ux * half)),
        to_px((base.0 + uy * half, base.1 - ux * half)),
    ];
    // The halo: a wide white line under the shaft and the head.
    root.draw(&PathElement::new(
        [to_px(a), to_px(tip)],
        WHITE.stroke_width(10),
    ))?;
    root.draw(&PathElement::new(shaft, INK.stroke_width(4)))?;
    root.draw(&Polygon::new(barb, INK.filled()))?;
    Ok(())
}

/// A thin arrow straight up from `(x, from_y)` to `(x, to_y)` (`to_y <
/// from_y`), in `color`: "goes on beyond the axis".
pub(crate) fn draw_up_arrow(
    root: &Area<'_>,
    x: i32,
    from_y: i32,
    to_y: i32,
    color: RGBColor,
) -> DrawResult {
    const HEAD: i32 = 10;
    const HALF: i32 = 5;
    root.draw(&PathElement::new(
        [(x, from_y), (x, to_y + HEAD)],
        color.stroke_width(2),
    ))?;
    root.draw(&Polygon::new(
        vec![(x, to_y), (x - HALF, to_y + HEAD), (x + HALF, to_y + HEAD)],
        color.filled(),
    ))?;
    Ok(())
}

/// A short vertical tick centred at `p` (a censoring mark).
pub(crate) fn draw_tick(root: &Area<'_>, p: (i32, i32), color: RGBColor) -> DrawResult {
    const HALF: i32 = 5;
    root.draw(&PathElement::new(
        [(p.0, p.1 - HALF), (p.0, p.1 + HALF)],
        color.stroke_width(2),
    ))?;
    Ok(())
}

/// A label in a white box with a dark border, centred at `p`.
pub(crate) fn draw_boxed_label(root: &Area<'_>, label: &str, p: (f64, f64)) -> DrawResult {
    let w = text_width(label, MARK_SIZE) + 10.0;
    let h = MARK_SIZE + 4.0;
    let corners = [
        to_px((p.0 - w / 2.0, p.1 - h / 2.0)),
        to_px((p.0 + w / 2.0, p.1 + h / 2.0)),
    ];
    root.draw(&Rectangle::new(corners, WHITE.filled()))?;
    root.draw(&Rectangle::new(corners, INK.stroke_width(1)))?;
    root.draw(&Text::new(
        label.to_owned(),
        to_px(p),
        bold_text_style(MARK_SIZE, &INK, HPos::Center, VPos::Center),
    ))?;
    Ok(())
}
