//! The paper world (`scenarios/worlds/paper`) for the learner's tests.
#![allow(dead_code)]

use sculpt_advice::{Graph, StateId};
use sculpt_grid::Tiling;
use sculpt_topo::{PointList, World, WorldConfig};

pub fn paper_world() -> World {
    let dir = format!(
        "{}/../../scenarios/worlds/paper",
        env!("CARGO_MANIFEST_DIR")
    );
    let maps: Vec<_> = (0..4)
        .map(|k| sculpt_grid::load_text(format!("{dir}/map-{k}.txt")).expect("paper map loads"))
        .collect();
    let text = std::fs::read_to_string(format!("{dir}/points.txt")).expect("points.txt");
    let points = PointList::parse(&text, "points.txt").expect("points parse");
    let tiling = Tiling::new(100, 100, 50, 50).unwrap();
    World::new(
        &tiling,
        &maps,
        &points.via_points,
        &points.features,
        &WorldConfig::PAPER,
    )
    .unwrap()
}

pub fn state(world: &World, name: &str) -> StateId {
    StateId(world.via_point_id(name).unwrap().0)
}

pub fn names(world: &World, states: &[StateId]) -> Vec<String> {
    states
        .iter()
        .map(|s| world.via_points()[s.get()].name.clone())
        .collect()
}

pub fn graph(world: &World) -> Graph {
    sculpt_learn::graph_of(world)
}
