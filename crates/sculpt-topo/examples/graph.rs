//! Builds a topological world from a small grid split into four maps, with
//! a via-point in each room and four linkage via-points ("doors") on the
//! shared borders, and prints its connectivity graph.
//!
//! ```sh
//! cargo run -p sculpt-topo --example graph
//! ```
//!
//! Each via-point `t` has one harmonic controller `a^t`, applicable at `s`
//! when `s` and `t` share a map (and a connected region of it); a door on a
//! border belongs to both maps it joins. Every pair is printed with the map
//! whose controller runs and the length of its path, then the route with
//! the fewest hops between two corners. Deterministic.

// An example reports what it did on stdout.
#![allow(clippy::print_stdout)]

use std::error::Error;

use sculpt_grid::Grid;
use sculpt_topo::{PointSpec, World, WorldConfig};

/// 20×20 cells, split into four 10×10 maps (map 0 top left, 1 top right,
/// 2 bottom left, 3 bottom right).
const MAP: &str = "\
....................
....................
..##..........##....
..##..........##....
....................
.......#####........
....................
....................
....................
.........#..........
.........#..........
....................
....................
....#########.......
....................
....................
..##..........##....
..##..........##....
....................
....................
";

fn main() -> Result<(), Box<dyn Error>> {
    let grid = Grid::parse_text(MAP)?;
    let via = [
        PointSpec::new("nw", 1, 1),
        PointSpec::new("ne", 1, 18),
        PointSpec::new("sw", 18, 1),
        PointSpec::new("se", 18, 18),
        // On a map's last row or column, facing a free cell of the next map.
        PointSpec::new("door-n", 4, 9),
        PointSpec::new("door-w", 9, 4),
        PointSpec::new("door-e", 9, 15),
        PointSpec::new("door-s", 15, 9),
    ];
    let world = World::split(&grid, 10, 10, &via, &[], &WorldConfig::PAPER)?;

    println!(
        "{} maps, {} via-points, {} applicable pairs (controllers)",
        world.tiling().len(),
        world.via_point_count(),
        world.controller_count()
    );
    for v in world.via_points() {
        let maps: Vec<String> = v.maps.iter().map(|m| m.to_string()).collect();
        let kind = if v.is_linkage() { "linkage" } else { "room" };
        println!(
            "  {:<7} at {} ({kind}, {})",
            v.name,
            v.cell,
            maps.join(" and ")
        );
    }

    println!("the graph (state -> target of the action: map, path length in cells):");
    for s in world.via_point_ids() {
        let pairs: Vec<String> = world
            .actions(s)
            .iter()
            .map(|&a| {
                let edge = world.edge(s, a).expect("an applicable pair has an edge");
                format!(
                    "{} ({}, {:.2})",
                    world.via_point(a.target()).name,
                    edge.map,
                    edge.length
                )
            })
            .collect();
        println!("  {:<7} -> {}", world.via_point(s).name, pairs.join(", "));
    }

    let (from, to) = (world.via_point_id("nw")?, world.via_point_id("se")?);
    let names = |route: Vec<_>| -> Vec<String> {
        route
            .into_iter()
            .map(|v| world.via_point(v).name.clone())
            .collect()
    };
    match world.fewest_hops(from, to) {
        Some(route) => println!("fewest hops nw -> se: {}", names(route).join(" -> ")),
        None => println!("se cannot be reached from nw"),
    }
    Ok(())
}
