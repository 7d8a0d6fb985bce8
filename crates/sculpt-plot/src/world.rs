//! The world figure: the grid, its maps, via points, start and target, paths
//! and advised pairs.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use sculpt_grid::{Cell, Grid};

use crate::PlotError;
use crate::axis::{TickedAxis, tick_step};
use crate::canvas::{
    Area, DESC_SIZE, DrawResult, FAINT_OPACITY, FONT, FREE, INK, MAP_BORDER, OBSTACLE, PAD,
    SMALL_SIZE, TICK_SIZE, TITLE_H, X_AREA, Y_AREA, palette, render, text_style, to_f,
};
use crate::legend::{Key, LegendEntry, draw_legend, legend_height, line_style};
use crate::markers::{draw_arrow, draw_boxed_label, draw_start, draw_target, draw_via_dot};

/// The world: the grid, its maps, via points, start and target, the paths the
/// agent took and the advised pairs.
#[derive(Clone, Copy, Debug)]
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
#[derive(Clone, Copy, Debug)]
pub struct PathSeries<'a> {
    /// Legend label, e.g. "(a) no advice".
    pub label: &'a str,
    /// The cells in order.
    pub cells: &'a [Cell],
    /// Draw dashed rather than solid.
    pub dashed: bool,
    /// Draw thin and light, under the other paths: a previous route, say.
    pub faint: bool,
}

/// An advised state-action pair: an arrow from `from` to `to`, labelled near
/// its middle.
#[derive(Clone, Copy, Debug)]
pub struct Mark<'a> {
    /// Label, e.g. "1".
    pub label: &'a str,
    /// The cell of the state.
    pub from: Cell,
    /// The cell the action leads to.
    pub to: Cell,
}

/// The longer side of the map, in pixels.
const MAP_SIDE: f64 = 680.0;
const MIN_WIDTH: u32 = 520;
/// How far apart overlapping paths are drawn: this many cells, and at least
/// `PATH_GAP_PX` pixels.
const PATH_GAP: f64 = 0.4;
const PATH_GAP_PX: f64 = 4.0;
/// How far apart (each from the centre line) a mark and its reverse are
/// drawn, in pixels.
const TWIN_OFFSET_PX: f64 = 7.0;
/// How far beside its arrow a mark's label is drawn, in pixels.
const LABEL_SHIFT_PX: f64 = 16.0;

/// The world chart: both axes count cells.
type WorldChart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<TickedAxis, TickedAxis>>;

/// The world: obstacles dark and free cells light, thin map borders, via
/// points, the start (circle) and target (cross), each path in its own colour
/// (slightly offset so that shared segments stay visible; faint paths thin,
/// light and underneath) and the advised pairs as labelled arrows. Row 0 is
/// at the top; cells are square.
///
/// # Errors
/// [`PlotError::CellOutsideGrid`] if a cell (start, target, via point, path
/// cell or mark end) lies outside the grid; [`PlotError::Render`] if drawing
/// fails.
pub fn world_svg(fig: &WorldFigure<'_>) -> Result<String, PlotError> {
    check_world(fig)?;
    let legend = world_legend(fig);
    let layout = WorldLayout::new(fig.grid.rows(), fig.grid.cols(), &legend);
    render(
        "world figure",
        (layout.width, layout.height),
        fig.title,
        |root| {
            let side = (layout.width - layout.chart_w) / 2;
            let area = root
                .margin(TITLE_H, 0, side, 0)
                .shrink((0, 0), (layout.chart_w, layout.chart_h));
            let chart = world_chart(&area, fig.grid)?;
            draw_world(root, &chart, fig)?;
            draw_legend(root, &legend, TITLE_H + layout.chart_h, layout.width)
        },
    )
}

fn check_cell(grid: &Grid, cell: Cell, what: impl FnOnce() -> String) -> Result<(), PlotError> {
    if grid.contains(cell) {
        Ok(())
    } else {
        Err(PlotError::CellOutsideGrid {
            what: what(),
            cell,
            rows: grid.rows(),
            cols: grid.cols(),
        })
    }
}

/// Every cell of the figure lies in its grid.
fn check_world(fig: &WorldFigure<'_>) -> Result<(), PlotError> {
    let grid = fig.grid;
    check_cell(grid, fig.start, || "the start".to_owned())?;
    check_cell(grid, fig.target, || "the target".to_owned())?;
    for (name, cell) in fig.via_points {
        check_cell(grid, *cell, || format!("via point {name:?}"))?;
    }
    for path in fig.paths {
        for (i, &cell) in path.cells.iter().enumerate() {
            check_cell(grid, cell, || format!("cell {i} of path {:?}", path.label))?;
        }
    }
    for mark in fig.marks {
        check_cell(grid, mark.from, || {
            format!("the state of mark {:?}", mark.label)
        })?;
        check_cell(grid, mark.to, || {
            format!("the action's cell of mark {:?}", mark.label)
        })?;
    }
    Ok(())
}

