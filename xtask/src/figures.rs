//! The paper's figures as SVG documents: the world with its paths (Figures 2,
//! 3 and 4), line charts of the user reward and the Q-values of the advised
//! pairs sweep by sweep (Figures 5 and 6), and bar charts of the speed-up.
//!
//! Pure: every function takes plain data and returns the SVG text; nothing here
//! reads or writes files. The output is deterministic (same input, same
//! bytes). Text is emitted as SVG `<text>` elements and laid out with
//! plotters' built-in width estimate, so no font is needed to draw; the viewer
//! renders the text in its own `sans-serif`.
//!
//! Non-finite numbers in chart data are an error, not skipped: a NaN reward or
//! Q-value is a bug upstream that a figure should not hide.

use anyhow::{Context, ensure};
use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use sculpt_grid::{Cell, Grid};

/// The world: the grid, its maps, via points, start and target, the paths the
/// agent took and the advised pairs.
pub struct WorldFigure<'a> {
    /// Title above the map.
    pub title: &'a str,
    /// The global grid, `(row, col)` with row 0 at the top. Obstacles are drawn
    /// dark, free cells light.
    pub grid: &'a Grid,
    /// Rows of one map: a thin border is drawn every `map_rows` rows (0: none).
    pub map_rows: usize,
    /// Columns of one map: a thin border is drawn every `map_cols` columns
    /// (0: none).
    pub map_cols: usize,
    /// Via points, drawn as small dots with their names.
    pub via_points: &'a [(String, Cell)],
    /// The initial via point, drawn as a circle.
    pub start: Cell,
    /// The target, drawn as a cross.
    pub target: Cell,
    /// Paths through cell centres, each in its own colour and in the legend.
    pub paths: &'a [PathSeries<'a>],
    /// Advised pairs, drawn as arrows with their labels.
    pub marks: &'a [Mark<'a>],
}

/// A path drawn as a polyline through the centres of its cells. A path may
/// revisit cells (a loop).
pub struct PathSeries<'a> {
    /// Legend label, e.g. "(a) no advice".
    pub label: &'a str,
    /// The cells in order.
    pub cells: &'a [Cell],
    /// Draw dashed rather than solid.
    pub dashed: bool,
}

/// An advised state-action pair: an arrow from `from` to `to`, labelled near
/// its middle.
pub struct Mark<'a> {
    /// Label, e.g. "1".
    pub label: &'a str,
    /// The cell of the state.
    pub from: Cell,
    /// The cell the action leads to.
    pub to: Cell,
}

/// One line of a [`LineChart`].
pub struct Series<'a> {
    /// Legend label.
    pub label: &'a str,
    /// `(x, y)` points, drawn in the given order.
    pub points: &'a [(f64, f64)],
}

/// A line chart with vertical event markers (e.g. "advice 1" at a sweep).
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
}

/// One bar of a [`BarChart`]: a mean with an error bar of ± `sd`.
pub struct Bar<'a> {
    /// Legend label; bars with the same label share a colour across groups.
    pub label: &'a str,
    /// Height of the bar.
    pub mean: f64,
    /// Half-length of the error bar (≥ 0).
    pub sd: f64,
}

/// Groups of bars side by side, e.g. "sweeps to final path" with bars
/// "no advice" and "advice".
pub struct BarChart<'a> {
    /// Title above the chart.
    pub title: &'a str,
    /// Description of the y axis.
    pub y_label: &'a str,
    /// `(group name, bars)`, left to right.
    pub groups: &'a [(&'a str, &'a [Bar<'a>])],
}

// Style.

const FONT: &str = "sans-serif";
// Sizes as plotters takes them: the SVG font-size is the size / 1.24.
const TITLE_SIZE: f64 = 26.0;
const DESC_SIZE: f64 = 19.0;
const TICK_SIZE: f64 = 16.0;
const LEGEND_SIZE: f64 = 17.0;
const SMALL_SIZE: f64 = 14.0;
const MARK_SIZE: f64 = 18.0;

/// Colours of paths, lines and bars: the Okabe-Ito palette, which stays
/// distinguishable with colour-vision deficiencies, without its yellow.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0x00, 0x72, 0xB2), // blue
    RGBColor(0xD5, 0x5E, 0x00), // vermillion
    RGBColor(0x00, 0x9E, 0x73), // bluish green
    RGBColor(0xCC, 0x79, 0xA7), // reddish purple
    RGBColor(0xE6, 0x9F, 0x00), // orange
    RGBColor(0x56, 0xB4, 0xE9), // sky blue
    RGBColor(0x00, 0x00, 0x00), // black
];
const INK: RGBColor = RGBColor(0x1A, 0x1A, 0x1A);
const OBSTACLE: RGBColor = RGBColor(0x4A, 0x4A, 0x4A);
const FREE: RGBColor = RGBColor(0xF5, 0xF5, 0xF0);
const MAP_BORDER: RGBColor = RGBColor(0x9A, 0x9A, 0x9A);
const GRID_LINE: RGBColor = RGBColor(0xDD, 0xDD, 0xDD);
const EVENT: RGBColor = RGBColor(0x55, 0x55, 0x55);

// Layout, in pixels.

const TITLE_H: u32 = 46;
const PAD: u32 = 14;
const X_AREA: u32 = 52;
const Y_AREA: u32 = 76;
const LEGEND_ROW_H: u32 = 26;
const LEGEND_KEY_W: u32 = 32;
/// The longer side of the map, in pixels.
const MAP_SIDE: f64 = 680.0;
const MIN_WIDTH: u32 = 520;
const CHART_W: u32 = 860;
const CHART_PLOT_H: u32 = 520;
/// How far apart overlapping paths are drawn: this many cells, and at least
/// `PATH_GAP_PX` pixels.
const PATH_GAP: f64 = 0.4;
const PATH_GAP_PX: f64 = 4.0;
const MIN_ARROW_PX: f64 = 26.0;

fn text_style(size: f64, color: &RGBColor, h: HPos, v: VPos) -> TextStyle<'_> {
    TextStyle::from((FONT, size).into_font())
        .color(color)
        .pos(Pos::new(h, v))
}

