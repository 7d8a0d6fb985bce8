//! Numerical quality of the harmonic fields and of the controller, on seeded
//! test maps: residuals, positivity, descent from every connected cell,
//! underflow reporting, solver agreement, and the φ-form failure on record.

mod common;

use common::{central_free_cell, grid, maze, rectangles, serpentine, speckled};
use sculpt_grid::{Cell, Grid, Occupancy};
use sculpt_harmonic::{
    DirectSolver, Field, HarmonicError, HarmonicSolver, SmoothParams, SorParams, SorSolver,
    phi_form,
};

/// ψ > 0 exactly on the goals' components, 0 elsewhere; residuals tiny.
fn check_field(field: &Field) {
    let g = field.grid();
    for r in 0..g.rows() {
        for c in 0..g.cols() {
            let cell = Cell::new(r, c);
            let psi = field.psi(cell);
            assert!(
                psi.is_finite() && (0.0..=1.0).contains(&psi),
                "psi {psi:e} at {cell}"
            );
            if field.is_reachable_from(cell) {
                assert!(psi > 0.0, "psi = 0 at connected {cell}");
            } else {
                assert_eq!(psi, 0.0, "psi at unconnected {cell}");
            }
        }
    }
    let res = field.residual();
    assert!(
        res.relative <= 1e-12,
        "normwise residual {:e}",
        res.relative
    );
    assert!(
        res.componentwise <= 1e-12,
        "componentwise residual {:e}",
        res.componentwise
    );
}

/// The descent reaches a goal from every connected free cell, strictly
/// climbing (or level, across a plateau or onto a level goal), without
/// repeating a cell and without cutting corners.
fn check_descent_everywhere(field: &Field) {
    let g = field.grid();
    for start in g.free_cells() {
        if !field.is_reachable_from(start) {
            assert!(matches!(
                field.descend(start),
                Err(HarmonicError::Unreachable { .. })
            ));
            continue;
        }
        let path = field
            .descend(start)
            .unwrap_or_else(|e| panic!("from {start}: {e}"));
        assert_eq!(path.cells[0], start);
        let mut seen = path.cells.clone();
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), path.cells.len(), "a repeated cell from {start}");
        assert!(field.goals().cells().contains(path.cells.last().unwrap()));
        for w in path.cells.windows(2) {
            let (a, b) = (w[0], w[1]);
            // Level only across a plateau or onto a level goal.
            assert!(field.psi(b) >= field.psi(a), "not climbing at {a} -> {b}");
            let (dr, dc) = (a.row.abs_diff(b.row), a.col.abs_diff(b.col));
            assert!(dr <= 1 && dc <= 1 && dr + dc >= 1);
            assert!(g.is_free(b));
            if dr + dc == 2 {
                assert!(
                    g.is_free(Cell::new(a.row, b.col)) && g.is_free(Cell::new(b.row, a.col)),
                    "corner cut"
                );
            }
        }
    }
}

#[test]
fn free_map_field_is_accurate_and_descends() {
    let g = Grid::new(50, 50);
    let f = DirectSolver::new(&g)
        .unwrap()
        .field(&[Cell::new(10, 37)])
        .unwrap();
    check_field(&f);
    check_descent_everywhere(&f);
    // On the symmetry line of a free map the path is straight.
    let g = Grid::new(21, 50);
    let f = DirectSolver::new(&g)
        .unwrap()
        .field(&[Cell::new(10, 37)])
        .unwrap();
    let p = f.descend(Cell::new(10, 0)).unwrap();
    assert_eq!(p.length, 37.0);
    assert!(p.cells.iter().all(|c| c.row == 10));
}

#[test]
fn two_cell_wide_maze_descends_from_every_cell() {
    let g = maze(50, 7);
    assert_eq!(g.components().count(), 1, "a perfect maze is connected");
    let goal = central_free_cell(&g);
    let f = DirectSolver::new(&g).unwrap().field(&[goal]).unwrap();
    let min = g
        .free_cells()
        .map(|c| f.psi(c))
        .fold(f64::INFINITY, f64::min);
    // The far corners of the maze are deep below what φ = 1 − ψ can hold.
    assert!(min < 1e-30, "maze min psi {min:e}");
    check_field(&f);
    check_descent_everywhere(&f);
}

#[test]
fn random_rectangles_250_descends_from_every_cell() {
    let g = rectangles(250, 250, 160, 24, 3);
    let goal = central_free_cell(&g);
    let f = DirectSolver::new(&g).unwrap().field(&[goal]).unwrap();
    check_field(&f);
    check_descent_everywhere(&f);
}

