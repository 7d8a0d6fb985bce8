//! Automatic linkage on real-sized and adversarial maps, and the work limit
//! that refuses a world too large to finish.

use std::collections::HashSet;

use proptest::prelude::*;
use sculpt_grid::{Cell, Grid, Occupancy, Tiling};
use sculpt_topo::{
    PointSpec, TopoError, WorkLimits, World, WorldConfig, auto_linkage, auto_linkage_avoiding,
    estimate_work,
};

/// A 20×20 world of 10×10 maps whose only openings from map 0 are its
/// corner cell (9, 9): one facing pair to the east, one to the south. Two
/// runs of length 1 meet on one cell.
fn corner_world() -> Grid {
    Grid::from_fn(20, 20, |c| {
        let on_border = c.row == 9 || c.row == 10 || c.col == 9 || c.col == 10;
        let opening = (c.row == 9 && (c.col == 9 || c.col == 10)) || (c.col == 9 && c.row == 10);
        if on_border && !opening {
            Occupancy::Obstacle
        } else {
            Occupancy::Free
        }
    })
}

#[test]
fn two_runs_meeting_at_a_corner_get_one_via_point() {
    let grid = corner_world();
    let tiling = Tiling::new(20, 20, 10, 10).unwrap();
    let links = auto_linkage(&grid, &tiling);
    let cells: Vec<Cell> = links.iter().map(|p| p.cell).collect();
    assert_eq!(
        cells.iter().filter(|&&c| c == Cell::new(9, 9)).count(),
        1,
        "{links:?}"
    );
    let unique: HashSet<Cell> = cells.iter().copied().collect();
    assert_eq!(unique.len(), cells.len());
    let world = World::split(&grid, 10, 10, &links, &[], &WorldConfig::PAPER).unwrap();
    // The corner via-point links map 0 with maps 1 (east) and 2 (south).
    let corner = world
        .via_points()
        .iter()
        .find(|v| v.cell == Cell::new(9, 9))
        .unwrap();
    let maps: Vec<u32> = corner.maps.iter().map(|m| m.0).collect();
    assert_eq!(maps, [0, 1, 2]);
}

#[test]
fn generated_points_keep_off_the_users_cells() {
    let grid = corner_world();
    let tiling = Tiling::new(20, 20, 10, 10).unwrap();
    let links = auto_linkage_avoiding(&grid, &tiling, &[Cell::new(9, 9)]);
    assert!(links.iter().all(|p| p.cell != Cell::new(9, 9)), "{links:?}");
    let mut points = vec![PointSpec::new("mine", 9, 9)];
    points.extend(links);
    World::split(&grid, 10, 10, &points, &[], &WorldConfig::PAPER).unwrap();
}

/// A random grid of `n × n` cells with rectangles; deterministic from seed.
fn rectangles(n: usize, seed: u64, count: usize) -> Grid {
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = |m: usize| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 33) as usize) % m
    };
    let mut grid = Grid::new(n, n);
    for _ in 0..count {
        let side = 12.min(n / 2);
        let (h, w) = (1 + next(side), 1 + next(side));
        let (r, c) = (next(n - h), next(n - w));
        for row in r..r + h {
            for col in c..c + w {
                grid.set(Cell::new(row, col), Occupancy::Obstacle);
            }
        }
    }
    grid
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Small maps and many obstacles make short runs at corners often; the
    /// linkage never doubles a cell and the world always accepts it.
    #[test]
    fn linkage_never_doubles_a_cell(seed in 0u64..10_000, map in 3usize..8, obstacles in 0usize..60) {
        let grid = rectangles(4 * map, seed, obstacles);
        let tiling = Tiling::new(4 * map, 4 * map, map, map).unwrap();
        let links = auto_linkage(&grid, &tiling);
        let unique: HashSet<Cell> = links.iter().map(|p| p.cell).collect();
        prop_assert_eq!(unique.len(), links.len());
        prop_assert!(World::split(&grid, map, map, &links, &[], &WorldConfig::PAPER).is_ok());
    }
}

/// A warehouse-sized map: 1000×1000 cells, 400 maps of 50×50, automatic
/// linkage at the default split.
#[test]
fn a_large_map_splits_into_hundreds_of_maps() {
    let grid = rectangles(1000, 7, 3000);
    let links = auto_linkage(&grid, &Tiling::new(1000, 1000, 50, 50).unwrap());
    assert!(links.len() > 400, "{} linkage via-points", links.len());
    let world = World::split(&grid, 50, 50, &links, &[], &WorldConfig::PAPER).unwrap();
    assert_eq!(world.tiling().len(), 400);
    assert!(world.controller_count() > links.len());
}

/// A via-point on every cell of a free 1000×1000 map is refused before any
/// work, with the numbers, instead of growing until the machine runs out
/// of memory.
#[test]
fn a_world_too_large_is_refused_before_it_is_built() {
    let grid = Grid::new(1000, 1000);
    let every: Vec<PointSpec> = (0..1000)
        .flat_map(|r| (0..1000).map(move |c| PointSpec::new(format!("v{r}-{c}"), r, c)))
        .collect();
    let e = World::split(&grid, 50, 50, &every, &[], &WorldConfig::PAPER).unwrap_err();
    assert!(matches!(e, TopoError::TooLarge { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("400 maps")
            && text.contains("1000000 via-points")
            && text.contains("limit of 8.6 GB"),
        "{text}"
    );
    // A smaller limit refuses a small world, and the estimate is what the
    // error reports.
    let tiling = Tiling::new(100, 100, 50, 50).unwrap();
    let few = [PointSpec::new("a", 10, 10), PointSpec::new("b", 60, 60)];
    let limits = WorkLimits { max_bytes: 1000 };
    match World::split_within(
        &tiling,
        &Grid::new(100, 100),
        &few,
        &[],
        &WorldConfig::PAPER,
        &limits,
    ) {
        Err(TopoError::TooLarge { estimate, limit }) => {
            assert_eq!(estimate, estimate_work(&tiling, &few));
            assert_eq!(limit, 1000);
        }
        other => panic!("{other:?}"),
    }
}