fn bold_text_style(size: f64, color: &RGBColor, h: HPos, v: VPos) -> TextStyle<'_> {
    TextStyle::from((FONT, size, FontStyle::Bold).into_font())
        .color(color)
        .pos(Pos::new(h, v))
}

/// An `f64` axis with the given ticks. (plotters' `with_key_points` on an `f64`
/// range loses the value formatter, so its mesh cannot be configured.)
struct TickedAxis {
    range: Range<f64>,
    ticks: Vec<f64>,
}

impl Ranged for TickedAxis {
    // Labels always come from an explicit formatter.
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        RangedCoordf64::from(self.range.clone()).map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        // Ticks are bold points only: no light mesh lines.
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.range.clone()
    }
}

/// A generous estimate of the rendered width of `text` in pixels (plotters'
/// own estimate is `0.455 × size` per byte; proportional fonts average less).
fn text_width(text: &str, size: f64) -> f64 {
    text.chars().count() as f64 * size * 0.5
}

fn to_px(p: (f64, f64)) -> (i32, i32) {
    (p.0.round() as i32, p.1.round() as i32)
}

// Legend: a centred, wrapping row of keys and labels below a figure.

#[derive(Clone, Copy)]
enum Key {
    Line { color: RGBColor, dashed: bool },
    Swatch(RGBColor),
    Dot,
    Circle,
    Cross,
    Arrow,
}

struct LegendEntry {
    label: String,
    key: Key,
}

