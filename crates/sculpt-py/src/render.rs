//! Drawing a world for Gymnasium's render modes: text (`"ansi"`) and an
//! RGB array (`"rgb_array"`), rasterised here from the occupancy grid.

use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyIndexError;
use pyo3::prelude::*;
use sculpt_grid::Cell;

use crate::scenario::Scenario;

fn check(s: &sculpt_scenario::Scenario, states: &[u32]) -> PyResult<()> {
    let n = s.world().via_point_count();
    match states.iter().find(|&&x| x as usize >= n) {
        Some(x) => Err(PyIndexError::new_err(format!(
            "state {x} out of range: the world has {n} via-points"
        ))),
        None => Ok(()),
    }
}

/// The map as text, at most `width` characters wide (cells are pooled:
/// `#` where any cell of a block is an obstacle), with `o` via-points, `*`
/// those of `route`, and `R` the robot at `at`; then a line naming where
/// the robot is and the route.
#[pyfunction]
#[pyo3(signature = (scenario, at, route, width = 64))]
pub(crate) fn render_ansi(
    scenario: &Scenario,
    at: u32,
    route: Vec<u32>,
    width: usize,
) -> PyResult<String> {
    let s = &scenario.inner;
    check(s, &route)?;
    check(s, &[at])?;
    let grid = s.world().grid();
    let scale = grid.cols().div_ceil(width.max(8));
    let (rows, cols) = (grid.rows().div_ceil(scale), grid.cols().div_ceil(scale));
    let mut chars = vec![vec![' '; cols]; rows];
    for (r, row) in chars.iter_mut().enumerate() {
        for (c, ch) in row.iter_mut().enumerate() {
            let blocked = (r * scale..((r + 1) * scale).min(grid.rows())).any(|y| {
                (c * scale..((c + 1) * scale).min(grid.cols()))
                    .any(|x| !grid.is_free(Cell::new(y, x)))
            });
            *ch = if blocked { '#' } else { '.' };
        }
    }
    let vias = s.world().via_points();
    let mut mark = |v: usize, ch: char| {
        let cell = vias[v].cell;
        chars[cell.row / scale][cell.col / scale] = ch;
    };
    for v in 0..vias.len() {
        mark(v, 'o');
    }
    for &v in &route {
        mark(v as usize, '*');
    }
    mark(at as usize, 'R');
    let mut out: String = chars
        .iter()
        .map(|r| r.iter().collect::<String>() + "\n")
        .collect();
    let names: Vec<&str> = route
        .iter()
        .map(|&v| vias[v as usize].name.as_str())
        .collect();
    out.push_str(&format!(
        "robot at {}; route: {}\n",
        vias[at as usize].name,
        if names.is_empty() {
            "-".to_string()
        } else {
            names.join(" → ")
        }
    ));
    Ok(out)
}

/// The map as an RGB image, `scale` pixels per cell (rows × cols × 3,
/// uint8): obstacles dark, free cells white, via-points blue, those of
/// `route` green, the robot red.
#[pyfunction]
#[pyo3(signature = (scenario, at, route, scale = 2))]
pub(crate) fn render_rgb<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    at: u32,
    route: Vec<u32>,
    scale: usize,
) -> PyResult<Bound<'py, numpy::PyArray3<u8>>> {
    let s = &scenario.inner;
    check(s, &route)?;
    check(s, &[at])?;
    let scale = scale.clamp(1, 16);
    let grid = s.world().grid();
    let (h, w) = (grid.rows() * scale, grid.cols() * scale);
    let mut px = vec![0u8; h * w * 3];
    let mut paint = |y: usize, x: usize, rgb: [u8; 3]| {
        if y < h && x < w {
            px[(y * w + x) * 3..(y * w + x) * 3 + 3].copy_from_slice(&rgb);
        }
    };
    for r in 0..grid.rows() {
        for c in 0..grid.cols() {
            let rgb = if grid.is_free(Cell::new(r, c)) {
                [255, 255, 255]
            } else {
                [60, 60, 60]
            };
            for dy in 0..scale {
                for dx in 0..scale {
                    paint(r * scale + dy, c * scale + dx, rgb);
                }
            }
        }
    }
    let vias = s.world().via_points();
    let mut dot = |v: usize, radius: usize, rgb: [u8; 3]| {
        let cell = vias[v].cell;
        let (cy, cx) = (cell.row * scale + scale / 2, cell.col * scale + scale / 2);
        for y in cy.saturating_sub(radius)..=cy + radius {
            for x in cx.saturating_sub(radius)..=cx + radius {
                paint(y, x, rgb);
            }
        }
    };
    for v in 0..vias.len() {
        dot(v, scale, [40, 90, 220]);
    }
    for &v in &route {
        dot(v as usize, scale, [30, 160, 60]);
    }
    dot(at as usize, 2 * scale, [220, 30, 30]);
    let flat = PyArray1::from_vec(py, px);
    flat.reshape([h, w, 3])
}
