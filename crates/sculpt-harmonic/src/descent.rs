//! The controller: climbing ψ from a start cell to the goal set, cell by cell
//! or as a smoothed continuous path.

use nalgebra::{Point2, Vector2};
use sculpt_grid::{Cell, Components, Grid};

use crate::{Field, HarmonicError};

/// A cell-to-cell controller path.
#[derive(Clone, Debug, PartialEq)]
pub struct GridPath {
    /// The cells visited, start first, the reached goal last. Consecutive
    /// cells are 8-neighbours; a diagonal step never cuts the corner of an
    /// obstacle (both orthogonal cells beside it are free).
    pub cells: Vec<Cell>,
    /// Euclidean length in cells: 1 per orthogonal step, √2 per diagonal one.
    pub length: f64,
}

/// A smoothed continuous path in the plane of the map.
///
/// Points are in cell units: `x` along the columns (to the right), `y` along
/// the rows (downwards), and cell `(row, col)` covers
/// `[col, col + 1) × [row, row + 1)`, so its centre is `(col + ½, row + ½)`.
/// Convert to metres with the map's `WorldFrame` from `sculpt-grid`.
#[derive(Clone, Debug, PartialEq)]
pub struct SmoothPath {
    /// The points, from the start cell's centre to the reached goal cell's
    /// centre.
    pub points: Vec<Point2<f64>>,
    /// Length of the polyline, in cells.
    pub length: f64,
}

/// Parameters of [`Field::smooth_path`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmoothParams {
    /// Step length in cells (> 0). Default 0.25.
    pub step: f64,
    /// Give up after this many times the cell path's length in steps. Default 4.
    pub budget_factor: f64,
}

impl Default for SmoothParams {
    fn default() -> Self {
        SmoothParams {
            step: 0.25,
            budget_factor: 4.0,
        }
    }
}

impl Field {
    /// Follows the field from `start` to the goal set: each step moves to the
    /// 8-neighbour with the steepest ascent of ψ (rise divided by the step's
    /// length, 1 or √2), never cutting a corner past an obstacle, and only
    /// ever to a strictly higher value, so the path cannot repeat a cell.
    ///
    /// Reachability is decided exactly from the connected components of the
    /// map before any value is read.
    ///
    /// # Errors
    /// [`HarmonicError::StartOutside`], [`HarmonicError::StartOnObstacle`],
    /// [`HarmonicError::Unreachable`] (another component);
    /// [`HarmonicError::Underflow`] when ψ is exactly 0 at a connected start
    /// (the field underflowed f64) and [`HarmonicError::Stalled`] when no
    /// neighbour is strictly higher (a numerically flat field). The
    /// controller never wanders: it stops and says why.
    pub fn descend(&self, start: Cell) -> Result<GridPath, HarmonicError> {
        check_start(&self.grid, self.components(), self.goals.cells(), start)?;
        if self.psi(start) == 0.0 {
            return Err(HarmonicError::Underflow { cell: start });
        }
        let psi = &self.psi;
        climb(&self.grid, self.goals.cells(), start, |i| psi[i])
    }

    /// One controller step from `cell`: `None` at a goal, else the cell
    /// that [`Field::descend`] would move to next. Simulators use it to
    /// resume the controller after a disturbance (a wheel slip).
    ///
    /// # Errors
    /// As [`Field::descend`].
    pub fn ascent_step(&self, cell: Cell) -> Result<Option<Cell>, HarmonicError> {
        check_start(&self.grid, self.components(), self.goals.cells(), cell)?;
        if self.goals.cells().binary_search(&cell).is_ok() {
            return Ok(None);
        }
        if self.psi(cell) == 0.0 {
            return Err(HarmonicError::Underflow { cell });
        }
        let psi = &self.psi;
        steepest_step(&self.grid, cell, &|i| psi[i]).map(|(n, _)| Some(n))
    }

    /// A smoothed path from `start` that follows the normalised gradient of
    /// the bilinear interpolation of ψ between cell centres (obstacles and the
    /// outside count 0), with fixed steps of `params.step` cells.
    ///
    /// It first runs [`Field::descend`] (so it reports the same reachability
    /// and underflow errors) and gives up with
    /// [`HarmonicError::SmoothPathFailed`] if it would enter an obstacle cell
    /// or has not arrived within `budget_factor` times the cell path's length.
    /// This is an approximation for robots moving in the plane; the cell path
    /// is the exact, guaranteed one.
    pub fn smooth_path(
        &self,
        start: Cell,
        params: SmoothParams,
    ) -> Result<SmoothPath, HarmonicError> {
        if !(params.step > 0.0 && params.step.is_finite()) {
            return Err(HarmonicError::InvalidParameter {
                name: "step",
                value: params.step,
                expected: "a finite number of cells > 0",
            });
        }
        if !(params.budget_factor >= 1.0 && params.budget_factor.is_finite()) {
            return Err(HarmonicError::InvalidParameter {
                name: "budget_factor",
                value: params.budget_factor,
                expected: "a finite number >= 1",
            });
        }
        let cell_path = self.descend(start)?;
        let centre = |c: Cell| Point2::new(c.col as f64 + 0.5, c.row as f64 + 0.5);
        let mut p = centre(start);
        let mut points = vec![p];
        let mut length = 0.0;
        let budget =
            ((cell_path.length + 2.0) * params.budget_factor / params.step).ceil() as usize;
        let is_goal = |c: Cell| self.goals.cells().binary_search(&c).is_ok();
        let mut here = start;
        for _ in 0..budget {
            if is_goal(here) {
                let end = centre(here);
                length += (end - p).norm();
                if end != p {
                    points.push(end);
                }
                return Ok(SmoothPath { points, length });
            }
            let g = self.bilinear_gradient(p);
            let norm = g.norm();
            if !(norm > 0.0 && norm.is_finite()) {
                return Err(HarmonicError::SmoothPathFailed {
                    reason: "found a flat gradient",
                    x: p.x,
                    y: p.y,
                });
            }
            let next = p + g * (params.step / norm);
            let cell = cell_at(next);
            match cell {
                Some(c) if self.grid.is_free(c) => {
                    here = c;
                }
                _ => {
                    return Err(HarmonicError::SmoothPathFailed {
                        reason: "would enter an obstacle",
                        x: next.x,
                        y: next.y,
                    });
                }
            }
            length += params.step;
            p = next;
            points.push(p);
        }
        Err(HarmonicError::SmoothPathFailed {
            reason: "ran out of steps",
            x: p.x,
            y: p.y,
        })
    }

