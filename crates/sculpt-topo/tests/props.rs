//! Property tests on random worlds: applicability equals "share a map and lie
//! in one connected component of its domain", computed here independently by
//! breadth-first search; controller paths are legal and no shorter than the
//! grid geodesic; linkage via-points belong to both maps; the CSR layout is
//! consistent.

use std::collections::VecDeque;

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sculpt_grid::{Cell, Grid, Tiling};
use sculpt_topo::{PointSpec, ViaPointId, World, WorldConfig, auto_linkage};

const MAP: usize = 10;

/// Whether global `cell` is in the domain of the map with origin `o`: the
/// map's rectangle grown by one cell, minus the ring's four corners.
fn in_domain(o: Cell, cell: Cell) -> bool {
    let (r, c) = (
        cell.row as isize - o.row as isize,
        cell.col as isize - o.col as isize,
    );
    let m = MAP as isize;
    let inside = (-1..=m).contains(&r) && (-1..=m).contains(&c);
    let corner = (r == -1 || r == m) && (c == -1 || c == m);
    inside && !corner
}

/// Grid distances from `from` within the domain at `o`: 4-connected BFS
/// hops, and the 8-connected no-corner-cutting geodesic length (Dijkstra on
/// steps of 1 and √2).
fn distances(g: &Grid, o: Cell, from: Cell) -> (Vec<Option<usize>>, Vec<f64>) {
    let ok = |c: Cell| g.is_free(c) && in_domain(o, c);
    let idx = |c: Cell| c.row * g.cols() + c.col;
    let mut hops = vec![None; g.len()];
    hops[idx(from)] = Some(0);
    let mut q = VecDeque::from([from]);
    while let Some(c) = q.pop_front() {
        for n in g.neighbors4(c) {
            if ok(n) && hops[idx(n)].is_none() {
                hops[idx(n)] = Some(hops[idx(c)].unwrap() + 1);
                q.push_back(n);
            }
        }
    }
    let mut dist = vec![f64::INFINITY; g.len()];
    dist[idx(from)] = 0.0;
    let mut done = vec![false; g.len()];
    while let Some(k) = (0..g.len())
        .filter(|&k| !done[k] && dist[k].is_finite())
        .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))
    {
        done[k] = true;
        let c = Cell::new(k / g.cols(), k % g.cols());
        for (n, diagonal) in g.moves(c) {
            if ok(n) {
                let d = dist[k]
                    + if diagonal {
                        std::f64::consts::SQRT_2
                    } else {
                        1.0
                    };
                if d < dist[idx(n)] {
                    dist[idx(n)] = d;
                }
            }
        }
    }
    (hops, dist)
}

fn arb_world() -> impl Strategy<Value = (Grid, Vec<PointSpec>)> {
    (
        arb_grid_sized(),
        proptest::collection::vec((0..2 * MAP, 0..2 * MAP), 2..10),
    )
        .prop_map(|(g, cells)| {
            let mut via: Vec<PointSpec> = Vec::new();
            for (k, (r, c)) in cells.into_iter().enumerate() {
                let cell = Cell::new(r, c);
                if g.is_free(cell) && !via.iter().any(|p| p.cell == cell) {
                    via.push(PointSpec {
                        name: format!("v{k}"),
                        cell,
                    });
                }
            }
            let tiling = Tiling::new(2 * MAP, 2 * MAP, MAP, MAP).unwrap();
            for p in auto_linkage(&g, &tiling) {
                if !via.iter().any(|q| q.cell == p.cell) {
                    via.push(p);
                }
            }
            (g, via)
        })
}

/// 20×20 grids (2×2 maps of 10×10) with obstacle density up to 0.35.
fn arb_grid_sized() -> impl Strategy<Value = Grid> {
    (0.0..0.35f64).prop_flat_map(|density| {
        proptest::collection::vec(proptest::bool::weighted(density), 4 * MAP * MAP).prop_map(
            |bits| {
                Grid::from_fn(2 * MAP, 2 * MAP, |c| {
                    if bits[c.row * 2 * MAP + c.col] {
                        sculpt_grid::Occupancy::Obstacle
                    } else {
                        sculpt_grid::Occupancy::Free
                    }
                })
            },
        )
    })
}

