//! The sculpt side of `cargo xtask bench-compare` (docs/performance.md):
//! the workloads H1, H2, Q1, W1 and W2, measured with criterion in the
//! group `compare`, and their inputs written for the peers' script
//! (`xtask/peers/peers.py`), so that both sides solve the same systems and
//! run the same sweep.
//!
//! - **H1**: the paper world's first 50×50 map, symbolic analysis, numeric
//!   factorization and the fields of 10 goals (also with the analysis
//!   shared, as a world of many maps of one shape does).
//! - **H2**: a free 1000×1000 map, one field (the central cell).
//! - **Q1**: one synchronous sweep of LEARN-WITH-USER-REWARDS on the random
//!   graph of the sweep benchmarks, 10⁶ states × 4 actions (seed 42).
//! - **W1**: a warehouse-shaped map of 1006×1674 cells (aisles of shelving,
//!   seeded) to a world at the 50×50 split with automatic linkage.
//! - **W2**: a 5000×5000 map of rooms to a world, the same way.
//!
//! Environment: `SCULPT_BENCH_DIR` is where the inputs and the side
//! measurements (peak memory, accuracy) go (default
//! `target/bench-compare`); `SCULPT_BENCH_QUICK=1` shrinks W2 to 2000×2000
//! for a smoke run (its label says so); `SCULPT_BENCH_ONLY=W2` (ids, comma
//! separated) runs only those. Every timed result is checked once
//! before timing, so a fast wrong answer cannot pass.

#[path = "../../crates/sculpt-harmonic/tests/common/mod.rs"]
mod common;
#[path = "../../crates/sculpt-learn/benches/common/random_graph.rs"]
mod random_graph;

use std::fs;
use std::hint::black_box;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use criterion::{Criterion, SamplingMode};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use sculpt_advice::{Advice, RewardModel, StateId};
use sculpt_grid::{Cell, Grid, Occupancy};
use sculpt_harmonic::faer::Par;
use sculpt_harmonic::{DirectSolver, GridSymbolic};
use sculpt_learn::{LearnParams, Task, TaskLearner, Update};
use sculpt_topo::{Layout, WorkLimits, World, WorldConfig};
use serde_json::{Value, json};

fn out_dir() -> PathBuf {
    let dir = std::env::var_os("SCULPT_BENCH_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/bench-compare"));
    fs::create_dir_all(dir.join("inputs")).expect("create the bench-compare directory");
    dir
}

fn quick() -> bool {
    std::env::var("SCULPT_BENCH_QUICK").is_ok_and(|v| v == "1")
}

/// Merges `value` under `key` into the side measurements file.
fn record(key: &str, value: Value) {
    let path = out_dir().join("sculpt-side.json");
    let mut all: Value = fs::read_to_string(&path)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_else(|| json!({}));
    all[key] = value;
    fs::write(&path, serde_json::to_string_pretty(&all).unwrap()).expect("write side file");
}

/// A one-dimensional `.npy` file (format 1.0), little-endian.
fn write_npy(name: &str, descr: &str, bytes: &[u8], len: usize) {
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': ({len},), }}");
    let unpadded = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - unpadded % 64) % 64));
    header.push('\n');
    let mut f = fs::File::create(out_dir().join("inputs").join(name)).expect("create .npy");
    f.write_all(b"\x93NUMPY\x01\x00").unwrap();
    f.write_all(&(header.len() as u16).to_le_bytes()).unwrap();
    f.write_all(header.as_bytes()).unwrap();
    f.write_all(bytes).unwrap();
}

fn npy_f64(name: &str, v: &[f64]) {
    let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
    write_npy(name, "<f8", &bytes, v.len());
}

fn npy_u32(name: &str, v: &[u32]) {
    let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
    write_npy(name, "<u4", &bytes, v.len());
}

/// Peak resident memory since the last reset, in bytes (Linux).
fn peak_resident() -> Option<u64> {
    let status = fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    Some(line.split_whitespace().nth(1)?.parse::<u64>().ok()? * 1024)
}

