//! World coordinates in metres: [`WorldFrame`] places a grid's cells in the
//! plane, the way ROS map_server does.

use nalgebra::{Isometry2, Point2, Vector2};

use crate::error::GridError;
use crate::grid::{Cell, Grid};

/// Continuous grid coordinates: `row` down from the top edge of the grid,
/// `col` right from its left edge, in cells. Cell `(r, c)` covers
/// `[r, r + 1) × [c, c + 1)`.
#[derive(Clone, Copy, PartialEq, Debug)]
pub struct GridPoint {
    /// Rows from the top edge.
    pub row: f64,
    /// Columns from the left edge.
    pub col: f64,
}

impl GridPoint {
    /// The centre of `cell`.
    pub fn center_of(cell: Cell) -> GridPoint {
        GridPoint {
            row: cell.row as f64 + 0.5,
            col: cell.col as f64 + 0.5,
        }
    }
}

/// Where a `rows × cols` grid lies in the world: map_server's `resolution`
/// and `origin`.
///
/// # Convention
///
/// - The map frame has x along the columns (to the right in the image) and
///   y along the rows *upwards*: image row 0 is the top of the map, the
///   largest y.
/// - `origin = (x, y, yaw)` is the pose of the lower-left corner of the
///   lower-left pixel (cell `(rows - 1, 0)`), as in map_server: a point at
///   `(u, v)` metres in the map frame is at `origin * (u, v)` in the world,
///   the map frame being rotated by `yaw` (counter-clockwise) about that
///   corner.
/// - Cell `(row, col)` covers the map-frame square
///   `[col, col + 1) × [rows - 1 - row, rows - row)` times `resolution`
///   (left and lower edges included, as ROS's `worldToMap` counts them); its
///   centre is at `((col + 0.5), (rows - row - 0.5)) * resolution`.
/// - [`GridPoint`] gives continuous grid coordinates in the same orientation
///   as [`Cell`]: row down from the top edge, column right from the left
///   edge, so cell `(r, c)` covers `[r, r + 1) × [c, c + 1)` and its centre
///   is `(r + 0.5, c + 0.5)`.
#[derive(Clone, Copy, PartialEq, Debug)]
pub struct WorldFrame {
    resolution: f64,
    origin: Isometry2<f64>,
    rows: usize,
    cols: usize,
}

impl WorldFrame {
    /// A frame with `resolution` metres per cell whose lower-left corner has
    /// the pose `origin`.
    ///
    /// # Errors
    /// [`GridError::InvalidFrame`] unless `resolution` is finite and
    /// positive, `origin` is finite and `rows, cols >= 1`.
    pub fn new(
        resolution: f64,
        origin: Isometry2<f64>,
        rows: usize,
        cols: usize,
    ) -> Result<WorldFrame, GridError> {
        let t = origin.translation.vector;
        let yaw = origin.rotation.angle();
        let ok = resolution.is_finite()
            && resolution > 0.0
            && t.x.is_finite()
            && t.y.is_finite()
            && yaw.is_finite()
            && rows > 0
            && cols > 0;
        if !ok {
            return Err(GridError::InvalidFrame {
                resolution,
                x: t.x,
                y: t.y,
                yaw,
                rows,
                cols,
            });
        }
        Ok(WorldFrame {
            resolution,
            origin,
            rows,
            cols,
        })
    }

    /// A frame from map_server's `resolution` and `origin: [x, y, yaw]`.
    ///
    /// # Errors
    /// As [`WorldFrame::new`].
    pub fn from_ros(
        resolution: f64,
        [x, y, yaw]: [f64; 3],
        rows: usize,
        cols: usize,
    ) -> Result<WorldFrame, GridError> {
        if !(x.is_finite() && y.is_finite() && yaw.is_finite()) {
            return Err(GridError::InvalidFrame {
                resolution,
                x,
                y,
                yaw,
                rows,
                cols,
            });
        }
        WorldFrame::new(
            resolution,
            Isometry2::new(Vector2::new(x, y), yaw),
            rows,
            cols,
        )
    }

    /// The frame of one metre per cell with the lower-left corner at the
    /// world origin, for maps without metadata.
    pub fn unit(grid: &Grid) -> WorldFrame {
        WorldFrame {
            resolution: 1.0,
            origin: Isometry2::identity(),
            rows: grid.rows(),
            cols: grid.cols(),
        }
    }

    /// Metres per cell.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// The pose of the lower-left corner of the lower-left cell.
    pub fn origin(&self) -> &Isometry2<f64> {
        &self.origin
    }

