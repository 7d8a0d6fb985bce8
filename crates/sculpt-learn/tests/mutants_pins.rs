//! Exact expectations for the parts of the learner that the other tests do
//! not pin (found by `cargo mutants`, see docs/mutants.md): the memory
//! estimate, sweep numbering, the bounds and task rewards the engine
//! reports, moving goals, potential shaping with goals and dead ends, an
//! advised row with an intermediate reward, stopping exactly at the
//! tolerance, synchronous sweeps over several parallel chunks, the
//! estimates of `P`, exploration's stopping and input checks, the
//! parameter checks at their boundaries, and the true values of routes.
//! Expected numbers are worked out by hand in the comments, or by a small
//! oracle written here.

use sculpt_advice::{Advice, Graph, PairId, RewardModel, StateId};
use sculpt_grid::Grid;
use sculpt_learn::{
    Counts, ExploreParams, GreedyPath, HistoryRow, LearnError, LearnParams, PathEnd, Probabilities,
    Target, Task, TaskLearner, estimate_probabilities, explore, graph_of, optimal_learner,
    route_value, sweeps_to_value, task_reward,
};
use sculpt_topo::{ExecutionModel, PointSpec, Simulator, World, WorldConfig};

fn id(k: u32) -> StateId {
    StateId(k)
}

fn pair(graph: &Graph, s: u32, t: u32) -> PairId {
    graph.pair(id(s), id(t)).unwrap()
}

fn close(a: f64, b: f64, eps: f64) -> bool {
    (a - b).abs() <= eps
}

fn paper(graph: &Graph, task: Task) -> TaskLearner<'_> {
    TaskLearner::new(graph, task, LearnParams::PAPER, RewardModel::Paper).unwrap()
}

fn advise_pair(l: &mut TaskLearner<'_>, s: u32, t: u32, p: &Probabilities) {
    l.advise(
        &Advice::Pair {
            state: id(s),
            target: id(t),
        },
        p,
    )
    .unwrap();
}

/// `table_bytes`: 8 bytes per pair and 26 per state for a fresh learner
/// (the struct docs), 8 more per state for the potentials of shaping, and
/// 40 per sparse entry (bias, user reward, intermediate reward), plus the
/// advised-row list and the history, which only grow.
#[test]
fn table_bytes_counts_every_table() {
    // 5 states, 6 pairs.
    let graph = Graph::from_adjacency(&[vec![1, 2], vec![2, 3], vec![4], vec![4], vec![]]).unwrap();
    let (m, n) = (graph.pair_count(), graph.states());
    assert_eq!((m, n), (6, 5));
    let task = Task::reach(id(0), id(4));
    let fresh = paper(&graph, task.clone());
    assert_eq!(fresh.table_bytes(), 8 * m + 26 * n);
    let shaped = TaskLearner::new(
        &graph,
        task.clone(),
        LearnParams::PAPER,
        RewardModel::Potential { k: 1.0 },
    )
    .unwrap();
    assert_eq!(shaped.table_bytes(), 8 * m + 34 * n);

    // One intermediate reward: one sparse entry (40) and one advised-row
    // index (4 bytes each, at least one).
    let with_extra = Task {
        intermediate: vec![(id(1), id(3), -0.5)],
        ..task.clone()
    };
    let extra = paper(&graph, with_extra).table_bytes() - fresh.table_bytes();
    assert!(extra >= 44 && (extra - 40) % 4 == 0, "{extra}");

    // Tracking a pair adds its history (one row so far, at least).
    let mut tracked = paper(&graph, task.clone());
    tracked.track(pair(&graph, 0, 1));
    let rows = tracked.table_bytes() - fresh.table_bytes();
    let row = std::mem::size_of::<HistoryRow>();
    assert!(rows >= row && rows % row == 0, "{rows}");

    // Same advised row and history, one more intermediate reward: exactly
    // one sparse entry more.
    let p = Probabilities::certain(&graph);
    let mut a = paper(&graph, task.clone());
    advise_pair(&mut a, 0, 1, &p);
    let mut b = paper(
        &graph,
        Task {
            intermediate: vec![(id(0), id(2), 0.25)],
            ..task
        },
    );
    advise_pair(&mut b, 0, 1, &p);
    assert_eq!(b.table_bytes() - a.table_bytes(), 40);

    // Advice at a state with 2 actions against one with 3 (same states,
    // same history, same advised rows): one pair (8) and one more bias and
    // user-reward entry (2 × 40).
    let g2 = Graph::from_adjacency(&[vec![1, 2], vec![], vec![], vec![]]).unwrap();
    let g3 = Graph::from_adjacency(&[vec![1, 2, 3], vec![], vec![], vec![]]).unwrap();
    let advised = |g: &Graph| {
        let mut l = paper(g, Task::reach(id(0), id(1)));
        advise_pair(&mut l, 0, 1, &Probabilities::certain(g));
        l.table_bytes()
    };
    assert_eq!(advised(&g3) - advised(&g2), 8 + 80);
}