/// Resets the peak resident memory to the current one (Linux ≥ 4.0).
fn reset_peak() -> bool {
    fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// The machine's dense rate on one core, in flops per second: faer's
/// 256×256 matrix product (`Par::Seq`), best of 20, the same kernels the
/// supernodal factorization calls on its (much smaller) blocks.
fn dense_rate() -> f64 {
    use sculpt_harmonic::faer::{Accum, Mat, linalg::matmul::matmul};
    let n = 256;
    let a = Mat::<f64>::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 * 0.1);
    let mut c = Mat::<f64>::zeros(n, n);
    let best = (0..20)
        .map(|_| {
            let t = std::time::Instant::now();
            matmul(
                c.as_mut(),
                Accum::Replace,
                a.as_ref(),
                a.as_ref(),
                1.0,
                Par::Seq,
            );
            black_box(&c);
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min);
    2.0 * (n * n * n) as f64 / best
}

fn h1(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/worlds/paper/map-0.txt");
    let text = fs::read_to_string(&path).expect("the paper world's map-0");
    let g = Grid::parse_text(&text).unwrap();
    let goals = common::ten_goals(&g);
    fs::write(out_dir().join("inputs/h1-map.txt"), &text).unwrap();
    let solver = DirectSolver::new(&g).unwrap();
    let fields = solver.fields(&goals).unwrap();
    let worst = fields
        .iter()
        .map(|f| f.residual().componentwise)
        .fold(0.0, f64::max);
    assert!(worst <= 1e-12, "H1 componentwise residual {worst:e}");
    let symbolic = Arc::new(GridSymbolic::new(50, 50).unwrap());
    record(
        "H1",
        json!({
            "cells": g.len(),
            "goals": goals.iter().map(|c| [c.row, c.col]).collect::<Vec<_>>(),
            "factor_entries": symbolic.factor_len(),
            "factor_flops": symbolic.factor_flops(),
            "dense_flops_per_s": dense_rate(),
            "componentwise_residual": worst,
        }),
    );
    let mut group = c.benchmark_group("compare");
    group.bench_function("H1", |b| {
        b.iter(|| {
            let s = DirectSolver::new(black_box(&g)).unwrap();
            black_box(s.fields(black_box(&goals)).unwrap())
        })
    });
    group.bench_function("H1 shared analysis", |b| {
        b.iter(|| {
            let s = DirectSolver::with_symbolic(Arc::clone(&symbolic), black_box(&g), Par::Seq)
                .unwrap();
            black_box(s.fields(black_box(&goals)).unwrap())
        })
    });
    // The breakdown: analysis alone, numeric factorization alone, and the
    // 10 fields from a factorization made before timing.
    group.bench_function("H1 analysis", |b| {
        b.iter(|| black_box(GridSymbolic::new(50, 50).unwrap()))
    });
    group.bench_function("H1 factorization", |b| {
        b.iter(|| {
            DirectSolver::with_symbolic(Arc::clone(&symbolic), black_box(&g), Par::Seq).unwrap()
        })
    });
    group.bench_function("H1 fields", |b| {
        b.iter(|| black_box(solver.fields(black_box(&goals)).unwrap()))
    });
    group.finish();
}

fn h2(c: &mut Criterion) {
    let n = 1000;
    let g = Grid::new(n, n);
    let goal = common::central_free_cell(&g);
    let field = DirectSolver::new(&g)
        .unwrap()
        .field_of_set(&[goal])
        .unwrap();
    let residual = field.residual();
    assert!(
        residual.relative <= 1e-12,
        "H2 residual {:e}",
        residual.relative
    );
    npy_f64("h2-psi.npy", field.psi_values());
    let tiny = field
        .psi_values()
        .iter()
        .copied()
        .filter(|&v| v > 0.0)
        .fold(1.0, f64::min);
    record(
        "H2",
        json!({
            "rows": n, "cols": n, "goal": [goal.row, goal.col],
            "relative_residual": residual.relative,
            "componentwise_residual": residual.componentwise,
            "smallest_psi": tiny,
        }),
    );
    drop(field);
    record("H2 breakdown", h2_breakdown(&g, goal));
    let mut group = c.benchmark_group("compare");
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(10));
    group.bench_function("H2", |b| {
        b.iter(|| {
            let s = DirectSolver::new(black_box(&g)).unwrap();
            black_box(s.fields(&[goal]).unwrap())
        })
    });
    group.finish();
}

/// Where H2's time goes, outside criterion (each phase is seconds long):
/// the median of 3 timed runs of the symbolic analysis, the numeric
/// factorization sequentially and with faer's `Par::rayon(2)` (which
/// parallelises inside each supernode's dense kernels; the supernodes are
/// visited one after another), and the one field; with the
/// factorization's flop count and this core's dense rate.
fn h2_breakdown(g: &Grid, goal: Cell) -> Value {
    fn median(mut f: impl FnMut() -> f64) -> f64 {
        let mut t: Vec<f64> = (0..3).map(|_| f()).collect();
        t.sort_by(f64::total_cmp);
        t[1]
    }
    let timed = |f: &mut dyn FnMut()| {
        let t = Instant::now();
        f();
        t.elapsed().as_secs_f64()
    };
    let sym = Arc::new(GridSymbolic::new(g.rows(), g.cols()).unwrap());
    let analysis =
        median(|| timed(&mut || drop(black_box(GridSymbolic::new(g.rows(), g.cols()).unwrap()))));
    let factor = |par: Par| {
        median(|| {
            timed(&mut || {
                drop(black_box(
                    DirectSolver::with_symbolic(Arc::clone(&sym), g, par).unwrap(),
                ))
            })
        })
    };
    let (seq, two) = (factor(Par::Seq), factor(Par::rayon(2)));
    let solver = DirectSolver::with_symbolic(Arc::clone(&sym), g, Par::Seq).unwrap();
    let field = median(|| timed(&mut || drop(black_box(solver.fields(&[goal]).unwrap()))));
    drop(solver);
    // What H2 times: DirectSolver::new factors a map this large in two
    // halves at once.
    let split_s = median(|| timed(&mut || drop(black_box(DirectSolver::new(g).unwrap()))));
    let split = DirectSolver::new(g).unwrap();
    let split_field_s = median(|| timed(&mut || drop(black_box(split.fields(&[goal]).unwrap()))));
    json!({
        "split_s": split_s, "split_field_s": split_field_s,
        "analysis_s": analysis, "factorization_s": seq, "factorization_rayon2_s": two,
        "field_s": field, "factor_flops": sym.factor_flops(), "factor_entries": sym.factor_len(),
        "dense_flops_per_s": dense_rate(),
    })
}

