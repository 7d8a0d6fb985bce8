//! Quartile charts: a median dot with a whisker from the first to the third
//! quartile per entry, grouped; quantiles not reached (censored) drawn as
//! arrows up past the top of the axis.

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use crate::PlotError;
use crate::axis::{TickedAxis, checked_range, short_number, tick_label};
use crate::canvas::{
    Area, CHART_PLOT_H, CHART_W, DESC_SIZE, DrawResult, FONT, GRID_LINE, INK, LEGEND_SIZE, PAD,
    SMALL_SIZE, TICK_SIZE, TITLE_H, X_AREA, Y_AREA, palette, render, text_style, text_width,
};
use crate::legend::{Key, LegendEntry, draw_legend, legend_height};
use crate::markers::draw_up_arrow;

/// One entry of a [`QuartileGroup`]: the median and quartiles of a sample,
/// e.g. the sweeps to the final path over seeds.
///
/// A `None` quantile was not reached within the budget (the sample is
/// censored there): the whisker runs on past the top of the axis as an arrow.
/// Only upper quantiles can be missing: `q1` `None` implies `median` `None`,
/// which implies `q3` `None`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuartileEntry<'a> {
    /// Legend label; entries with the same label share a colour across groups.
    pub label: &'a str,
    /// The median, drawn as a dot (`None`: not reached).
    pub median: Option<f64>,
    /// The first quartile, the bottom of the whisker (`None`: not reached).
    pub q1: Option<f64>,
    /// The third quartile, the top of the whisker (`None`: not reached).
    pub q3: Option<f64>,
    /// A short note above the entry, e.g. "6/10 not reached in 500 sweeps".
    pub note: Option<&'a str>,
}

/// Entries side by side under one name, e.g. "sweeps to final path" with
/// entries "no advice" and "advice".
#[derive(Clone, Copy, Debug)]
pub struct QuartileGroup<'a> {
    /// Name, written under the group.
    pub name: &'a str,
    /// The entries, left to right.
    pub entries: &'a [QuartileEntry<'a>],
}

/// Groups of median-and-quartile entries.
#[derive(Clone, Copy, Debug)]
pub struct QuartileChart<'a> {
    /// Title above the chart.
    pub title: &'a str,
    /// Description of the y axis.
    pub y_label: &'a str,
    /// The groups, left to right.
    pub groups: &'a [QuartileGroup<'a>],
}

/// Room above the plot for the arrows and notes of censored entries, in
/// pixels.
const CENSORED_BAND_H: u32 = 72;
/// Length of a "not reached" arrow above the top of the axis, in pixels.
const ARROW_PX: i32 = 30;
/// Vertical distance between staggered notes, in pixels.
const NOTE_STAGGER_PX: i32 = 18;
/// Radius of a median dot, in pixels.
const DOT_R: i32 = 5;
/// Share of a group's width holding its entries.
const GROUP_FILL: f64 = 0.8;

type QuartileCtx<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<TickedAxis, RangedCoordf64>>;

/// A quartile chart: per entry a dot at the median and a whisker from the
/// first to the third quartile, in the colour of its label (one legend entry
/// per label); a quantile not reached is an arrow up past the top of the
/// axis, with the entry's note above it. The y axis includes 0.
///
/// # Errors
/// [`PlotError::NonFiniteQuantile`] for a NaN or infinite quantile,
/// [`PlotError::QuantilesOutOfOrder`] unless `q1 <= median <= q3` with only
/// upper quantiles missing, [`PlotError::InvalidRange`] if the values are too
/// large to pad, [`PlotError::Render`] if drawing fails.
pub fn quartile_chart_svg(chart: &QuartileChart<'_>) -> Result<String, PlotError> {
    for group in chart.groups {
        for entry in group.entries {
            check_entry(group.name, entry)?;
        }
    }
    let y_range = checked_range("y", quartile_range(chart))?;
    let labels = distinct_labels(chart);
    let censored = chart.groups.iter().flat_map(|g| g.entries).any(is_censored);
    let legend = quartile_legend(&labels, censored);
    let band = if censored { CENSORED_BAND_H } else { 0 };
    let chart_h = CHART_PLOT_H + X_AREA + 2 * PAD;
    let height = TITLE_H + band + chart_h + legend_height(&legend, CHART_W);
    render("quartile chart", (CHART_W, height), chart.title, |root| {
        let area = root
            .margin(TITLE_H + band, 0, 0, 0)
            .shrink((0, 0), (CHART_W, chart_h));
        let ctx = quartile_axes(&area, chart, y_range)?;
        for (g, group) in chart.groups.iter().enumerate() {
            draw_group(root, &ctx, g, group, &labels)?;
        }
        draw_legend(root, &legend, TITLE_H + band + chart_h, CHART_W)
    })
}

