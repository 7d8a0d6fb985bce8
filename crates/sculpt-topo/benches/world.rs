//! Benchmarks of world building (issue "Topological world"): every
//! controller of a world, on one core (a one-thread rayon pool) and on all
//! cores.
//!
//! - `paper`: the Figure-2 world, four 50×50 maps (target ≤ 10 ms on one
//!   core).
//! - `turtlebot3`: the bundled real map split into 50×50 maps with
//!   automatic linkage via-points.
//!
//! Inputs are loaded before timing; the world's size is checked once.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use sculpt_topo::{World, WorldConfig};

fn build(c: &mut Criterion) {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let d = common::paper_data();
    let (via, feats) = (&d.points.via_points, &d.points.features);
    let world = World::new(&d.tiling, &d.maps, via, feats, &WorldConfig::PAPER).unwrap();
    eprintln!(
        "paper: {} via-points, {} controllers",
        world.via_point_count(),
        world.controller_count()
    );
    assert_eq!(world.controller_count(), 134);
    let mut group = c.benchmark_group("world");
    group.bench_function("paper (1 thread)", |b| {
        one.install(|| {
            b.iter(|| {
                black_box(
                    World::new(
                        &d.tiling,
                        black_box(&d.maps),
                        via,
                        feats,
                        &WorldConfig::PAPER,
                    )
                    .unwrap(),
                )
            })
        })
    });
    group.bench_function("paper (all threads)", |b| {
        b.iter(|| {
            black_box(
                World::new(
                    &d.tiling,
                    black_box(&d.maps),
                    via,
                    feats,
                    &WorldConfig::PAPER,
                )
                .unwrap(),
            )
        })
    });
    group.finish();

    let grid = common::turtlebot_grid();
    let via = common::turtlebot_linkage(&grid);
    let world = World::split(&grid, 50, 50, &via, &[], &WorldConfig::PAPER).unwrap();
    eprintln!(
        "turtlebot3: {} via-points, {} controllers (state-action pairs)",
        world.via_point_count(),
        world.controller_count()
    );
    assert!(world.controller_count() > 0);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut group = c.benchmark_group("world");
    group.bench_function("turtlebot3 (1 thread)", |b| {
        one.install(|| {
            b.iter(|| {
                black_box(
                    World::split(black_box(&grid), 50, 50, &via, &[], &WorldConfig::PAPER).unwrap(),
                )
            })
        })
    });
    group.bench_function("turtlebot3 (all threads)", |b| {
        b.iter(|| {
            black_box(
                World::split(black_box(&grid), 50, 50, &via, &[], &WorldConfig::PAPER).unwrap(),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, build);
criterion_main!(benches);