fn q1(c: &mut Criterion) {
    let n = 1_000_000usize;
    let (graph, p) = random_graph::random_graph(n, 4, 42);
    let task = Task::reach(StateId(1), StateId(0));
    let params = LearnParams {
        update: Update::Synchronous,
        ..LearnParams::PAPER
    };
    let mut learner = TaskLearner::new(&graph, task, params, RewardModel::Paper).unwrap();
    for s in (1..n as u32).step_by(n / 8) {
        let t = graph.targets(StateId(s))[0];
        let advice = Advice::Pair {
            state: StateId(s),
            target: StateId(t),
        };
        learner.advise(&advice, &p).unwrap();
    }
    for _ in 0..3 {
        learner.sweep(&p).unwrap();
    }
    assert!(learner.q_values().iter().any(|&q| q > 0.0));
    let (offsets, targets) = graph.csr();
    npy_u32("q1-offsets.npy", offsets);
    npy_u32("q1-targets.npy", targets);
    npy_f64("q1-p.npy", p.as_slice());
    npy_f64("q1-q.npy", learner.q_values());
    record(
        "Q1",
        json!({
            "states": n, "pairs": targets.len(), "goal": 0, "gamma": params.gamma,
            "table_bytes": learner.table_bytes(),
        }),
    );
    let mut group = c.benchmark_group("compare");
    group
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(6));
    group.bench_function("Q1", |b| {
        b.iter(|| black_box(learner.sweep(black_box(&p)).unwrap()))
    });
    // The floor: the same bytes streamed without the random gather (read
    // p, the targets and Q, write Q, read and write w), in the same
    // parallel chunks; what a sweep costs beyond it is the gather.
    let mut q = learner.q_values().to_vec();
    let mut w = vec![0.0f64; n];
    group.bench_function("Q1 streaming floor", |b| {
        b.iter(|| {
            use rayon::prelude::*;
            let (pv, tv) = (p.as_slice(), targets);
            q.par_chunks_mut(4 * 4096)
                .zip(w.par_chunks_mut(4096))
                .enumerate()
                .for_each(|(i, (qc, wc))| {
                    let base = i * 4 * 4096;
                    for (j, wj) in wc.iter_mut().enumerate() {
                        let mut best = f64::NEG_INFINITY;
                        for k in 4 * j..4 * j + 4 {
                            let t = tv[base + k] as f64 * 1e-300;
                            let new = pv[base + k] * (qc[k] + t);
                            qc[k] = new;
                            best = best.max(new);
                        }
                        *wj = 0.9 * best + *wj * 1e-300;
                    }
                });
            black_box(&q);
        })
    });
    // The gather alone: the 4 × 10⁶ reads of w at the pairs' successors
    // (random), and nothing else, in the same parallel chunks.
    let w_old = vec![0.5f64; n];
    group.bench_function("Q1 gather floor", |b| {
        b.iter(|| {
            use rayon::prelude::*;
            let sum: f64 = targets
                .par_chunks(4 * 4096)
                .map(|tc| tc.iter().map(|&t| w_old[t as usize]).sum::<f64>())
                .sum();
            black_box(sum)
        })
    });
    group.finish();
}