fn check_world(g: &Grid, via: &[PointSpec]) -> Result<(), TestCaseError> {
    let world = World::split(g, MAP, MAP, via, &[], &WorldConfig::PAPER)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let tiling = world.tiling();
    let origins: Vec<Cell> = tiling.map_ids().map(|m| tiling.map_origin(m)).collect();
    // Membership: every domain that holds the via-point's cell.
    for (k, p) in via.iter().enumerate() {
        let v = world.via_point(ViaPointId(k as u32));
        let expected: Vec<u32> = (0..origins.len() as u32)
            .filter(|&m| in_domain(origins[m as usize], p.cell))
            .collect();
        let got: Vec<u32> = v.maps.iter().map(|m| m.0).collect();
        prop_assert_eq!(&got, &expected, "maps of {}", p.name);
        if p.name.starts_with("link-") {
            prop_assert!(v.is_linkage(), "{} should be a linkage via-point", p.name);
        }
    }
    // Applicability and paths.
    let csr = world.csr();
    prop_assert_eq!(csr.states(), via.len());
    for s in world.via_point_ids() {
        let acts = world.actions(s);
        prop_assert!(acts.windows(2).all(|w| w[0] < w[1]), "actions ascending");
        prop_assert_eq!(acts.len(), csr.range(s).len());
        let from = via[s.get()].cell;
        let per_map: Vec<(Vec<Option<usize>>, Vec<f64>)> =
            origins.iter().map(|&o| distances(g, o, from)).collect();
        for t in world.via_point_ids() {
            let to = via[t.get()].cell;
            let idx = to.row * g.cols() + to.col;
            let oracle = s != t
                && origins.iter().enumerate().any(|(m, &o)| {
                    in_domain(o, from) && in_domain(o, to) && per_map[m].0[idx].is_some()
                });
            prop_assert_eq!(
                world.is_applicable(s, t.action()),
                oracle,
                "{} -> {}",
                via[s.get()].name,
                via[t.get()].name
            );
            prop_assert_eq!(
                world.is_applicable(s, t.action()),
                world.is_applicable(t, s.action()),
                "symmetric"
            );
            let Some(edge) = world.edge(s, t.action()) else {
                continue;
            };
            prop_assert_eq!(edge.cells.first(), Some(&from));
            prop_assert_eq!(edge.cells.last(), Some(&to));
            let o = origins[edge.map.0 as usize];
            let mut length = 0.0;
            for w in edge.cells.windows(2) {
                let step = g.moves(w[0]).find(|&(c, _)| c == w[1]);
                prop_assert!(step.is_some(), "illegal step {} -> {}", w[0], w[1]);
                prop_assert!(in_domain(o, w[1]), "path leaves its map's domain");
                length += if step.unwrap().1 {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                };
            }
            prop_assert!((length - edge.length).abs() < 1e-9);
            let geodesic = per_map[edge.map.0 as usize].1[idx];
            prop_assert!(
                edge.length >= geodesic - 1e-9,
                "path {} shorter than the geodesic {}",
                edge.length,
                geodesic
            );
        }
    }
    // Fewest hops agrees with a BFS over `is_applicable`.
    let n = via.len();
    if n >= 2 {
        let (a, b) = (ViaPointId(0), ViaPointId((n - 1) as u32));
        let path = world.fewest_hops(a, b);
        let mut hops = vec![usize::MAX; n];
        hops[0] = 0;
        let mut q = VecDeque::from([a]);
        while let Some(s) = q.pop_front() {
            for t in world.neighbours(s) {
                if hops[t.get()] == usize::MAX {
                    hops[t.get()] = hops[s.get()] + 1;
                    q.push_back(t);
                }
            }
        }
        match path {
            Some(p) => {
                prop_assert_eq!(p.len() - 1, hops[n - 1]);
                prop_assert!(
                    p.windows(2)
                        .all(|w| world.is_applicable(w[0], w[1].action()))
                );
                prop_assert_eq!(world.components()[0], world.components()[n - 1]);
            }
            None => {
                prop_assert_eq!(hops[n - 1], usize::MAX);
                prop_assert!(world.components()[0] != world.components()[n - 1]);
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn applicability_and_paths_match_grid_search((g, via) in arb_world()) {
        check_world(&g, &via)?;
    }
}
