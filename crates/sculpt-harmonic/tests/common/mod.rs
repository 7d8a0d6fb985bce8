//! Seeded test maps shared by the integration tests and the benchmarks'
//! sanity checks: mazes, random rectangles, corridors.
#![allow(dead_code)]

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use sculpt_grid::{Cell, Grid, Occupancy};

/// A grid from rows of `#` (obstacle) and `.` (free).
pub fn grid(rows: &[&str]) -> Grid {
    Grid::from_fn(rows.len(), rows[0].len(), |c| {
        match rows[c.row].as_bytes()[c.col] {
            b'#' => Occupancy::Obstacle,
            _ => Occupancy::Free,
        }
    })
}

pub fn rng(seed: u64) -> Xoshiro256PlusPlus {
    Xoshiro256PlusPlus::seed_from_u64(seed)
}

/// A perfect maze of 2-cell-wide passages and 1-cell-wide walls on a
/// `size × size` map (randomised depth-first search, seeded).
pub fn maze(size: usize, seed: u64) -> Grid {
    let n = (size - 1) / 3; // blocks per side
    let mut g = Grid::filled(size, size, Occupancy::Obstacle);
    let open = |g: &mut Grid, r0: usize, c0: usize, h: usize, w: usize| {
        for r in r0..r0 + h {
            for c in c0..c0 + w {
                g.set(Cell::new(r, c), Occupancy::Free);
            }
        }
    };
    let mut seen = vec![false; n * n];
    let mut stack = vec![(0usize, 0usize)];
    seen[0] = true;
    open(&mut g, 1, 1, 2, 2);
    let mut rng = rng(seed);
    while let Some(&(br, bc)) = stack.last() {
        let mut next = Vec::new();
        if br > 0 && !seen[(br - 1) * n + bc] {
            next.push((br - 1, bc));
        }
        if br + 1 < n && !seen[(br + 1) * n + bc] {
            next.push((br + 1, bc));
        }
        if bc > 0 && !seen[br * n + bc - 1] {
            next.push((br, bc - 1));
        }
        if bc + 1 < n && !seen[br * n + bc + 1] {
            next.push((br, bc + 1));
        }
        if next.is_empty() {
            stack.pop();
            continue;
        }
        let (nr, nc) = next[rng.random_range(0..next.len())];
        seen[nr * n + nc] = true;
        open(&mut g, 1 + 3 * nr, 1 + 3 * nc, 2, 2);
        // Open the wall between the blocks.
        let (r0, c0) = (1 + 3 * br.min(nr), 1 + 3 * bc.min(nc));
        if nr != br {
            open(&mut g, r0 + 2, c0, 1, 2);
        } else {
            open(&mut g, r0, c0 + 2, 2, 1);
        }
        stack.push((nr, nc));
    }
    g
}

/// `count` random rectangular obstacles of side 2..=max_side on a free
/// `rows × cols` map (seeded).
pub fn rectangles(rows: usize, cols: usize, count: usize, max_side: usize, seed: u64) -> Grid {
    let mut g = Grid::new(rows, cols);
    let mut rng = rng(seed);
    for _ in 0..count {
        let h = rng.random_range(2..=max_side);
        let w = rng.random_range(2..=max_side);
        let r0 = rng.random_range(0..rows.saturating_sub(h).max(1));
        let c0 = rng.random_range(0..cols.saturating_sub(w).max(1));
        for r in r0..(r0 + h).min(rows) {
            for c in c0..(c0 + w).min(cols) {
                g.set(Cell::new(r, c), Occupancy::Obstacle);
            }
        }
    }
    g
}

/// Random obstacle cells with probability `p` (seeded).
pub fn speckled(rows: usize, cols: usize, p: f64, seed: u64) -> Grid {
    let mut rng = rng(seed);
    Grid::from_fn(rows, cols, |_| {
        if rng.random_bool(p) {
            Occupancy::Obstacle
        } else {
            Occupancy::Free
        }
    })
}

/// A 1-cell-wide serpentine corridor filling a `rows × cols` map (walls on
/// every other row, a gap alternating between the ends); its length is about
/// `rows * cols / 2` cells.
pub fn serpentine(rows: usize, cols: usize) -> Grid {
    Grid::from_fn(rows, cols, |c| {
        if c.row % 2 == 0 {
            Occupancy::Free
        } else {
            let gap = if (c.row / 2) % 2 == 0 { cols - 1 } else { 0 };
            if c.col == gap {
                Occupancy::Free
            } else {
                Occupancy::Obstacle
            }
        }
    })
}

/// The free cell of the largest component nearest to the map centre.
pub fn central_free_cell(g: &Grid) -> Cell {
    let comps = g.components();
    let largest = (0..comps.count())
        .map(|i| sculpt_grid::ComponentId(i as u32))
        .max_by_key(|&id| comps.size(id))
        .expect("a free cell");
    let (cr, cc) = (g.rows() as isize / 2, g.cols() as isize / 2);
    g.free_cells()
        .filter(|&c| comps.of(c) == Some(largest))
        .min_by_key(|c| (c.row as isize - cr).abs() + (c.col as isize - cc).abs())
        .expect("a free cell")
}

/// 10 goals spread evenly over the free cells of `g`'s largest component
/// (the benchmarks' goals: sculpt-harmonic's and `cargo xtask
/// bench-compare`'s H1).
pub fn ten_goals(g: &Grid) -> Vec<Cell> {
    let centre = central_free_cell(g);
    let comps = g.components();
    let cells: Vec<Cell> = g
        .free_cells()
        .filter(|&c| comps.connected(c, centre))
        .collect();
    (0..10).map(|k| cells[k * cells.len() / 10]).collect()
}
