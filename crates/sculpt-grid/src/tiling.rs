//! Splitting one large grid into maps of a fixed size, laid out as a grid of
//! maps, and the borders where neighbouring maps meet.
//!
//! Maps do not overlap: a 100×100 grid is four 50×50 maps. Maps are numbered
//! row-major by [`MapId`], map `(0, 0)` at the top left. A grid that is not a
//! whole number of maps is an error for [`Tiling::new`]; to tile it anyway,
//! take [`Tiling::covering`], which rounds the grid up, and pad the grid
//! with obstacles at the bottom and right with [`Tiling::pad`] (or
//! [`Grid::pad_to`]).

use std::fmt;

use crate::error::GridError;
use crate::grid::{Cell, Grid, MAX_CELLS, Occupancy};

/// The paper's map size: 50×50 cells.
pub const DEFAULT_MAP_SIZE: usize = 50;

/// Identifier of a map in a [`Tiling`]: `map_row * maps_across + map_col`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
#[repr(transparent)]
pub struct MapId(pub u32);

impl MapId {
    /// The id as a `usize`, for indexing the maps of [`Tiling::split`].
    #[inline]
    pub const fn get(self) -> usize {
        self.0 as usize
    }
}

impl fmt::Display for MapId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "map {}", self.0)
    }
}

/// How the two maps of a [`Border`] touch.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum Adjacency {
    /// `second` is right of `first`: the border is `first`'s last column
    /// facing `second`'s first column.
    Right,
    /// `second` is below `first`: the border is `first`'s last row facing
    /// `second`'s first row.
    Below,
}

/// The shared border of two 4-neighbouring maps.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub struct Border {
    /// The upper or left map (the smaller id).
    pub first: MapId,
    /// The lower or right map.
    pub second: MapId,
    /// Where `second` lies relative to `first`.
    pub adjacency: Adjacency,
    /// The pairs of facing cells, in global coordinates: each `(a, b)` has
    /// `a` on `first`'s edge and `b` its 4-neighbour on `second`'s edge,
    /// top to bottom or left to right.
    pub cells: Vec<(Cell, Cell)>,
}

/// A `grid_rows × grid_cols` grid cut into `map_rows × map_cols` maps.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct Tiling {
    grid_rows: usize,
    grid_cols: usize,
    map_rows: usize,
    map_cols: usize,
}

impl Tiling {
    /// The tiling of a `grid_rows × grid_cols` grid into
    /// `map_rows × map_cols` maps.
    ///
    /// # Errors
    /// [`GridError::TilingSize`] if a size is zero or the grid exceeds
    /// [`MAX_CELLS`]; [`GridError::TilingNotMultiple`] if the grid is not a
    /// whole number of maps.
    pub fn new(
        grid_rows: usize,
        grid_cols: usize,
        map_rows: usize,
        map_cols: usize,
    ) -> Result<Tiling, GridError> {
        let t = Tiling {
            grid_rows,
            grid_cols,
            map_rows,
            map_cols,
        };
        let cells = grid_rows.checked_mul(grid_cols).filter(|&n| n <= MAX_CELLS);
        if grid_rows == 0 || grid_cols == 0 || map_rows == 0 || map_cols == 0 || cells.is_none() {
            return Err(GridError::TilingSize {
                grid_rows,
                grid_cols,
                map_rows,
                map_cols,
            });
        }
        if grid_rows % map_rows != 0 || grid_cols % map_cols != 0 {
            return Err(GridError::TilingNotMultiple {
                grid_rows,
                grid_cols,
                map_rows,
                map_cols,
            });
        }
        Ok(t)
    }

    /// The smallest tiling by `map_rows × map_cols` maps that covers a
    /// `grid_rows × grid_cols` grid: its size is rounded up to whole maps.
    /// Pad the grid to it with [`Tiling::pad`].
    ///
    /// # Errors
    /// [`GridError::TilingSize`] if a size is zero or the rounded grid
    /// exceeds [`MAX_CELLS`].
    pub fn covering(
        grid_rows: usize,
        grid_cols: usize,
        map_rows: usize,
        map_cols: usize,
    ) -> Result<Tiling, GridError> {
        let size = || GridError::TilingSize {
            grid_rows,
            grid_cols,
            map_rows,
            map_cols,
        };
        if map_rows == 0 || map_cols == 0 {
            return Err(size());
        }
        let rows = grid_rows
            .div_ceil(map_rows)
            .checked_mul(map_rows)
            .ok_or_else(size)?;
        let cols = grid_cols
            .div_ceil(map_cols)
            .checked_mul(map_cols)
            .ok_or_else(size)?;
        Tiling::new(rows, cols, map_rows, map_cols).map_err(|_| size())
    }

