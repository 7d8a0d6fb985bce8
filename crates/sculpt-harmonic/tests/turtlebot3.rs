//! The controller on the bundled real map (TurtleBot3 world, 384×384 cells at
//! 5 cm): whole-map fields, and the same map split into 50×50 maps.

use sculpt_grid::{Cell, LoadOptions, Tiling, load_map};
use sculpt_harmonic::DirectSolver;

fn turtlebot() -> sculpt_grid::Grid {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/maps/turtlebot3_world/map.yaml"
    );
    load_map(path, &LoadOptions::default())
        .expect("the bundled map loads")
        .grid
}

#[test]
fn descends_from_every_connected_cell_of_the_real_map() {
    let g = turtlebot();
    let solver = DirectSolver::new(&g).unwrap();
    let goals = [
        Cell::new(178, 245),
        Cell::new(140, 190),
        Cell::new(220, 200),
    ];
    for field in solver.fields(&goals).unwrap() {
        let res = field.residual();
        assert!(
            res.relative <= 1e-12 && res.componentwise <= 1e-12,
            "{res:?}"
        );
        let mut reached = 0;
        for start in g.free_cells() {
            if field.is_reachable_from(start) {
                let p = field
                    .descend(start)
                    .unwrap_or_else(|e| panic!("{start}: {e}"));
                assert_eq!(p.cells.last(), field.goals().cells().first());
                reached += 1;
            }
        }
        // The arena is one component of 7936 cells (plus three isolated cells).
        assert_eq!(reached, 7936);
    }
}

#[test]
fn split_into_50x50_maps_every_map_solves() {
    let g = turtlebot();
    let tiling = Tiling::covering(g.rows(), g.cols(), 50, 50).unwrap();
    let padded = tiling.pad(&g).unwrap();
    let maps = tiling.split(&padded).unwrap();
    let solvers = DirectSolver::factor_all(&maps);
    let mut solved = 0;
    for (map, solver) in maps.iter().zip(solvers) {
        let solver = solver.unwrap();
        let Some(goal) = map.free_cells().next() else {
            continue;
        };
        let field = solver.field(&[goal]).unwrap();
        for start in map.free_cells().filter(|&c| field.is_reachable_from(c)) {
            field.descend(start).unwrap();
        }
        solved += 1;
    }
    assert!(solved >= 4, "maps with free cells: {solved}");
}
