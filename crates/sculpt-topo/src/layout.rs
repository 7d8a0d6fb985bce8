//! One grid laid out as a world: the one routine that splits a grid into
//! maps, places the linkage via-points and holds the world to its work
//! limits, for scenario files (`Split` and `Grid` worlds) and for an
//! advisor's drafts alike.

use sculpt_grid::{Cell, Grid, Tiling};

use crate::{PointSpec, TopoError, WorkLimits, World, WorldConfig, auto_linkage_avoiding};

/// How one grid becomes a world of maps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    /// The size (rows, columns) of each map; the grid is padded with
    /// obstacles at the bottom and right to whole maps.
    pub map_size: (usize, usize),
    /// Whether linkage via-points are placed on the maps' shared borders
    /// ([`auto_linkage_avoiding`], keeping off the given via-points' cells).
    pub auto_linkage: bool,
    /// The world's parameters.
    pub config: WorldConfig,
    /// The most work the world may take.
    pub limits: WorkLimits,
}

/// A grid laid out: the world, and the linkage via-points placed (in the
/// world after the given ones).
#[derive(Debug)]
pub struct LaidOut {
    /// The world.
    pub world: World,
    /// The linkage via-points [`Layout::auto_linkage`] placed.
    pub linkage: Vec<PointSpec>,
}

/// Why a grid could not be laid out, with the linkage via-points placed
/// before the refusal (none if it came before they were), so that a caller
/// can say which point the error is about.
#[derive(Debug)]
pub struct LayoutError {
    /// The world's refusal.
    pub error: TopoError,
    /// The linkage via-points placed so far.
    pub linkage: Vec<PointSpec>,
}

impl World {
    /// `grid` laid out by `layout`: split into maps, with `via_points`,
    /// then the linkage via-points, and `features`. The work is estimated
    /// from the given via-points before the grid is padded, so a grid too
    /// large for the limits is refused before its padded copy is made
    /// (a 1 × 4 000 000 map pads to 50 × 4 000 000 cells).
    ///
    /// # Errors
    /// A map size that does not tile ([`TopoError::Grid`]), a world above
    /// the limits ([`TopoError::TooLarge`]), and [`World::split_within`]'s
    /// errors, as a [`LayoutError`] with the linkage via-points placed so
    /// far.
    pub fn lay_out(
        grid: &Grid,
        via_points: &[PointSpec],
        features: &[PointSpec],
        layout: &Layout,
    ) -> Result<LaidOut, Box<LayoutError>> {
        let fail =
            |error: TopoError, linkage: Vec<PointSpec>| Box::new(LayoutError { error, linkage });
        let (rows, cols) = layout.map_size;
        let tiling = Tiling::covering(grid.rows(), grid.cols(), rows, cols)
            .map_err(|e| fail(e.into(), vec![]))?;
        crate::estimate_work(&tiling, via_points)
            .check(&layout.limits)
            .map_err(|e| fail(e, vec![]))?;
        let padded = tiling.pad(grid).map_err(|e| fail(e.into(), vec![]))?;
        let linkage = if layout.auto_linkage {
            let taken: Vec<Cell> = via_points.iter().map(|p| p.cell).collect();
            auto_linkage_avoiding(&padded, &tiling, &taken)
        } else {
            Vec::new()
        };
        let mut all = via_points.to_vec();
        all.extend(linkage.iter().cloned());
        match World::build(
            tiling,
            padded,
            &all,
            features,
            &layout.config,
            &layout.limits,
        ) {
            Ok(world) => Ok(LaidOut { world, linkage }),
            Err(e) => Err(fail(e, linkage)),
        }
    }
}
