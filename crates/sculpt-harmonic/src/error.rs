//! The crate's one error type.

use sculpt_grid::Cell;

/// Why a harmonic field or a controller path could not be produced.
#[derive(Clone, Debug, thiserror::Error)]
#[non_exhaustive]
pub enum HarmonicError {
    /// The goal set is empty.
    #[error("the goal set is empty: give at least one goal cell")]
    NoGoal,
    /// A goal cell lies outside the map.
    #[error("goal {cell} lies outside the {rows}×{cols} map")]
    GoalOutside {
        /// The offending goal.
        cell: Cell,
        /// Map rows.
        rows: usize,
        /// Map columns.
        cols: usize,
    },
    /// A goal cell is an obstacle.
    #[error("goal {cell} is an obstacle: goals must be free cells")]
    GoalOnObstacle {
        /// The offending goal.
        cell: Cell,
    },
    /// A start cell lies outside the map.
    #[error("start {cell} lies outside the {rows}×{cols} map")]
    StartOutside {
        /// The offending start.
        cell: Cell,
        /// Map rows.
        rows: usize,
        /// Map columns.
        cols: usize,
    },
    /// A start cell is an obstacle.
    #[error("start {cell} is an obstacle: the robot must start on a free cell")]
    StartOnObstacle {
        /// The offending start.
        cell: Cell,
    },
    /// The start lies in another 4-connected component of the free cells than
    /// every goal: no controller can reach the goal. Decided exactly from the
    /// components, never from the field's values.
    #[error(
        "goal unreachable from {start}: it lies in another connected component of the free cells"
    )]
    Unreachable {
        /// The start cell.
        start: Cell,
    },
    /// The start is connected to a goal but the field is exactly zero there:
    /// the potential underflowed f64 (a corridor some hundreds of cells
    /// long), or, for an SOR field, relaxation left a value this tiny at 0.
    #[error(
        "the harmonic field is 0 at {cell} although the goal is connected: it underflowed f64 \
         (the corridor to the goal is too long for one field: split the map or add a via-point), \
         or an iterative solve did not resolve values this small (use the direct solver)"
    )]
    Underflow {
        /// Where the field is zero.
        cell: Cell,
    },
    /// The descent reached a cell with no strictly higher free neighbour. In
    /// exact arithmetic this cannot happen on a connected cell (discrete
    /// maximum principle); in f64 it means the field went flat (subnormal
    /// values, or `1 - phi` rounding when the phi form is used).
    #[error(
        "the descent stalled at {cell} (psi = {psi:e}): no neighbour has a strictly higher potential; \
         the field is numerically flat here"
    )]
    Stalled {
        /// Where the descent stopped.
        cell: Cell,
        /// The field value there.
        psi: f64,
    },
    /// The smoothed continuous path ran into an obstacle cell or did not arrive
    /// within its step budget. The cell-to-cell path is still available.
    #[error("the smoothed path {reason} near ({x:.3}, {y:.3}); use the cell path instead")]
    SmoothPathFailed {
        /// What happened.
        reason: &'static str,
        /// Continuous x (column direction) where it happened.
        x: f64,
        /// Continuous y (row direction) where it happened.
        y: f64,
    },
    /// SOR relaxation did not reach its tolerance within its iteration budget.
    #[error(
        "SOR did not converge: relative residual {residual:e} after {iterations} iterations \
         (tolerance {tolerance:e}); raise max_iterations or use the direct solver"
    )]
    NotConverged {
        /// Iterations run.
        iterations: usize,
        /// Relative residual reached.
        residual: f64,
        /// Tolerance asked for.
        tolerance: f64,
    },
    /// A solver parameter is out of range (NaN, non-positive tolerance, ω outside (0, 2)).
    #[error("invalid solver parameter {name} = {value}: {expected}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Value given.
        value: f64,
        /// What is accepted.
        expected: &'static str,
    },
    /// A warm-start field belongs to a map of another shape.
    #[error("warm-start field is {got_rows}×{got_cols} but the map is {rows}×{cols}")]
    ShapeMismatch {
        /// Map rows.
        rows: usize,
        /// Map columns.
        cols: usize,
        /// Field rows.
        got_rows: usize,
        /// Field columns.
        got_cols: usize,
    },
    /// The map is too large for the solver's 32-bit sparse indices.
    #[error("map too large for the sparse solver: {cells} cells")]
    TooLarge {
        /// Number of cells.
        cells: usize,
    },
    /// faer's sparse Cholesky failed (out of memory, index overflow, or a
    /// non-positive pivot, which the Laplacian of a grid cannot produce).
    #[error("sparse Cholesky factorization failed: {0:?}")]
    Factorization(faer::linalg::solvers::LltError),
    /// faer's symbolic analysis failed (out of memory or index overflow).
    #[error("sparse symbolic analysis failed: {0:?}")]
    Symbolic(faer::sparse::FaerError),
}

impl From<faer::linalg::solvers::LltError> for HarmonicError {
    fn from(e: faer::linalg::solvers::LltError) -> Self {
        HarmonicError::Factorization(e)
    }
}

impl From<faer::sparse::FaerError> for HarmonicError {
    fn from(e: faer::sparse::FaerError) -> Self {
        HarmonicError::Symbolic(e)
    }
}