/// On record: the classical φ form goes flat on this map and its descent
/// stalls, which is why the crate computes ψ directly (see docs/readings.md, "Model").
#[test]
fn phi_form_stalls_on_random_rectangles_250() {
    let g = rectangles(250, 250, 160, 24, 3);
    let goal = central_free_cell(&g);
    let psi = DirectSolver::new(&g).unwrap().field(&[goal]).unwrap();
    let phi = phi_form::solve_phi(&g, &[goal]).unwrap();
    // φ is exactly 1.0 on some connected cells: no information left there.
    let flat = g
        .free_cells()
        .filter(|&c| psi.is_reachable_from(c) && phi.phi(c) == 1.0)
        .count();
    assert!(flat > 0, "phi never rounded to 1");
    let min_psi = g
        .free_cells()
        .filter(|&c| psi.is_reachable_from(c))
        .map(|c| psi.psi(c))
        .fold(f64::INFINITY, f64::min);
    assert!(min_psi > 0.0 && min_psi < 1.1e-16, "min psi {min_psi:e}");
    let mut stalled = 0;
    for start in g
        .free_cells()
        .filter(|&c| psi.is_reachable_from(c))
        .step_by(7)
    {
        match phi.descend(start) {
            Ok(_) => {}
            Err(HarmonicError::Stalled { .. }) => stalled += 1,
            Err(e) => panic!("unexpected {e}"),
        }
        // ψ never stalls from the same cell.
        psi.descend(start).unwrap();
    }
    assert!(stalled > 0, "the phi form should stall somewhere");
}

#[test]
fn underflow_is_reported_never_wandered() {
    // A 1-wide corridor of about 1250 cells: ψ decays by 2 − √3 ≈ 0.27 per
    // cell and underflows f64 after roughly 560 cells.
    let g = serpentine(50, 50);
    let goal = Cell::new(0, 0);
    let f = DirectSolver::new(&g).unwrap().field(&[goal]).unwrap();
    let far = Cell::new(48, 49);
    assert!(f.is_reachable_from(far));
    match f.descend(far) {
        Err(HarmonicError::Underflow { .. } | HarmonicError::Stalled { .. }) => {}
        other => panic!("expected underflow, got {other:?}"),
    }
    // Near the goal the field is fine.
    let near = Cell::new(4, 10);
    let p = f.descend(near).unwrap();
    assert_eq!(*p.cells.last().unwrap(), goal);
    // Every start either reaches the goal or reports why; none loops.
    let (mut ok, mut under) = (0, 0);
    for start in g.free_cells() {
        match f.descend(start) {
            Ok(p) => {
                assert_eq!(*p.cells.last().unwrap(), goal);
                ok += 1;
            }
            Err(HarmonicError::Underflow { .. } | HarmonicError::Stalled { .. }) => under += 1,
            Err(e) => panic!("{e}"),
        }
    }
    assert!(ok > 100 && under > 100, "ok {ok}, underflow {under}");
}

#[test]
fn errors_name_the_problem() {
    let g = grid(&["..#..", "..#..", "..#.."]);
    let s = DirectSolver::new(&g).unwrap();
    assert!(matches!(s.field(&[]), Err(HarmonicError::NoGoal)));
    assert!(matches!(
        s.field(&[Cell::new(0, 2)]),
        Err(HarmonicError::GoalOnObstacle { .. })
    ));
    assert!(matches!(
        s.field(&[Cell::new(3, 0)]),
        Err(HarmonicError::GoalOutside { .. })
    ));
    let f = s.field(&[Cell::new(0, 0)]).unwrap();
    assert!(matches!(
        f.descend(Cell::new(1, 4)),
        Err(HarmonicError::Unreachable { .. })
    ));
    assert!(matches!(
        f.descend(Cell::new(1, 2)),
        Err(HarmonicError::StartOnObstacle { .. })
    ));
    assert!(matches!(
        f.descend(Cell::new(9, 9)),
        Err(HarmonicError::StartOutside { .. })
    ));
    let msg = f.descend(Cell::new(1, 4)).unwrap_err().to_string();
    assert!(
        msg.contains("(1, 4)") && msg.contains("connected component"),
        "{msg}"
    );
    assert_eq!(f.psi(Cell::new(1, 4)), 0.0);
    assert!(
        SorSolver::new(
            &g,
            SorParams {
                omega: Some(2.5),
                ..SorParams::DEFAULT
            }
        )
        .is_err()
    );
    assert!(
        SorSolver::new(
            &g,
            SorParams {
                tolerance: f64::NAN,
                ..SorParams::DEFAULT
            }
        )
        .is_err()
    );
}

