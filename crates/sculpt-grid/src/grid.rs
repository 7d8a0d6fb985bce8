//! The occupancy grid: cells, typed indices and 4-connected components.

use std::fmt;

/// A cell of a grid, addressed as `(row, col)`.
///
/// Row 0 is the top row, column 0 the leftmost column: `(0, 0)` is the
/// top-left cell, rows grow downwards and columns grow to the right. This is
/// the order of the lines of a text map and of the pixels of a PGM image.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Cell {
    /// Row, counted from the top (0-based).
    pub row: usize,
    /// Column, counted from the left (0-based).
    pub col: usize,
}

impl Cell {
    /// The cell at `(row, col)`.
    pub const fn new(row: usize, col: usize) -> Cell {
        Cell { row, col }
    }
}

impl fmt::Display for Cell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {})", self.row, self.col)
    }
}

/// The row-major linear index of a cell in one particular grid:
/// `row * cols + col`.
///
/// An index is only meaningful for the grid that produced it
/// ([`Grid::index`]); it is what solvers use to address their unknowns.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
#[repr(transparent)]
pub struct CellIndex(u32);

impl CellIndex {
    /// The index as a `usize`, for indexing slices laid out row-major.
    #[inline]
    pub const fn get(self) -> usize {
        self.0 as usize
    }
}

/// What a cell holds.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum Occupancy {
    /// The robot may stand here.
    Free,
    /// An obstacle (wall, furniture, or unknown space treated as blocked).
    Obstacle,
}

/// The largest number of cells a grid may have: indices are stored as `u32`.
pub const MAX_CELLS: usize = u32::MAX as usize;

/// A rectangular occupancy grid of `rows × cols` cells, each free or an
/// obstacle.
///
/// Coordinates follow [`Cell`]: `(row, col)` with `(0, 0)` at the top left.
/// Its [`Display`](fmt::Display) prints the text map format (`#` obstacle,
/// `.` free), one line per row, which keeps test failures readable.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Grid {
    rows: usize,
    cols: usize,
    /// `true` where the cell is an obstacle, row-major.
    obstacle: Vec<bool>,
}

impl Grid {
    /// A grid with every cell free.
    ///
    /// # Panics
    /// If `rows` or `cols` is zero, or `rows * cols` exceeds [`MAX_CELLS`]:
    /// these are programming errors. Loaders check their input and return an
    /// error instead.
    pub fn new(rows: usize, cols: usize) -> Grid {
        Grid::filled(rows, cols, Occupancy::Free)
    }

    /// A grid with every cell set to `occupancy`.
    ///
    /// # Panics
    /// As [`Grid::new`].
    pub fn filled(rows: usize, cols: usize, occupancy: Occupancy) -> Grid {
        assert!(
            rows > 0 && cols > 0,
            "a grid needs at least one row and one column"
        );
        let n = rows.checked_mul(cols).filter(|&n| n <= MAX_CELLS);
        let n = n.expect("grid too large: rows * cols must fit in u32");
        Grid {
            rows,
            cols,
            obstacle: vec![occupancy == Occupancy::Obstacle; n],
        }
    }

    /// A grid whose cell `(row, col)` is `f(cell)`.
    ///
    /// # Panics
    /// As [`Grid::new`].
    pub fn from_fn(rows: usize, cols: usize, mut f: impl FnMut(Cell) -> Occupancy) -> Grid {
        let mut grid = Grid::new(rows, cols);
        for row in 0..rows {
            for col in 0..cols {
                let cell = Cell::new(row, col);
                grid.set(cell, f(cell));
            }
        }
        grid
    }

    /// Number of rows.
    #[inline]
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    #[inline]
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Number of cells, `rows * cols`.
    #[inline]
    pub fn len(&self) -> usize {
        self.obstacle.len()
    }

    /// Always `false`: a grid has at least one cell. Present for API symmetry.
    #[inline]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Whether `cell` lies inside the grid.
    #[inline]
    pub fn contains(&self, cell: Cell) -> bool {
        cell.row < self.rows && cell.col < self.cols
    }

    /// The linear index of `cell`, or `None` when it lies outside.
    #[inline]
    pub fn index(&self, cell: Cell) -> Option<CellIndex> {
        self.contains(cell)
            .then(|| CellIndex((cell.row * self.cols + cell.col) as u32))
    }

    /// The cell of a linear index.
    ///
    /// # Panics
    /// If `index` is out of range for this grid.
    #[inline]
    pub fn cell(&self, index: CellIndex) -> Cell {
        let i = index.get();
        assert!(
            i < self.len(),
            "cell index {i} out of range for a grid of {} cells",
            self.len()
        );
        Cell::new(i / self.cols, i % self.cols)
    }

    /// What `cell` holds, or `None` when it lies outside the grid.
    #[inline]
    pub fn get(&self, cell: Cell) -> Option<Occupancy> {
        self.index(cell).map(|i| self.occupancy_at(i))
    }