/// Sweeps are numbered from 1 by the learner (`sweeps`, `SweepReport`,
/// history rows) and counted per call by `run`. A chain `0 → 1 → 2`, goal
/// 2, `P = 1`: sweep 1 brings `Q(1, a²) = 1`, sweep 2 `Q(0, a¹) = 0.9`,
/// sweep 3 changes nothing and converges.
#[test]
fn sweeps_are_numbered_and_counted() {
    let graph = Graph::from_adjacency(&[vec![1], vec![2], vec![]]).unwrap();
    let p = Probabilities::certain(&graph);
    let mut l = paper(&graph, Task::reach(id(0), id(2)));
    let k = pair(&graph, 0, 1);
    l.track(k);
    assert_eq!(l.sweeps(), 0);
    let r = l.run(&p).unwrap();
    assert!(r.converged);
    assert_eq!((r.sweeps, r.last.sweep, l.sweeps()), (3, 3, 3));
    assert_eq!(l.q_values(), [0.9, 1.0]);
    let s = l.sweep(&p).unwrap();
    assert_eq!((s.sweep, s.max_dq, s.max_drv), (4, 0.0, 0.0));
    let r = l.run(&p).unwrap();
    assert_eq!((r.sweeps, r.last.sweep, l.sweeps()), (1, 5, 5));
    let rows: Vec<(usize, f64)> = l.history().iter().map(|h| (h.sweep, h.q)).collect();
    assert_eq!(
        rows,
        [(0, 0.0), (1, 0.0), (2, 0.9), (3, 0.9), (4, 0.9), (5, 0.9)]
    );
    assert!(l.history().iter().all(|h| h.pair == k && h.bias == 0));
}

/// The engine's task rewards and bounds at a fixed point, by hand. `0 →
/// {1, 2}`, `1 → 3`, `2 → 3`, goal 3, state 2 to avoid (−0.5) and +0.25 on
/// `(0, a²)`, `P = 1`: `Q(1, a³) = Q(2, a³) = 1`, `Q(0, a¹) = 0.9`,
/// `Q(0, a²) = −0.5 + 0.25 + 0.9 = 0.65`.
#[test]
fn task_rewards_and_bounds_are_exact() {
    let graph = Graph::from_adjacency(&[vec![1, 2], vec![3], vec![3], vec![]]).unwrap();
    let p = Probabilities::certain(&graph);
    let task = Task {
        avoid: vec![(id(2), -0.5)],
        intermediate: vec![(id(0), id(2), 0.25)],
        ..Task::reach(id(0), id(3))
    };
    let params = LearnParams {
        tolerance: 1e-13,
        ..LearnParams::PAPER
    };
    let mut l = TaskLearner::new(&graph, task, params, RewardModel::Paper).unwrap();
    assert!(l.run(&p).unwrap().converged);
    let expect_q = [0.9, 0.65, 1.0, 1.0];
    assert_eq!(l.q_values().len(), 4);
    for (q, e) in l.q_values().iter().zip(expect_q) {
        assert!(close(*q, e, 1e-12), "{:?}", l.q_values());
    }
    let (a1, a2, b, c) = (
        pair(&graph, 0, 1),
        pair(&graph, 0, 2),
        pair(&graph, 1, 3),
        pair(&graph, 2, 3),
    );
    assert_eq!(
        [a1, a2, b, c].map(|k| l.task_reward(k)),
        [0.0, -0.25, 1.0, 1.0]
    );
    // (lower, upper) = (−max_b Q(s, b) − r_τ, (1 − γ) Q(s, a) − r_τ).
    let expect = [
        (a1, (-0.9, 0.09)),
        (a2, (-0.65, 0.315)),
        (b, (-2.0, -0.9)),
        (c, (-2.0, -0.9)),
    ];
    for (k, (lower, upper)) in expect {
        let (lo, up) = l.bounds(k);
        assert!(
            close(lo, lower, 1e-12) && close(up, upper, 1e-12),
            "{k:?}: {lo} {up}"
        );
    }
}