#[test]
fn multi_goal_solve_matches_single_solves() {
    let g = speckled(40, 40, 0.2, 11);
    let s = DirectSolver::new(&g).unwrap();
    let goals: Vec<Cell> = g.free_cells().step_by(97).take(10).collect();
    let many = s.fields(&goals).unwrap();
    for (goal, f) in goals.iter().zip(&many) {
        let one = s.field(&[*goal]).unwrap();
        // One column or ten: different kernels, same numbers to rounding.
        for (a, b) in one.psi_values().iter().zip(f.psi_values()) {
            assert!(
                (a - b).abs() <= 1e-14 * a.abs().max(b.abs()),
                "{a:e} vs {b:e}"
            );
        }
        check_field(f);
    }
}

#[test]
fn goal_set_field_is_one_on_every_goal() {
    let g = rectangles(60, 60, 20, 10, 5);
    let s = DirectSolver::new(&g).unwrap();
    let goals: Vec<Cell> = g.free_cells().step_by(211).take(6).collect();
    let f = s.field(&goals).unwrap();
    for &goal in &goals {
        assert_eq!(f.psi(goal), 1.0);
    }
    check_field(&f);
    check_descent_everywhere(&f);
    // A goal set of adjacent cells (a doorway): the inner weights vanish.
    let door = [
        Cell::new(0, 0),
        Cell::new(0, 1),
        Cell::new(1, 0),
        Cell::new(1, 1),
    ];
    let g = Grid::new(20, 20);
    let f = DirectSolver::new(&g).unwrap().field(&door).unwrap();
    check_field(&f);
}

/// A free cell whose four orthogonal neighbours are all goals has ψ = 1
/// exactly, level with them: the controller steps onto a goal instead of
/// stalling (proptest's counterexample, 4×5 free map, from CI).
#[test]
fn a_cell_enclosed_by_goals_steps_onto_one() {
    let g = Grid::new(4, 5);
    let goals = [
        Cell::new(3, 3),
        Cell::new(1, 3),
        Cell::new(2, 4),
        Cell::new(2, 2),
    ];
    let f = DirectSolver::new(&g).unwrap().field_of_set(&goals).unwrap();
    let inside = Cell::new(2, 3);
    assert_eq!(f.psi(inside), 1.0);
    // Up, (1, 3), is the first move.
    assert_eq!(f.ascent_step(inside).unwrap(), Some(Cell::new(1, 3)));
    let p = f.descend(inside).unwrap();
    assert_eq!(p.cells, [inside, Cell::new(1, 3)]);
    assert_eq!(p.length, 1.0);
    check_field(&f);
    check_descent_everywhere(&f);
}

/// A 3×3 pocket of free cells enclosed by a ring of goals: ψ is 1 up to
/// rounding on the whole pocket, and 1 exactly at its centre once clamped
/// (a plateau with no goal beside it); the controller leaves it from every
/// cell, from the centre by the fewest level moves.
#[test]
fn a_pocket_enclosed_by_goals_is_climbed_out_of() {
    let g = Grid::new(9, 9);
    let mut goals = Vec::new();
    for r in 2..=6 {
        for c in 2..=6 {
            if r == 2 || r == 6 || c == 2 || c == 6 {
                goals.push(Cell::new(r, c));
            }
        }
    }
    let f = DirectSolver::new(&g).unwrap().field_of_set(&goals).unwrap();
    let centre = Cell::new(4, 4);
    assert_eq!(f.psi(centre), 1.0);
    let p = f.descend(centre).unwrap();
    assert_eq!(p.cells.len(), 3, "{:?}", p.cells);
    assert!(goals.contains(p.cells.last().unwrap()));
    check_descent_everywhere(&f);
}

/// Rounding can leave the weighted sum of a goal set's columns an ulp above
/// 1 beside the goals (proptest's counterexample, 4×9 map): ψ is clamped
/// to 1, so every non-goal cell is at most as high as the goals.
#[test]
fn a_goal_set_field_never_exceeds_one() {
    let g = grid(&[".#..#....", ".....#...", "..#.#...#", "#.#..#.##"]);
    let goals = [
        Cell::new(3, 6),
        Cell::new(2, 7),
        Cell::new(2, 5),
        Cell::new(1, 6),
    ];
    let f = DirectSolver::new(&g).unwrap().field_of_set(&goals).unwrap();
    // (2, 6) is enclosed by the four goals: 1.0000000000000002 unclamped.
    assert_eq!(f.psi(Cell::new(2, 6)), 1.0);
    assert_eq!(f.descend(Cell::new(2, 6)).unwrap().cells.len(), 2);
    check_field(&f);
    check_descent_everywhere(&f);
}

