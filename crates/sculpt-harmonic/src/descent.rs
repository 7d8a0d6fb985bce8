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
    /// ever to a strictly higher value or onto a goal cell (ψ = 1) at least
    /// as high, so the path cannot repeat a cell. The goal rule matters
    /// where ψ is exactly 1 beside the goal set, for instance at a free cell
    /// whose four orthogonal neighbours are all goals. Where nothing is
    /// higher, the cell is on a plateau (equal values, which the discrete
    /// Laplace equation allows): the controller takes the fewest level moves
    /// to a cell from which it can climb again, or to a goal, so it still
    /// never repeats a cell.
    ///
    /// Reachability is decided exactly from the connected components of the
    /// map before any value is read.
    ///
    /// # Errors
    /// [`HarmonicError::StartOutside`], [`HarmonicError::StartOnObstacle`],
    /// [`HarmonicError::Unreachable`] (another component);
    /// [`HarmonicError::Underflow`] when ψ is exactly 0 at a connected start
    /// (the field underflowed f64) and [`HarmonicError::Stalled`] when no
    /// neighbour is strictly higher, none is a level goal and the plateau has
    /// no exit (rounding made a flat spot a local maximum). The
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
        let value = |i: usize| psi[i];
        match steepest_step(&self.grid, self.goals.cells(), cell, &value) {
            Ok((n, _)) => Ok(Some(n)),
            Err(stalled) => plateau_path(&self.grid, self.goals.cells(), cell, &value)
                .map(|p| Some(p[1]))
                .ok_or(stalled),
        }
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
        match steepest_step(grid, goals, here, &value) {
            Ok((next, step)) => {
                cells.push(next);
                length += step;
                here = next;
            }
            Err(stalled) => {
                let level = plateau_path(grid, goals, here, &value).ok_or(stalled)?;
                for w in level.windows(2) {
                    length += step_length(w[0], w[1]);
                }
                here = *level.last().expect("a path");
                cells.extend_from_slice(&level[1..]);
            }
        }
    }
    Ok(GridPath { cells, length })
}

fn step_length(a: Cell, b: Cell) -> f64 {
    if a.row != b.row && a.col != b.col {
        std::f64::consts::SQRT_2
    } else {
        1.0
    }
}

/// Where no neighbour is strictly higher and none is a level goal, the cell
/// lies on a plateau of the field: a connected set of cells of equal value.
/// The discrete Laplace equation allows them (a cell whose four neighbours
/// all hold its value, or a pocket enclosed by goals, where the clamped ψ
/// is 1), but in exact arithmetic every plateau below the goals' value has
/// a cell with a strictly higher neighbour, and one at their value holds a
/// goal. This is the fewest legal moves through level cells from `here` to
/// the first such exit — a goal or a cell with a strictly higher move —
/// breadth first, ties to the earlier move (`here` first, the exit last).
/// `None` when the plateau has no exit: rounding made a flat spot a local
/// maximum, and the controller stalls.
fn plateau_path(
    grid: &Grid,
    goals: &[Cell],
    here: Cell,
    value: &impl Fn(usize) -> f64,
) -> Option<Vec<Cell>> {
    let cols = grid.cols();
    let at = |c: Cell| value(c.row * cols + c.col);
    let v = at(here);
    let exit = |c: Cell| goals.binary_search(&c).is_ok() || grid.moves(c).any(|(n, _)| at(n) > v);
    let mut parent: std::collections::HashMap<Cell, Cell> = std::collections::HashMap::new();
    let mut queue = std::collections::VecDeque::from([here]);
    parent.insert(here, here);
    while let Some(c) = queue.pop_front() {
        for (n, _) in grid.moves(c) {
            if parent.contains_key(&n) || at(n) != v {
                continue;
            }
            parent.insert(n, c);
            if exit(n) {
                let mut path = vec![n];
                let mut step = n;
                while step != here {
                    step = parent[&step];
                    path.push(step);
                }
                path.reverse();
                return Some(path);
            }
            queue.push_back(n);
        }
    }
    None
}

