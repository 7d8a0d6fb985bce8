//! Controller domains pinned on worlds small enough to work out by hand:
//! which maps a via-point belongs to under the halo rule (the map plus its
//! neighbours' facing border cells, the ring's four corners excluded), the
//! exact controller paths in global cells, the map chosen between two
//! shared maps, fewest hops and the labelling of components.

use sculpt_grid::{Cell, Grid, MapId};
use sculpt_topo::{ActionId, PointSpec, ViaPointId, World, WorldConfig};

/// A free 4×6 world of 2×3 maps (ids 0 1 / 2 3) with four via-points:
///
/// ```text
///      col 0 1 2 | 3 4 5
/// row 0    a . . | . . .
///     1    . . b | . . .
///     ---------------------
///     2    . . . | d . .
///     3    . . . | . . c
/// ```
///
/// `b` lies in map 0's corner: it is in the halo of maps 1 (left column)
/// and 2 (top row) but is the ring corner of map 3. Likewise `d` belongs to
/// maps 1, 2 and 3, not 0.
fn four_maps() -> World {
    let via = [
        PointSpec::new("a", 0, 0),
        PointSpec::new("b", 1, 2),
        PointSpec::new("c", 3, 5),
        PointSpec::new("d", 2, 3),
    ];
    World::split(&Grid::new(4, 6), 2, 3, &via, &[], &WorldConfig::PAPER).unwrap()
}

const A: ViaPointId = ViaPointId(0);
const B: ViaPointId = ViaPointId(1);
const C: ViaPointId = ViaPointId(2);
const D: ViaPointId = ViaPointId(3);

fn maps(w: &World, v: ViaPointId) -> Vec<u32> {
    w.via_point(v).maps.iter().map(|m| m.0).collect()
}

#[test]
fn membership_follows_the_halo_without_ring_corners() {
    let w = four_maps();
    assert_eq!(maps(&w, A), [0]);
    assert_eq!(maps(&w, B), [0, 1, 2]);
    assert_eq!(maps(&w, C), [3]);
    assert_eq!(maps(&w, D), [1, 2, 3]);
    assert!(!w.via_point(A).is_linkage());
    assert!(w.via_point(B).is_linkage() && w.via_point(D).is_linkage());
}

#[test]
fn applicable_pairs_are_those_sharing_a_map() {
    let w = four_maps();
    let acts = |s| w.actions(s).to_vec();
    assert_eq!(acts(A), [B.action()]);
    assert_eq!(acts(B), [A.action(), D.action()]);
    assert_eq!(acts(C), [D.action()]);
    assert_eq!(acts(D), [B.action(), C.action()]);
    assert_eq!(w.controller_count(), 6);
    let csr = w.csr();
    assert_eq!(csr.offsets, [0, 1, 3, 4, 6]);
}

#[test]
fn paths_are_global_cells_of_the_chosen_map() {
    let w = four_maps();
    // b and d share maps 1 and 2. In either domain the diagonal b → d is
    // blocked by a ring corner (map 1's (2, 2), map 2's (1, 3)), so both
    // paths take two orthogonal steps; the tie goes to map 1, where the
    // path runs through (1, 3).
    let bd = w.edge(B, D.action()).unwrap();
    assert_eq!(bd.map, MapId(1));
    assert_eq!(
        bd.cells,
        [Cell::new(1, 2), Cell::new(1, 3), Cell::new(2, 3)]
    );
    assert_eq!(bd.length, 2.0);
    let db = w.edge(D, B.action()).unwrap();
    assert_eq!(db.map, MapId(1));
    assert_eq!(
        db.cells,
        [Cell::new(2, 3), Cell::new(1, 3), Cell::new(1, 2)]
    );
    assert_eq!(db.length, 2.0);
    // a → b in map 0 and d → c in map 3: one diagonal and one orthogonal
    // step, the 8-connected geodesic.
    for (s, t, map, from, to) in [
        (A, B, 0, Cell::new(0, 0), Cell::new(1, 2)),
        (B, A, 0, Cell::new(1, 2), Cell::new(0, 0)),
        (D, C, 3, Cell::new(2, 3), Cell::new(3, 5)),
        (C, D, 3, Cell::new(3, 5), Cell::new(2, 3)),
    ] {
        let e = w.edge(s, t.action()).unwrap();
        assert_eq!(e.map, MapId(map));
        assert_eq!(e.cells.len(), 3);
        assert_eq!((e.cells[0], e.cells[2]), (from, to));
        let mid = e.cells[1];
        assert!(
            mid.row.abs_diff(from.row).max(mid.col.abs_diff(from.col)) == 1
                && mid.row.abs_diff(to.row).max(mid.col.abs_diff(to.col)) == 1,
            "{:?}",
            e.cells
        );
        assert_eq!(e.length, std::f64::consts::SQRT_2 + 1.0);
    }
}

#[test]
fn fewest_hops_and_components_on_a_chain() {
    let w = four_maps();
    assert_eq!(w.fewest_hops(A, C), Some(vec![A, B, D, C]));
    assert_eq!(w.fewest_hops(C, A), Some(vec![C, D, B, A]));
    assert_eq!(w.fewest_hops(B, D), Some(vec![B, D]));
    assert_eq!(w.components(), [0, 0, 0, 0]);
}

#[test]
fn components_are_numbered_by_their_smallest_via_point() {
    // One 3×6 map cut in two by a wall.
    let grid = Grid::parse_text("..#...\n..#...\n..#...\n").unwrap();
    let via = [
        PointSpec::new("p0", 0, 0),
        PointSpec::new("p1", 2, 4),
        PointSpec::new("p2", 1, 1),
        PointSpec::new("p3", 0, 5),
        PointSpec::new("p4", 2, 0),
    ];
    let w = World::split(&grid, 3, 6, &via, &[], &WorldConfig::PAPER).unwrap();
    assert_eq!(w.components(), [0, 1, 0, 1, 0]);
    let p = |k: u32| ViaPointId(k);
    assert_eq!(w.fewest_hops(p(0), p(1)), None);
    assert_eq!(w.fewest_hops(p(3), p(2)), None);
    assert_eq!(w.fewest_hops(p(0), p(4)), Some(vec![p(0), p(4)]));
    assert_eq!(w.fewest_hops(p(3), p(1)), Some(vec![p(3), p(1)]));
    assert_eq!(w.actions(p(1)), [ActionId(3)]);
    assert_eq!(w.actions(p(2)), [ActionId(0), ActionId(4)]);
    // Three components, the middle one a single via-point.
    let grid = Grid::parse_text(".#.#.\n.#.#.\n").unwrap();
    let via = [
        PointSpec::new("x", 0, 4),
        PointSpec::new("y", 1, 0),
        PointSpec::new("z", 0, 2),
        PointSpec::new("w", 0, 0),
    ];
    let w = World::split(&grid, 2, 5, &via, &[], &WorldConfig::PAPER).unwrap();
    assert_eq!(w.components(), [0, 1, 2, 1]);
}