/// Moving the goal keeps the values learnt, clears the new goal's row and
/// moves the final reward. `0 → 1`, `1 → {2, 3}`, `2 → 3`, goal 3 at first
/// (converged: `Q(0, a¹) = 0.9`, `Q(1, a²) = 0.9`, `Q(1, a³) = 1`,
/// `Q(2, a³) = 1`); then goal 2: `w = (0.81, 0.9, 1, 0)` and one sweep gives
/// `Q(0, a¹) = 0.9`, `Q(1, a²) = 1`, `Q(1, a³) = 0`, `Q(2, a³) = 0`.
#[test]
fn moving_the_goal_moves_the_final_reward() {
    let graph = Graph::from_adjacency(&[vec![1], vec![2, 3], vec![3], vec![]]).unwrap();
    let p = Probabilities::certain(&graph);
    let mut l = paper(&graph, Task::reach(id(0), id(3)));
    assert!(l.run(&p).unwrap().converged);
    assert_eq!(l.q_values(), [0.9, 0.9, 1.0, 1.0]);
    assert!(l.set_goals(&[id(9)]).is_err());
    l.set_goals(&[id(2), id(2)]).unwrap();
    assert_eq!(l.task().goals, [id(2)]);
    assert!(l.is_goal(id(2)) && !l.is_goal(id(3)));
    let (a, b2, b3, c) = (
        pair(&graph, 0, 1),
        pair(&graph, 1, 2),
        pair(&graph, 1, 3),
        pair(&graph, 2, 3),
    );
    assert_eq!(
        [a, b2, b3, c].map(|k| l.task_reward(k)),
        [0.0, 1.0, 0.0, 0.0]
    );
    assert_eq!(l.q(c), 0.0, "the new goal's row is cleared");
    l.sweep(&p).unwrap();
    let got = [a, b2, b3, c].map(|k| l.q(k));
    let expect = [0.9, 1.0, 0.0, 0.0];
    for (g, e) in got.iter().zip(expect) {
        assert!(close(*g, e, 1e-15), "{got:?}");
    }
}

/// Potential shaping on a graph with a goal that has an action and a dead
/// end, both receiving advice: their potentials stay 0. `0 → {1, 2, 4}`,
/// `1 → 3` (P = 0.5), `2 → {3, 4}`, `3 → 0` (the goal), `4` (no actions),
/// `5 → 1`; advice `(0, a¹)`, `(0, a⁴)`, `(2, a³)`, `k = 1`. Positive bias
/// flows into 1, 3 and 4 (1 each), so `Φ(1) = ½` and `Φ(3) = Φ(4) = 0`.
/// Unshaped: `Q(1, a³) = 0.5 / (1 − 0.45) = 10/11`, `Q(0, a¹) = Q(5, a¹) =
/// 9/11`, `Q(0, a²) = 0.9`, `Q(2, a³) = 1`, the rest 0. Shaped values are
/// `Q(s, a) − Φ(s)`: only the row of state 1 moves, by −½, although rows
/// 0 and 5 lead into it.
#[test]
fn potential_shaping_spares_goals_and_dead_ends() {
    let graph =
        Graph::from_adjacency(&[vec![1, 2, 4], vec![3], vec![3, 4], vec![0], vec![], vec![1]])
            .unwrap();
    let mut pv = vec![1.0; graph.pair_count()];
    pv[pair(&graph, 1, 3).get()] = 0.5;
    let p = Probabilities::new(&graph, pv).unwrap();
    let params = LearnParams {
        tolerance: 1e-13,
        ..LearnParams::PAPER
    };
    let mut l = TaskLearner::new(
        &graph,
        Task::reach(id(0), id(3)),
        params,
        RewardModel::Potential { k: 1.0 },
    )
    .unwrap();
    for (s, t) in [(0, 1), (0, 4), (2, 3)] {
        advise_pair(&mut l, s, t, &p);
    }
    assert!(l.run(&p).unwrap().converged);
    let expect = [
        ((0, 1), 9.0 / 11.0, 0.45),
        ((0, 2), 0.9, 0.0),
        ((0, 4), 0.0, 0.0),
        ((1, 3), 10.0 / 11.0 - 0.5, -0.5),
        ((2, 3), 1.0, 0.0),
        ((2, 4), 0.0, 0.0),
        ((3, 0), 0.0, 0.0),
        ((5, 1), 9.0 / 11.0, 0.45),
    ];
    for ((s, t), q, f) in expect {
        let k = pair(&graph, s, t);
        // F(s, a^t) = γ Φ(t) − Φ(s).
        assert!(
            close(l.q(k), q, 1e-10) && close(l.user_reward(k), f, 1e-15),
            "({s}, {t}): Q {} (expected {q}), F {} (expected {f})",
            l.q(k),
            l.user_reward(k)
        );
    }
}

