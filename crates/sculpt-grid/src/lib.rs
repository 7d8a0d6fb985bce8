//! Occupancy grid maps for sculpt.
//!
//! A [`Grid`] is a rectangle of free and obstacle cells addressed as
//! [`Cell`]`{ row, col }`, with `(0, 0)` the top-left cell, rows growing
//! downwards and columns to the right. Cells have typed row-major indices
//! ([`CellIndex`]), and [`Grid::components`] labels the 4-connected
//! components of the free cells, which is what decides exactly whether a
//! harmonic controller can reach a goal.
#![forbid(unsafe_code)]

mod grid;

pub use crate::grid::{Cell, CellIndex, ComponentId, Components, Grid, MAX_CELLS, Occupancy};