/// A warehouse-shaped map: outer walls, rows of shelving two cells deep
/// with an aisle of five between, in bays 40 cells long with cross-aisles
/// of 10 between them, and seeded 2×2 pillars (one per 20 000 cells).
pub fn warehouse(rows: usize, cols: usize, seed: u64) -> Grid {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut g = Grid::new(rows, cols);
    let edge = |r: usize, c: usize| r == 0 || c == 0 || r + 1 == rows || c + 1 == cols;
    for r in 0..rows {
        for c in 0..cols {
            let shelf_row = r >= 20 && r + 20 < rows && (r - 20) % 7 < 2;
            let cross_aisle = c < 20 || c + 20 > cols || !(5..45).contains(&(c % 50));
            if edge(r, c) || (shelf_row && !cross_aisle) {
                g.set(Cell::new(r, c), Occupancy::Obstacle);
            }
        }
    }
    for _ in 0..rows * cols / 20_000 {
        let (r, c) = (rng.random_range(1..rows - 2), rng.random_range(1..cols - 2));
        for (dr, dc) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            g.set(Cell::new(r + dr, c + dc), Occupancy::Obstacle);
        }
    }
    g
}

/// A map of 50×50 rooms: walls one cell thick at rows and columns
/// `25 + 50k` (through the middle of every 50×50 map, so each shared
/// border has two runs of free cells), and in every wall between two rooms
/// a door three cells wide at a seeded place.
pub fn rooms(n: usize, seed: u64) -> Grid {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let wall = |k: usize| 25 + 50 * k;
    let is_wall = |x: usize| x % 50 == 25;
    let mut g = Grid::from_fn(n, n, |c| {
        if is_wall(c.row) || is_wall(c.col) {
            Occupancy::Obstacle
        } else {
            Occupancy::Free
        }
    });
    // Segment j of a wall runs between the walls j − 1 and j across it.
    let segment = |j: usize| (if j == 0 { 0 } else { wall(j - 1) + 1 }, wall(j).min(n));
    for k in (0..).map(wall).take_while(|&w| w < n) {
        for j in (0..).take_while(|&j| segment(j).0 < n) {
            let (a, b) = segment(j);
            for horizontal in [true, false] {
                if b - a < 3 {
                    continue;
                }
                let d = a + rng.random_range(0..=b - a - 3);
                for x in d..d + 3 {
                    let cell = if horizontal {
                        Cell::new(k, x)
                    } else {
                        Cell::new(x, k)
                    };
                    g.set(cell, Occupancy::Free);
                }
            }
        }
    }
    g
}

fn layout() -> Layout {
    Layout {
        map_size: (50, 50),
        auto_linkage: true,
        config: WorldConfig::PAPER,
        limits: WorkLimits::DEFAULT,
    }
}

/// Times a world build once outside criterion for its peak memory, checks
/// it, records its size, then lets criterion time it.
fn world_bench(c: &mut Criterion, id: &str, label: String, grid: &Grid) {
    let reset = reset_peak();
    let before = peak_resident();
    let laid = World::lay_out(grid, &[], &[], &layout()).expect("the world builds");
    let peak = peak_resident().filter(|_| reset);
    assert!(laid.world.controller_count() > laid.linkage.len());
    let memory = laid.world.memory();
    record(
        id,
        json!({
            "label": label,
            "rows": grid.rows(), "cols": grid.cols(),
            "maps": laid.world.tiling().len(),
            "via_points": laid.world.via_point_count(),
            "controllers": laid.world.controller_count(),
            "peak_resident_bytes": peak,
            "resident_before_bytes": before.filter(|_| reset),
            "field_count": memory.field_count,
            "field_bytes": memory.fields,
            "path_bytes": memory.paths,
            "grid_bytes": memory.grids,
        }),
    );
    drop(laid);
    let mut group = c.benchmark_group("compare");
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(100))
        .measurement_time(Duration::from_secs(1));
    group.bench_function(id, |b| {
        b.iter(|| black_box(World::lay_out(black_box(grid), &[], &[], &layout()).unwrap()))
    });
    group.finish();
}

fn w1(c: &mut Criterion) {
    let g = warehouse(1006, 1674, 7);
    world_bench(c, "W1", "warehouse-shaped 1006×1674".into(), &g);
}

fn w2(c: &mut Criterion) {
    let n = if quick() { 2000 } else { 5000 };
    let g = rooms(n, 11);
    world_bench(c, "W2", format!("rooms {n}×{n}"), &g);
}

/// The workloads by id, run in this order; `SCULPT_BENCH_ONLY=ID[,ID…]`
/// runs only those (so that each runs in a process of its own and its peak
/// memory is its own).
type Workload = (&'static str, fn(&mut Criterion));

const WORKLOADS: [Workload; 5] = [("H1", h1), ("H2", h2), ("Q1", q1), ("W1", w1), ("W2", w2)];

fn main() {
    let only = std::env::var("SCULPT_BENCH_ONLY").ok();
    let selected = |id: &str| {
        only.as_deref()
            .is_none_or(|o| o.split(',').any(|x| x == id))
    };
    let mut c = Criterion::default().configure_from_args();
    for (id, run) in WORKLOADS {
        if selected(id) {
            run(&mut c);
        }
    }
    c.final_summary();
}