#[test]
fn factor_all_matches_one_by_one() {
    let maps: Vec<Grid> = (0..6)
        .map(|s| speckled(50, 50, 0.25, 100 + s))
        .chain([maze(52, 1)])
        .collect();
    let all = DirectSolver::factor_all(&maps);
    for (g, s) in maps.iter().zip(all) {
        let s = s.unwrap();
        let goal = central_free_cell(g);
        let a = s.field(&[goal]).unwrap();
        let b = DirectSolver::new(g).unwrap().field(&[goal]).unwrap();
        for (x, y) in a.psi_values().iter().zip(b.psi_values()) {
            assert!(
                (x - y).abs() <= 1e-15 * x.abs().max(y.abs()).max(1e-300),
                "{x:e} vs {y:e}"
            );
        }
    }
}

#[test]
fn direct_and_sor_agree() {
    for (g, seed) in [
        (speckled(30, 30, 0.2, 1), 1),
        (rectangles(40, 30, 8, 8, 2), 2),
        (maze(31, 3), 3),
    ] {
        let goal = central_free_cell(&g);
        let d = DirectSolver::new(&g).unwrap().field(&[goal]).unwrap();
        let sor = SorSolver::new(&g, SorParams::DEFAULT).unwrap();
        let (s, report) = sor.solve(&[goal], None).unwrap();
        assert!(report.residual <= 1e-12, "seed {seed}: {report:?}");
        let err = d
            .psi_values()
            .iter()
            .zip(s.psi_values())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err <= 1e-9, "seed {seed}: max |direct - sor| = {err:e}");
        // Both controllers agree where the field is well above the error.
        for start in g.free_cells().filter(|&c| d.psi(c) > 1e-6) {
            assert_eq!(
                d.descend(start).unwrap().cells.last(),
                s.descend(start).unwrap().cells.last()
            );
        }
    }
}

#[test]
fn sor_warm_start_after_a_door_closes() {
    // Two rooms joined by two doors; closing one changes the field a little.
    let mut rows = vec!["..............................".to_string(); 30];
    rows[15] = "#####..###################..##".to_string();
    let refs: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
    let open = grid(&refs);
    let mut closed = open.clone();
    closed.set(Cell::new(15, 5), Occupancy::Obstacle);
    closed.set(Cell::new(15, 6), Occupancy::Obstacle);
    let goal = [Cell::new(2, 2)];
    let before = SorSolver::new(&open, SorParams::DEFAULT)
        .unwrap()
        .solve(&goal, None)
        .unwrap()
        .0;
    let sor = SorSolver::new(&closed, SorParams::DEFAULT).unwrap();
    let (cold, cold_report) = sor.solve(&goal, None).unwrap();
    let (warm, warm_report) = sor.solve(&goal, Some(&before)).unwrap();
    assert!(
        warm_report.iterations < cold_report.iterations,
        "{warm_report:?} vs {cold_report:?}"
    );
    let direct = DirectSolver::new(&closed).unwrap().field(&goal).unwrap();
    for f in [&cold, &warm] {
        let err = direct
            .psi_values()
            .iter()
            .zip(f.psi_values())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err <= 1e-9, "{err:e}");
        assert_eq!(f.psi(Cell::new(15, 5)), 0.0);
    }
    // A warm start of another shape is refused.
    let other = SorSolver::new(&Grid::new(5, 5), SorParams::DEFAULT).unwrap();
    assert!(matches!(
        other.solve(&[Cell::new(0, 0)], Some(&before)),
        Err(HarmonicError::ShapeMismatch { .. })
    ));
}

#[test]
fn sor_reports_non_convergence() {
    let g = Grid::new(40, 40);
    let sor = SorSolver::new(
        &g,
        SorParams {
            max_iterations: 5,
            check_every: 1,
            ..SorParams::DEFAULT
        },
    )
    .unwrap();
    assert!(matches!(
        sor.solve(&[Cell::new(0, 0)], None),
        Err(HarmonicError::NotConverged { iterations: 5, .. })
    ));
}