/// An advised row with an intermediate reward: the reward enters the user
/// reward's bound with its sign. `0 → {1, 2}`, `1 → 3`, `2 → 3`, goal 3,
/// −0.5 on `(0, a¹)`, `P = 1`, `α_v = 1`, `(0, a¹)` recommended before any
/// sweep. Sweep 1: `U = 0.1 · 0 + 0.5`, `r_v = ½ U = 0.25`, `Q(0, a¹) = 0 −
/// 0.5 + 0.25`; the discouraged `(0, a²)` has `L' = 0`, `r_v = 0`. Sweep 2:
/// `U = 0.1 · (−0.25) + 0.5 = 0.475`, `r_v = 0.2375`, `Q(0, a¹) = 0.9 − 0.5 +
/// 0.2375`; `L' = 0.25 > 0` is clamped, `Q(0, a²) = 0.9`.
#[test]
fn an_intermediate_reward_enters_the_user_reward_of_its_row() {
    let graph = Graph::from_adjacency(&[vec![1, 2], vec![3], vec![3], vec![]]).unwrap();
    let p = Probabilities::certain(&graph);
    let task = Task {
        intermediate: vec![(id(0), id(1), -0.5)],
        ..Task::reach(id(0), id(3))
    };
    let params = LearnParams {
        alpha_v: 1.0,
        ..LearnParams::PAPER
    };
    let mut l = TaskLearner::new(&graph, task, params, RewardModel::Paper).unwrap();
    advise_pair(&mut l, 0, 1, &p);
    let (a1, a2) = (pair(&graph, 0, 1), pair(&graph, 0, 2));
    for (rv1, q1, q2) in [(0.25, -0.25, 0.0), (0.2375, 0.6375, 0.9)] {
        l.sweep(&p).unwrap();
        assert!(
            close(l.user_reward(a1), rv1, 1e-15)
                && close(l.q(a1), q1, 1e-15)
                && l.user_reward(a2) == 0.0
                && close(l.q(a2), q2, 1e-15),
            "sweep {}: r_v {} Q {} / r_v {} Q {}",
            l.sweeps(),
            l.user_reward(a1),
            l.q(a1),
            l.user_reward(a2),
            l.q(a2)
        );
    }
}

/// "Converged" means both changes strictly below the tolerance: a change
/// equal to it is one sweep more, in `run` and in `run_until_stable_path`.
#[test]
fn a_change_equal_to_the_tolerance_is_not_converged() {
    // ΔQ: 0 → 1 with R = 0.5: sweep 1 changes Q(0, a¹) by exactly 0.5, sweep
    // 2 by 0.
    let graph = Graph::from_adjacency(&[vec![1], vec![]]).unwrap();
    let p = Probabilities::certain(&graph);
    let task = Task {
        final_reward: 0.5,
        ..Task::reach(id(0), id(1))
    };
    let params = LearnParams {
        tolerance: 0.5,
        ..LearnParams::PAPER
    };
    let fresh = || TaskLearner::new(&graph, task.clone(), params, RewardModel::Paper).unwrap();
    let r = fresh().run(&p).unwrap();
    assert_eq!((r.sweeps, r.converged, r.last.max_dq), (2, true, 0.0));
    let (r, settled) = fresh().run_until_stable_path(&p).unwrap();
    assert_eq!((r.sweeps, r.converged, settled), (2, true, 1));

    // Δr_v: `0 → {1, 2}` with P = 0 (Q stays 0), +0.5 on (0, a²), α_v = 1,
    // (0, a¹) recommended: sweep 1 moves r_v(0, a²) from 0 to ω_*(−1) = −0.1
    // (the weighted bound ½ · (−0.5) is lower), by exactly the tolerance
    // 0.1; sweep 2 changes nothing.
    let graph = Graph::from_adjacency(&[vec![1, 2], vec![], vec![], vec![]]).unwrap();
    let p = Probabilities::new(&graph, vec![0.0, 0.0]).unwrap();
    let task = Task {
        intermediate: vec![(id(0), id(2), 0.5)],
        ..Task::reach(id(0), id(3))
    };
    let params = LearnParams {
        tolerance: 0.1,
        alpha_v: 1.0,
        ..LearnParams::PAPER
    };
    let fresh = || {
        let mut l = TaskLearner::new(&graph, task.clone(), params, RewardModel::Paper).unwrap();
        advise_pair(&mut l, 0, 1, &p);
        l
    };
    let mut l = fresh();
    let r = l.run(&p).unwrap();
    assert_eq!((r.sweeps, r.converged, r.last.max_drv), (2, true, 0.0));
    assert_eq!(l.user_reward(pair(&graph, 0, 2)), -0.1);
    assert_eq!(l.q_values(), [0.0, 0.0]);
    let (r, _) = fresh().run_until_stable_path(&p).unwrap();
    assert_eq!((r.sweeps, r.converged), (2, true));
}

