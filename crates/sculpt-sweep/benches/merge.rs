//! Records per second of `merge` at 10⁵ records: a records folder of one
//! scenario, 50,000 seeds and two schedules, whose records are copies of a
//! real run's with their regret and time varied by seed (merge reads,
//! checks, sorts and summarises them; their values only need to vary).
//!
//! `cargo bench -p sculpt-sweep --bench merge`
#![allow(missing_docs)]

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use sculpt_sweep::{Outcome, Record, Shard, Store, Sweep, merge, run_shard};

const SEEDS: u64 = 50_000;

fn folder() -> std::path::PathBuf {
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/sweeps");
    let text = format!(
        r#"Sweep(name: "merge-bench", scenarios: ["../paper.ron"], seeds: Range(0, {SEEDS}),
            schedules: [Schedule(name: "none"), Schedule(name: "optimal", along_optimal_route: true)],
            record: Speed(episodes: 20))"#
    );
    let sweep = Sweep::parse(&text, &scenarios.join("bench.ron")).expect("a sweep");
    let dir = std::env::temp_dir().join("sculpt-merge-bench");
    let _ = std::fs::remove_dir_all(&dir);
    // One real run per schedule, then copies for every key.
    let real = std::env::temp_dir().join("sculpt-merge-bench-real");
    let _ = std::fs::remove_dir_all(&real);
    let one = sweep.clone().with_seeds(1);
    run_shard(&one, &real, Shard::ALL, 1, &|_, _| {}).expect("the runs");
    let samples = merge(&real).expect("merged").records;
    let store = Store::open(&dir, sweep.manifest()).expect("a store");
    for key in sweep.keys() {
        let mut r: Record = samples
            .iter()
            .find(|s| s.key.schedule == key.schedule)
            .expect("a sample")
            .clone();
        if let Outcome::Speed(m) = &mut r.outcome {
            let f = 1.0 + (key.seed % 97) as f64 / 100.0;
            m.regret *= f;
            m.time = (m.time * f).round();
        }
        r.key = key;
        store.write(&r).expect("written");
    }
    dir
}

fn bench(c: &mut Criterion) {
    let dir = folder();
    let n = merge(&dir).expect("merged").runs;
    assert_eq!(n as u64, 2 * SEEDS);
    let mut g = c.benchmark_group("merge");
    g.sample_size(10);
    g.throughput(criterion::Throughput::Elements(n as u64));
    g.bench_function("1e5 records", |b| {
        b.iter(|| merge(&dir).expect("merged").to_json().len())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