    /// The gradient of the bilinear interpolation of ψ at `p`, with the four
    /// corner values scaled by their maximum (so tiny fields keep a
    /// well-defined direction; the magnitude is not meaningful).
    fn bilinear_gradient(&self, p: Point2<f64>) -> Vector2<f64> {
        let u = p.x - 0.5;
        let v = p.y - 0.5;
        let (c0, r0) = (u.floor(), v.floor());
        let (fx, fy) = (u - c0, v - r0);
        let at = |r: f64, c: f64| -> f64 {
            if r < 0.0 || c < 0.0 {
                return 0.0;
            }
            self.psi(Cell::new(r as usize, c as usize))
        };
        let mut q = [
            at(r0, c0),
            at(r0, c0 + 1.0),
            at(r0 + 1.0, c0),
            at(r0 + 1.0, c0 + 1.0),
        ];
        let m = q.iter().fold(0.0f64, |a, &b| a.max(b));
        if m > 0.0 {
            for x in &mut q {
                *x /= m;
            }
        }
        let [q00, q01, q10, q11] = q;
        let dx = (1.0 - fy) * (q01 - q00) + fy * (q11 - q10);
        let dy = (1.0 - fx) * (q10 - q00) + fx * (q11 - q01);
        Vector2::new(dx, dy)
    }
}

/// The cell containing the continuous point `p`, if its coordinates are
/// non-negative.
fn cell_at(p: Point2<f64>) -> Option<Cell> {
    (p.x >= 0.0 && p.y >= 0.0).then(|| Cell::new(p.y as usize, p.x as usize))
}

/// Checks that `start` is a free cell of `grid` connected to some goal.
pub(crate) fn check_start(
    grid: &Grid,
    components: &Components,
    goals: &[Cell],
    start: Cell,
) -> Result<(), HarmonicError> {
    if !grid.contains(start) {
        return Err(HarmonicError::StartOutside {
            cell: start,
            rows: grid.rows(),
            cols: grid.cols(),
        });
    }
    if !grid.is_free(start) {
        return Err(HarmonicError::StartOnObstacle { cell: start });
    }
    if !goals.iter().any(|&g| components.connected(start, g)) {
        return Err(HarmonicError::Unreachable { start });
    }
    Ok(())
}

/// Steepest ascent of `value` (per row-major cell index) from `start` to any
/// of `goals` (sorted). The caller has checked `start` ([`check_start`]).
/// Shared by the ψ controller and by the φ-form demonstration, which climbs
/// `−φ`.
pub(crate) fn climb(
    grid: &Grid,
    goals: &[Cell],
    start: Cell,
    value: impl Fn(usize) -> f64,
) -> Result<GridPath, HarmonicError> {
    let is_goal = |c: Cell| goals.binary_search(&c).is_ok();
    let mut cells = vec![start];
    let mut length = 0.0;
    let mut here = start;
    while !is_goal(here) {
        let (next, step) = steepest_step(grid, here, &value)?;
        cells.push(next);
        length += step;
        here = next;
    }
    Ok(GridPath { cells, length })
}

/// One step of steepest ascent of `value` from `here`: the legal move
/// ([`Grid::moves`]) to a strictly higher value with the largest rise per
/// unit length, ties to the earlier move. Returns the cell and the step's
/// length, or [`HarmonicError::Stalled`].
fn steepest_step(
    grid: &Grid,
    here: Cell,
    value: &impl Fn(usize) -> f64,
) -> Result<(Cell, f64), HarmonicError> {
    let cols = grid.cols();
    let v = value(here.row * cols + here.col);
    let mut best: Option<(f64, Cell, f64)> = None; // (slope, cell, step)
    for (n, diagonal) in grid.moves(here) {
        let vn = value(n.row * cols + n.col);
        if vn <= v {
            continue;
        }
        let step = if diagonal {
            std::f64::consts::SQRT_2
        } else {
            1.0
        };
        let slope = (vn - v) / step;
        if best.is_none_or(|(s, ..)| slope > s) {
            best = Some((slope, n, step));
        }
    }
    best.map(|(_, n, step)| (n, step))
        .ok_or(HarmonicError::Stalled { cell: here, psi: v })
}
