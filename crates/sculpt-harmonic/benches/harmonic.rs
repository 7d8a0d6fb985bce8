//! Benchmarks of the harmonic solvers (issue "Workspace foundation").
//!
//! 1. `map50/*`: one 50×50 map with obstacles, factorization plus the fields
//!    of 10 goals (target ≤ 1 ms on one core).
//! 2. `single/*`: one field on free and obstructed grids of 100², 500² and
//!    1000² cells, analysis + factorization + solve (target: 1000² free
//!    ≤ 1.5 s on 2 cores).
//! 3. `sor/*`: red-black SOR to the same normwise relative residual (1e-12),
//!    for comparison.
//!
//! Inputs are seeded and built outside the timed closures; each timed result
//! is checked once before timing, so a fast wrong answer cannot pass.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sculpt_grid::Grid;
use sculpt_harmonic::faer::Par;
use sculpt_harmonic::{DirectSolver, GridSymbolic, SorParams, SorSolver};

fn map50(c: &mut Criterion) {
    let g = common::rectangles(50, 50, 12, 9, 8);
    let goals = common::ten_goals(&g);
    let symbolic = Arc::new(GridSymbolic::new(50, 50).unwrap());
    // Check once: every field is accurate.
    let s = DirectSolver::with_symbolic(Arc::clone(&symbolic), &g, Par::Seq).unwrap();
    for f in s.fields(&goals).unwrap() {
        assert!(f.residual().relative <= 1e-12);
    }
    let mut group = c.benchmark_group("map50");
    group.bench_function("factor+10 goals (shared symbolic)", |b| {
        b.iter(|| {
            let s = DirectSolver::with_symbolic(Arc::clone(&symbolic), black_box(&g), Par::Seq)
                .unwrap();
            black_box(s.fields(black_box(&goals)).unwrap())
        })
    });
    group.bench_function("analyse+factor+10 goals", |b| {
        b.iter(|| {
            let s = DirectSolver::new(black_box(&g)).unwrap();
            black_box(s.fields(black_box(&goals)).unwrap())
        })
    });
    group.bench_function("symbolic analysis only", |b| {
        b.iter(|| black_box(GridSymbolic::new(50, 50).unwrap()))
    });
    group.bench_function("sor 10 goals", |b| {
        let sor = SorSolver::new(&g, SorParams::DEFAULT).unwrap();
        b.iter(|| {
            for &goal in &goals {
                black_box(sor.solve(&[goal], None).unwrap());
            }
        })
    });
    group.finish();
}

fn grids(n: usize) -> [(&'static str, Grid); 2] {
    let count = n * n / 400; // about a quarter of the cells obstructed
    [
        ("free", Grid::new(n, n)),
        (
            "obstructed",
            common::rectangles(n, n, count, (n / 20).max(3), 42),
        ),
    ]
}

fn single(c: &mut Criterion) {
    let mut group = c.benchmark_group("single");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    for n in [100usize, 500, 1000] {
        for (kind, g) in grids(n) {
            let goal = common::central_free_cell(&g);
            let par = Par::Seq; // faster than Par::rayon(2) here, see DirectSolver::with_par
            let f = DirectSolver::with_par(&g, par)
                .unwrap()
                .field_of_set(&[goal])
                .unwrap();
            assert!(f.residual().relative <= 1e-12);
            group.bench_with_input(BenchmarkId::new(format!("direct {kind}"), n), &g, |b, g| {
                b.iter(|| {
                    let s = DirectSolver::with_par(black_box(g), par).unwrap();
                    black_box(s.fields(&[goal]).unwrap())
                })
            });
        }
    }
    group.finish();
}

fn sor(c: &mut Criterion) {
    let mut group = c.benchmark_group("sor");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    for n in [100usize, 500] {
        for (kind, g) in grids(n) {
            let goal = common::central_free_cell(&g);
            let sor = SorSolver::new(&g, SorParams::DEFAULT).unwrap();
            let (_, report) = sor.solve(&[goal], None).unwrap();
            assert!(report.residual <= 1e-12);
            group.bench_with_input(BenchmarkId::new(format!("sor {kind}"), n), &g, |b, _| {
                b.iter(|| black_box(sor.solve(black_box(&[goal]), None).unwrap()))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, map50, single, sor);
criterion_main!(benches);