    /// The tiling of `grid` into maps of [`DEFAULT_MAP_SIZE`]² cells.
    ///
    /// # Errors
    /// As [`Tiling::new`].
    pub fn for_grid(grid: &Grid) -> Result<Tiling, GridError> {
        Tiling::new(grid.rows(), grid.cols(), DEFAULT_MAP_SIZE, DEFAULT_MAP_SIZE)
    }

    /// Rows of the whole grid.
    pub fn grid_rows(&self) -> usize {
        self.grid_rows
    }

    /// Columns of the whole grid.
    pub fn grid_cols(&self) -> usize {
        self.grid_cols
    }

    /// Rows of each map.
    pub fn map_rows(&self) -> usize {
        self.map_rows
    }

    /// Columns of each map.
    pub fn map_cols(&self) -> usize {
        self.map_cols
    }

    /// Number of rows of maps.
    pub fn maps_down(&self) -> usize {
        self.grid_rows / self.map_rows
    }

    /// Number of columns of maps.
    pub fn maps_across(&self) -> usize {
        self.grid_cols / self.map_cols
    }

    /// Number of maps.
    pub fn len(&self) -> usize {
        self.maps_down() * self.maps_across()
    }

    /// Always `false`: a tiling has at least one map.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// All map ids, in order.
    pub fn map_ids(&self) -> impl Iterator<Item = MapId> + use<> {
        (0..self.len() as u32).map(MapId)
    }

    /// Whether `id` is a map of this tiling.
    pub fn contains(&self, id: MapId) -> bool {
        id.get() < self.len()
    }

    /// The id of the map in row `map_row` and column `map_col` of the layout,
    /// or `None` outside it.
    pub fn map_id(&self, map_row: usize, map_col: usize) -> Option<MapId> {
        (map_row < self.maps_down() && map_col < self.maps_across())
            .then(|| MapId((map_row * self.maps_across() + map_col) as u32))
    }

    /// The `(map_row, map_col)` of a map in the layout.
    ///
    /// # Panics
    /// If `id` is not a map of this tiling.
    pub fn map_at(&self, id: MapId) -> (usize, usize) {
        assert!(
            self.contains(id),
            "{id} out of range for a tiling of {} maps",
            self.len()
        );
        (id.get() / self.maps_across(), id.get() % self.maps_across())
    }

    /// The global cell at the top left of map `id`.
    ///
    /// # Panics
    /// If `id` is not a map of this tiling.
    pub fn map_origin(&self, id: MapId) -> Cell {
        let (r, c) = self.map_at(id);
        Cell::new(r * self.map_rows, c * self.map_cols)
    }

    /// The map holding a global cell and the cell's position in that map,
    /// or `None` if the cell lies outside the grid.
    pub fn to_local(&self, global: Cell) -> Option<(MapId, Cell)> {
        if global.row >= self.grid_rows || global.col >= self.grid_cols {
            return None;
        }
        let id = self.map_id(global.row / self.map_rows, global.col / self.map_cols)?;
        Some((
            id,
            Cell::new(global.row % self.map_rows, global.col % self.map_cols),
        ))
    }

    /// The global cell of cell `local` of map `id`, or `None` if `id` is not
    /// a map of this tiling or `local` lies outside a map.
    pub fn to_global(&self, id: MapId, local: Cell) -> Option<Cell> {
        if !self.contains(id) || local.row >= self.map_rows || local.col >= self.map_cols {
            return None;
        }
        let origin = self.map_origin(id);
        Some(Cell::new(origin.row + local.row, origin.col + local.col))
    }