    /// What the cell with linear index `index` holds.
    ///
    /// # Panics
    /// If `index` is out of range.
    #[inline]
    pub fn occupancy_at(&self, index: CellIndex) -> Occupancy {
        if self.obstacle[index.get()] {
            Occupancy::Obstacle
        } else {
            Occupancy::Free
        }
    }

    /// Whether `cell` is inside the grid and free. Cells outside are not free.
    #[inline]
    pub fn is_free(&self, cell: Cell) -> bool {
        self.get(cell) == Some(Occupancy::Free)
    }

    /// Sets what `cell` holds.
    ///
    /// # Panics
    /// If `cell` lies outside the grid.
    #[inline]
    pub fn set(&mut self, cell: Cell, occupancy: Occupancy) {
        let i = self
            .index(cell)
            .unwrap_or_else(|| panic!("cell {cell} outside a {}×{} grid", self.rows, self.cols));
        self.obstacle[i.get()] = occupancy == Occupancy::Obstacle;
    }

    /// Per-cell obstacle flags, row-major (`true` = obstacle).
    #[inline]
    pub fn obstacle_mask(&self) -> &[bool] {
        &self.obstacle
    }

    /// Number of free cells.
    pub fn free_count(&self) -> usize {
        self.obstacle.iter().filter(|&&o| !o).count()
    }

    /// All free cells, row-major.
    pub fn free_cells(&self) -> impl Iterator<Item = Cell> + '_ {
        let cols = self.cols;
        self.obstacle
            .iter()
            .enumerate()
            .filter(|(_, o)| !**o)
            .map(move |(i, _)| Cell::new(i / cols, i % cols))
    }

    /// The up-to-four orthogonal neighbours of `cell` inside the grid, in the
    /// order up, left, right, down (free or not).
    pub fn neighbors4(&self, cell: Cell) -> impl Iterator<Item = Cell> + '_ {
        let Cell { row, col } = cell;
        let up = (row > 0).then(|| Cell::new(row - 1, col));
        let left = (col > 0).then(|| Cell::new(row, col - 1));
        let right = (col + 1 < self.cols).then(|| Cell::new(row, col + 1));
        let down = (row + 1 < self.rows).then(|| Cell::new(row + 1, col));
        [up, left, right, down].into_iter().flatten()
    }

    /// The moves a robot on the free cell `cell` can make to an
    /// 8-neighbour: to a free cell, and diagonally only when both orthogonal
    /// cells beside the step are free (never cutting an obstacle's corner).
    /// Yields `(cell, diagonal)` in the fixed order up, left, right, down,
    /// up-left, up-right, down-left, down-right. Nothing when `cell` is not a
    /// free cell of the grid.
    pub fn moves(&self, cell: Cell) -> impl Iterator<Item = (Cell, bool)> + '_ {
        const STEPS: [(isize, isize); 8] = [
            (-1, 0),
            (0, -1),
            (0, 1),
            (1, 0),
            (-1, -1),
            (-1, 1),
            (1, -1),
            (1, 1),
        ];
        let origin_free = self.is_free(cell);
        let at = move |dr: isize, dc: isize| -> Option<Cell> {
            let r = cell.row.checked_add_signed(dr)?;
            let c = cell.col.checked_add_signed(dc)?;
            let n = Cell::new(r, c);
            self.is_free(n).then_some(n)
        };
        STEPS
            .into_iter()
            .filter(move |_| origin_free)
            .filter_map(move |(dr, dc)| {
                let n = at(dr, dc)?;
                let diagonal = dr != 0 && dc != 0;
                if diagonal && (at(dr, 0).is_none() || at(0, dc).is_none()) {
                    return None;
                }
                Some((n, diagonal))
            })
    }

    /// The sub-grid of `rows × cols` cells whose top-left cell is `origin`.
    ///
    /// # Panics
    /// If the window does not lie inside the grid, or is empty.
    pub fn window(&self, origin: Cell, rows: usize, cols: usize) -> Grid {
        assert!(
            origin.row + rows <= self.rows && origin.col + cols <= self.cols,
            "window {rows}×{cols} at {origin} outside a {}×{} grid",
            self.rows,
            self.cols
        );
        Grid::from_fn(rows, cols, |c| {
            let g = Cell::new(origin.row + c.row, origin.col + c.col);
            self.get(g).expect("inside by the assertion above")
        })
    }

    /// Labels the 4-connected components of the free cells.
    ///
    /// Two free cells are connected when a path of orthogonal steps through
    /// free cells joins them. This is exactly the coupling of the 5-point
    /// Laplacian, so it decides which cells a harmonic field can reach.
    pub fn components(&self) -> Components {
        const NONE: u32 = u32::MAX;
        let mut label = vec![NONE; self.len()];
        let mut sizes = Vec::new();
        let mut stack = Vec::new();
        for start in 0..self.len() {
            if self.obstacle[start] || label[start] != NONE {
                continue;
            }
            let id = sizes.len() as u32;
            let mut size = 0usize;
            label[start] = id;
            stack.push(start);
            while let Some(i) = stack.pop() {
                size += 1;
                let cell = Cell::new(i / self.cols, i % self.cols);
                for n in self.neighbors4(cell) {
                    let j = n.row * self.cols + n.col;
                    if !self.obstacle[j] && label[j] == NONE {
                        label[j] = id;
                        stack.push(j);
                    }
                }
            }
            sizes.push(size);
        }
        Components {
            cols: self.cols,
            label,
            sizes,
        }
    }
}