fn world_legend(fig: &WorldFigure<'_>) -> Vec<LegendEntry> {
    let mut legend: Vec<LegendEntry> = fig
        .paths
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let key = Key::Line {
                color: palette(i),
                dashed: p.dashed,
                faint: p.faint,
            };
            LegendEntry::new(p.label, key)
        })
        .collect();
    legend.push(LegendEntry::new("start", Key::Circle));
    legend.push(LegendEntry::new("target", Key::Cross));
    if !fig.via_points.is_empty() {
        legend.push(LegendEntry::new("via point", Key::Dot));
    }
    if !fig.marks.is_empty() {
        legend.push(LegendEntry::new("advised pair", Key::Arrow));
    }
    legend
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
        let cell = MAP_SIDE / rows.max(cols).max(1) as f64;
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

/// Data coordinates of the centre of `cell`: x = col, y = rows - row, so that
/// row 0 is at the top.
fn centre(rows: usize, cell: Cell) -> (f64, f64) {
    (cell.col as f64 + 0.5, rows as f64 - cell.row as f64 - 0.5)
}

/// The axes of the world: columns along x, rows down y, ticks at round cell
/// numbers.
fn world_chart<'a, 'b>(area: &'a Area<'b>, grid: &Grid) -> DrawResult<WorldChart<'a, 'b>> {
    let (rows, cols) = (grid.rows(), grid.cols());
    let (rows_f, cols_f) = (rows as f64, cols as f64);
    let x_ticks = (0..cols).step_by(tick_step(cols, 10));
    let y_ticks = (0..rows).step_by(tick_step(rows, 10));
    let mut chart = ChartBuilder::on(area)
        .margin(PAD)
        .x_label_area_size(X_AREA)
        .y_label_area_size(Y_AREA)
        .build_cartesian_2d(
            TickedAxis {
                range: 0.0..cols_f,
                ticks: x_ticks.map(|c| c as f64 + 0.5).collect(),
            },
            TickedAxis {
                range: 0.0..rows_f,
                ticks: y_ticks.map(|r| rows_f - r as f64 - 0.5).collect(),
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
    Ok(chart)
}

/// Everything inside and over the map.
fn draw_world(root: &Area<'_>, chart: &WorldChart<'_, '_>, fig: &WorldFigure<'_>) -> DrawResult {
    let rows = fig.grid.rows();
    draw_cells(chart, fig)?;
    // Pixels per cell (the same on both axes up to rounding; at least 1 so
    // that the gap between paths stays finite).
    let (x0, _) = chart.backend_coord(&(0.0, 0.0));
    let (x1, _) = chart.backend_coord(&(fig.grid.cols() as f64, 0.0));
    let cell_px = (f64::from(x1 - x0) / fig.grid.cols() as f64).max(1.0);
    draw_paths(chart, fig, PATH_GAP.max(PATH_GAP_PX / cell_px))?;

    let px = |c: Cell| to_f(chart.backend_coord(&centre(rows, c)));
    draw_mark_arrows(root, fig.marks, &px)?;
    for (name, cell) in fig.via_points {
        let p = chart.backend_coord(&centre(rows, *cell));
        draw_via_dot(root, p)?;
        root.draw(&Text::new(
            name.clone(),
            (p.0 + 5, p.1 - 4),
            text_style(SMALL_SIZE, &INK, HPos::Left, VPos::Bottom),
        ))?;
    }
    let marker = (0.8 * cell_px).clamp(6.0, 14.0).round() as i32;
    draw_start(root, chart.backend_coord(&centre(rows, fig.start)), marker)?;
    draw_target(root, chart.backend_coord(&centre(rows, fig.target)), marker)?;
    draw_mark_labels(root, fig.marks, &px)
}

/// Free cells, obstacles (one rectangle per horizontal run), map borders and
/// the frame.
fn draw_cells(chart: &WorldChart<'_, '_>, fig: &WorldFigure<'_>) -> DrawResult {
    let area = chart.plotting_area();
    let (rows, cols) = (fig.grid.rows(), fig.grid.cols());
    let (rows_f, cols_f) = (rows as f64, cols as f64);
    area.draw(&Rectangle::new(
        [(0.0, 0.0), (cols_f, rows_f)],
        FREE.filled(),
    ))?;
    for (row, first, last) in obstacle_runs(fig.grid) {
        let top = rows_f - row as f64;
        area.draw(&Rectangle::new(
            [(first as f64, top), ((last + 1) as f64, top - 1.0)],
            OBSTACLE.filled(),
        ))?;
    }
    let border = MAP_BORDER.stroke_width(1);
    for col in borders(cols, fig.map_cols) {
        let x = col as f64;
        area.draw(&PathElement::new([(x, 0.0), (x, rows_f)], border))?;
    }
    for row in borders(rows, fig.map_rows) {
        let y = rows_f - row as f64;
        area.draw(&PathElement::new([(0.0, y), (cols_f, y)], border))?;
    }
    area.draw(&Rectangle::new(
        [(0.0, 0.0), (cols_f, rows_f)],
        INK.stroke_width(1),
    ))?;
    Ok(())
}

/// The inner map borders along an axis of `n` cells with maps `size` cells
/// long (none when `size` is 0).
fn borders(n: usize, size: usize) -> impl Iterator<Item = usize> {
    let step = size.max(1);
    (step..n).step_by(step).filter(move |_| size > 0)
}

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

/// Offset of path `i` of `n`, in cells, centred on 0 and `gap` cells apart.
/// It is applied along the diagonal so that overlapping horizontal and
/// vertical segments both stay visible.
fn path_offset(i: usize, n: usize, gap: f64) -> f64 {
    (i as f64 - (n.max(1) - 1) as f64 / 2.0) * gap
}

/// The paths, faint ones first (underneath), each offset by its index.
fn draw_paths(chart: &WorldChart<'_, '_>, fig: &WorldFigure<'_>, gap: f64) -> DrawResult {
    let rows = fig.grid.rows();
    let n = fig.paths.len();
    let order = fig.paths.iter().enumerate().filter(|(_, p)| p.faint);
    let order = order.chain(fig.paths.iter().enumerate().filter(|(_, p)| !p.faint));
    for (i, path) in order {
        let offset = path_offset(i, n, gap);
        let points: Vec<(f64, f64)> = path
            .cells
            .iter()
            .map(|&c| {
                let (x, y) = centre(rows, c);
                (x + offset, y + offset)
            })
            .collect();
        draw_path(chart, path, &points, palette(i))?;
    }
    Ok(())
}

fn draw_path(
    chart: &WorldChart<'_, '_>,
    path: &PathSeries<'_>,
    points: &[(f64, f64)],
    color: RGBColor,
) -> DrawResult {
    let area = chart.plotting_area();
    let style = line_style(color, path.faint, 3);
    match points {
        [] => {}
        [p] => {
            let dot = if path.faint {
                color.mix(FAINT_OPACITY).filled()
            } else {
                color.filled()
            };
            area.draw(&Circle::new(*p, 5, dot))?;
        }
        _ if path.dashed => {
            area.draw(&DashedPathElement::new(points.iter().copied(), 9, 5, style))?;
        }
        _ => {
            area.draw(&PathElement::new(points.to_vec(), style))?;
        }
    }
    Ok(())
}

/// The arrows of the advised pairs, in canvas pixels. A pair and its reverse
/// on one segment are each moved to their own left so that both stay visible.
fn draw_mark_arrows(
    root: &Area<'_>,
    marks: &[Mark<'_>],
    px: &impl Fn(Cell) -> (f64, f64),
) -> DrawResult {
    for mark in marks {
        let (mut a, mut b) = (px(mark.from), px(mark.to));
        let reversed = marks.iter().any(|m| m.from == mark.to && m.to == mark.from);
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        if reversed && len >= 1.0 {
            let (nx, ny) = (
                (b.1 - a.1) / len * TWIN_OFFSET_PX,
                -(b.0 - a.0) / len * TWIN_OFFSET_PX,
            );
            a = (a.0 + nx, a.1 + ny);
            b = (b.0 + nx, b.1 + ny);
        }
        draw_arrow(root, a, b)?;
    }
    Ok(())
}

/// The labels of the advised pairs: beside the middle of each arrow, on its
/// left; above when the arrow is a point.
fn draw_mark_labels(
    root: &Area<'_>,
    marks: &[Mark<'_>],
    px: &impl Fn(Cell) -> (f64, f64),
) -> DrawResult {
    for mark in marks {
        let (a, b) = (px(mark.from), px(mark.to));
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = dx.hypot(dy);
        let (nx, ny) = if len < 1.0 {
            (0.0, -1.0)
        } else {
            (dy / len, -dx / len)
        };
        let mid = (
            (a.0 + b.0) / 2.0 + nx * LABEL_SHIFT_PX,
            (a.1 + b.1) / 2.0 + ny * LABEL_SHIFT_PX,
        );
        draw_boxed_label(root, mark.label, mid)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests;
