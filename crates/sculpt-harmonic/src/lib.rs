//! Harmonic-potential motion controllers on grid maps.
//!
//! A harmonic controller (Connolly & Grupen 1992) steers a robot to a goal by
//! following a solution of Laplace's equation over the free cells of a map:
//! the potential φ is 0 on the goal cells and 1 on obstacles and on the cells
//! just outside the map, and its negative gradient leads from any connected
//! cell to the goal without local minima. This crate solves the 5-point
//! discrete problem and follows it:
//!
//! - [`DirectSolver`]: faer's sparse Cholesky with a geometric
//!   nested-dissection ordering. One factorization per map serves every goal
//!   on it (two triangular solves per goal, many goals in one multi-column
//!   solve); maps of one shape share one symbolic analysis
//!   ([`GridSymbolic`]); [`DirectSolver::factor_all`] factors many maps in
//!   parallel with rayon. The default.
//! - [`SorSolver`]: red-black successive over-relaxation, the classical
//!   iterative method, behind the same [`HarmonicSolver`] trait, with a warm
//!   start from a previous field.
//! - [`Field::descend`]: the controller's cell path (steepest ascent of ψ over
//!   the 8 neighbours, no corner cutting) and [`Field::smooth_path`], a
//!   continuous path along the interpolated gradient.
//!
//! # ψ, not φ
//!
//! Fields are stored as ψ = 1 − φ, computed directly (goal 1, obstacles 0),
//! never as 1 minus a number near 1: far from the goal φ is within 1e-16 of 1
//! and rounds to exactly 1.0 in f64, so a φ field goes flat a few dozen cells
//! down a corridor and descent stalls. ψ is positive and decays towards 0,
//! where f64 keeps about 300 orders of magnitude. [`phi_form`] keeps the φ
//! formulation, and its failure, on record.
//!
//! # What is exact and what is approximate
//!
//! - Reachability is exact: a goal is reachable from a cell iff they share a
//!   4-connected component of free cells ([`sculpt_grid::Grid::components`]).
//!   No threshold on ψ is ever used for it.
//! - The direct solve is accurate to rounding: normwise relative residual
//!   about 1e-16 (tested ≤ 1e-12), and, because the Cholesky factor of this
//!   M-matrix has non-positive off-diagonals, tiny values of ψ keep their
//!   relative accuracy (componentwise residual tested ≤ 1e-12) until f64
//!   underflows near 1e-308. There the controller reports
//!   [`HarmonicError::Underflow`] or [`HarmonicError::Stalled`]; it never
//!   wanders.
//! - SOR stops at a normwise relative residual tolerance (default 1e-12); its
//!   tiny values are approximate.
//! - The cell path climbs ψ strictly, so it never repeats a cell and ends at
//!   a goal. The smoothed path is an approximation that may give up
//!   ([`HarmonicError::SmoothPathFailed`]).
//! - Results are deterministic: `Par::Seq` by default; faer documents that
//!   its kernels are not bit-portable across platforms.
//!
//! # Example
//! ```
//! use sculpt_grid::{Cell, Grid};
//! use sculpt_harmonic::{DirectSolver, SmoothParams};
//!
//! let grid = Grid::parse_text(
//!     "..........\n\
//!      .########.\n\
//!      .#......#.\n\
//!      .#.####.#.\n\
//!      ...#..#...\n",
//! )?;
//! let solver = DirectSolver::new(&grid)?; // factor once
//! let goals = [Cell::new(2, 4), Cell::new(0, 9)];
//! let fields = solver.fields(&goals)?; // one field per goal, one solve
//! let path = fields[0].descend(Cell::new(0, 0))?;
//! assert_eq!(path.cells.last(), Some(&Cell::new(2, 4)));
//! let smooth = fields[1].smooth_path(Cell::new(4, 0), SmoothParams::default())?;
//! assert!(smooth.length >= 9.0);
//! assert!(fields[0].residual().relative <= 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod descent;
mod direct;
mod error;
mod field;
mod ordering;
pub mod phi_form;
mod sor;
mod split;

pub use crate::descent::{GridPath, SmoothParams, SmoothPath};
pub use crate::direct::{DirectSolver, GridSymbolic};
pub use crate::error::HarmonicError;
pub use crate::field::{Field, GoalSet, Residual};
pub use crate::sor::{SorParams, SorReport, SorSolver};

/// faer, re-exported so that callers choosing a [`faer::Par`] use the same
/// version as this crate.
pub use faer;

/// A way of computing the harmonic field of a goal set on one map.
pub trait HarmonicSolver {
    /// The map.
    fn grid(&self) -> &sculpt_grid::Grid;

    /// The field whose goal is the set `goals` (one or more free cells).
    fn field(&self, goals: &[sculpt_grid::Cell]) -> Result<Field, HarmonicError>;
}