/// Synchronous sweeps split the states into chunks of 4096 rows; with more
/// than two chunks every row must still read and write its own pairs. An
/// oracle written here (plain Jacobi sweeps over the CSR) gives the values
/// after three sweeps. States `s ≥ 1` act towards the goal 0 (success
/// probability varying with `s`) and towards `s + 1`; the goal has an action
/// too (skipped).
#[test]
fn synchronous_sweeps_across_several_chunks() {
    let n = 2 * 4096 + 5;
    let adj: Vec<Vec<u32>> = (0..n as u32)
        .map(|s| match s {
            0 => vec![1],
            s if s + 1 < n as u32 => vec![0, s + 1],
            _ => vec![0],
        })
        .collect();
    let graph = Graph::from_adjacency(&adj).unwrap();
    let (offsets, targets) = graph.csr();
    let mut pv = vec![1.0; graph.pair_count()];
    for s in 1..n {
        pv[offsets[s] as usize] = 0.3 + 0.15 * (s % 5) as f64;
    }
    let p = Probabilities::new(&graph, pv.clone()).unwrap();
    let mut l = paper(&graph, Task::reach(id(n as u32 - 1), id(0)));
    let gamma = 0.9;
    let mut q = vec![0.0f64; graph.pair_count()];
    for _ in 0..3 {
        l.sweep(&p).unwrap();
        let v: Vec<f64> = (0..n)
            .map(|s| {
                let row = offsets[s] as usize..offsets[s + 1] as usize;
                if s == 0 {
                    0.0
                } else {
                    q[row].iter().copied().fold(f64::NEG_INFINITY, f64::max)
                }
            })
            .collect();
        let old = q.clone();
        for s in 1..n {
            for k in offsets[s] as usize..offsets[s + 1] as usize {
                let t = targets[k] as usize;
                let r = if t == 0 { 1.0 } else { 0.0 };
                q[k] = pv[k] * (r + gamma * v[t]) + (1.0 - pv[k]) * gamma * old[k];
            }
        }
    }
    assert_eq!(l.q_values().len(), q.len());
    for (k, (a, b)) in l.q_values().iter().zip(&q).enumerate() {
        assert!(close(*a, *b, 1e-12), "pair {k}: {a} vs {b}");
    }
    // The values are not trivial: 3 sweeps reach 2 steps back.
    assert!(q.iter().filter(|&&x| x > 0.0).count() > n);
}

/// A recommended state whose sub-task converges but whose greedy path does
/// not reach it falls back to the fewest-hops path. `0 → {1, 2}`, 1 a dead
/// end, `2 → 3` with P = 0: in the sub-task "reach 3" every `Q` stays 0, the
/// tie at 0 goes to the dead end 1, so the advice follows `0 → 2 → 3`.
#[test]
fn state_advice_falls_back_to_fewest_hops_when_the_sub_task_misses() {
    let graph = Graph::from_adjacency(&[vec![1, 2], vec![], vec![3], vec![]]).unwrap();
    let p = Probabilities::new(&graph, vec![1.0, 1.0, 0.0]).unwrap();
    let mut sub = paper(&graph, Task::reach(id(0), id(3)));
    assert!(sub.run(&p).unwrap().converged);
    let path = sub.greedy_path(id(0));
    assert_eq!(path.states, [id(0), id(1)]);
    assert_eq!(path.end, PathEnd::DeadEnd);
    assert!(!path.reaches_goal());
    let mut l = paper(&graph, Task::reach(id(0), id(3)));
    let pairs = l
        .advise(
            &Advice::State {
                state: id(3),
                from: None,
            },
            &p,
        )
        .unwrap();
    assert_eq!(pairs, [pair(&graph, 0, 2), pair(&graph, 2, 3)]);
    assert_eq!(l.bias().get(pair(&graph, 0, 1)), -1);
    // The other two ends.
    let looped = GreedyPath {
        states: vec![id(0), id(1)],
        end: PathEnd::Loop(id(0)),
    };
    assert!(!looped.reaches_goal());
    let reached = GreedyPath {
        states: vec![id(0), id(3)],
        end: PathEnd::Goal,
    };
    assert!(reached.reaches_goal());
}

/// `Counts`: the estimate is `(successes + a) / (tries + a + b)`.
#[test]
fn counts_estimate_the_beta_posterior_mean() {
    let graph = Graph::from_adjacency(&[vec![1, 2], vec![], vec![]]).unwrap();
    let mut c = Counts::new(&graph, 1.0, 3.0).unwrap();
    let (k0, k1) = (PairId(0), PairId(1));
    assert_eq!((c.estimate(k0), c.executions()), (0.25, 0));
    c.record(k0, true);
    c.record(k0, false);
    c.record(k0, true);
    assert_eq!(c.executions(), 3);
    // (2 + 1) / (3 + 1 + 3) and the untried (0 + 1) / (0 + 4).
    assert_eq!(c.estimate(k0), 3.0 / 7.0);
    assert_eq!(c.estimate(k1), 0.25);
    assert_eq!(c.probabilities(&graph).as_slice(), [3.0 / 7.0, 0.25]);
    for (a, b) in [(0.0, 0.0), (-1.0, 2.0), (f64::INFINITY, 1.0)] {
        assert!(Counts::new(&graph, a, b).is_err(), "{a} {b}");
    }
}

