//! The bundled real map as a topological world: split into 50×50 maps with
//! automatic linkage via-points.

mod common;

#[test]
fn turtlebot3_world_is_connected_through_linkage_via_points() {
    let world = common::turtlebot_world();
    assert!(
        world.via_point_count() >= 4,
        "{} linkage via-points",
        world.via_point_count()
    );
    for v in world.via_points() {
        // Two maps, or three for a border cell at a map's corner (it faces
        // both neighbours).
        assert!(
            v.is_linkage() && v.maps.len() <= 3,
            "{} belongs to {:?}",
            v.name,
            v.maps
        );
    }
    // The arena is one free region, so its border crossings link up.
    let labels = world.components();
    let biggest = (0..world.via_point_count())
        .map(|i| labels.iter().filter(|&&l| l == labels[i]).count())
        .max()
        .unwrap();
    assert!(
        biggest * 2 > world.via_point_count(),
        "components {labels:?}"
    );
    for e in world.edges() {
        assert!(e.length >= 1.0 && e.cells.len() >= 2);
    }
}