/// Entry positions `(x, row)` relative to the legend's left edge, and the
/// number of rows, for a legend `width` pixels wide.
fn legend_layout(entries: &[LegendEntry], width: u32) -> (Vec<(f64, u32)>, u32) {
    let avail = f64::from(width.saturating_sub(2 * PAD));
    let widths: Vec<f64> = entries
        .iter()
        .map(|e| f64::from(LEGEND_KEY_W) + 8.0 + text_width(&e.label, LEGEND_SIZE))
        .collect();
    const GAP: f64 = 24.0;
    // Assign rows greedily, then centre each row.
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

fn legend_height(entries: &[LegendEntry], width: u32) -> u32 {
    let (_, rows) = legend_layout(entries, width);
    if rows == 0 {
        0
    } else {
        rows * LEGEND_ROW_H + PAD
    }
}

fn draw_legend(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    entries: &[LegendEntry],
    top: u32,
    width: u32,
) -> anyhow::Result<()> {
    let (positions, _) = legend_layout(entries, width);
    for (entry, &(x, row)) in entries.iter().zip(&positions) {
        let y = f64::from(top + row * LEGEND_ROW_H) + f64::from(LEGEND_ROW_H) / 2.0;
        let (x0, x1, xm) = (
            x,
            x + f64::from(LEGEND_KEY_W),
            x + f64::from(LEGEND_KEY_W) / 2.0,
        );
        match entry.key {
            Key::Line { color, dashed } => {
                let line = [to_px((x0, y)), to_px((x1, y))];
                if dashed {
                    root.draw(&DashedPathElement::new(line, 7, 4, color.stroke_width(3)))?;
                } else {
                    root.draw(&PathElement::new(line, color.stroke_width(3)))?;
                }
            }
            Key::Swatch(color) => {
                root.draw(&Rectangle::new(
                    [to_px((x0 + 4.0, y - 7.0)), to_px((x1 - 4.0, y + 7.0))],
                    color.filled(),
                ))?;
            }
            Key::Dot => draw_via_dot(root, to_px((xm, y)))?,
            Key::Circle => draw_start(root, to_px((xm, y)), 7)?,
            Key::Cross => draw_target(root, to_px((xm, y)), 7)?,
            Key::Arrow => draw_arrow(root, (x0 + 2.0, y), (x1 - 2.0, y))?,
        }
        root.draw(&Text::new(
            entry.label.clone(),
            to_px((x1 + 8.0, y)),
            text_style(LEGEND_SIZE, &INK, HPos::Left, VPos::Center),
        ))?;
    }
    Ok(())
}

fn draw_title(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    title: &str,
    width: u32,
) -> anyhow::Result<()> {
    root.draw(&Text::new(
        title.to_owned(),
        (width as i32 / 2, TITLE_H as i32 / 2 + 4),
        text_style(TITLE_SIZE, &INK, HPos::Center, VPos::Center),
    ))?;
    Ok(())
}

// Markers, in pixel coordinates of the whole canvas.

fn draw_via_dot(root: &DrawingArea<SVGBackend<'_>, Shift>, p: (i32, i32)) -> anyhow::Result<()> {
    root.draw(&Circle::new(p, 4, WHITE.filled()))?;
    root.draw(&Circle::new(p, 3, INK.filled()))?;
    Ok(())
}

fn draw_start(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    p: (i32, i32),
    radius: i32,
) -> anyhow::Result<()> {
    root.draw(&Circle::new(p, radius, WHITE.stroke_width(6)))?;
    root.draw(&Circle::new(p, radius, INK.stroke_width(3)))?;
    Ok(())
}

fn draw_target(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    p: (i32, i32),
    half: i32,
) -> anyhow::Result<()> {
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
/// `MIN_ARROW_PX` long so that an action to a neighbouring cell still reads as
/// an arrow; a ring when `a` and `b` coincide.
/// How far apart (each from the centre line) a mark and its reverse are
/// drawn, in pixels.
const TWIN_OFFSET_PX: f64 = 7.0;

fn draw_arrow(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    a: (f64, f64),
    b: (f64, f64),
) -> anyhow::Result<()> {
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
    let head = 14.0;
    let half = 6.0;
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

/// A label in a white box with a dark border, centred at `p`.
fn draw_boxed_label(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    label: &str,
    p: (f64, f64),
) -> anyhow::Result<()> {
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

// The world.

/// Maximal horizontal runs of obstacles: `(row, first col, last col)`.
fn obstacle_runs(grid: &Grid) -> Vec<(usize, usize, usize)> {
    let mut runs = Vec::new();
    for row in 0..grid.rows() {
        let mut start = None;
        for col in 0..=grid.cols() {
            let blocked = col < grid.cols() && !grid.is_free(Cell::new(row, col));
            match (blocked, start) {
                (true, None) => start = Some(col),
                (false, Some(first)) => {
                    runs.push((row, first, col - 1));
                    start = None;
                }
                _ => {}
            }
        }
    }
    runs
}

/// A tick every `step` cells, with `step` in 1, 2, 5, 10, 20, 50, … so that
/// there are at most `max_ticks` ticks.
fn tick_step(n: usize, max_ticks: usize) -> usize {
    let mut scale = 1;
    loop {
        for m in [1, 2, 5] {
            let step = m * scale;
            if n.div_ceil(step) <= max_ticks {
                return step;
            }
        }
        scale *= 10;
    }
}

/// Pixel sizes of the world figure.
#[derive(Debug, PartialEq)]
struct WorldLayout {
    width: u32,
    height: u32,
    /// Plotting area, in pixels (one more than the mapped span, as plotters
    /// maps a range onto `0..=w-1`).
    plot_w: u32,
    plot_h: u32,
    /// Width and height of the area holding the map and its axes.
    chart_w: u32,
    chart_h: u32,
}

impl WorldLayout {
    fn new(rows: usize, cols: usize, legend: &[LegendEntry]) -> WorldLayout {
        let cell = MAP_SIDE / rows.max(cols) as f64;
        let plot_w = (cols as f64 * cell).round() as u32 + 1;
        let plot_h = (rows as f64 * cell).round() as u32 + 1;
        let chart_w = plot_w + Y_AREA + 2 * PAD;
        let chart_h = plot_h + X_AREA + 2 * PAD;
        let width = chart_w.max(MIN_WIDTH);
        let height = TITLE_H + chart_h + legend_height(legend, width);
        WorldLayout {
            width,
            height,
            plot_w,
            plot_h,
            chart_w,
            chart_h,
        }
    }
}

fn check_cell(grid: &Grid, cell: Cell, what: &str) -> anyhow::Result<()> {
    ensure!(
        grid.contains(cell),
        "{what} {cell} is outside the {}x{} grid",
        grid.rows(),
        grid.cols()
    );
    Ok(())
}

/// Offset of path `i` of `n`, in cells, centred on 0 and `gap` cells apart.
/// It is applied along the diagonal so that overlapping horizontal and
/// vertical segments both stay visible.
fn path_offset(i: usize, n: usize, gap: f64) -> f64 {
    (i as f64 - (n.max(1) - 1) as f64 / 2.0) * gap
}

/// The world: obstacles dark and free cells light, thin map borders, via
/// points, the start (circle) and target (cross), each path in its own colour
/// (slightly offset so that shared segments stay visible) and the advised
/// pairs as labelled arrows. Row 0 is at the top; cells are square.
///
/// # Errors
/// If a cell (start, target, via point, path cell or mark end) lies outside the
/// grid, or drawing fails.
pub fn world_svg(fig: &WorldFigure<'_>) -> anyhow::Result<String> {
    let grid = fig.grid;
    check_cell(grid, fig.start, "start")?;
    check_cell(grid, fig.target, "target")?;
    for (name, cell) in fig.via_points {
        check_cell(grid, *cell, &format!("via point {name:?}"))?;
    }
    for path in fig.paths {
        for &cell in path.cells {
            check_cell(grid, cell, &format!("a cell of path {:?}", path.label))?;
        }
    }
    for mark in fig.marks {
        check_cell(grid, mark.from, &format!("mark {:?}", mark.label))?;
        check_cell(grid, mark.to, &format!("mark {:?}", mark.label))?;
    }

    let mut legend: Vec<LegendEntry> = fig
        .paths
        .iter()
        .enumerate()
        .map(|(i, p)| LegendEntry {
            label: p.label.to_owned(),
            key: Key::Line {
                color: PALETTE[i % PALETTE.len()],
                dashed: p.dashed,
            },
        })
        .collect();
    legend.push(LegendEntry {
        label: "start".to_owned(),
        key: Key::Circle,
    });
    legend.push(LegendEntry {
        label: "target".to_owned(),
        key: Key::Cross,
    });
    if !fig.via_points.is_empty() {
        legend.push(LegendEntry {
            label: "via point".to_owned(),
            key: Key::Dot,
        });
    }
    if !fig.marks.is_empty() {
        legend.push(LegendEntry {
            label: "advised pair".to_owned(),
            key: Key::Arrow,
        });
    }

    let (rows, cols) = (grid.rows(), grid.cols());
    let layout = WorldLayout::new(rows, cols, &legend);
    let (rows_f, cols_f) = (rows as f64, cols as f64);
    // Data coordinates: x = col, y = rows - row, so row 0 is at the top; a
    // cell's centre is (col + 0.5, rows - row - 0.5).
    let centre = |c: Cell| (c.col as f64 + 0.5, rows_f - c.row as f64 - 0.5);

    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (layout.width, layout.height)).into_drawing_area();
        root.fill(&WHITE)?;
        draw_title(&root, fig.title, layout.width)?;
        let side = (layout.width - layout.chart_w) / 2;
        let chart_area = root.margin(TITLE_H, 0, side, 0);
        let chart_area = chart_area.shrink((0, 0), (layout.chart_w, layout.chart_h));

        let x_step = tick_step(cols, 10);
        let y_step = tick_step(rows, 10);
        let x_ticks: Vec<f64> = (0..cols).step_by(x_step).map(|c| c as f64 + 0.5).collect();
        let y_ticks: Vec<f64> = (0..rows)
            .step_by(y_step)
            .map(|r| rows_f - r as f64 - 0.5)
            .collect();
        let mut chart = ChartBuilder::on(&chart_area)
            .margin(PAD)
            .x_label_area_size(X_AREA)
            .y_label_area_size(Y_AREA)
            .build_cartesian_2d(
                TickedAxis {
                    range: 0.0..cols_f,
                    ticks: x_ticks,
                },
                TickedAxis {
                    range: 0.0..rows_f,
                    ticks: y_ticks,
                },
            )?;
        let col_label = |x: &f64| format!("{}", (x - 0.5).round() as i64);
        let row_label = |y: &f64| format!("{}", (rows_f - y - 0.5).round() as i64);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("column")
            .y_desc("row")
            .x_label_formatter(&col_label)
            .y_label_formatter(&row_label)
            .label_style((FONT, TICK_SIZE))
            .axis_desc_style((FONT, DESC_SIZE))
            .draw()?;

        let area = chart.plotting_area();
        area.draw(&Rectangle::new(
            [(0.0, 0.0), (cols_f, rows_f)],
            FREE.filled(),
        ))?;
        for (row, first, last) in obstacle_runs(grid) {
            let top = rows_f - row as f64;
            area.draw(&Rectangle::new(
                [(first as f64, top), ((last + 1) as f64, top - 1.0)],
                OBSTACLE.filled(),
            ))?;
        }
        if fig.map_cols > 0 {
            for col in (fig.map_cols..cols).step_by(fig.map_cols) {
                let x = col as f64;
                area.draw(&PathElement::new(
                    [(x, 0.0), (x, rows_f)],
                    MAP_BORDER.stroke_width(1),
                ))?;
            }
        }
        if fig.map_rows > 0 {
            for row in (fig.map_rows..rows).step_by(fig.map_rows) {
                let y = rows_f - row as f64;
                area.draw(&PathElement::new(
                    [(0.0, y), (cols_f, y)],
                    MAP_BORDER.stroke_width(1),
                ))?;
            }
        }
        area.draw(&Rectangle::new(
            [(0.0, 0.0), (cols_f, rows_f)],
            INK.stroke_width(1),
        ))?;

        // Pixels per cell (the same on both axes up to rounding).
        let cell_px = f64::from(layout.plot_w - 1) / cols_f;
        let px = |c: Cell| chart.backend_coord(&centre(c));

        let path_gap = PATH_GAP.max(PATH_GAP_PX / cell_px);
        for (i, path) in fig.paths.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            let offset = path_offset(i, fig.paths.len(), path_gap);
            let points: Vec<(f64, f64)> = path
                .cells
                .iter()
                .map(|&c| {
                    let (x, y) = centre(c);
                    (x + offset, y + offset)
                })
                .collect();
            match points.len() {
                0 => {}
                1 => {
                    area.draw(&Circle::new(points[0], 5, color.filled()))?;
                }
                _ if path.dashed => {
                    area.draw(&DashedPathElement::new(points, 9, 5, color.stroke_width(3)))?;
                }
                _ => {
                    area.draw(&PathElement::new(points, color.stroke_width(3)))?;
                }
            }
        }

        // Overlays in canvas pixels.
        let to_f = |p: (i32, i32)| (f64::from(p.0), f64::from(p.1));
        for mark in fig.marks {
            let (mut a, mut b) = (to_f(px(mark.from)), to_f(px(mark.to)));
            // Two marks on one segment in opposite directions (a pair and its
            // reverse): move each to its own left so both stay visible.
            let reversed = fig
                .marks
                .iter()
                .any(|m| m.from == mark.to && m.to == mark.from);
            let len = (b.0 - a.0).hypot(b.1 - a.1);
            if reversed && len >= 1.0 {
                let (nx, ny) = (
                    (b.1 - a.1) / len * TWIN_OFFSET_PX,
                    -(b.0 - a.0) / len * TWIN_OFFSET_PX,
                );
                a = (a.0 + nx, a.1 + ny);
                b = (b.0 + nx, b.1 + ny);
            }
            draw_arrow(&root, a, b)?;
        }
        for (name, cell) in fig.via_points {
            let p = px(*cell);
            draw_via_dot(&root, p)?;
            root.draw(&Text::new(
                name.clone(),
                (p.0 + 5, p.1 - 4),
                text_style(SMALL_SIZE, &INK, HPos::Left, VPos::Bottom),
            ))?;
        }
        let marker = (0.8 * cell_px).clamp(6.0, 14.0).round() as i32;
        draw_start(&root, px(fig.start), marker)?;
        draw_target(&root, px(fig.target), marker)?;
        for mark in fig.marks {
            let (a, b) = (to_f(px(mark.from)), to_f(px(mark.to)));
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let len = dx.hypot(dy);
            // Beside the middle of the arrow, on its left; above when it is a
            // point.
            let (nx, ny) = if len < 1.0 {
                (0.0, -1.0)
            } else {
                (dy / len, -dx / len)
            };
            let shift = 16.0;
            let mid = (
                (a.0 + b.0) / 2.0 + nx * shift,
                (a.1 + b.1) / 2.0 + ny * shift,
            );
            draw_boxed_label(&root, mark.label, mid)?;
        }

        draw_legend(&root, &legend, TITLE_H + layout.chart_h, layout.width)?;
        root.present().context("rendering the world figure")?;
    }
    Ok(svg)
}

// Charts.

/// `lo..hi` covering `values` with `margin` × the span on each side; a
/// degenerate span is widened so that the axis stays readable.
fn padded_range(values: impl Iterator<Item = f64>, margin: f64) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if lo > hi {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= f64::EPSILON * lo.abs().max(hi.abs()).max(1.0) {
        let pad = (lo.abs() * 0.1).max(0.5);
        return (lo - pad, hi + pad);
    }
    (lo - margin * span, hi + margin * span)
}

/// A line chart: each series a coloured line (with point markers when it has
/// few points), each event a vertical dashed line with its label, the legend
/// below. Ranges come from the data with a margin.
///
/// # Errors
/// If a point or an event has a non-finite coordinate, or drawing fails.
pub fn line_chart_svg(chart: &LineChart<'_>) -> anyhow::Result<String> {
    for s in chart.series {
        for (i, &(x, y)) in s.points.iter().enumerate() {
            ensure!(
                x.is_finite() && y.is_finite(),
                "point {i} of series {:?} is not finite: ({x}, {y})",
                s.label
            );
        }
    }
    for &(x, label) in chart.events {
        ensure!(x.is_finite(), "event {label:?} is at a non-finite x: {x}");
    }
    let all_points = || chart.series.iter().flat_map(|s| s.points.iter());
    let (x_lo, x_hi) = padded_range(
        all_points()
            .map(|p| p.0)
            .chain(chart.events.iter().map(|e| e.0)),
        0.02,
    );
    let (y_lo, y_hi) = padded_range(all_points().map(|p| p.1), 0.08);

    let legend: Vec<LegendEntry> = chart
        .series
        .iter()
        .enumerate()
        .map(|(i, s)| LegendEntry {
            label: s.label.to_owned(),
            key: Key::Line {
                color: PALETTE[i % PALETTE.len()],
                dashed: false,
            },
        })
        .collect();
    let width = CHART_W;
    let chart_h = CHART_PLOT_H + X_AREA + 2 * PAD;
    let height = TITLE_H + chart_h + legend_height(&legend, width);

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE)?;
        draw_title(&root, chart.title, width)?;
        let area = root
            .margin(TITLE_H, 0, 0, 0)
            .shrink((0, 0), (width, chart_h));
        let mut ctx = ChartBuilder::on(&area)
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

        for (i, &(x, label)) in chart.events.iter().enumerate() {
            ctx.plotting_area().draw(&DashedPathElement::new(
                [(x, y_lo), (x, y_hi)],
                7,
                5,
                EVENT.stroke_width(2),
            ))?;
            // Staggered so that labels of nearby events do not overprint.
            let (px, py) = ctx.backend_coord(&(x, y_hi));
            let (tx, ty) = (px + 5, py + 4 + (i % 2) as i32 * 22);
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
        for (i, s) in chart.series.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            if s.points.len() >= 2 {
                ctx.draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    color.stroke_width(2),
                ))?;
            }
            if s.points.len() <= 40 {
                ctx.draw_series(s.points.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
            }
        }

        draw_legend(&root, &legend, TITLE_H + chart_h, width)?;
        root.present().context("rendering the line chart")?;
    }
    Ok(svg)
}

