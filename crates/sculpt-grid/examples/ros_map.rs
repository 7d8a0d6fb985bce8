//! Loads the bundled ROS map (TurtleBot3 world, map_server YAML and PGM),
//! prints its size, free cells and world frame, and splits it into the
//! paper's 50×50 maps.
//!
//! ```sh
//! cargo run -p sculpt-grid --example ros_map
//! ```
//!
//! The 384×384 grid is not a whole number of 50×50 maps, so it is first
//! padded with obstacles at the bottom and right to 400×400 (8×8 maps).
//! The table shows the free cells of each map; `-` marks a map that is all
//! obstacles. Deterministic: the same output on every run.

// An example reports what it did on stdout.
#![allow(clippy::print_stdout)]

use std::error::Error;

use sculpt_grid::{Cell, DEFAULT_MAP_SIZE, LoadOptions, MapFormat, Tiling, load_map};

const MAP: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../scenarios/maps/turtlebot3_world/map.yaml"
);

fn main() -> Result<(), Box<dyn Error>> {
    // Unknown cells (neither free nor occupied by map_server's thresholds)
    // load as obstacles: `LoadOptions::default()`.
    let map = load_map(MAP, &LoadOptions::default())?;
    assert_eq!(map.format, MapFormat::RosYaml);
    let grid = &map.grid;
    println!(
        "turtlebot3_world: {} × {} cells, {} free ({:.1} %), {} components of free cells",
        grid.rows(),
        grid.cols(),
        grid.free_count(),
        100.0 * grid.free_count() as f64 / grid.len() as f64,
        grid.components().count(),
    );
    if let Some(frame) = &map.frame {
        // Cell (0, 0) is the top-left one; the ROS origin is the lower-left
        // corner of the lower-left cell.
        let corner = frame.cell_center_to_world(Cell::new(0, 0));
        println!(
            "{} m per cell; centre of cell (0, 0) at ({:.3} m, {:.3} m)",
            frame.resolution(),
            corner.x,
            corner.y
        );
    }

    let tiling = Tiling::covering(grid.rows(), grid.cols(), DEFAULT_MAP_SIZE, DEFAULT_MAP_SIZE)?;
    let maps = tiling.split(&tiling.pad(grid)?)?;
    println!(
        "split into {} maps of {}×{} ({} down × {} across, padded to {}×{}); free cells per map:",
        maps.len(),
        tiling.map_rows(),
        tiling.map_cols(),
        tiling.maps_down(),
        tiling.maps_across(),
        tiling.grid_rows(),
        tiling.grid_cols(),
    );
    for map_row in 0..tiling.maps_down() {
        let row: Vec<String> = (0..tiling.maps_across())
            .map(|map_col| {
                let id = tiling.map_id(map_row, map_col).expect("inside the tiling");
                match maps[id.get()].free_count() {
                    0 => format!("{:>5}", "-"),
                    n => format!("{n:>5}"),
                }
            })
            .collect();
        println!("{}", row.join(""));
    }
    let free_maps = maps.iter().filter(|m| m.free_count() > 0).count();
    let borders = tiling.borders().count();
    println!("{free_maps} maps have free cells; {borders} shared borders between maps");
    Ok(())
}
