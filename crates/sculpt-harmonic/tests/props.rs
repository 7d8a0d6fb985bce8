//! Property tests on random maps and goals: the discrete maximum principle,
//! agreement of the direct and SOR solvers, and the controller's guarantee.

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sculpt_grid::arbitrary::arb_grid_with_free_cells;
use sculpt_grid::{Cell, Grid};
use sculpt_harmonic::{DirectSolver, Field, SorParams, SorSolver};

/// ψ at the 4 orthogonal neighbours (0 for obstacles and outside).
fn neighbours(f: &Field, g: &Grid, c: Cell) -> [f64; 4] {
    let at =
        |dr: isize, dc: isize| match (c.row.checked_add_signed(dr), c.col.checked_add_signed(dc)) {
            (Some(r), Some(col)) => f.psi(Cell::new(r, col)),
            _ => 0.0,
        };
    let _ = g;
    [at(-1, 0), at(0, -1), at(0, 1), at(1, 0)]
}

/// No interior extremum: every free non-goal cell lies between the smallest
/// and largest of its neighbours (to a relative 1e-14, plus `slack` in
/// absolute terms), and, for an exact solve (`slack == 0`), ψ = 0 only
/// where the goals cannot be reached. A strictly higher neighbour is not
/// required: the discrete equation allows plateaus (on a 3×6 map a cell
/// and its four neighbours are all exactly 1/3), which the controller
/// crosses; the descent checks test that it reaches a goal from every cell.
///
/// Relaxation controls the residual, not tiny values, so SOR is checked with
/// an absolute slack of its tolerance scale.
fn check_maximum_principle(f: &Field, slack: f64) -> Result<(), TestCaseError> {
    let g = f.grid();
    for c in g.free_cells() {
        if f.goals().cells().contains(&c) {
            prop_assert_eq!(f.psi(c), 1.0);
            continue;
        }
        let nb = neighbours(f, g, c);
        let (lo, hi) = nb.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        let psi = f.psi(c);
        prop_assert!(
            psi <= hi * (1.0 + 1e-14) + slack,
            "interior maximum at {}: {:e} > {:e}",
            c,
            psi,
            hi
        );
        prop_assert!(
            psi >= lo * (1.0 - 1e-14) - slack,
            "interior minimum at {}: {:e} < {:e}",
            c,
            psi,
            lo
        );
        if slack > 0.0 {
            continue;
        }
        if psi == 0.0 {
            prop_assert!(!f.is_reachable_from(c), "psi = 0 at connected {}", c);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn direct_field_obeys_the_maximum_principle((g, goals) in arb_grid_with_free_cells(24, 24, 0.5, 1)) {
        let f = DirectSolver::new(&g).unwrap().field(&goals).unwrap();
        check_maximum_principle(&f, 0.0)?;
        let res = f.residual();
        prop_assert!(res.relative <= 1e-12 && res.componentwise <= 1e-12, "{:?}", res);
        // The controller reaches the goal from every connected cell.
        for start in g.free_cells().filter(|&c| f.is_reachable_from(c)) {
            let p = f.descend(start).map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert_eq!(p.cells.last(), Some(&goals[0]));
        }
    }

    #[test]
    fn goal_set_field_obeys_the_maximum_principle((g, goals) in arb_grid_with_free_cells(20, 20, 0.4, 4)) {
        let f = DirectSolver::new(&g).unwrap().field_of_set(&goals).unwrap();
        check_maximum_principle(&f, 0.0)?;
        prop_assert!(f.residual().relative <= 1e-12);
        // The controller reaches the goal set from every connected cell.
        for start in g.free_cells().filter(|&c| f.is_reachable_from(c)) {
            let p = f.descend(start).map_err(|e| TestCaseError::fail(format!("from {start}: {e}")))?;
            prop_assert!(f.goals().cells().contains(p.cells.last().unwrap()));
            prop_assert!(p.cells.windows(2).all(|w| f.psi(w[1]) >= f.psi(w[0])));
            let mut seen = p.cells.clone();
            seen.sort();
            seen.dedup();
            prop_assert_eq!(seen.len(), p.cells.len());
        }
    }

    #[test]
    fn direct_and_sor_agree((g, goals) in arb_grid_with_free_cells(20, 20, 0.4, 1)) {
        let d = DirectSolver::new(&g).unwrap().field(&goals).unwrap();
        let (s, report) = SorSolver::new(&g, SorParams::DEFAULT).unwrap().solve(&goals, None).unwrap();
        prop_assert!(report.residual <= 1e-12);
        check_maximum_principle(&s, 1e-10)?;
        for (a, b) in d.psi_values().iter().zip(s.psi_values()) {
            prop_assert!((a - b).abs() <= 1e-9, "direct {:e} vs sor {:e}", a, b);
        }
    }
}