/// A 10×10 open map with via-points `a`, `b`, `d` (ids 0, 1, 2); every pair
/// is applicable.
fn three_point_world() -> World {
    let points = [
        PointSpec::new("a", 1, 1),
        PointSpec::new("b", 8, 1),
        PointSpec::new("d", 8, 8),
    ];
    World::split(
        &Grid::new(10, 10),
        10,
        10,
        &points,
        &[],
        &WorldConfig::PAPER,
    )
    .unwrap()
}

/// Monte Carlo estimates of controllers that always or never succeed are
/// exactly 1 and 0.
#[test]
fn estimated_probabilities_are_success_frequencies() {
    let world = three_point_world();
    let graph = graph_of(&world);
    assert_eq!(graph.pair_count(), 6);
    let truth: Vec<f64> = world
        .edges()
        .iter()
        .map(|e| {
            if (e.from.0, e.to.action().0) == (0, 2) {
                0.0
            } else {
                1.0
            }
        })
        .collect();
    let model = ExecutionModel::PerPair(truth.clone());
    let est = estimate_probabilities(&world, &graph, &model, 3, 1).unwrap();
    assert_eq!(est.as_slice(), &truth[..]);
}

/// Exploration with ε = 0 on sure controllers, `Beta(1, 1)` (every estimate
/// ½ at first), one synchronous sweep per execution. Episode 1: all `Q` are
/// 0, the tie goes to `a → b`; after its sweep `Q(b, a^d) = ½ > Q(b, a^a)
/// = 0`, so `b → d`, and the episode ends at the goal (2 executions). Then
/// `Q(a, a^d) = 0.725 > Q(a, a^b) = 0.3`: episode 2 is `a → d` (3
/// executions in all), and the greedy path is `a, d` after both episodes.
#[test]
fn exploration_stops_at_the_goal_and_counts_from_the_first_episode() {
    let world = three_point_world();
    let graph = graph_of(&world);
    let (a, b, d) = (id(0), id(1), id(2));
    let params = ExploreParams {
        epsilon: 0.0,
        episodes: 2,
        max_steps: 10,
        sweeps_per_step: 1,
        seed: 5,
    };
    let run = |reference: &[StateId]| {
        let mut l = paper(&graph, Task::reach(a, d));
        let mut sim = Simulator::new(&world, ExecutionModel::Deterministic, 1).unwrap();
        let mut counts = Counts::new(&graph, 1.0, 1.0).unwrap();
        let report = explore(
            &mut l,
            &mut sim,
            &mut counts,
            Target::States,
            &params,
            Some(reference),
        )
        .unwrap();
        (report, counts)
    };
    let (report, counts) = run(&[a, d]);
    assert_eq!(report.executions, 3);
    assert_eq!(report.paths, [vec![a, d], vec![a, d]]);
    assert_eq!(report.executions_to_reference, Some(2));
    assert_eq!(report.resolved_goals, [d]);
    // One success each on a → b, b → d, a → d: (1 + 1) / (1 + 2).
    for (s, t) in [(0, 1), (1, 2), (0, 2)] {
        assert_eq!(counts.estimate(pair(&graph, s, t)), 2.0 / 3.0);
    }
    assert_eq!(counts.estimate(pair(&graph, 1, 0)), 0.5);
    // A reference the last episode does not follow: never settled.
    assert_eq!(run(&[a, b, d]).0.executions_to_reference, None);

    // Refused input: ε outside [0, 1], and a learner whose graph is not the
    // simulator world's (fewer pairs; or more states).
    let mut sim = Simulator::new(&world, ExecutionModel::Deterministic, 1).unwrap();
    let mut counts = Counts::new(&graph, 1.0, 1.0).unwrap();
    for epsilon in [1.5, -0.5] {
        let mut l = paper(&graph, Task::reach(a, d));
        let bad = ExploreParams { epsilon, ..params };
        let err = explore(&mut l, &mut sim, &mut counts, Target::States, &bad, None);
        assert!(matches!(
            err,
            Err(LearnError::InvalidParameter {
                name: "epsilon",
                ..
            })
        ));
    }
    let fewer_pairs = Graph::from_adjacency(&[vec![1, 2], vec![0, 2], vec![]]).unwrap();
    let more_states =
        Graph::from_adjacency(&[vec![1, 2, 3], vec![0, 2, 3], vec![], vec![]]).unwrap();
    for g in [&fewer_pairs, &more_states] {
        let mut l = paper(g, Task::reach(a, d));
        let mut counts = Counts::new(g, 1.0, 1.0).unwrap();
        let err = explore(&mut l, &mut sim, &mut counts, Target::States, &params, None);
        assert!(
            matches!(err, Err(LearnError::InvalidParameter { name: "graph", .. })),
            "{} states, {} pairs",
            g.states(),
            g.pair_count()
        );
    }
}

