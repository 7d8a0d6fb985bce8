//! Fixtures shared by the integration tests and the benchmarks: the bundled
//! TurtleBot3 map split into 50×50 maps, and (when present) the paper world.
#![allow(dead_code)]

use sculpt_grid::{Grid, LoadOptions, Tiling, load_map};
use sculpt_topo::{PointSpec, World, WorldConfig, auto_linkage};

pub fn repo_path(rel: &str) -> String {
    format!("{}/../../{rel}", env!("CARGO_MANIFEST_DIR"))
}

/// The TurtleBot3 map (384×384, unknown cells as obstacles).
pub fn turtlebot_grid() -> Grid {
    load_map(
        repo_path("scenarios/maps/turtlebot3_world/map.yaml"),
        &LoadOptions::default(),
    )
    .expect("the bundled map loads")
    .grid
}

/// The linkage via-points of the TurtleBot3 map split into 50×50 maps.
pub fn turtlebot_linkage(grid: &Grid) -> Vec<PointSpec> {
    let tiling = Tiling::covering(grid.rows(), grid.cols(), 50, 50).unwrap();
    auto_linkage(&tiling.pad(grid).unwrap(), &tiling)
}

/// The TurtleBot3 world: 50×50 maps, automatic linkage via-points.
pub fn turtlebot_world() -> World {
    let grid = turtlebot_grid();
    let via = turtlebot_linkage(&grid);
    World::split(&grid, 50, 50, &via, &[], &WorldConfig::PAPER).unwrap()
}

/// The paper's Figure-2 world (`scenarios/worlds/paper`): four 50×50 maps,
/// 2×2, with its via-points and features; text loaded before any timing.
pub struct PaperWorldData {
    pub tiling: Tiling,
    pub maps: Vec<Grid>,
    pub points: sculpt_topo::PointList,
}

pub fn paper_data() -> PaperWorldData {
    let dir = repo_path("scenarios/worlds/paper");
    let maps = (0..4)
        .map(|k| sculpt_grid::load_text(format!("{dir}/map-{k}.txt")).expect("paper map loads"))
        .collect();
    let text = std::fs::read_to_string(format!("{dir}/points.txt")).expect("points.txt");
    let points = sculpt_topo::PointList::parse(&text, "points.txt").expect("points parse");
    PaperWorldData {
        tiling: Tiling::new(100, 100, 50, 50).unwrap(),
        maps,
        points,
    }
}

pub fn paper_world() -> World {
    let d = paper_data();
    World::new(
        &d.tiling,
        &d.maps,
        &d.points.via_points,
        &d.points.features,
        &WorldConfig::PAPER,
    )
    .unwrap()
}
