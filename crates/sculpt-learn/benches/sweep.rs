//! Sweeps of LEARN-WITH-USER-REWARDS on random graphs of 1e4, 1e5 and 1e6
//! states × 4 actions (target: ≤ 15 ms per sweep at 1e6 states, ≤ 150 MB
//! for that graph with its tables).
//!
//! Graphs are seeded (xoshiro256++), built before timing; each state has 4
//! distinct random successors, success probabilities in [0.5, 1], goal
//! state 0, a handful of advised pairs. The memory of the 1e6 graph with its
//! tables is printed, counted exactly and as the process's peak resident
//! size (`/proc/self/status`).

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
#[path = "common/random_graph.rs"]
mod random_graph;

use random_graph::random_graph;
use sculpt_advice::{Advice, RewardModel, StateId};
use sculpt_learn::{LearnParams, Task, TaskLearner, Update};

fn peak_resident_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

fn sweeps(c: &mut Criterion) {
    let mut group = c.benchmark_group("sweep");
    group
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(6));
    for n in [10_000usize, 100_000, 1_000_000] {
        let (graph, p) = random_graph(n, 4, 42);
        let task = Task::reach(StateId(1), StateId(0));
        for update in [Update::Synchronous, Update::InPlace] {
            let params = LearnParams {
                update,
                ..LearnParams::PAPER
            };
            let mut learner =
                TaskLearner::new(&graph, task.clone(), params, RewardModel::Paper).unwrap();
            for s in (1..n as u32).step_by(n / 8) {
                let t = graph.targets(StateId(s))[0];
                learner
                    .advise(
                        &Advice::Pair {
                            state: StateId(s),
                            target: StateId(t),
                        },
                        &p,
                    )
                    .unwrap();
            }
            // Sanity: values grow from the goal.
            for _ in 0..3 {
                learner.sweep(&p).unwrap();
            }
            assert!(learner.q_values().iter().any(|&q| q > 0.0));
            if n == 1_000_000 && update == Update::Synchronous {
                let (offsets, targets) = graph.csr();
                let graph_bytes = (offsets.len() + targets.len()) * 4;
                let p_bytes = p.len() * 8;
                let mb = |b: usize| b as f64 / 1e6;
                eprintln!(
                    "1e6 states × 4 actions: graph {:.1} MB + P {:.1} MB + learner tables {:.1} MB = {:.1} MB; \
                     peak resident {:.0} MB",
                    mb(graph_bytes),
                    mb(p_bytes),
                    mb(learner.table_bytes()),
                    mb(graph_bytes + p_bytes + learner.table_bytes()),
                    peak_resident_mb().unwrap_or(f64::NAN)
                );
            }
            group.bench_with_input(BenchmarkId::new(format!("{update:?}"), n), &n, |b, _| {
                b.iter(|| black_box(learner.sweep(black_box(&p)).unwrap()))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, sweeps);
criterion_main!(benches);