/// The parameter checks at each boundary, the task's reward checks, and the
/// probability table's.
#[test]
fn parameters_are_checked_at_their_boundaries() {
    let name_of = |params: LearnParams| match params.validate() {
        Ok(()) => "ok",
        Err(LearnError::InvalidParameter { name, .. }) => name,
        Err(e) => panic!("{e}"),
    };
    let with = |f: fn(&mut LearnParams)| {
        let mut p = LearnParams::PAPER;
        f(&mut p);
        name_of(p)
    };
    assert_eq!(name_of(LearnParams::PAPER), "ok");
    assert_eq!(with(|p| p.gamma = 0.0), "gamma");
    assert_eq!(with(|p| p.gamma = 1.0), "gamma");
    assert_eq!(with(|p| p.gamma = 1.5), "gamma");
    assert_eq!(with(|p| p.gamma = -0.5), "gamma");
    assert_eq!(with(|p| p.gamma = 0.5), "ok");
    assert_eq!(with(|p| p.alpha_v = 0.0), "alpha_v");
    assert_eq!(with(|p| p.alpha_v = 1.0), "ok");
    assert_eq!(with(|p| p.alpha_v = 1.5), "alpha_v");
    assert_eq!(with(|p| p.alpha_v = f64::NAN), "alpha_v");
    assert_eq!(with(|p| p.tolerance = 0.0), "tolerance");
    assert_eq!(with(|p| p.tolerance = f64::INFINITY), "tolerance");
    assert_eq!(with(|p| p.tolerance = f64::NAN), "tolerance");
    assert_eq!(with(|p| p.tolerance = 0.5), "ok");
    assert_eq!(with(|p| p.max_sweeps = 0), "max_sweeps");
    assert_eq!(with(|p| p.max_sweeps = 1), "ok");

    let graph = Graph::from_adjacency(&[vec![1], vec![0], vec![]]).unwrap();
    let task = Task::reach(id(0), id(1));
    let refused = |t: Task| match t.validate(&graph) {
        Ok(()) => "ok".to_string(),
        Err(LearnError::InvalidParameter { name, .. }) => name.to_string(),
        Err(e) => e.to_string(),
    };
    assert_eq!(refused(task.clone()), "ok");
    assert_eq!(
        refused(Task {
            final_reward: f64::NAN,
            ..task.clone()
        }),
        "final_reward"
    );
    assert_eq!(
        refused(Task {
            avoid: vec![(id(2), f64::NEG_INFINITY)],
            ..task.clone()
        }),
        "avoid reward"
    );
    assert_eq!(
        refused(Task {
            intermediate: vec![(id(0), id(1), f64::INFINITY)],
            ..task.clone()
        }),
        "intermediate reward"
    );
    assert_eq!(
        refused(Task {
            intermediate: vec![(id(0), id(2), -1.0)],
            ..task.clone()
        }),
        "action a^2 is not applicable at state 0"
    );

    let mut p = Probabilities::certain(&graph);
    assert!(!p.is_empty() && p.len() == 2);
    assert!(Probabilities::certain(&Graph::from_adjacency(&[vec![]]).unwrap()).is_empty());
    p.set(1, 0.25).unwrap();
    assert_eq!(p.as_slice(), [1.0, 0.25]);
    assert!(matches!(
        p.set(2, 0.5),
        Err(LearnError::ProbabilityCount { pairs: 2, got: 3 })
    ));
    assert!(matches!(
        p.set(0, 1.5),
        Err(LearnError::Probability { pair: 0, value }) if value == 1.5
    ));
    // A sweep with another graph's probabilities is refused, not a panic.
    let mut l = paper(&graph, task);
    let other = Probabilities::new(
        &Graph::from_adjacency(&[vec![1], vec![]]).unwrap(),
        vec![1.0],
    )
    .unwrap();
    assert!(matches!(
        l.sweep(&other),
        Err(LearnError::ProbabilityCount { pairs: 2, got: 1 })
    ));
    assert_eq!(l.sweeps(), 0);
}

/// `value::task_reward`: `R` into a goal, plus the avoid reward of the
/// target, plus the intermediate reward of *this* pair only; and the same
/// numbers as the learner's own `task_reward`.
#[test]
fn true_task_reward_is_goal_plus_avoid_plus_the_pairs_own_reward() {
    let graph = Graph::from_adjacency(&[vec![1, 2], vec![2], vec![]]).unwrap();
    let task = Task {
        avoid: vec![(id(1), -0.5)],
        intermediate: vec![(id(0), id(1), 0.25), (id(1), id(2), 0.125)],
        ..Task::reach(id(0), id(2))
    };
    let l = paper(&graph, task.clone());
    for ((s, t), r) in [((0, 1), -0.25), ((0, 2), 1.0), ((1, 2), 1.125)] {
        assert_eq!(task_reward(&task, id(s), id(t)), r, "({s}, {t})");
        assert_eq!(l.task_reward(pair(&graph, s, t)), r, "({s}, {t})");
    }
}

