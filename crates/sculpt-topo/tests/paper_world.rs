//! The paper's Figure-2 world: four 50×50 maps (100×100 cells), 22
//! via-points, 3 features. The numbers checked here were computed
//! independently (a Python BFS and Cholesky solve written for the fixture,
//! see `scenarios/worlds/paper/README.md`).

mod common;

use sculpt_topo::{ViaPointId, World};

fn id(w: &World, name: &str) -> ViaPointId {
    w.via_point_id(name).unwrap()
}

fn route_length(w: &World, names: &[&str]) -> f64 {
    names
        .windows(2)
        .map(|p| {
            w.edge(id(w, p[0]), id(w, p[1]).action())
                .unwrap_or_else(|| panic!("{p:?} applicable"))
                .length
        })
        .sum()
}

#[test]
fn structure_matches_the_fixture() {
    let w = common::paper_world();
    assert_eq!(w.via_point_count(), 22);
    assert_eq!(w.controller_count(), 134, "67 symmetric edges");
    assert_eq!(w.features().len(), 3);
    let linkage: Vec<&str> = w
        .via_points()
        .iter()
        .filter(|v| v.is_linkage())
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(
        linkage,
        [
            "hall-n",
            "hall-w",
            "hall-e",
            "hall-s",
            "store-door",
            "gallery-door",
            "lounge-door"
        ]
    );
    assert!(w.components().iter().all(|&c| c == 0), "connected");
    // Regions are cliques: n_s = region size − 1 summed over regions.
    assert_eq!(w.actions(id(&w, "start")).len(), 6, "R0 has 7 via-points");
    assert_eq!(
        w.actions(id(&w, "store")).len(),
        1,
        "the dead end leads only back to its door"
    );
    assert_eq!(w.actions(id(&w, "hall-n")).len(), 6 + 6, "in R0 and R1");
}

#[test]
fn routes_a_and_b() {
    let w = common::paper_world();
    let (start, target) = (id(&w, "start"), id(&w, "target"));
    assert_eq!(
        w.fewest_hops(start, target).unwrap().len(),
        4,
        "3 controller executions"
    );
    let a = route_length(&w, &["start", "hall-n", "hall-e", "target"]);
    let b = route_length(&w, &["start", "hall-w", "hall-s", "target"]);
    // No shorter than the 8-connected geodesics computed independently for
    // the fixture (145.36 and 160.18 cells), and close to them.
    assert!((145.35..=145.36 * 1.03).contains(&a), "route (a) {a}");
    assert!((160.17..=160.18 * 1.03).contains(&b), "route (b) {b}");
    assert!(b > a * 1.05 && b < a * 1.15, "route (b) is 5–15% longer");
    assert!(
        w.is_applicable(id(&w, "hall-w"), start.action()),
        "advice 2's pair (hall-w, a^start)"
    );
}

#[test]
fn features_are_seen_where_the_fixture_says() {
    let w = common::paper_world();
    let seen_from = |f: &str| -> Vec<&str> {
        let f = w.feature_id(f).unwrap();
        w.via_point_ids()
            .filter(|&v| w.sees(v).contains(&f))
            .map(|v| w.via_point(v).name.as_str())
            .collect()
    };
    assert_eq!(seen_from("poster"), ["target"]);
    assert_eq!(seen_from("extinguisher"), ["store"]);
    assert_eq!(seen_from("plant"), ["lounge", "lounge-door"]);
}