    /// The up-to-four maps sharing a border with `id`, in the order up,
    /// left, right, down.
    ///
    /// # Panics
    /// If `id` is not a map of this tiling.
    pub fn neighbors4(&self, id: MapId) -> impl Iterator<Item = MapId> + use<> {
        let (r, c) = self.map_at(id);
        let t = *self;
        let up = r.checked_sub(1).and_then(|r| t.map_id(r, c));
        let left = c.checked_sub(1).and_then(|c| t.map_id(r, c));
        let right = t.map_id(r, c + 1);
        let down = t.map_id(r + 1, c);
        [up, left, right, down].into_iter().flatten()
    }

    /// `grid` padded at the bottom and right with obstacles to this tiling's
    /// size.
    ///
    /// # Errors
    /// [`GridError::TilingGridSize`] if `grid` is larger than the tiling.
    pub fn pad(&self, grid: &Grid) -> Result<Grid, GridError> {
        if grid.rows() > self.grid_rows || grid.cols() > self.grid_cols {
            return Err(self.size_error(grid));
        }
        Ok(grid.pad_to(self.grid_rows, self.grid_cols, Occupancy::Obstacle))
    }

    /// The maps of `grid`, indexed by [`MapId::get`].
    ///
    /// # Errors
    /// [`GridError::TilingGridSize`] if `grid` is not of this tiling's size.
    pub fn split(&self, grid: &Grid) -> Result<Vec<Grid>, GridError> {
        if grid.rows() != self.grid_rows || grid.cols() != self.grid_cols {
            return Err(self.size_error(grid));
        }
        Ok(self
            .map_ids()
            .map(|id| grid.window(self.map_origin(id), self.map_rows, self.map_cols))
            .collect())
    }

    /// The grid made of `maps`, indexed by [`MapId::get`]: the inverse of
    /// [`Tiling::split`].
    ///
    /// # Errors
    /// [`GridError::TilingMapCount`] if there are not [`Tiling::len`] maps;
    /// [`GridError::TilingMapSize`] if one is not `map_rows × map_cols`.
    pub fn assemble(&self, maps: &[Grid]) -> Result<Grid, GridError> {
        if maps.len() != self.len() {
            return Err(GridError::TilingMapCount {
                expected: self.len(),
                found: maps.len(),
            });
        }
        for (id, map) in self.map_ids().zip(maps) {
            if map.rows() != self.map_rows || map.cols() != self.map_cols {
                return Err(GridError::TilingMapSize {
                    map: id.0,
                    expected_rows: self.map_rows,
                    expected_cols: self.map_cols,
                    rows: map.rows(),
                    cols: map.cols(),
                });
            }
        }
        Ok(Grid::from_fn(self.grid_rows, self.grid_cols, |global| {
            let (id, local) = self.to_local(global).expect("inside by construction");
            maps[id.get()].get(local).expect("inside by the size check")
        }))
    }

    /// Every border between two 4-neighbouring maps, once: for each map in
    /// id order, its border with the map to its right, then with the map
    /// below. There are `maps_down * (maps_across - 1)` borders of
    /// [`Adjacency::Right`] and `(maps_down - 1) * maps_across` of
    /// [`Adjacency::Below`].
    pub fn borders(&self) -> impl Iterator<Item = Border> + use<> {
        let t = *self;
        t.map_ids().flat_map(move |id| {
            let (r, c) = t.map_at(id);
            let right = t
                .map_id(r, c + 1)
                .map(|b| t.border(id, b, Adjacency::Right));
            let below = t
                .map_id(r + 1, c)
                .map(|b| t.border(id, b, Adjacency::Below));
            [right, below].into_iter().flatten()
        })
    }

    /// The border between maps `a` and `b` (in either order), or `None` if
    /// they are not 4-neighbours in this tiling.
    pub fn border_between(&self, a: MapId, b: MapId) -> Option<Border> {
        if !self.contains(a) || !self.contains(b) {
            return None;
        }
        let (first, second) = if a < b { (a, b) } else { (b, a) };
        let ((r1, c1), (r2, c2)) = (self.map_at(first), self.map_at(second));
        if r1 == r2 && c1 + 1 == c2 {
            Some(self.border(first, second, Adjacency::Right))
        } else if c1 == c2 && r1 + 1 == r2 {
            Some(self.border(first, second, Adjacency::Below))
        } else {
            None
        }
    }