/// `v` with three significant digits, without trailing zeros: 180, 12.5, 8,
/// 0.00123.
fn short_number(v: f64) -> String {
    if v == 0.0 {
        return "0".to_owned();
    }
    let decimals = (2 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
    trim_zeros(format!("{v:.decimals$}"))
}

/// An axis tick: `v` rounded to 6 decimals, without trailing zeros (plotters
/// prints 50 as "50.0").
fn tick_label(v: f64) -> String {
    trim_zeros(format!("{v:.6}"))
}

fn trim_zeros(mut s: String) -> String {
    if s.contains('.') {
        let kept = s.trim_end_matches('0').trim_end_matches('.').len();
        s.truncate(kept);
    }
    if s == "-0" { "0".to_owned() } else { s }
}

/// Grouped bars with ± sd error bars and "mean ± sd" above each bar. Bars with
/// the same label share a colour across groups and one legend entry. The y axis
/// includes 0.
///
/// # Errors
/// If a mean or sd is not finite or an sd is negative, or drawing fails.
pub fn bar_chart_svg(chart: &BarChart<'_>) -> anyhow::Result<String> {
    for &(group, bars) in chart.groups {
        for bar in bars {
            ensure!(
                bar.mean.is_finite() && bar.sd.is_finite() && bar.sd >= 0.0,
                "bar {:?} of group {group:?} needs a finite mean and a finite sd >= 0: {} ± {}",
                bar.label,
                bar.mean,
                bar.sd
            );
        }
    }
    // Colours by label, in order of first appearance.
    let mut labels: Vec<&str> = Vec::new();
    for &(_, bars) in chart.groups {
        for bar in bars {
            if !labels.contains(&bar.label) {
                labels.push(bar.label);
            }
        }
    }
    let color_of = |label: &str| {
        let i = labels.iter().position(|&l| l == label).unwrap_or(0);
        PALETTE[i % PALETTE.len()]
    };
    let legend: Vec<LegendEntry> = labels
        .iter()
        .map(|&l| LegendEntry {
            label: l.to_owned(),
            key: Key::Swatch(color_of(l)),
        })
        .collect();

    let ends = chart
        .groups
        .iter()
        .flat_map(|g| g.1.iter())
        .flat_map(|b| [b.mean - b.sd, b.mean + b.sd]);
    let (lo, hi) = ends.fold((0.0f64, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let hi = if hi <= lo { lo + 1.0 } else { hi };
    let span = hi - lo;
    let y_hi = hi + 0.15 * span;
    let y_lo = if lo < 0.0 { lo - 0.05 * span } else { 0.0 };
    let n = chart.groups.len();
    let x_hi = n.max(1) as f64;

    let width = CHART_W;
    let chart_h = CHART_PLOT_H + X_AREA + 2 * PAD;
    let height = TITLE_H + chart_h + legend_height(&legend, width);

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE)?;
        draw_title(&root, chart.title, width)?;
        let area = root
            .margin(TITLE_H, 0, 0, 0)
            .shrink((0, 0), (width, chart_h));
        let centres: Vec<f64> = (0..n).map(|g| g as f64 + 0.5).collect();
        let mut ctx = ChartBuilder::on(&area)
            .margin(PAD)
            .margin_right(2 * PAD)
            .x_label_area_size(X_AREA)
            .y_label_area_size(Y_AREA)
            .build_cartesian_2d(
                TickedAxis {
                    range: 0.0..x_hi,
                    ticks: centres,
                },
                y_lo..y_hi,
            )?;
        let tick = |v: &f64| tick_label(*v);
        let group_name = |x: &f64| {
            let g = x.floor() as usize;
            chart
                .groups
                .get(g)
                .map_or(String::new(), |g| g.0.to_owned())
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

        for (g, &(_, bars)) in chart.groups.iter().enumerate() {
            let slot = 0.8 / bars.len().max(1) as f64;
            for (i, bar) in bars.iter().enumerate() {
                let x0 = g as f64 + 0.1 + i as f64 * slot;
                let (left, right, mid) = (x0 + 0.1 * slot, x0 + 0.9 * slot, x0 + 0.5 * slot);
                let plot = ctx.plotting_area();
                plot.draw(&Rectangle::new(
                    [(left, 0.0), (right, bar.mean)],
                    color_of(bar.label).filled(),
                ))?;
                let (low, high) = (bar.mean - bar.sd, bar.mean + bar.sd);
                let cap = 0.15 * slot;
                let style = INK.stroke_width(2);
                plot.draw(&PathElement::new([(mid, low), (mid, high)], style))?;
                plot.draw(&PathElement::new(
                    [(mid - cap, low), (mid + cap, low)],
                    style,
                ))?;
                plot.draw(&PathElement::new(
                    [(mid - cap, high), (mid + cap, high)],
                    style,
                ))?;
                let (px, py) = ctx.backend_coord(&(mid, high.max(0.0)));
                root.draw(&Text::new(
                    format!("{} ± {}", short_number(bar.mean), short_number(bar.sd)),
                    (px, py - 6),
                    text_style(SMALL_SIZE, &INK, HPos::Center, VPos::Bottom),
                ))?;
            }
        }

        draw_legend(&root, &legend, TITLE_H + chart_h, width)?;
        root.present().context("rendering the bar chart")?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sculpt_grid::Occupancy;

    /// The contents of the `<text>` elements, unescaped.
    fn texts(svg: &str) -> Vec<String> {
        let mut out = Vec::new();
        let mut rest = svg;
        while let Some(start) = rest.find("<text") {
            let after = &rest[start..];
            let open_end = after.find('>').expect("an unclosed <text> tag");
            let body = &after[open_end + 1..];
            let close = body.find("</text>").expect("a <text> without </text>");
            out.push(
                body[..close]
                    .trim()
                    .replace("&lt;", "<")
                    .replace("&gt;", ">")
                    .replace("&quot;", "\"")
                    .replace("&apos;", "'")
                    .replace("&amp;", "&"),
            );
            rest = &body[close..];
        }
        out
    }

    fn assert_texts(svg: &str, expected: &[&str]) {
        assert!(
            svg.starts_with("<svg"),
            "not an SVG: {}",
            &svg[..svg.len().min(80)]
        );
        assert!(svg.trim_end().ends_with("</svg>"));
        let texts = texts(svg);
        for e in expected {
            assert!(texts.iter().any(|t| t == e), "no text {e:?} in {texts:?}");
        }
    }

    /// A 12×12 world of four 6×6 maps with a wall between the top two.
    fn small_grid() -> Grid {
        Grid::from_fn(12, 12, |c| {
            if c.col == 6 && c.row < 4 {
                Occupancy::Obstacle
            } else {
                Occupancy::Free
            }
        })
    }

    fn line(from: Cell, to: Cell) -> Vec<Cell> {
        let mut cells = vec![from];
        let mut c = from;
        while c != to {
            if c.col != to.col {
                c.col = if c.col < to.col { c.col + 1 } else { c.col - 1 };
            } else {
                c.row = if c.row < to.row { c.row + 1 } else { c.row - 1 };
            }
            cells.push(c);
        }
        cells
    }

    #[test]
    fn world_has_title_axes_legend_and_names() {
        let grid = small_grid();
        let via = vec![
            ("v1".to_owned(), Cell::new(1, 1)),
            ("v<2>&".to_owned(), Cell::new(10, 10)),
        ];
        let a = line(Cell::new(1, 1), Cell::new(10, 10));
        let b = [
            line(Cell::new(1, 1), Cell::new(8, 1)),
            line(Cell::new(8, 1), Cell::new(10, 10)),
        ]
        .concat();
        let paths = [
            PathSeries {
                label: "(a) no advice",
                cells: &a,
                dashed: false,
            },
            PathSeries {
                label: "(b) advice 1",
                cells: &b,
                dashed: true,
            },
        ];
        let marks = [Mark {
            label: "1",
            from: Cell::new(7, 1),
            to: Cell::new(8, 1),
        }];
        let fig = WorldFigure {
            title: "Figure 4: paths",
            grid: &grid,
            map_rows: 6,
            map_cols: 6,
            via_points: &via,
            start: Cell::new(1, 1),
            target: Cell::new(10, 10),
            paths: &paths,
            marks: &marks,
        };
        let svg = world_svg(&fig).unwrap();
        assert_texts(
            &svg,
            &[
                "Figure 4: paths",
                "column",
                "row",
                "(a) no advice",
                "(b) advice 1",
                "start",
                "target",
                "via point",
                "advised pair",
                "v1",
                "v<2>&",
                "1",
            ],
        );
        assert!(svg.contains("v&lt;2&gt;&amp;"), "names are escaped");
        assert_eq!(svg, world_svg(&fig).unwrap(), "deterministic");
    }

    #[test]
    fn world_row_zero_is_at_the_top() {
        let grid = Grid::new(10, 10);
        let fig = WorldFigure {
            title: "t",
            grid: &grid,
            map_rows: 0,
            map_cols: 0,
            via_points: &[
                ("top".to_owned(), Cell::new(0, 0)),
                ("bottom".to_owned(), Cell::new(9, 0)),
            ],
            start: Cell::new(0, 0),
            target: Cell::new(9, 9),
            paths: &[],
            marks: &[],
        };
        let svg = world_svg(&fig).unwrap();
        let y_of = |name: &str| -> i32 {
            let end = svg.find(&format!(">\n{name}\n</text>")).unwrap();
            let tag = &svg[svg[..end].rfind("<text").unwrap()..end];
            let y = tag.split(" y=\"").nth(1).unwrap();
            y[..y.find('"').unwrap()].parse().unwrap()
        };
        assert!(y_of("top") < y_of("bottom"));
    }

    #[test]
    fn world_edge_cases_do_not_panic() {
        let one = Grid::new(1, 1);
        let single = [Cell::new(0, 0)];
        let paths = [
            PathSeries {
                label: "empty",
                cells: &[],
                dashed: false,
            },
            PathSeries {
                label: "single",
                cells: &single,
                dashed: true,
            },
        ];
        let marks = [Mark {
            label: "self",
            from: Cell::new(0, 0),
            to: Cell::new(0, 0),
        }];
        let fig = WorldFigure {
            title: "1x1",
            grid: &one,
            map_rows: 50,
            map_cols: 50,
            via_points: &[],
            start: Cell::new(0, 0),
            target: Cell::new(0, 0),
            paths: &paths,
            marks: &marks,
        };
        let svg = world_svg(&fig).unwrap();
        assert_texts(&svg, &["1x1", "empty", "single", "self", "column", "row"]);

        let tall = Grid::new(100, 1);
        let fig = WorldFigure {
            title: "tall",
            grid: &tall,
            paths: &[],
            marks: &[],
            ..fig
        };
        assert_texts(&world_svg(&fig).unwrap(), &["tall"]);
    }

    #[test]
    fn world_draws_a_loop() {
        let grid = Grid::new(6, 6);
        let cells = [
            line(Cell::new(0, 0), Cell::new(3, 3)),
            line(Cell::new(3, 3), Cell::new(3, 1)),
            line(Cell::new(3, 1), Cell::new(2, 1)),
            line(Cell::new(2, 1), Cell::new(2, 3)),
            line(Cell::new(2, 3), Cell::new(3, 3)),
        ]
        .concat();
        let paths = [PathSeries {
            label: "loop",
            cells: &cells,
            dashed: false,
        }];
        let fig = WorldFigure {
            title: "Figure 3: a simple loop",
            grid: &grid,
            map_rows: 0,
            map_cols: 0,
            via_points: &[],
            start: Cell::new(0, 0),
            target: Cell::new(5, 5),
            paths: &paths,
            marks: &[],
        };
        let svg = world_svg(&fig).unwrap();
        assert_texts(&svg, &["Figure 3: a simple loop", "loop"]);
        // One polyline through every revisited centre.
        let polyline = svg
            .lines()
            .filter(|l| l.contains("<polyline"))
            .map(|l| l.matches(',').count())
            .max()
            .unwrap();
        assert!(
            polyline >= cells.len(),
            "{polyline} points for {} cells",
            cells.len()
        );
    }

    #[test]
    fn world_rejects_cells_outside_the_grid() {
        let grid = Grid::new(4, 4);
        let outside = [Cell::new(0, 0), Cell::new(4, 0)];
        let paths = [PathSeries {
            label: "bad",
            cells: &outside,
            dashed: false,
        }];
        let fig = WorldFigure {
            title: "t",
            grid: &grid,
            map_rows: 0,
            map_cols: 0,
            via_points: &[],
            start: Cell::new(0, 0),
            target: Cell::new(3, 3),
            paths: &paths,
            marks: &[],
        };
        let err = world_svg(&fig).unwrap_err().to_string();
        assert!(err.contains("(4, 0)"), "{err}");
        let fig = WorldFigure {
            paths: &[],
            target: Cell::new(0, 9),
            ..fig
        };
        assert!(world_svg(&fig).is_err());
    }

    #[test]
    fn obstacles_are_merged_into_horizontal_runs() {
        let grid = Grid::from_fn(3, 6, |c| match (c.row, c.col) {
            (0, _) => Occupancy::Obstacle,
            (1, 1 | 2 | 4) => Occupancy::Obstacle,
            _ => Occupancy::Free,
        });
        assert_eq!(obstacle_runs(&grid), vec![(0, 0, 5), (1, 1, 2), (1, 4, 4)]);

        // A 100×100 world with walls around its four maps stays small.
        let grid = Grid::from_fn(100, 100, |c| {
            let wall = |v: usize| v == 0 || v == 99 || v == 50;
            if wall(c.row) || (wall(c.col) && c.row % 50 != 25) {
                Occupancy::Obstacle
            } else {
                Occupancy::Free
            }
        });
        let runs = obstacle_runs(&grid).len();
        let fig = WorldFigure {
            title: "four maps",
            grid: &grid,
            map_rows: 50,
            map_cols: 50,
            via_points: &[],
            start: Cell::new(10, 10),
            target: Cell::new(90, 90),
            paths: &[],
            marks: &[],
        };
        let svg = world_svg(&fig).unwrap();
        let rects = svg.matches("<rect").count();
        assert!(rects <= runs + 10, "{rects} rects for {runs} runs");
        assert!(svg.len() < 100_000, "{} bytes", svg.len());
    }

    #[test]
    fn world_cells_are_square() {
        for (rows, cols) in [(100, 100), (50, 100), (100, 50), (7, 3), (1, 1)] {
            let l = WorldLayout::new(rows, cols, &[]);
            let sx = f64::from(l.plot_w - 1) / cols as f64;
            let sy = f64::from(l.plot_h - 1) / rows as f64;
            assert!(
                (sx - sy).abs() * (rows.max(cols) as f64) < 1.0,
                "{rows}x{cols}: {sx} {sy}"
            );
            assert!(l.width <= 900 && l.height <= 900, "{l:?}");
        }
    }

    #[test]
    fn paths_are_offset_symmetrically() {
        assert_eq!(path_offset(0, 1, 0.4), 0.0);
        assert_eq!(path_offset(0, 3, 0.4), -0.4);
        assert_eq!(path_offset(1, 3, 0.4), 0.0);
        assert_eq!(path_offset(2, 3, 0.4), 0.4);
        assert_eq!(path_offset(0, 2, 0.4), -0.2);
        assert_eq!(path_offset(1, 2, 0.4), 0.2);
    }

    #[test]
    fn numbers_are_short() {
        assert_eq!(short_number(180.0), "180");
        assert_eq!(short_number(12.5), "12.5");
        assert_eq!(short_number(8.0), "8");
        assert_eq!(short_number(0.0), "0");
        assert_eq!(short_number(4213.7), "4214");
        assert_eq!(short_number(0.001234), "0.00123");
        assert_eq!(short_number(-2.0), "-2");
        assert_eq!(tick_label(50.0), "50");
        assert_eq!(tick_label(0.30000000000000004), "0.3");
        assert_eq!(tick_label(-0.0000001), "0");
        assert_eq!(tick_label(-1.5), "-1.5");
    }

    #[test]
    fn tick_steps_are_round() {
        assert_eq!(tick_step(1, 10), 1);
        assert_eq!(tick_step(10, 10), 1);
        assert_eq!(tick_step(12, 10), 2);
        assert_eq!(tick_step(100, 10), 10);
        assert_eq!(tick_step(101, 10), 20);
    }

    #[test]
    fn line_chart_has_title_axes_legend_and_events() {
        let r: Vec<(f64, f64)> = (0..200)
            .map(|i| (i as f64, (i as f64 / 20.0).sin()))
            .collect();
        let q = [(120.0, 0.5), (150.0, 0.75)];
        let series = [
            Series {
                label: "r_v(s, a')",
                points: &r,
            },
            Series {
                label: "Q(s, a')",
                points: &q,
            },
        ];
        let chart = LineChart {
            title: "Figure 5: user reward",
            x_label: "sweep",
            y_label: "user reward",
            series: &series,
            events: &[(120.0, "advice 1"), (160.0, "advice 2")],
        };
        let svg = line_chart_svg(&chart).unwrap();
        assert_texts(
            &svg,
            &[
                "Figure 5: user reward",
                "sweep",
                "user reward",
                "r_v(s, a')",
                "Q(s, a')",
                "advice 1",
                "advice 2",
            ],
        );
        assert_eq!(svg, line_chart_svg(&chart).unwrap(), "deterministic");
    }

    #[test]
    fn line_chart_edge_cases() {
        let single = [(3.0, 2.0)];
        let flat = [(0.0, 1.0), (5.0, 1.0)];
        let series = [
            Series {
                label: "empty",
                points: &[],
            },
            Series {
                label: "single",
                points: &single,
            },
            Series {
                label: "flat",
                points: &flat,
            },
        ];
        let chart = LineChart {
            title: "edges",
            x_label: "x",
            y_label: "y",
            series: &series,
            events: &[],
        };
        assert_texts(
            &line_chart_svg(&chart).unwrap(),
            &["edges", "empty", "single", "flat"],
        );

        let nothing = LineChart {
            title: "nothing",
            x_label: "x",
            y_label: "y",
            series: &[],
            events: &[(1.0, "only an event")],
        };
        assert_texts(
            &line_chart_svg(&nothing).unwrap(),
            &["nothing", "only an event"],
        );
        let empty = LineChart {
            events: &[],
            ..nothing
        };
        assert_texts(&line_chart_svg(&empty).unwrap(), &["nothing", "x", "y"]);
    }

    #[test]
    fn line_chart_rejects_non_finite_data() {
        for bad in [(f64::NAN, 1.0), (1.0, f64::NAN), (1.0, f64::INFINITY)] {
            let points = [(0.0, 0.0), bad];
            let series = [Series {
                label: "bad",
                points: &points,
            }];
            let chart = LineChart {
                title: "t",
                x_label: "x",
                y_label: "y",
                series: &series,
                events: &[],
            };
            let err = line_chart_svg(&chart).unwrap_err().to_string();
            assert!(err.contains("\"bad\""), "{err}");
        }
        let chart = LineChart {
            title: "t",
            x_label: "x",
            y_label: "y",
            series: &[],
            events: &[(f64::NAN, "e")],
        };
        assert!(line_chart_svg(&chart).is_err());
    }

    #[test]
    fn padded_ranges() {
        assert_eq!(padded_range([].into_iter(), 0.1), (0.0, 1.0));
        assert_eq!(padded_range([2.0].into_iter(), 0.1), (1.5, 2.5));
        assert_eq!(padded_range([10.0, 10.0].into_iter(), 0.1), (9.0, 11.0));
        assert_eq!(padded_range([0.0, 10.0].into_iter(), 0.1), (-1.0, 11.0));
    }

    #[test]
    fn bar_chart_has_title_axis_legend_and_groups() {
        let sweeps = [
            Bar {
                label: "no advice",
                mean: 180.0,
                sd: 12.5,
            },
            Bar {
                label: "advice",
                mean: 120.0,
                sd: 8.0,
            },
        ];
        let executions = [
            Bar {
                label: "no advice",
                mean: 4200.0,
                sd: 300.0,
            },
            Bar {
                label: "advice",
                mean: 2900.0,
                sd: 250.0,
            },
        ];
        let groups: [(&str, &[Bar<'_>]); 2] = [
            ("sweeps to final path", &sweeps),
            ("controller executions (P learnt)", &executions),
        ];
        let chart = BarChart {
            title: "Speed-up from advice",
            y_label: "mean over seeds",
            groups: &groups,
        };
        let svg = bar_chart_svg(&chart).unwrap();
        assert_texts(
            &svg,
            &[
                "Speed-up from advice",
                "mean over seeds",
                "sweeps to final path",
                "controller executions (P learnt)",
                "no advice",
                "advice",
                "180 ± 12.5",
                "120 ± 8",
            ],
        );
        // One legend entry per label, not per bar.
        let texts = texts(&svg);
        assert_eq!(texts.iter().filter(|t| *t == "advice").count(), 1);
        assert_eq!(svg, bar_chart_svg(&chart).unwrap(), "deterministic");
    }

    #[test]
    fn bar_chart_edge_cases() {
        let zero = [Bar {
            label: "zero",
            mean: 0.0,
            sd: 0.0,
        }];
        let negative = [Bar {
            label: "negative",
            mean: -2.0,
            sd: 1.0,
        }];
        let groups: [(&str, &[Bar<'_>]); 3] = [("none", &[]), ("z", &zero), ("n", &negative)];
        let chart = BarChart {
            title: "edges",
            y_label: "y",
            groups: &groups,
        };
        assert_texts(
            &bar_chart_svg(&chart).unwrap(),
            &["edges", "y", "zero", "negative"],
        );
        let empty = BarChart {
            title: "empty",
            y_label: "y",
            groups: &[],
        };
        assert_texts(&bar_chart_svg(&empty).unwrap(), &["empty", "y"]);

        for (mean, sd) in [(f64::NAN, 1.0), (1.0, f64::NAN), (1.0, -1.0)] {
            let bars = [Bar {
                label: "bad",
                mean,
                sd,
            }];
            let groups: [(&str, &[Bar<'_>]); 1] = [("g", &bars)];
            let chart = BarChart {
                title: "t",
                y_label: "y",
                groups: &groups,
            };
            assert!(bar_chart_svg(&chart).is_err(), "{mean} ± {sd}");
        }
    }
}