/// One step of steepest ascent of `value` from `here`: the legal move
/// ([`Grid::moves`]) to a strictly higher value with the largest rise per
/// unit length, ties to the earlier move. Failing that, the first legal move
/// onto a goal (sorted `goals`) whose value is not lower: goals hold the
/// field's maximum, so beside them ψ may round to exactly their value and
/// the strict rule alone would stall one step short. Returns the cell and the
/// step's length, or [`HarmonicError::Stalled`].
fn steepest_step(
    grid: &Grid,
    goals: &[Cell],
    here: Cell,
    value: &impl Fn(usize) -> f64,
) -> Result<(Cell, f64), HarmonicError> {
    let cols = grid.cols();
    let v = value(here.row * cols + here.col);
    let mut best: Option<(f64, Cell, f64)> = None; // (slope, cell, step)
    let mut level_goal: Option<(Cell, f64)> = None;
    for (n, diagonal) in grid.moves(here) {
        let vn = value(n.row * cols + n.col);
        let step = if diagonal {
            std::f64::consts::SQRT_2
        } else {
            1.0
        };
        if vn <= v {
            if vn == v && level_goal.is_none() && goals.binary_search(&n).is_ok() {
                level_goal = Some((n, step));
            }
            continue;
        }
        let slope = (vn - v) / step;
        if best.is_none_or(|(s, ..)| slope > s) {
            best = Some((slope, n, step));
        }
    }
    best.map(|(_, n, step)| (n, step))
        .or(level_goal)
        .ok_or(HarmonicError::Stalled { cell: here, psi: v })
}

