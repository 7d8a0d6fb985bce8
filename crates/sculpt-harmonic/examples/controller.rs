//! Solves the harmonic field of one goal on a small text map and prints the
//! controller's path to it, drawn over the map.
//!
//! ```sh
//! cargo run -p sculpt-harmonic --example controller
//! ```
//!
//! The map is factored once ([`DirectSolver::new`]); the goal's field is
//! two triangular solves. The controller climbs ψ = 1 − φ from the start
//! over the 8 neighbours without cutting corners, so the path never repeats
//! a cell and ends at the goal. Deterministic.

// An example reports what it did on stdout.
#![allow(clippy::print_stdout)]

use std::error::Error;

use sculpt_grid::{Cell, Grid};
use sculpt_harmonic::DirectSolver;

/// A 12×20 room with a wall and a pillar between the start (S, bottom
/// left) and the goal (G, top right).
const MAP: &str = "\
....................
....................
.........#..........
.........#..........
.........#....###...
.........#....###...
.........#..........
.........#..........
....................
....................
....................
....................
";

fn main() -> Result<(), Box<dyn Error>> {
    let grid = Grid::parse_text(MAP)?;
    let (start, goal) = (Cell::new(11, 1), Cell::new(1, 18));

    let solver = DirectSolver::new(&grid)?;
    let field = solver.field(&[goal])?;
    let path = field.descend(start)?;

    println!(
        "{}×{} map, {} free cells; goal {goal}, start {start}",
        grid.rows(),
        grid.cols(),
        grid.free_count()
    );
    println!(
        "psi(start) = {:e}; relative residual of the solve {:.1e}",
        field.psi(start),
        field.residual().relative
    );
    println!(
        "path: {} cells, length {:.3} cells (1 per straight step, √2 per diagonal)",
        path.cells.len(),
        path.length
    );

    // The map with the path: S start, G goal, * the cells in between.
    let mut rows: Vec<Vec<char>> = MAP.lines().map(|l| l.chars().collect()).collect();
    for &c in &path.cells {
        rows[c.row][c.col] = '*';
    }
    rows[start.row][start.col] = 'S';
    rows[goal.row][goal.col] = 'G';
    for row in rows {
        println!("  {}", row.into_iter().collect::<String>());
    }

    let cells: Vec<String> = path.cells.iter().map(|c| c.to_string()).collect();
    println!("cells: {}", cells.join(" "));
    Ok(())
}
