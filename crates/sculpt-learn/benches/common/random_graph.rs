//! The random graphs of the sweep benchmarks, shared with
//! `cargo xtask bench-compare` (its Q1 workload includes this file), so
//! that both measure the same graph.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use sculpt_advice::Graph;
use sculpt_learn::Probabilities;

/// `n` states with `degree` distinct random successors each (never the
/// state itself), sorted; success probabilities uniform in [0.5, 1]; seeded
/// (xoshiro256++).
pub fn random_graph(n: usize, degree: usize, seed: u64) -> (Graph, Probabilities) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut offsets = Vec::with_capacity(n + 1);
    let mut targets = Vec::with_capacity(n * degree);
    offsets.push(0u32);
    let mut row = Vec::with_capacity(degree);
    for s in 0..n as u32 {
        row.clear();
        while row.len() < degree {
            let t = rng.random_range(0..n as u32);
            if t != s && !row.contains(&t) {
                row.push(t);
            }
        }
        row.sort_unstable();
        targets.extend_from_slice(&row);
        offsets.push(targets.len() as u32);
    }
    let p = (0..targets.len())
        .map(|_| rng.random_range(0.5..=1.0))
        .collect();
    let graph = Graph::from_csr(offsets, targets).unwrap();
    let p = Probabilities::new(&graph, p).unwrap();
    (graph, p)
}