/// Exact checks of the controller's rules on hand-made fields: ψ is given
/// cell by cell (it need not be harmonic), so every expected cell, step and
/// point below is worked out by hand from the documented rules.
#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_1_SQRT_2, SQRT_2};
    use std::sync::{Arc, OnceLock};

    use nalgebra::{Point2, Vector2};
    use sculpt_grid::{Cell, Grid, Occupancy};

    use super::{cell_at, steepest_step};
    use crate::{Field, GoalSet, HarmonicError, SmoothParams};

    /// A grid from rows of `#` (obstacle) and `.` (free).
    fn grid(rows: &[&str]) -> Grid {
        Grid::from_fn(rows.len(), rows[0].len(), |c| {
            if rows[c.row].as_bytes()[c.col] == b'#' {
                Occupancy::Obstacle
            } else {
                Occupancy::Free
            }
        })
    }

    /// A field with the given ψ (row-major) and goals.
    fn field(rows: &[&str], goals: &[Cell], psi: &[f64]) -> Field {
        let g = grid(rows);
        assert_eq!(psi.len(), g.len());
        Field {
            goals: GoalSet::new(&g, goals).unwrap(),
            grid: Arc::new(g),
            components: Arc::new(OnceLock::new()),
            psi: psi.to_vec(),
        }
    }

    #[test]
    fn cell_at_floors_non_negative_points_and_rejects_negative_ones() {
        assert_eq!(cell_at(Point2::new(0.0, 0.0)), Some(Cell::new(0, 0)));
        assert_eq!(cell_at(Point2::new(2.75, 1.25)), Some(Cell::new(1, 2)));
        assert_eq!(cell_at(Point2::new(3.0, 4.5)), Some(Cell::new(4, 3)));
        assert_eq!(cell_at(Point2::new(-0.25, 1.5)), None);
        assert_eq!(cell_at(Point2::new(1.5, -0.25)), None);
        assert_eq!(cell_at(Point2::new(-0.1, -0.1)), None);
    }

    const FREE_3X4: [&str; 3] = ["....", "....", "...."];

    fn step_from(values: &[f64], here: Cell) -> Result<(Cell, f64), HarmonicError> {
        steepest_step(&grid(&FREE_3X4), &[], here, &|i| values[i])
    }

    #[test]
    fn steepest_step_divides_the_rise_by_the_step_length() {
        // From (1, 1) at 0.1: right (1, 2) rises 0.5 per cell, the diagonal
        // (0, 2) rises 0.65 over √2 ≈ 0.46 per cell: the orthogonal step wins.
        #[rustfmt::skip]
        let v = [
            0.0, 0.0,  0.75, 0.0,
            0.0, 0.1,  0.6,  0.0,
            0.0, 0.0,  0.0,  0.0,
        ];
        assert_eq!(
            step_from(&v, Cell::new(1, 1)).unwrap(),
            (Cell::new(1, 2), 1.0)
        );
        // From (1, 1) at 0.5: right rises 0.05, the diagonal 0.2 / √2 ≈ 0.14.
        #[rustfmt::skip]
        let v = [
            0.0, 0.0,  0.7,  0.0,
            0.0, 0.5,  0.55, 0.0,
            0.0, 0.0,  0.0,  0.0,
        ];
        assert_eq!(
            step_from(&v, Cell::new(1, 1)).unwrap(),
            (Cell::new(0, 2), SQRT_2)
        );
    }

    #[test]
    fn steepest_step_breaks_ties_towards_the_earlier_move() {
        // Up, left and down all rise 0.3: up is the first move.
        #[rustfmt::skip]
        let v = [
            0.0, 0.5, 0.0, 0.0,
            0.5, 0.2, 0.0, 0.0,
            0.0, 0.5, 0.0, 0.0,
        ];
        assert_eq!(
            step_from(&v, Cell::new(1, 1)).unwrap(),
            (Cell::new(0, 1), 1.0)
        );
    }

    #[test]
    fn steepest_step_moves_onto_a_level_goal_only_when_nothing_is_higher() {
        let level = |v: &[f64], goals: &[Cell], here: Cell| {
            steepest_step(&grid(&FREE_3X4), goals, here, &|i| v[i])
        };
        // (1, 1) at 1.0 beside goals (1, 0) and (1, 2) also at 1.0, and a
        // non-goal (0, 1) at 1.0: the first goal in move order, left (1, 0).
        #[rustfmt::skip]
        let v = [
            0.5, 1.0, 0.5, 0.0,
            1.0, 1.0, 1.0, 0.0,
            0.5, 0.5, 0.5, 0.0,
        ];
        let goals = [Cell::new(1, 0), Cell::new(1, 2)];
        assert_eq!(
            level(&v, &goals, Cell::new(1, 1)).unwrap(),
            (Cell::new(1, 0), 1.0)
        );
        // A level non-goal neighbour alone is no way out: it stalls.
        assert!(matches!(
            level(&v, &[], Cell::new(1, 1)),
            Err(HarmonicError::Stalled { .. })
        ));
        // A goal below the cell (the diagonal (0, 2) at 0.5) is no way out.
        assert!(matches!(
            level(&v, &[Cell::new(0, 2)], Cell::new(1, 1)),
            Err(HarmonicError::Stalled { cell, psi }) if cell == Cell::new(1, 1) && psi == 1.0
        ));
        // A level diagonal goal is taken, with a step of √2.
        #[rustfmt::skip]
        let v = [
            0.5, 0.5, 1.0, 0.0,
            0.5, 1.0, 0.5, 0.0,
            0.5, 0.5, 0.5, 0.0,
        ];
        assert_eq!(
            level(&v, &[Cell::new(0, 2)], Cell::new(1, 1)).unwrap(),
            (Cell::new(0, 2), SQRT_2)
        );
        // A strictly higher neighbour wins over an earlier level goal, and a
        // lower goal is never taken.
        #[rustfmt::skip]
        let v = [
            0.5, 0.5, 0.0, 0.0,
            0.4, 0.5, 0.6, 0.0,
            0.0, 0.0, 0.0, 0.0,
        ];
        let goals = [Cell::new(0, 1), Cell::new(1, 0)];
        assert_eq!(
            level(&v, &goals, Cell::new(1, 1)).unwrap(),
            (Cell::new(1, 2), 1.0)
        );
        #[rustfmt::skip]
        let v = [
            0.0, 0.4, 0.0, 0.0,
            0.0, 0.5, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0,
        ];
        assert!(level(&v, &[Cell::new(0, 1)], Cell::new(1, 1)).is_err());
    }

    #[test]
    fn descend_crosses_a_plateau_by_the_fewest_level_moves() {
        // (2, 0) at 0.3 has only level neighbours (0.3) and lower ones. The
        // plateau {(1,0), (1,1), (2,0), (2,1)} is searched breadth first:
        // up, (1, 0), comes first and is an exit (its diagonal (0, 1) is
        // 0.6). The climb goes on from there, to (0, 1) and the goal (0, 2).
        let f = field(
            &["...", "...", "..."],
            &[Cell::new(0, 2)],
            &[0.1, 0.6, 1.0, 0.3, 0.3, 0.2, 0.3, 0.3, 0.1],
        );
        let p = f.descend(Cell::new(2, 0)).unwrap();
        assert_eq!(
            p.cells,
            [
                Cell::new(2, 0),
                Cell::new(1, 0),
                Cell::new(0, 1),
                Cell::new(0, 2)
            ]
        );
        assert_eq!(p.length, 1.0 + SQRT_2 + 1.0);
        assert_eq!(
            f.ascent_step(Cell::new(2, 0)).unwrap(),
            Some(Cell::new(1, 0))
        );
        // Two level moves: (1, 0) is lower now, (1, 1) the only exit, reached
        // by the diagonal from (2, 0).
        let f = field(
            &["...", "...", "..."],
            &[Cell::new(0, 2)],
            &[0.1, 0.6, 1.0, 0.2, 0.3, 0.2, 0.3, 0.3, 0.1],
        );
        let p = f.descend(Cell::new(2, 0)).unwrap();
        assert_eq!(p.cells, [Cell::new(2, 0), Cell::new(1, 1), Cell::new(0, 2)]);
        assert_eq!(p.length, 2.0 * SQRT_2);
        // A plateau with no exit stalls where it started.
        #[rustfmt::skip]
        let flat = field(
            &FREE_3X4,
            &[Cell::new(0, 3)],
            &[
                0.1, 0.1, 0.1, 1.0,
                0.3, 0.3, 0.1, 0.5,
                0.3, 0.3, 0.1, 0.2,
            ],
        );
        assert!(matches!(
            flat.descend(Cell::new(2, 0)),
            Err(HarmonicError::Stalled { cell, .. }) if cell == Cell::new(2, 0)
        ));
    }

    #[test]
    fn steepest_step_stalls_with_the_value_where_it_stands() {
        // (1, 2) at 0.9, every neighbour lower; other cells hold values that
        // a misread of the index would find higher.
        #[rustfmt::skip]
        let v = [
            0.05, 0.1, 0.2, 0.3,
            0.15, 0.4, 0.9, 0.5,
            0.05, 0.7, 0.6, 0.8,
        ];
        match step_from(&v, Cell::new(1, 2)) {
            Err(HarmonicError::Stalled { cell, psi }) => {
                assert_eq!(cell, Cell::new(1, 2));
                assert_eq!(psi, 0.9);
            }
            other => panic!("expected a stall, got {other:?}"),
        }
        // From (2, 0) at 0.05: right (2, 1) rises 0.65, up 0.1, up-right
        // (1, 1) 0.35 / √2 ≈ 0.25.
        assert_eq!(
            step_from(&v, Cell::new(2, 0)).unwrap(),
            (Cell::new(2, 1), 1.0)
        );
        // From (0, 3) at 0.3: down (1, 3) rises 0.2, left (0, 2) falls,
        // down-left (1, 2) rises 0.6 / √2 ≈ 0.42.
        assert_eq!(
            step_from(&v, Cell::new(0, 3)).unwrap(),
            (Cell::new(1, 2), SQRT_2)
        );
    }

    /// ψ = 2^c / 32 in both rows of a 2×6 map, goals the last column: the
    /// bilinear gradient on row 0's centre line is exactly (½, 0) after
    /// scaling, so the smooth path runs straight along y = ½.
    fn doubling_corridor() -> Field {
        let mut psi = Vec::new();
        for _ in 0..2 {
            for c in 0..6 {
                psi.push(f64::from(1u32 << c) / 32.0);
            }
        }
        field(
            &["......", "......"],
            &[Cell::new(0, 5), Cell::new(1, 5)],
            &psi,
        )
    }

    #[test]
    fn descend_and_ascent_step_follow_the_corridor() {
        let f = doubling_corridor();
        let path = f.descend(Cell::new(1, 0)).unwrap();
        let row1: Vec<Cell> = (0..6).map(|c| Cell::new(1, c)).collect();
        assert_eq!(path.cells, row1);
        assert_eq!(path.length, 5.0);
        assert_eq!(
            f.ascent_step(Cell::new(1, 2)).unwrap(),
            Some(Cell::new(1, 3))
        );
        assert_eq!(
            f.ascent_step(Cell::new(0, 4)).unwrap(),
            Some(Cell::new(0, 5))
        );
        assert_eq!(f.ascent_step(Cell::new(1, 5)).unwrap(), None);
        // A diagonal then an orthogonal step: length 1 + √2.
        let f = field(
            &["...", "..."],
            &[Cell::new(1, 2)],
            &[0.1, 0.2, 0.7, 0.15, 0.5, 1.0],
        );
        let path = f.descend(Cell::new(0, 0)).unwrap();
        assert_eq!(
            path.cells,
            [Cell::new(0, 0), Cell::new(1, 1), Cell::new(1, 2)]
        );
        assert_eq!(path.length, SQRT_2 + 1.0);
        assert_eq!(
            f.ascent_step(Cell::new(0, 0)).unwrap(),
            Some(Cell::new(1, 1))
        );
    }

    fn straight_points(step: f64, to: f64) -> Vec<Point2<f64>> {
        let n = ((to - 0.5) / step) as usize;
        (0..=n)
            .map(|k| Point2::new(0.5 + k as f64 * step, 0.5))
            .collect()
    }

    #[test]
    fn smooth_path_runs_straight_in_exact_steps() {
        let f = doubling_corridor();
        // Quarter steps from x = 0.5 to 5.0 (18 steps), then the goal centre.
        let p = f
            .smooth_path(Cell::new(0, 0), SmoothParams::default())
            .unwrap();
        let mut expected = straight_points(0.25, 5.0);
        expected.push(Point2::new(5.5, 0.5));
        assert_eq!(p.points, expected);
        assert_eq!(p.length, 5.0);
        // Half steps, budget ⌈(5 + 2) · 1 / 0.5⌉ = 14: 9 steps and the check.
        let half = SmoothParams {
            step: 0.5,
            budget_factor: 1.0,
        };
        let p = f.smooth_path(Cell::new(0, 0), half).unwrap();
        let mut expected = straight_points(0.5, 5.0);
        expected.push(Point2::new(5.5, 0.5));
        assert_eq!(p.points, expected);
        assert_eq!(p.length, 5.0);
        // Whole steps land on the goal's centre, which is not repeated;
        // budget ⌈(5 + 2) · 2 / 1⌉ = 14 for 5 steps and the check.
        let whole = SmoothParams {
            step: 1.0,
            budget_factor: 2.0,
        };
        let p = f.smooth_path(Cell::new(0, 0), whole).unwrap();
        assert_eq!(p.points, straight_points(1.0, 5.5));
        assert_eq!(p.length, 5.0);
    }

    #[test]
    fn smooth_path_from_a_goal_is_its_centre() {
        let f = doubling_corridor();
        let p = f
            .smooth_path(Cell::new(1, 5), SmoothParams::default())
            .unwrap();
        assert_eq!(p.points, [Point2::new(5.5, 1.5)]);
        assert_eq!(p.length, 0.0);
        // The smallest accepted budget factor.
        let p = f
            .smooth_path(
                Cell::new(0, 5),
                SmoothParams {
                    step: 0.25,
                    budget_factor: 1.0,
                },
            )
            .unwrap();
        assert_eq!(p.points, [Point2::new(5.5, 0.5)]);
    }

    #[test]
    fn smooth_path_rejects_bad_parameters() {
        // From a goal, so that an accepted bad value could not loop.
        let f = doubling_corridor();
        let goal = Cell::new(0, 5);
        for step in [0.0, -0.25, f64::NAN, f64::INFINITY] {
            let params = SmoothParams {
                step,
                budget_factor: 4.0,
            };
            match f.smooth_path(goal, params) {
                Err(HarmonicError::InvalidParameter { name, .. }) => assert_eq!(name, "step"),
                other => panic!("step {step}: {other:?}"),
            }
        }
        for budget_factor in [0.5, 0.0, f64::NAN, f64::INFINITY] {
            let params = SmoothParams {
                step: 0.25,
                budget_factor,
            };
            match f.smooth_path(goal, params) {
                Err(HarmonicError::InvalidParameter { name, .. }) => {
                    assert_eq!(name, "budget_factor")
                }
                other => panic!("budget factor {budget_factor}: {other:?}"),
            }
        }
    }

    fn smooth_failure(f: &Field, start: Cell, step: f64) -> (&'static str, f64, f64) {
        let params = SmoothParams {
            step,
            budget_factor: 4.0,
        };
        match f.smooth_path(start, params) {
            Err(HarmonicError::SmoothPathFailed { reason, x, y }) => (reason, x, y),
            other => panic!("expected a smooth-path failure, got {other:?}"),
        }
    }

    #[test]
    fn smooth_path_stops_on_a_flat_gradient() {
        // At (½, ½) the quad is 0.5, 0.5 / 0.5, 1: both one-sided slopes are
        // zero. The cell path takes the diagonal.
        let f = field(&["..", ".."], &[Cell::new(1, 1)], &[0.5, 0.5, 0.5, 1.0]);
        assert_eq!(f.descend(Cell::new(0, 0)).unwrap().cells.len(), 2);
        assert_eq!(
            smooth_failure(&f, Cell::new(0, 0), 0.25),
            ("found a flat gradient", 0.5, 0.5)
        );
    }

    #[test]
    fn smooth_path_stops_before_an_obstacle_or_the_edge() {
        // Row 0 is wall; at (½, 3/2) the gradient is (½, −½): a whole step
        // goes up-right into the wall cell (0, 1).
        let f = field(&["##", ".."], &[Cell::new(1, 1)], &[0.0, 0.0, 0.5, 1.0]);
        let (reason, x, y) = smooth_failure(&f, Cell::new(1, 0), 1.0);
        assert_eq!(reason, "would enter an obstacle");
        assert!((x - (0.5 + FRAC_1_SQRT_2)).abs() < 1e-12, "x {x}");
        assert!((y - (1.5 - FRAC_1_SQRT_2)).abs() < 1e-12, "y {y}");
        // One row: the same step leaves the map through its top edge.
        let f = field(&[".."], &[Cell::new(0, 1)], &[0.5, 1.0]);
        let (reason, x, y) = smooth_failure(&f, Cell::new(0, 0), 1.0);
        assert_eq!(reason, "would enter an obstacle");
        assert!((x - (0.5 + FRAC_1_SQRT_2)).abs() < 1e-12, "x {x}");
        assert!((y - (0.5 - FRAC_1_SQRT_2)).abs() < 1e-12, "y {y}");
    }

    #[test]
    fn bilinear_gradient_scales_by_the_largest_corner() {
        #[rustfmt::skip]
        let f = field(&["...", "...", "..."], &[Cell::new(2, 2)], &[
            0.03,  0.25,   0.5,
            0.125, 0.0625, 0.125,
            0.25,  0.25,   0.5,
        ]);
        // Inside the quad of rows 1–2, columns 1–2 (fx = ¼, fy = ½); corners
        // scaled by 0.5 to 0.125, 0.25 / 0.5, 1.
        assert_eq!(
            f.bilinear_gradient(Point2::new(1.75, 2.0)),
            Vector2::new(0.3125, 0.46875)
        );
        // Above row 0 (fx = ½, fy = ¾): the row outside counts 0; corners
        // 0, 0 / 0.25, 0.5 scaled to 0, 0 / 0.5, 1.
        assert_eq!(
            f.bilinear_gradient(Point2::new(2.0, 0.25)),
            Vector2::new(0.375, 0.75)
        );
        // Left of column 0 (fx = ¾, fy = ½): corners 0, 0.125 / 0, 0.25
        // scaled to 0, 0.5 / 0, 1.
        assert_eq!(
            f.bilinear_gradient(Point2::new(0.25, 2.0)),
            Vector2::new(0.75, 0.375)
        );
        // Past the bottom-right centre (fx = fy = ¼): only (2, 2) is inside.
        assert_eq!(
            f.bilinear_gradient(Point2::new(2.75, 2.75)),
            Vector2::new(-0.75, -0.75)
        );
    }
}