fn check_entry(group: &str, e: &QuartileEntry<'_>) -> Result<(), PlotError> {
    for (quantile, q) in [("q1", e.q1), ("median", e.median), ("q3", e.q3)] {
        if let Some(value) = q.filter(|v| !v.is_finite()) {
            return Err(PlotError::NonFiniteQuantile {
                group: group.to_owned(),
                entry: e.label.to_owned(),
                quantile,
                value,
            });
        }
    }
    let in_order = |lower: Option<f64>, upper: Option<f64>| match (lower, upper) {
        (Some(a), Some(b)) => a <= b,
        (None, Some(_)) => false,
        (_, None) => true,
    };
    if in_order(e.q1, e.median) && in_order(e.median, e.q3) {
        Ok(())
    } else {
        Err(PlotError::QuantilesOutOfOrder {
            group: group.to_owned(),
            entry: e.label.to_owned(),
            q1: e.q1,
            median: e.median,
            q3: e.q3,
        })
    }
}

fn is_censored(e: &QuartileEntry<'_>) -> bool {
    e.q3.is_none()
}

/// The y range: 0 and every quantile reached, with room above for the
/// notes; `0..1` when nothing was reached.
fn quartile_range(chart: &QuartileChart<'_>) -> (f64, f64) {
    let values = chart
        .groups
        .iter()
        .flat_map(|g| g.entries)
        .flat_map(|e| [e.q1, e.median, e.q3])
        .flatten();
    let (lo, hi) = values.fold((0.0f64, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let hi = if hi <= lo { lo + 1.0 } else { hi };
    let span = hi - lo;
    let y_lo = if lo < 0.0 { lo - 0.05 * span } else { 0.0 };
    (y_lo, hi + 0.15 * span)
}

/// The entry labels in order of first appearance: label `i` has colour `i`.
fn distinct_labels<'a>(chart: &QuartileChart<'a>) -> Vec<&'a str> {
    let mut labels: Vec<&str> = Vec::new();
    for entry in chart.groups.iter().flat_map(|g| g.entries) {
        if !labels.contains(&entry.label) {
            labels.push(entry.label);
        }
    }
    labels
}

fn quartile_legend(labels: &[&str], censored: bool) -> Vec<LegendEntry> {
    let mut legend: Vec<LegendEntry> = labels
        .iter()
        .enumerate()
        .map(|(i, l)| LegendEntry::new(l, Key::Whisker(palette(i))))
        .collect();
    if censored {
        legend.push(LegendEntry::new("not reached (censored)", Key::UpArrow));
    }
    legend
}

/// The axes: group names under their centres, values up the y axis.
fn quartile_axes<'a, 'b>(
    area: &'a Area<'b>,
    chart: &QuartileChart<'_>,
    (y_lo, y_hi): (f64, f64),
) -> DrawResult<QuartileCtx<'a, 'b>> {
    let n = chart.groups.len();
    let x_hi = n.max(1) as f64;
    let mut ctx = ChartBuilder::on(area)
        .margin(PAD)
        .margin_right(2 * PAD)
        .x_label_area_size(X_AREA)
        .y_label_area_size(Y_AREA)
        .build_cartesian_2d(
            TickedAxis {
                range: 0.0..x_hi,
                ticks: (0..n).map(|g| g as f64 + 0.5).collect(),
            },
            y_lo..y_hi,
        )?;
    let tick = |v: &f64| tick_label(*v);
    let group_name = |x: &f64| {
        let g = x.floor().max(0.0) as usize;
        chart
            .groups
            .get(g)
            .map_or(String::new(), |g| g.name.to_owned())
    };
    ctx.configure_mesh()
        .disable_x_mesh()
        .x_label_formatter(&group_name)
        .y_label_formatter(&tick)
        .y_desc(chart.y_label)
        .y_labels(8)
        .max_light_lines(0)
        .bold_line_style(GRID_LINE.stroke_width(1))
        .x_label_style((FONT, LEGEND_SIZE))
        .y_label_style((FONT, TICK_SIZE))
        .axis_desc_style((FONT, DESC_SIZE))
        .draw()?;
    if y_lo < 0.0 {
        ctx.plotting_area().draw(&PathElement::new(
            [(0.0, 0.0), (x_hi, 0.0)],
            INK.stroke_width(1),
        ))?;
    }
    Ok(ctx)
}