#[test]
fn smooth_path_reaches_the_goal_through_free_cells() {
    for g in [Grid::new(50, 50), rectangles(50, 50, 12, 9, 8), maze(50, 2)] {
        let goal = central_free_cell(&g);
        let f = DirectSolver::new(&g).unwrap().field(&[goal]).unwrap();
        let mut ok = 0;
        let mut tried = 0;
        for start in g.free_cells().step_by(13) {
            tried += 1;
            let cells = f.descend(start).unwrap();
            match f.smooth_path(start, SmoothParams::default()) {
                Ok(p) => {
                    ok += 1;
                    let last = p.points.last().unwrap();
                    assert_eq!(
                        (last.x, last.y),
                        (goal.col as f64 + 0.5, goal.row as f64 + 0.5)
                    );
                    for q in &p.points {
                        assert!(g.is_free(Cell::new(q.y as usize, q.x as usize)));
                    }
                    // Gradient flow may pass an obstacle on the other side
                    // than the cell path, but it does not wander.
                    assert!(
                        p.length <= 2.0 * cells.length + 2.0,
                        "{} vs {}",
                        p.length,
                        cells.length
                    );
                }
                Err(HarmonicError::SmoothPathFailed { .. }) => {}
                Err(e) => panic!("{e}"),
            }
        }
        assert!(ok * 10 >= tried * 9, "smooth path succeeded {ok}/{tried}");
    }
}

#[test]
fn solving_is_deterministic() {
    let g = rectangles(80, 80, 30, 12, 9);
    let goal = central_free_cell(&g);
    let a = DirectSolver::new(&g).unwrap().field(&[goal]).unwrap();
    let b = DirectSolver::new(&g).unwrap().field(&[goal]).unwrap();
    assert!(
        a.psi_values()
            .iter()
            .zip(b.psi_values())
            .all(|(x, y)| x.to_bits() == y.to_bits())
    );
}

/// Both solvers behind the one trait, as a caller that does not care which.
#[test]
fn solvers_are_interchangeable_behind_the_trait() {
    let g = maze(31, 5);
    let goal = [central_free_cell(&g)];
    let direct = DirectSolver::new(&g).unwrap();
    let sor = SorSolver::new(&g, SorParams::DEFAULT).unwrap();
    let solvers: [&dyn HarmonicSolver; 2] = [&direct, &sor];
    let fields: Vec<Field> = solvers.iter().map(|s| s.field(&goal).unwrap()).collect();
    for s in solvers {
        assert_eq!(s.grid(), &g);
    }
    // Where the field is well above SOR's tolerance both controllers agree;
    // far down the maze only the direct solve resolves ψ (see `sor` docs).
    let start = g
        .free_cells()
        .find(|&c| (1e-6..1e-4).contains(&fields[0].psi(c)))
        .unwrap();
    assert_eq!(
        fields[0].descend(start).unwrap().cells,
        fields[1].descend(start).unwrap().cells
    );
}

/// Stepping the controller one cell at a time retraces `descend`.
#[test]
fn ascent_steps_retrace_the_descent() {
    let g = maze(50, 9);
    let f = DirectSolver::new(&g)
        .unwrap()
        .field(&[central_free_cell(&g)])
        .unwrap();
    for start in g.free_cells().step_by(31) {
        let path = f.descend(start).unwrap();
        let mut here = start;
        let mut stepped = vec![here];
        while let Some(next) = f.ascent_step(here).unwrap() {
            stepped.push(next);
            here = next;
        }
        assert_eq!(stepped, path.cells);
    }
    assert!(matches!(
        f.ascent_step(Cell::new(0, 0)),
        Err(HarmonicError::StartOnObstacle { .. })
    ));
}

/// On a 1×3 corridor with the goal at the end, `4ψ = Σ neighbours` (the
/// outside 0) gives ψ = 1/15, 4/15, 1 by hand; the controller walks it.
#[test]
fn three_cell_corridor_matches_the_hand_solution() {
    let g = grid(&["..."]);
    let f = DirectSolver::new(&g)
        .unwrap()
        .field(&[Cell::new(0, 2)])
        .unwrap();
    assert!((f.psi(Cell::new(0, 0)) - 1.0 / 15.0).abs() < 1e-16);
    assert!((f.psi(Cell::new(0, 1)) - 4.0 / 15.0).abs() < 1e-16);
    assert_eq!(f.psi(Cell::new(0, 2)), 1.0);
    let p = f.descend(Cell::new(0, 0)).unwrap();
    assert_eq!(p.cells, [Cell::new(0, 0), Cell::new(0, 1), Cell::new(0, 2)]);
    assert_eq!(p.length, 2.0);
    assert_eq!(
        f.ascent_step(Cell::new(0, 0)).unwrap(),
        Some(Cell::new(0, 1))
    );
    assert_eq!(
        f.ascent_step(Cell::new(0, 1)).unwrap(),
        Some(Cell::new(0, 2))
    );
    assert_eq!(f.ascent_step(Cell::new(0, 2)).unwrap(), None);
}
