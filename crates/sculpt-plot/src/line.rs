//! Line charts: lines, step functions (survival curves) and dashed lines, with
//! censoring marks and vertical event markers.

use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use crate::PlotError;
use crate::axis::{checked_range, padded_range, tick_label};
use crate::canvas::{
    Area, CHART_PLOT_H, CHART_W, DESC_SIZE, DrawResult, EVENT, FONT, GRID_LINE, LEGEND_SIZE, PAD,
    TICK_SIZE, TITLE_H, X_AREA, Y_AREA, palette, render, text_style, text_width,
};
use crate::legend::{Key, LegendEntry, draw_legend, legend_height};
use crate::markers::draw_tick;

/// How a [`Series`] joins its points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum SeriesStyle {
    /// Straight segments from point to point, with dots when there are few
    /// points.
    #[default]
    Line,
    /// A right-continuous step function: the value of point `i` holds from its
    /// x up to the next point's x, then drops (or rises) vertically. The curve
    /// ends at the last point: to draw the last level on to the end of
    /// follow-up, repeat the last y there. For Kaplan–Meier survival curves;
    /// x must not decrease.
    Step,
    /// Straight dashed segments, with dots when there are few points.
    Dashed,
}

/// One line of a [`LineChart`].
#[derive(Clone, Copy, Debug)]
pub struct Series<'a> {
    /// Legend label.
    pub label: &'a str,
    /// `(x, y)` points, drawn in the given order.
    pub points: &'a [(f64, f64)],
    /// How the points are joined.
    pub style: SeriesStyle,
    /// `(x, y)` places of small vertical ticks in the series' colour, e.g. the
    /// censoring marks of a survival curve (empty: none).
    pub marks: &'a [(f64, f64)],
}

impl<'a> Series<'a> {
    /// A plain [`SeriesStyle::Line`] without marks.
    pub const fn new(label: &'a str, points: &'a [(f64, f64)]) -> Series<'a> {
        Series {
            label,
            points,
            style: SeriesStyle::Line,
            marks: &[],
        }
    }
}

/// A line chart with vertical event markers (e.g. "advice 1" at a sweep).
#[derive(Clone, Copy, Debug)]
pub struct LineChart<'a> {
    /// Title above the chart.
    pub title: &'a str,
    /// Description of the x axis.
    pub x_label: &'a str,
    /// Description of the y axis.
    pub y_label: &'a str,
    /// The lines.
    pub series: &'a [Series<'a>],
    /// Vertical dashed lines at `x`, each with its label.
    pub events: &'a [(f64, &'a str)],
    /// A fixed y range `(bottom, top)`, e.g. `(0.0, 1.0)` for survival
    /// curves; `None`: from the data, with a margin.
    pub y_range: Option<(f64, f64)>,
    /// Legend label of the series' marks, e.g. "censored"; `None`: no legend
    /// entry for them.
    pub marks_label: Option<&'a str>,
}

/// The `(low, high)` ends of an axis.
type Span = (f64, f64);

/// At most this many points get a dot each.
const MAX_DOTS: usize = 40;
/// Vertical distance between staggered event labels, in pixels.
const EVENT_STAGGER_PX: i32 = 22;