/// The true value of a route that loops back behind a first step: `0 → 1
/// → 2 → 1 → …`, +1 on `(1, a²)`, `P = 1`: `V(1) = 1 + γ² V(1) = 1 / 0.19`
/// and `V(0) = γ V(1) = 0.9 / 0.19`.
#[test]
fn true_value_of_a_loop_entered_after_a_step() {
    let graph = Graph::from_adjacency(&[vec![1], vec![2], vec![1], vec![]]).unwrap();
    let p = Probabilities::certain(&graph);
    let task = Task {
        intermediate: vec![(id(1), id(2), 1.0)],
        ..Task::reach(id(0), id(3))
    };
    let v = route_value(
        &graph,
        &task,
        &p,
        0.9,
        &[id(0), id(1), id(2)],
        PathEnd::Loop(id(1)),
    );
    assert!(close(v, 0.9 / 0.19, 1e-10), "{v}");
}

/// `optimal_learner` runs to 1e-13 with at least 10⁶ sweeps whatever the
/// parameters say. `0 → 1 → 2`, goal 2, `P = ½` each: `Q(1, a²) = 0.5 /
/// (1 − 0.45) = 10/11`, `Q(0, a¹) = 0.5 · 0.9 · 10/11 / 0.55 = 90/121`.
#[test]
fn the_optimal_learner_ignores_a_coarse_tolerance_and_budget() {
    let graph = Graph::from_adjacency(&[vec![1], vec![2], vec![]]).unwrap();
    let p = Probabilities::new(&graph, vec![0.5, 0.5]).unwrap();
    let coarse = LearnParams {
        tolerance: 0.5,
        max_sweeps: 1,
        ..LearnParams::PAPER
    };
    let l = optimal_learner(&graph, &Task::reach(id(0), id(2)), coarse, &p).unwrap();
    assert_eq!(l.params().tolerance, 1e-13);
    assert_eq!(l.params().max_sweeps, 1_000_000);
    assert!(
        close(l.q(PairId(0)), 90.0 / 121.0, 1e-12) && close(l.q(PairId(1)), 10.0 / 11.0, 1e-12),
        "{:?}",
        l.q_values()
    );
}

/// `sweeps_to_value` at its boundaries: a route worth exactly the criterion
/// is inside it, and a change equal to the tolerance is not converged.
#[test]
fn sweeps_to_value_at_exact_boundaries() {
    // The route 0 → 2 → 3 is worth exactly 0.9 (= (1 − 0) · 0.9) from sweep 2
    // on (the first sweep still ties towards 1 → 4 → 5 → 3, worth 0.729).
    let graph =
        Graph::from_adjacency(&[vec![1, 2], vec![4], vec![3], vec![], vec![5], vec![3]]).unwrap();
    let p = Probabilities::certain(&graph);
    let mut l = paper(&graph, Task::reach(id(0), id(3)));
    let r = sweeps_to_value(&mut l, &p, 0.9, 0.0).unwrap();
    assert_eq!((r.to_criterion, r.to_tolerance, r.converged), (2, 5, true));

    // ΔQ equal to the tolerance (0 → 1, R = 0.5, tolerance 0.5): 2 sweeps.
    let graph = Graph::from_adjacency(&[vec![1], vec![]]).unwrap();
    let p = Probabilities::certain(&graph);
    let task = Task {
        final_reward: 0.5,
        ..Task::reach(id(0), id(1))
    };
    let params = LearnParams {
        tolerance: 0.5,
        ..LearnParams::PAPER
    };
    let mut l = TaskLearner::new(&graph, task, params, RewardModel::Paper).unwrap();
    let r = sweeps_to_value(&mut l, &p, 0.5, 0.01).unwrap();
    assert_eq!((r.to_criterion, r.to_tolerance, r.converged), (1, 2, true));

    // Δr_v equal to the tolerance (the case of
    // `a_change_equal_to_the_tolerance_is_not_converged`): 2 sweeps.
    let graph = Graph::from_adjacency(&[vec![1, 2], vec![], vec![], vec![]]).unwrap();
    let p = Probabilities::new(&graph, vec![0.0, 0.0]).unwrap();
    let task = Task {
        intermediate: vec![(id(0), id(2), 0.5)],
        ..Task::reach(id(0), id(3))
    };
    let params = LearnParams {
        tolerance: 0.1,
        alpha_v: 1.0,
        ..LearnParams::PAPER
    };
    let mut l = TaskLearner::new(&graph, task, params, RewardModel::Paper).unwrap();
    advise_pair(&mut l, 0, 1, &p);
    let r = sweeps_to_value(&mut l, &p, 0.0, 0.5).unwrap();
    assert_eq!((r.to_criterion, r.to_tolerance, r.converged), (1, 2, true));
}