impl fmt::Display for Grid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for row in self.obstacle.chunks(self.cols) {
            let line: String = row.iter().map(|&o| if o { '#' } else { '.' }).collect();
            writeln!(f, "{line}")?;
        }
        Ok(())
    }
}

impl fmt::Debug for Grid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "Grid {}×{}", self.rows, self.cols)?;
        fmt::Display::fmt(self, f)
    }
}

/// Identifier of a 4-connected component of free cells (see
/// [`Grid::components`]). Components are numbered `0..count()` in row-major
/// order of their first cell.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
#[repr(transparent)]
pub struct ComponentId(pub u32);

/// The 4-connected components of a grid's free cells.
#[derive(Clone, Debug)]
pub struct Components {
    cols: usize,
    label: Vec<u32>,
    sizes: Vec<usize>,
}

impl Components {
    /// Number of components.
    pub fn count(&self) -> usize {
        self.sizes.len()
    }

    /// The component of `cell`, or `None` for an obstacle or a cell outside.
    pub fn of(&self, cell: Cell) -> Option<ComponentId> {
        if cell.col >= self.cols {
            return None;
        }
        let i = cell.row.checked_mul(self.cols)?.checked_add(cell.col)?;
        match self.label.get(i) {
            Some(&l) if l != u32::MAX => Some(ComponentId(l)),
            _ => None,
        }
    }

    /// Whether `a` and `b` are free cells of the same component.
    pub fn connected(&self, a: Cell, b: Cell) -> bool {
        matches!((self.of(a), self.of(b)), (Some(x), Some(y)) if x == y)
    }

    /// Number of cells of component `id`.
    pub fn size(&self, id: ComponentId) -> usize {
        self.sizes[id.0 as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_round_trips_and_display_is_the_text_format() {
        let mut g = Grid::new(3, 4);
        g.set(Cell::new(1, 2), Occupancy::Obstacle);
        for cell in (0..3).flat_map(|r| (0..4).map(move |c| Cell::new(r, c))) {
            assert_eq!(g.cell(g.index(cell).unwrap()), cell);
        }
        assert_eq!(g.index(Cell::new(3, 0)), None);
        assert_eq!(g.to_string(), "....\n..#.\n....\n");
        assert_eq!(g.free_count(), 11);
    }

    #[test]
    fn components_split_at_walls() {
        let g = Grid::from_fn(3, 5, |c| {
            if c.col == 2 {
                Occupancy::Obstacle
            } else {
                Occupancy::Free
            }
        });
        let comps = g.components();
        assert_eq!(comps.count(), 2);
        assert!(comps.connected(Cell::new(0, 0), Cell::new(2, 1)));
        assert!(!comps.connected(Cell::new(0, 0), Cell::new(0, 3)));
        assert_eq!(comps.of(Cell::new(1, 2)), None);
        assert_eq!(comps.size(ComponentId(0)), 6);
    }

    #[test]
    fn moves_never_cut_corners() {
        let g = Grid::from_fn(3, 3, |c| {
            if c == Cell::new(0, 1) {
                Occupancy::Obstacle
            } else {
                Occupancy::Free
            }
        });
        let from_centre: Vec<Cell> = g.moves(Cell::new(1, 1)).map(|(c, _)| c).collect();
        // Up is blocked, and so are both upper diagonals (they pass (0, 1)).
        assert_eq!(
            from_centre,
            [
                Cell::new(1, 0),
                Cell::new(1, 2),
                Cell::new(2, 1),
                Cell::new(2, 0),
                Cell::new(2, 2)
            ]
        );
        assert_eq!(
            g.moves(Cell::new(0, 1)).count(),
            0,
            "no moves from an obstacle"
        );
        assert_eq!(
            g.moves(Cell::new(0, 0)).map(|(c, _)| c).collect::<Vec<_>>(),
            [Cell::new(1, 0)]
        );
    }

    #[test]
    fn diagonal_contact_does_not_connect() {
        let g = Grid::from_fn(2, 2, |c| {
            if c.row == c.col {
                Occupancy::Free
            } else {
                Occupancy::Obstacle
            }
        });
        assert_eq!(g.components().count(), 2);
    }
}