type LineCtx<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A line chart: each series a coloured line, step function or dashed line
/// (lines with point markers when they have few points), its marks as small
/// ticks, each event a vertical dashed line with its label, the legend below.
/// The x range comes from the data with a margin, the y range too unless
/// fixed.
///
/// # Errors
/// [`PlotError::NonFinitePoint`] or [`PlotError::NonFiniteEvent`] for a
/// non-finite coordinate, [`PlotError::Unsorted`] for a step series whose x
/// decreases, [`PlotError::InvalidRange`] for a fixed y range that is not
/// finite with bottom < top (or data too large to pad),
/// [`PlotError::OutsideRange`] for a point or mark outside the fixed range,
/// and [`PlotError::Render`] if drawing fails.
pub fn line_chart_svg(chart: &LineChart<'_>) -> Result<String, PlotError> {
    let fixed = chart.y_range.map(|r| checked_range("y", r)).transpose()?;
    for s in chart.series {
        check_series(s, fixed)?;
    }
    for &(x, label) in chart.events {
        if !x.is_finite() {
            return Err(PlotError::NonFiniteEvent {
                label: label.to_owned(),
                x,
            });
        }
    }
    let (x_range, y_range) = line_ranges(chart, fixed)?;
    let legend = line_legend(chart);
    let chart_h = CHART_PLOT_H + X_AREA + 2 * PAD;
    let size = (CHART_W, TITLE_H + chart_h + legend_height(&legend, CHART_W));
    render("line chart", size, chart.title, |root| {
        let area = root
            .margin(TITLE_H, 0, 0, 0)
            .shrink((0, 0), (CHART_W, chart_h));
        let ctx = line_axes(&area, chart, x_range, y_range)?;
        draw_events(root, &ctx, chart.events, y_range)?;
        for (i, s) in chart.series.iter().enumerate() {
            draw_series(root, &ctx, s, palette(i))?;
        }
        draw_legend(root, &legend, TITLE_H + chart_h, CHART_W)
    })
}

/// Points and marks finite (and within the fixed range); a step series'
/// x non-decreasing.
fn check_series(s: &Series<'_>, fixed: Option<(f64, f64)>) -> Result<(), PlotError> {
    for (item, values) in [("point", s.points), ("mark", s.marks)] {
        for (index, &(x, y)) in values.iter().enumerate() {
            let series = || s.label.to_owned();
            if !(x.is_finite() && y.is_finite()) {
                return Err(PlotError::NonFinitePoint {
                    series: series(),
                    item,
                    index,
                    x,
                    y,
                });
            }
            if let Some((lo, hi)) = fixed.filter(|&(lo, hi)| !(lo..=hi).contains(&y)) {
                return Err(PlotError::OutsideRange {
                    series: series(),
                    item,
                    index,
                    y,
                    lo,
                    hi,
                });
            }
        }
    }
    if s.style == SeriesStyle::Step {
        for (index, pair) in s.points.windows(2).enumerate() {
            if pair[1].0 < pair[0].0 {
                return Err(PlotError::Unsorted {
                    series: s.label.to_owned(),
                    index: index + 1,
                    x: pair[1].0,
                    previous: pair[0].0,
                });
            }
        }
    }
    Ok(())
}

/// The x and y ranges: from the (checked) data with a margin, or fixed.
fn line_ranges(
    chart: &LineChart<'_>,
    fixed: Option<(f64, f64)>,
) -> Result<(Span, Span), PlotError> {
    let all = || {
        chart
            .series
            .iter()
            .flat_map(|s| s.points.iter().chain(s.marks))
    };
    let xs = all().map(|p| p.0).chain(chart.events.iter().map(|e| e.0));
    let x = checked_range("x", padded_range(xs, 0.02))?;
    let y = match fixed {
        Some(range) => range,
        None => checked_range("y", padded_range(all().map(|p| p.1), 0.08))?,
    };
    Ok((x, y))
}

fn line_legend(chart: &LineChart<'_>) -> Vec<LegendEntry> {
    let mut legend: Vec<LegendEntry> = chart
        .series
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let key = Key::Line {
                color: palette(i),
                dashed: s.style == SeriesStyle::Dashed,
                faint: false,
            };
            LegendEntry::new(s.label, key)
        })
        .collect();
    let has_marks = chart.series.iter().any(|s| !s.marks.is_empty());
    if let Some(label) = chart.marks_label.filter(|_| has_marks) {
        legend.push(LegendEntry::new(label, Key::Tick));
    }
    legend
}

