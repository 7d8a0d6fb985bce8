//! Bad worlds get errors naming the item, never a panic; features are seen
//! by the documented rule and resolved to the closest known via-points.

use sculpt_grid::{Cell, Grid, Tiling};
use sculpt_topo::{FeatureModel, PointList, PointSpec, TopoError, World, WorldConfig};

fn open(rows: usize, cols: usize) -> Grid {
    Grid::new(rows, cols)
}

fn walls() -> Grid {
    Grid::parse_text("......\n..##..\n......\n......\n").unwrap()
}

#[test]
fn misplaced_and_misnamed_items_are_named() {
    let g = walls();
    let cfg = WorldConfig::PAPER;
    let check = |via: &[PointSpec], feats: &[PointSpec], expected: &str| {
        let err = World::split(&g, 2, 3, via, feats, &cfg).unwrap_err();
        assert_eq!(err.to_string(), expected);
    };
    check(
        &[PointSpec::new("a", 1, 2)],
        &[],
        "via-point \"a\" at (1, 2) lies on an obstacle: move it to a free cell",
    );
    check(
        &[PointSpec::new("a", 9, 0)],
        &[],
        "via-point \"a\" at (9, 0) lies outside the 4×6 world",
    );
    check(
        &[PointSpec::new("a", 0, 0), PointSpec::new("a", 0, 1)],
        &[],
        "duplicate via-point name \"a\": names must be unique",
    );
    check(
        &[PointSpec::new("a b", 0, 0)],
        &[],
        "invalid via-point name \"a b\": use letters, digits, '_' and '-'",
    );
    check(
        &[],
        &[PointSpec::new("f", 1, 3)],
        "feature \"f\" at (1, 3) lies on an obstacle: move it to a free cell",
    );
    let err = World::split(
        &g,
        2,
        3,
        &[],
        &[],
        &WorldConfig {
            sensing_radius: f64::NAN,
        },
    )
    .unwrap_err();
    assert!(
        err.to_string()
            .starts_with("invalid parameter sensing_radius = NaN"),
        "{err}"
    );
}

#[test]
fn maps_of_mismatched_sizes_or_count() {
    let tiling = Tiling::new(4, 8, 4, 4).unwrap();
    let err = World::new(
        &tiling,
        &[open(4, 4), open(4, 5)],
        &[],
        &[],
        &WorldConfig::PAPER,
    )
    .unwrap_err();
    assert!(matches!(err, TopoError::MapSize { map: 1, .. }), "{err}");
    assert_eq!(
        err.to_string(),
        "map 1 is 4×5 but every map must be 4×4: all maps of a world have one size"
    );
    let err = World::new(&tiling, &[open(4, 4)], &[], &[], &WorldConfig::PAPER).unwrap_err();
    assert_eq!(err.to_string(), "expected 2 maps for a 1×2 layout, got 1");
}

#[test]
fn unknown_names_suggest() {
    let via = [
        PointSpec::new("door-east", 0, 0),
        PointSpec::new("start", 3, 5),
    ];
    let w = World::split(&open(4, 6), 4, 6, &via, &[], &WorldConfig::PAPER).unwrap();
    assert_eq!(
        w.via_point_id("door").unwrap_err().to_string(),
        "unknown via-point \"door\", did you mean \"door-east\"?"
    );
    assert_eq!(
        w.via_point_id("x").unwrap_err().to_string(),
        "unknown via-point \"x\": known via-points are door-east, start"
    );
    assert_eq!(
        w.feature_id("x").unwrap_err().to_string(),
        "unknown feature \"x\": the world has no features"
    );
}

#[test]
fn features_are_seen_by_radius_and_line_of_sight() {
    // A wall hides the poster from `behind`; `far` is out of range.
    let g = Grid::parse_text(
        "\
..........
..........
....#.....
....#.....
..........
",
    )
    .unwrap();
    let list = PointList::parse(
        "via near 3 7\nvia behind 3 1\nvia far 0 0\nvia tie 1 7\nfeature poster 2 7\n",
        "<points>",
    )
    .unwrap();
    let w = World::split(
        &g,
        5,
        10,
        &list.via_points,
        &list.features,
        &WorldConfig {
            sensing_radius: 6.5,
        },
    )
    .unwrap();
    let poster = w.feature_id("poster").unwrap();
    let id = |n: &str| w.via_point_id(n).unwrap();
    assert_eq!(w.sees(id("near")), [poster]);
    assert_eq!(w.sees(id("tie")), [poster]);
    assert!(
        w.sees(id("behind")).is_empty(),
        "the wall blocks the line of sight"
    );
    assert!(w.sees(id("far")).is_empty(), "out of the sensing radius");
    assert!(
        w.sees_from(Cell::new(4, 4), poster),
        "from below the wall the line is clear"
    );
    assert!(
        !w.sees_from(Cell::new(4, 1), poster),
        "this line clips the wall at (3, 4)"
    );

    let mut model = FeatureModel::new(&w);
    assert_eq!(
        model.resolve(&w, poster),
        None,
        "unknown until observed: explore"
    );
    assert!(model.observe(&w, id("far")).is_empty());
    assert_eq!(model.observe(&w, id("tie")), [poster]);
    assert_eq!(model.resolve(&w, poster), Some(vec![id("tie")]));
    assert!(
        model.observe(&w, id("near")).is_empty(),
        "already known: not new"
    );
    // Both are one cell from the poster: a tie resolves to both.
    assert_eq!(model.resolve(&w, poster), Some(vec![id("near"), id("tie")]));
    assert_eq!(model.known(poster), [id("near"), id("tie")]);
}