    fn border(&self, first: MapId, second: MapId, adjacency: Adjacency) -> Border {
        let a = self.map_origin(first);
        let cells = match adjacency {
            Adjacency::Right => {
                let col = a.col + self.map_cols - 1;
                (a.row..a.row + self.map_rows)
                    .map(|row| (Cell::new(row, col), Cell::new(row, col + 1)))
                    .collect()
            }
            Adjacency::Below => {
                let row = a.row + self.map_rows - 1;
                (a.col..a.col + self.map_cols)
                    .map(|col| (Cell::new(row, col), Cell::new(row + 1, col)))
                    .collect()
            }
        };
        Border {
            first,
            second,
            adjacency,
            cells,
        }
    }

    fn size_error(&self, grid: &Grid) -> GridError {
        GridError::TilingGridSize {
            expected_rows: self.grid_rows,
            expected_cols: self.grid_cols,
            rows: grid.rows(),
            cols: grid.cols(),
        }
    }
}

impl Grid {
    /// This grid grown to `rows × cols`, the new cells (at the bottom and
    /// right) set to `fill`.
    ///
    /// # Panics
    /// If `rows` or `cols` is smaller than the grid's, or `rows * cols`
    /// exceeds [`MAX_CELLS`].
    pub fn pad_to(&self, rows: usize, cols: usize, fill: Occupancy) -> Grid {
        assert!(
            rows >= self.rows() && cols >= self.cols(),
            "cannot pad a {}×{} grid to {rows}×{cols}",
            self.rows(),
            self.cols()
        );
        Grid::from_fn(rows, cols, |c| self.get(c).unwrap_or(fill))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_by_two_maps_of_fifty() {
        let t = Tiling::for_grid(&Grid::new(100, 100)).unwrap();
        assert_eq!((t.maps_down(), t.maps_across(), t.len()), (2, 2, 4));
        assert_eq!(
            t.to_local(Cell::new(49, 50)),
            Some((MapId(1), Cell::new(49, 0)))
        );
        assert_eq!(
            t.to_local(Cell::new(50, 49)),
            Some((MapId(2), Cell::new(0, 49)))
        );
        assert_eq!(t.to_local(Cell::new(100, 0)), None);
        assert_eq!(
            t.to_global(MapId(3), Cell::new(0, 0)),
            Some(Cell::new(50, 50))
        );
        assert_eq!(t.to_global(MapId(4), Cell::new(0, 0)), None);
        assert_eq!(t.to_global(MapId(0), Cell::new(50, 0)), None);
        assert_eq!(
            t.neighbors4(MapId(0)).collect::<Vec<_>>(),
            [MapId(1), MapId(2)]
        );
        let borders: Vec<_> = t
            .borders()
            .map(|b| (b.first.0, b.second.0, b.adjacency))
            .collect();
        assert_eq!(
            borders,
            [
                (0, 1, Adjacency::Right),
                (0, 2, Adjacency::Below),
                (1, 3, Adjacency::Below),
                (2, 3, Adjacency::Right)
            ]
        );
        let b = t.border_between(MapId(3), MapId(1)).unwrap();
        assert_eq!(b.cells.len(), 50);
        assert_eq!(b.cells[0], (Cell::new(49, 50), Cell::new(50, 50)));
        assert_eq!(t.border_between(MapId(0), MapId(3)), None);
    }

    #[test]
    fn sizes_must_be_multiples_unless_padded() {
        let err = Tiling::new(100, 120, 50, 50).unwrap_err();
        assert!(matches!(err, GridError::TilingNotMultiple { .. }), "{err}");
        assert!(matches!(
            Tiling::new(100, 100, 0, 50),
            Err(GridError::TilingSize { .. })
        ));
        let t = Tiling::covering(3, 5, 2, 2).unwrap();
        assert_eq!((t.grid_rows(), t.grid_cols(), t.len()), (4, 6, 6));
        let padded = t.pad(&Grid::new(3, 5)).unwrap();
        assert_eq!(padded.to_string(), ".....#\n.....#\n.....#\n######\n");
        assert!(matches!(
            t.pad(&Grid::new(5, 5)),
            Err(GridError::TilingGridSize { .. })
        ));
        assert!(matches!(
            t.split(&Grid::new(3, 5)),
            Err(GridError::TilingGridSize { .. })
        ));
        assert!(matches!(
            t.assemble(&[]),
            Err(GridError::TilingMapCount {
                expected: 6,
                found: 0
            })
        ));
    }
}