/// The axes, their light grid and descriptions.
fn line_axes<'a, 'b>(
    area: &'a Area<'b>,
    chart: &LineChart<'_>,
    (x_lo, x_hi): (f64, f64),
    (y_lo, y_hi): (f64, f64),
) -> DrawResult<LineCtx<'a, 'b>> {
    let mut ctx = ChartBuilder::on(area)
        .margin(PAD)
        .margin_right(3 * PAD)
        .x_label_area_size(X_AREA)
        .y_label_area_size(Y_AREA)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)?;
    let tick = |v: &f64| tick_label(*v);
    ctx.configure_mesh()
        .x_desc(chart.x_label)
        .y_desc(chart.y_label)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .x_labels(10)
        .y_labels(8)
        .max_light_lines(0)
        .bold_line_style(GRID_LINE.stroke_width(1))
        .label_style((FONT, TICK_SIZE))
        .axis_desc_style((FONT, DESC_SIZE))
        .draw()?;
    Ok(ctx)
}

/// Each event: a vertical dashed line over the whole y range and its label at
/// the top, staggered so that labels of nearby events do not overprint.
fn draw_events(
    root: &Area<'_>,
    ctx: &LineCtx<'_, '_>,
    events: &[(f64, &str)],
    (y_lo, y_hi): (f64, f64),
) -> DrawResult {
    for (i, &(x, label)) in events.iter().enumerate() {
        ctx.plotting_area().draw(&DashedPathElement::new(
            [(x, y_lo), (x, y_hi)],
            7,
            5,
            EVENT.stroke_width(2),
        ))?;
        let (px, py) = ctx.backend_coord(&(x, y_hi));
        let (tx, ty) = (px + 5, py + 4 + (i % 2) as i32 * EVENT_STAGGER_PX);
        // A translucent backing keeps the label readable over the lines.
        let w = text_width(label, LEGEND_SIZE).round() as i32;
        root.draw(&Rectangle::new(
            [(tx - 2, ty - 1), (tx + w + 2, ty + LEGEND_SIZE as i32)],
            WHITE.mix(0.85).filled(),
        ))?;
        root.draw(&Text::new(
            label.to_owned(),
            (tx, ty),
            text_style(LEGEND_SIZE, &EVENT, HPos::Left, VPos::Top),
        ))?;
    }
    Ok(())
}

/// One series: its line, its dots and its marks.
fn draw_series(
    root: &Area<'_>,
    ctx: &LineCtx<'_, '_>,
    s: &Series<'_>,
    color: RGBColor,
) -> DrawResult {
    let plot = ctx.plotting_area();
    let style = color.stroke_width(2);
    if s.points.len() >= 2 {
        match s.style {
            SeriesStyle::Step => plot.draw(&PathElement::new(step_vertices(s.points), style))?,
            SeriesStyle::Dashed => plot.draw(&DashedPathElement::new(
                s.points.iter().copied(),
                9,
                5,
                style,
            ))?,
            _ => plot.draw(&PathElement::new(s.points.to_vec(), style))?,
        }
    }
    let dots = match s.style {
        SeriesStyle::Step => s.points.len() == 1,
        _ => s.points.len() <= MAX_DOTS,
    };
    if dots {
        for &p in s.points {
            plot.draw(&Circle::new(p, 3, color.filled()))?;
        }
    }
    for m in s.marks {
        draw_tick(root, ctx.backend_coord(m), color)?;
    }
    Ok(())
}

/// The vertices of the right-continuous step function through `points`:
/// from each point horizontally to the next point's x, then vertically to
/// its y. A vertex equal to the one before it (two points at one x, or a
/// level that does not change) is left out.
fn step_vertices(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    fn push(out: &mut Vec<(f64, f64)>, p: (f64, f64)) {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    let mut out = Vec::with_capacity(2 * points.len());
    for &(x, y) in points {
        if let Some(&(_, prev_y)) = out.last() {
            push(&mut out, (x, prev_y));
        }
        push(&mut out, (x, y));
    }
    out
}

#[cfg(test)]
mod tests;
