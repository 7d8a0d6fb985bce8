//! Loads a real ROS map and plans on it: the TurtleBot3 world is split into
//! 50×50 maps with linkage via-points placed automatically on the shared
//! borders, and the learner finds a route from one via-point to another.
//!
//! ```sh
//! cargo run -p sculpt-learn --example ros_route
//! ```
//!
//! The map (map_server YAML and PGM, 384×384 cells of 5 cm) is padded to
//! 8×8 maps; each via-point's harmonic controller is solved on its maps.
//! Controllers succeed with probability 0.995 per cell of their path
//! (`ExecutionModel::LengthDecay`), so the learner prefers short, few-hop
//! routes. The route is printed via-point by via-point with its cells and
//! metres, then its length in total. The same world as
//! `scenarios/turtlebot3.ron`. Deterministic.

// An example reports what it did on stdout.
#![allow(clippy::print_stdout)]

use std::error::Error;

use sculpt_advice::{RewardModel, StateId};
use sculpt_grid::{LoadOptions, Tiling, load_map};
use sculpt_learn::{LearnParams, Task, TaskLearner, graph_of, model_probabilities};
use sculpt_topo::{ExecutionModel, PointSpec, ViaPointId, World, WorldConfig, auto_linkage};

const MAP: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../scenarios/maps/turtlebot3_world/map.yaml"
);
const MAP_SIZE: usize = 50;

fn main() -> Result<(), Box<dyn Error>> {
    let map = load_map(MAP, &LoadOptions::default())?;
    let grid = &map.grid;

    // Linkage via-points on the borders of the padded grid, then the two
    // ends of the task: the west and east sides of the arena.
    let tiling = Tiling::covering(grid.rows(), grid.cols(), MAP_SIZE, MAP_SIZE)?;
    let mut via = auto_linkage(&tiling.pad(grid)?, &tiling);
    let linkage = via.len();
    via.push(PointSpec::new("west", 184, 148));
    via.push(PointSpec::new("east", 178, 245));
    let world = World::split(grid, MAP_SIZE, MAP_SIZE, &via, &[], &WorldConfig::PAPER)?;
    println!(
        "{}×{} cells in {} maps of {MAP_SIZE}×{MAP_SIZE}; {linkage} linkage via-points placed, \
         {} via-points, {} controllers",
        grid.rows(),
        grid.cols(),
        world.tiling().len(),
        world.via_point_count(),
        world.controller_count()
    );

    let graph = graph_of(&world);
    let p = model_probabilities(
        &world,
        &graph,
        &ExecutionModel::LengthDecay { per_cell: 0.995 },
    )
    .expect("length decay states its probabilities");
    let state = |name: &str| world.via_point_id(name).map(|v| StateId(v.0));
    let (start, target) = (state("west")?, state("east")?);
    let mut learner = TaskLearner::new(
        &graph,
        Task::reach(start, target),
        LearnParams::PAPER,
        RewardModel::Paper,
    )?;
    let report = learner.run(&p)?;
    let path = learner.greedy_path(start);
    println!(
        "learnt in {} sweeps (converged: {}); V(west) = {:.4}; the route {}:",
        report.sweeps,
        report.converged,
        learner.v(start),
        if path.reaches_goal() {
            "reaches east"
        } else {
            "does not reach east"
        }
    );

    // Learner states are via-points, by index (see `graph_of`).
    let via_points: Vec<ViaPointId> = path.states.iter().map(|s| ViaPointId(s.0)).collect();
    let frame = map.frame.as_ref();
    let mut cells = 0.0;
    for (i, &v) in via_points.iter().enumerate() {
        let point = world.via_point(v);
        let place = frame.map_or(String::new(), |f| {
            let p = f.cell_center_to_world(point.cell);
            format!(" = ({:.2} m, {:.2} m)", p.x, p.y)
        });
        let leg = via_points.get(i + 1).map_or(String::new(), |next| {
            let edge = world
                .edge(v, next.action())
                .expect("a greedy step is an applicable pair");
            cells += edge.length;
            format!("  -> {:.1} cells on {}", edge.length, edge.map)
        });
        println!("  {:<14} {}{place}{leg}", point.name, point.cell);
    }
    let metres = frame.map_or(f64::NAN, |f| cells * f.resolution());
    println!(
        "{} via-points, {:.1} cells of controller paths ({metres:.2} m)",
        path.states.len(),
        cells
    );
    Ok(())
}
