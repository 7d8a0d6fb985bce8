//! The direct solver: what its symbolic analysis reports of the work, and
//! the fields of a large map factored in two halves.

mod common;

/// The flop count of a factorization: nothing for one cell; for two
/// coupled cells one division and one multiply-add (3 flops); a 50×50 map
/// about 5.5 × 10⁶; and the `n^{3/2}` growth of nested dissection.
#[test]
fn factor_flops_count_the_supernodal_work() {
    let flops = |r, c| {
        sculpt_harmonic::GridSymbolic::new(r, c)
            .unwrap()
            .factor_flops()
    };
    assert_eq!(flops(1, 1), 0.0);
    assert_eq!(flops(1, 2), 3.0);
    let f50 = flops(50, 50);
    assert!((4.5e6..6.5e6).contains(&f50), "{f50:e}");
    let growth = flops(100, 100) / f50;
    assert!(
        (5.0..12.0).contains(&growth),
        "×{growth} from 50² to 100² cells"
    );
}

/// A map of at least `SPLIT_CELLS` (250,000) cells is factored in two
/// halves at once; its fields equal, cell by cell to 1e-12 relative (measured: 1e-14), those
/// of the single factorization that smaller maps use (with a shared
/// analysis, `with_symbolic`), down to ψ far below 1e-8; and they are
/// harmonic to a componentwise residual of 1e-12. A 560×450 map of
/// random rectangles (the cut runs across its rows) with a goal set and
/// single goals.
#[test]
fn a_large_map_in_two_halves_keeps_the_fields_of_one_factorization() {
    use std::sync::Arc;

    use sculpt_harmonic::{DirectSolver, GridSymbolic, faer::Par};

    let g = common::rectangles(560, 450, 900, 12, 7);
    let goals = common::ten_goals(&g);
    let split = DirectSolver::new(&g).unwrap();
    let whole = DirectSolver::with_symbolic(
        Arc::new(GridSymbolic::new(g.rows(), g.cols()).unwrap()),
        &g,
        Par::Seq,
    )
    .unwrap();
    let pairs = split
        .fields(&goals)
        .unwrap()
        .into_iter()
        .zip(whole.fields(&goals).unwrap())
        .chain([(
            split.field_of_set(&goals[..3]).unwrap(),
            whole.field_of_set(&goals[..3]).unwrap(),
        )]);
    let (mut worst, mut smallest) = (0.0f64, f64::INFINITY);
    for (a, b) in pairs {
        assert!(
            a.residual().componentwise <= 1e-12,
            "{:e}",
            a.residual().componentwise
        );
        for (&x, &y) in a.psi_values().iter().zip(b.psi_values()) {
            if y == 0.0 {
                assert_eq!(x, 0.0);
            } else {
                worst = worst.max(((x - y) / y).abs());
                smallest = smallest.min(y);
            }
        }
    }
    assert!(worst <= 1e-12, "relative difference {worst:e}");
    assert!(smallest < 1e-8, "smallest ψ compared {smallest:e}");
}