    /// Number of rows of the grid.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns of the grid.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// The world position of a grid point. Points outside the grid are
    /// extrapolated.
    pub fn grid_point_to_world(&self, p: GridPoint) -> Point2<f64> {
        let local = Point2::new(
            p.col * self.resolution,
            (self.rows as f64 - p.row) * self.resolution,
        );
        self.origin.transform_point(&local)
    }

    /// The grid point at a world position (possibly outside the grid).
    pub fn world_to_grid_point(&self, p: Point2<f64>) -> GridPoint {
        let local = self.origin.inverse_transform_point(&p);
        GridPoint {
            row: self.rows as f64 - local.y / self.resolution,
            col: local.x / self.resolution,
        }
    }

    /// The world position of the centre of `cell` (extrapolated for cells
    /// outside the grid).
    pub fn cell_center_to_world(&self, cell: Cell) -> Point2<f64> {
        self.grid_point_to_world(GridPoint::center_of(cell))
    }

    /// The cell containing a grid point, or `None` outside the grid (or for
    /// NaN). Cells include their top and left edges.
    pub fn grid_point_to_cell(&self, p: GridPoint) -> Option<Cell> {
        let inside =
            (0.0..self.rows as f64).contains(&p.row) && (0.0..self.cols as f64).contains(&p.col);
        // Inside and non-negative, so the casts are exact floors.
        inside.then(|| Cell::new(p.row as usize, p.col as usize))
    }

    /// The cell containing a world position, or `None` outside the grid (or
    /// for NaN).
    ///
    /// As in ROS (costmap_2d's `worldToMap`), a cell includes its left and
    /// lower edges in the map frame: the origin corner itself is in cell
    /// `(rows - 1, 0)`, the top edge of the map is outside. (On the top edge
    /// of a cell this differs from [`WorldFrame::grid_point_to_cell`] of
    /// [`WorldFrame::world_to_grid_point`], which counts rows downwards.)
    pub fn world_to_cell(&self, p: Point2<f64>) -> Option<Cell> {
        let local = self.origin.inverse_transform_point(&p);
        let (u, v) = (local.x / self.resolution, local.y / self.resolution);
        let inside = (0.0..self.cols as f64).contains(&u) && (0.0..self.rows as f64).contains(&v);
        // Inside and non-negative, so the casts are exact floors.
        inside.then(|| Cell::new(self.rows - 1 - v as usize, u as usize))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_without_yaw() {
        let f = WorldFrame::from_ros(0.5, [1.0, 2.0, 0.0], 4, 3).unwrap();
        let lower_left = f.grid_point_to_world(GridPoint { row: 4.0, col: 0.0 });
        assert!((lower_left - Point2::new(1.0, 2.0)).norm() < 1e-12);
        let top_right = f.grid_point_to_world(GridPoint { row: 0.0, col: 3.0 });
        assert!((top_right - Point2::new(2.5, 4.0)).norm() < 1e-12);
        assert_eq!(
            f.world_to_cell(Point2::new(1.1, 2.1)),
            Some(Cell::new(3, 0))
        );
        assert_eq!(
            f.world_to_cell(Point2::new(2.4, 3.9)),
            Some(Cell::new(0, 2))
        );
        assert_eq!(f.world_to_cell(Point2::new(0.9, 2.1)), None);
        // The lower and left edges belong to the grid, the upper and right
        // edges do not.
        assert_eq!(
            f.world_to_cell(Point2::new(1.0, 2.0)),
            Some(Cell::new(3, 0))
        );
        assert_eq!(f.world_to_cell(Point2::new(1.1, 4.0)), None);
        assert_eq!(f.world_to_cell(Point2::new(2.5, 3.0)), None);
        assert_eq!(
            f.world_to_cell(Point2::new(1.5, 3.0)),
            Some(Cell::new(1, 1))
        );
        assert_eq!(
            f.grid_point_to_cell(GridPoint { row: 0.0, col: 0.0 }),
            Some(Cell::new(0, 0))
        );
        assert_eq!(f.grid_point_to_cell(GridPoint { row: 4.0, col: 0.0 }), None);
        assert_eq!(f.world_to_cell(Point2::new(f64::NAN, 3.0)), None);
    }

    #[test]
    fn invalid_frames() {
        for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                WorldFrame::from_ros(r, [0.0; 3], 1, 1),
                Err(GridError::InvalidFrame { .. })
            ));
        }
        assert!(WorldFrame::from_ros(1.0, [f64::NAN, 0.0, 0.0], 1, 1).is_err());
        assert!(WorldFrame::from_ros(1.0, [0.0, 0.0, 0.0], 0, 1).is_err());
    }
}
