//! Proptest strategies for grids (feature `proptest`), so that every crate's
//! property tests draw maps the same way.
//!
//! Grids are drawn as a size, an obstacle density and a bit pattern, so they
//! shrink towards small, empty maps.

use proptest::prelude::*;

use crate::{Cell, Grid, Occupancy};

/// Grids of `1..=max_rows × 1..=max_cols` cells whose cells are obstacles
/// with a probability drawn from `0..=max_density` (per grid).
pub fn arb_grid(max_rows: usize, max_cols: usize, max_density: f64) -> impl Strategy<Value = Grid> {
    let max_density = max_density.clamp(0.0, 1.0);
    (1..=max_rows.max(1), 1..=max_cols.max(1), 0.0..=max_density).prop_flat_map(
        |(rows, cols, density)| {
            proptest::collection::vec(proptest::bool::weighted(density), rows * cols).prop_map(
                move |bits| {
                    Grid::from_fn(rows, cols, |c| {
                        if bits[c.row * cols + c.col] {
                            Occupancy::Obstacle
                        } else {
                            Occupancy::Free
                        }
                    })
                },
            )
        },
    )
}

/// A grid from [`arb_grid`] with at least one free cell, and `k` of its free
/// cells (drawn with repetition, so possibly fewer distinct ones).
pub fn arb_grid_with_free_cells(
    max_rows: usize,
    max_cols: usize,
    max_density: f64,
    k: usize,
) -> impl Strategy<Value = (Grid, Vec<Cell>)> {
    arb_grid(max_rows, max_cols, max_density)
        .prop_filter("needs a free cell", |g| g.free_count() > 0)
        .prop_flat_map(move |g| {
            let n = g.free_count();
            (Just(g), proptest::collection::vec(0..n, k.max(1)))
        })
        .prop_map(|(g, picks)| {
            let free: Vec<Cell> = g.free_cells().collect();
            let cells = picks.into_iter().map(|i| free[i]).collect();
            (g, cells)
        })
}
