//! A harmonic field over one map, and the goal sets it is solved for.

use std::sync::{Arc, OnceLock};

use sculpt_grid::{Cell, Components, Grid};

use crate::HarmonicError;

/// A validated, sorted, duplicate-free set of goal cells on one map.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GoalSet {
    cells: Vec<Cell>,
}

impl GoalSet {
    /// Checks that `cells` is non-empty and that every cell is a free cell of
    /// `grid`. Duplicates are dropped; the set is kept sorted (row-major).
    pub fn new(grid: &Grid, cells: &[Cell]) -> Result<GoalSet, HarmonicError> {
        if cells.is_empty() {
            return Err(HarmonicError::NoGoal);
        }
        for &cell in cells {
            if !grid.contains(cell) {
                return Err(HarmonicError::GoalOutside {
                    cell,
                    rows: grid.rows(),
                    cols: grid.cols(),
                });
            }
            if !grid.is_free(cell) {
                return Err(HarmonicError::GoalOnObstacle { cell });
            }
        }
        let mut cells = cells.to_vec();
        cells.sort_unstable();
        cells.dedup();
        Ok(GoalSet { cells })
    }

    /// The goal cells, sorted row-major.
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }
}

/// The harmonic potential of one map for one goal set, stored as
/// ψ = 1 − φ.
///
/// ψ is 1 on the goal cells, 0 on obstacles (and, implicitly, on the cells
/// just outside the map), and discrete-harmonic on every other free cell:
/// `4 ψ(c) = Σ ψ(n)` over the four orthogonal neighbours `n` of `c`. It is
/// positive exactly on the free cells of the goals' connected components and
/// zero elsewhere. The controller climbs ψ, which is the same as descending
/// the classical potential φ = 1 − ψ; but ψ keeps its relative accuracy where
/// it is tiny, whereas φ = 1 − ψ rounds to exactly 1 as soon as ψ < 1.1e-16.
#[derive(Clone, Debug)]
pub struct Field {
    pub(crate) grid: Arc<Grid>,
    /// Labelled on first use (reachability), shared by every field of a
    /// solver.
    pub(crate) components: Arc<OnceLock<Components>>,
    pub(crate) goals: GoalSet,
    /// ψ per cell, row-major; 0 on obstacles.
    pub(crate) psi: Vec<f64>,
}

impl Field {
    /// The map the field was solved on.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The connected components of the map's free cells (computed once,
    /// on first use, for all fields of one solver).
    pub fn components(&self) -> &Components {
        self.components.get_or_init(|| self.grid.components())
    }

    /// The goal set.
    pub fn goals(&self) -> &GoalSet {
        &self.goals
    }

    /// ψ at `cell`; 0 for obstacles and for cells outside the map.
    #[inline]
    pub fn psi(&self, cell: Cell) -> f64 {
        self.grid.index(cell).map_or(0.0, |i| self.psi[i.get()])
    }

    /// The classical potential φ = 1 − ψ at `cell` (1 on obstacles and
    /// outside). Computed by subtraction, so it is exactly 1.0 wherever
    /// ψ < 2⁻⁵³ ≈ 1.1e-16: use it for display only, never to steer.
    #[inline]
    pub fn phi(&self, cell: Cell) -> f64 {
        1.0 - self.psi(cell)
    }

    /// ψ for every cell, row-major (obstacles 0).
    pub fn psi_values(&self) -> &[f64] {
        &self.psi
    }

    /// Whether the goal set can be reached from `cell` by some controller:
    /// `cell` is free and shares a 4-connected component with a goal. Exact:
    /// it reads the connected components, not the field values.
    pub fn is_reachable_from(&self, cell: Cell) -> bool {
        self.goals
            .cells
            .iter()
            .any(|&g| self.components().connected(cell, g))
    }

    /// The residuals of the discrete Laplace equation, summarised.
    ///
    /// For every free non-goal cell `c` the residual is
    /// `r(c) = 4 ψ(c) − Σ ψ(n)` (obstacles and outside cells count 0, goals 1).
    pub fn residual(&self) -> Residual {
        let (rows, cols) = (self.grid.rows(), self.grid.cols());
        let mut max_r = 0.0f64;
        let mut max_scale = 0.0f64;
        let mut max_rel = 0.0f64;
        let mut is_goal = vec![false; self.psi.len()];
        for &g in &self.goals.cells {
            is_goal[g.row * cols + g.col] = true;
        }
        let mask = self.grid.obstacle_mask();
        for r in 0..rows {
            for c in 0..cols {
                let i = r * cols + c;
                if mask[i] || is_goal[i] {
                    continue;
                }
                let mut sum = 0.0;
                if r > 0 {
                    sum += self.psi[i - cols];
                }
                if r + 1 < rows {
                    sum += self.psi[i + cols];
                }
                if c > 0 {
                    sum += self.psi[i - 1];
                }
                if c + 1 < cols {
                    sum += self.psi[i + 1];
                }
                let centre = 4.0 * self.psi[i];
                let res = (centre - sum).abs();
                let scale = centre.abs() + sum.abs();
                max_r = max_r.max(res);
                max_scale = max_scale.max(scale);
                if scale > 0.0 {
                    max_rel = max_rel.max(res / scale);
                }
            }
        }
        Residual {
            max_abs: max_r,
            relative: if max_scale > 0.0 {
                max_r / max_scale
            } else {
                0.0
            },
            componentwise: max_rel,
        }
    }
}

/// How well a [`Field`] satisfies the discrete Laplace equation (see
/// [`Field::residual`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residual {
    /// `max |r(c)|`.
    pub max_abs: f64,
    /// The normwise relative residual `max |r(c)| / max (4|ψ(c)| + Σ|ψ(n)|)`,
    /// i.e. `‖b − Aψ‖∞` relative to the size of the terms of `Aψ`. The direct
    /// solver reaches about 1e-16; SOR stops at its tolerance on this number.
    pub relative: f64,
    /// The componentwise relative residual `max |r(c)| / (4ψ(c) + Σψ(n))`,
    /// over cells where the denominator is positive. It is small only when
    /// even tiny values of ψ are accurate to working precision; the direct
    /// solver achieves this (its triangular solves add non-negative terms
    /// only), relaxation does not.
    pub componentwise: f64,
}