/// Where an entry is drawn, in canvas pixels.
struct Slot {
    /// The entry's centre line.
    x: i32,
    /// Top of the axis.
    top: i32,
    /// Half-width of the whisker caps.
    cap: i32,
    /// Which row of notes (0 or 1) the note goes in.
    note_row: i32,
}

/// The entries of group `g`, evenly spaced over the middle of its width.
fn draw_group(
    root: &Area<'_>,
    ctx: &QuartileCtx<'_, '_>,
    g: usize,
    group: &QuartileGroup<'_>,
    labels: &[&str],
) -> DrawResult {
    let y_top = ctx.y_range().end;
    let slot_w = GROUP_FILL / group.entries.len().max(1) as f64;
    let slot_px = ctx.backend_coord(&(slot_w, y_top)).0 - ctx.backend_coord(&(0.0, y_top)).0;
    // Notes wider than their slot take turns in two rows.
    let wide = group
        .entries
        .iter()
        .filter_map(|e| e.note)
        .any(|n| text_width(n, SMALL_SIZE) > f64::from(slot_px));
    for (i, entry) in group.entries.iter().enumerate() {
        let mid = g as f64 + (1.0 - GROUP_FILL) / 2.0 + (i as f64 + 0.5) * slot_w;
        let (x, top) = ctx.backend_coord(&(mid, y_top));
        let slot = Slot {
            x,
            top,
            cap: (slot_px / 6).clamp(2, 8),
            note_row: if wide { (i % 2) as i32 } else { 0 },
        };
        let color = palette(labels.iter().position(|&l| l == entry.label).unwrap_or(0));
        draw_entry(
            root,
            |v| ctx.backend_coord(&(mid, v)).1,
            entry,
            &slot,
            color,
        )?;
    }
    Ok(())
}

/// One entry: whisker (and arrow when censored), median dot and value, note.
/// `y_px` maps a value to its pixel row.
fn draw_entry(
    root: &Area<'_>,
    y_px: impl Fn(f64) -> i32,
    e: &QuartileEntry<'_>,
    slot: &Slot,
    color: RGBColor,
) -> DrawResult {
    let x = slot.x;
    let whisker = color.stroke_width(2);
    let cap = |y: i32| PathElement::new([(x - slot.cap, y), (x + slot.cap, y)], whisker);
    let bottom = e.q1.map(&y_px);
    if let Some(b) = bottom {
        root.draw(&cap(b))?;
    }
    let note_y = match e.q3.map(&y_px) {
        Some(t) => {
            root.draw(&PathElement::new(
                [(x, bottom.unwrap_or(t)), (x, t)],
                whisker,
            ))?;
            root.draw(&cap(t))?;
            t - 6
        }
        None => {
            if let Some(b) = bottom {
                root.draw(&PathElement::new([(x, b), (x, slot.top)], whisker))?;
            }
            draw_up_arrow(root, x, slot.top, slot.top - ARROW_PX, color)?;
            slot.top - ARROW_PX - 4
        }
    };
    if let Some(m) = e.median {
        let p = (x, y_px(m));
        root.draw(&Circle::new(p, DOT_R + 1, WHITE.filled()))?;
        root.draw(&Circle::new(p, DOT_R, color.filled()))?;
        root.draw(&Text::new(
            short_number(m),
            (x + DOT_R + 4, p.1),
            text_style(SMALL_SIZE, &INK, HPos::Left, VPos::Center),
        ))?;
    }
    if let Some(note) = e.note {
        root.draw(&Text::new(
            note.to_owned(),
            (x, note_y - slot.note_row * NOTE_STAGGER_PX),
            text_style(SMALL_SIZE, &INK, HPos::Center, VPos::Bottom),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests;
