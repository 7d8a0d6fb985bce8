//! Line of sight on a grid, and the record of discovered features.

use sculpt_grid::{Cell, Grid};

use crate::{FeatureId, ViaPointId, World};

/// Whether every cell that the straight segment between the centres of `a`
/// and `b` passes through is free ("supercover" rule: a cell counts when the
/// segment meets its closed square, so where the segment passes exactly
/// through a grid corner, both cells beside that corner must be free too).
/// Exact: integer arithmetic only. Both end cells must be free.
pub fn line_of_sight(grid: &Grid, a: Cell, b: Cell) -> bool {
    let free = |r: i64, c: i64| r >= 0 && c >= 0 && grid.is_free(Cell::new(r as usize, c as usize));
    let (mut r, mut c) = (a.row as i64, a.col as i64);
    let (dr, dc) = ((b.row as i64 - r).abs(), (b.col as i64 - c).abs());
    let (sr, sc) = ((b.row as i64 - r).signum(), (b.col as i64 - c).signum());
    if !free(r, c) {
        return false;
    }
    // The segment crosses the i-th vertical cell boundary at parameter
    // (2i + 1) / (2 dc) and the j-th horizontal one at (2j + 1) / (2 dr);
    // compare them cross-multiplied.
    let (mut i, mut j) = (0i64, 0i64);
    while i < dc || j < dr {
        let tc = (2 * i + 1) * dr;
        let tr = (2 * j + 1) * dc;
        if j >= dr || (i < dc && tc < tr) {
            c += sc;
            i += 1;
        } else if i >= dc || tr < tc {
            r += sr;
            j += 1;
        } else {
            // Through a corner: the two cells beside it are touched too.
            if !free(r, c + sc) || !free(r + sr, c) {
                return false;
            }
            r += sr;
            c += sc;
            i += 1;
            j += 1;
        }
        if !free(r, c) {
            return false;
        }
    }
    true
}

/// What the robot has learnt about where features are seen: the
/// via-point–feature pairs it has observed, stored when first seen.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct FeatureModel {
    /// Per feature, the via-points known to see it, ascending.
    known: Vec<Vec<ViaPointId>>,
}

impl FeatureModel {
    /// An empty model for `world`'s features: nothing known yet.
    pub fn new(world: &World) -> FeatureModel {
        FeatureModel {
            known: vec![Vec::new(); world.features().len()],
        }
    }

    /// The robot is at `at` and looks around: records the features seen from
    /// there and returns those that were new.
    pub fn observe(&mut self, world: &World, at: ViaPointId) -> Vec<FeatureId> {
        let mut new = Vec::new();
        for &f in world.sees(at) {
            let list = &mut self.known[f.get()];
            if let Err(k) = list.binary_search(&at) {
                list.insert(k, at);
                if list.len() == 1 {
                    new.push(f);
                }
            }
        }
        new
    }

    /// The via-points known to see `f`, ascending.
    pub fn known(&self, f: FeatureId) -> &[ViaPointId] {
        &self.known[f.get()]
    }

    /// Where a task whose target is `f` is rewarded: the via-point(s) known
    /// to see `f` that are closest to it (Euclidean distance between cell
    /// centres; all of them on an exact tie). `None` while no via-point is
    /// known to see it: the agent must explore.
    pub fn resolve(&self, world: &World, f: FeatureId) -> Option<Vec<ViaPointId>> {
        let cell = world.feature(f).cell;
        let d2 = |v: ViaPointId| {
            let c = world.via_point(v).cell;
            let (dr, dc) = (c.row.abs_diff(cell.row), c.col.abs_diff(cell.col));
            dr * dr + dc * dc
        };
        let best = self.known[f.get()].iter().map(|&v| d2(v)).min()?;
        Some(
            self.known[f.get()]
                .iter()
                .copied()
                .filter(|&v| d2(v) == best)
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sculpt_grid::Occupancy;

    fn grid(rows: &[&str]) -> Grid {
        Grid::from_fn(rows.len(), rows[0].len(), |c| {
            if rows[c.row].as_bytes()[c.col] == b'#' {
                Occupancy::Obstacle
            } else {
                Occupancy::Free
            }
        })
    }

    #[test]
    fn straight_and_blocked_lines() {
        let g = grid(&["......", "..#...", "......"]);
        assert!(line_of_sight(&g, Cell::new(0, 0), Cell::new(0, 5)));
        assert!(
            !line_of_sight(&g, Cell::new(1, 0), Cell::new(1, 5)),
            "wall in the row"
        );
        assert!(line_of_sight(&g, Cell::new(2, 0), Cell::new(2, 5)));
        assert!(
            line_of_sight(&g, Cell::new(1, 1), Cell::new(1, 1)),
            "a cell sees itself"
        );
        // Symmetric.
        for a in g.free_cells() {
            for b in g.free_cells() {
                assert_eq!(line_of_sight(&g, a, b), line_of_sight(&g, b, a), "{a} {b}");
            }
        }
    }

    #[test]
    fn corners_count_as_touched() {
        // The diagonal (0,0)→(2,2) passes exactly through the corners of
        // (0,1)/(1,0) and (1,2)/(2,1).
        let open = grid(&["...", "...", "..."]);
        assert!(line_of_sight(&open, Cell::new(0, 0), Cell::new(2, 2)));
        let pinched = grid(&[".#.", "...", "..."]);
        assert!(!line_of_sight(&pinched, Cell::new(0, 0), Cell::new(2, 2)));
        // A shallow line (0,0)→(1,3) crosses (0,1), (0,2)? no: it leaves row 0
        // at column 1.5 exactly on a boundary? It crosses x = 1.5 at y = 0.5,
        // a corner: cells (0,1)…(1,2) are all touched.
        let g = grid(&["....", "...."]);
        assert!(line_of_sight(&g, Cell::new(0, 0), Cell::new(1, 3)));
        let g = grid(&["..#.", "...."]);
        assert!(
            !line_of_sight(&g, Cell::new(0, 0), Cell::new(1, 3)),
            "touches (0,2) at a corner"
        );
        let g = grid(&["...#", "#..."]);
        assert!(
            line_of_sight(&g, Cell::new(0, 0), Cell::new(1, 3)),
            "never meets (0,3) or (1,0)"
        );
    }
}
