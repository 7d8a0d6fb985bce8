//! The engine pinned to exact numbers, computed by hand or by a small
//! independent oracle here, so that a subtly wrong engine fails: the
//! smoothing of the user reward and its use in the same sweep, synchronous
//! against in-place sweeps, the stopping rule, sweep and execution counts,
//! tie-breaking, and which path a recommended state expands to.

use sculpt_advice::{Advice, Graph, PairId, RewardModel, StateId};
use sculpt_grid::Grid;
use sculpt_learn::{
    Counts, ExploreParams, LearnParams, Probabilities, Target, Task, TaskLearner, Update, explore,
    graph_of,
};
use sculpt_topo::{ExecutionModel, PointSpec, Simulator, World, WorldConfig};

fn id(k: u32) -> StateId {
    StateId(k)
}

fn params(update: Update) -> LearnParams {
    LearnParams {
        update,
        ..LearnParams::PAPER
    }
}

/// `0 → {1, 2}`, `1 → 3`, `2 → 3`, goal 3: two routes of equal value.
fn diamond() -> Graph {
    Graph::from_adjacency(&[vec![1, 2], vec![3], vec![3], vec![]]).unwrap()
}

/// After advice at a converged state, sweep by sweep: `r_v^i = r_v^(i−1) +
/// α_v (f(Q^(i−1)) − r_v^(i−1))` and `Q^i = P (r_τ + r_v^i + γ V(t)) +
/// (1 − P) γ Q^(i−1)`, with the user reward of *this* sweep. The oracle
/// below recomputes both pairs at state 0 by those formulas.
#[test]
fn user_reward_is_smoothed_and_used_in_the_same_sweep() {
    let graph = diamond();
    let p02 = 0.8;
    let p = Probabilities::new(&graph, vec![1.0, p02, 1.0, 1.0]).unwrap();
    for update in [Update::Synchronous, Update::InPlace] {
        let mut l = TaskLearner::new(
            &graph,
            Task::reach(id(0), id(3)),
            params(update),
            RewardModel::Paper,
        )
        .unwrap();
        assert!(l.run(&p).unwrap().converged);
        let (k1, k2) = (
            graph.pair(id(0), id(1)).unwrap(),
            graph.pair(id(0), id(2)).unwrap(),
        );
        // Converged: V(1) = V(2) = 1 exactly, Q(0, a¹) = 0.9 and Q(0, a²) =
        // 0.8·0.9/(1 − 0.9·0.2) to the tolerance.
        let q2_star = 0.8 * 0.9 / (1.0 - 0.9 * 0.2);
        assert!(l.v(id(1)) == 1.0 && l.v(id(2)) == 1.0);
        assert!((l.q(k1) - 0.9).abs() < 1e-9 && (l.q(k2) - q2_star).abs() < 1e-9);
        let q2_star = l.q(k2);
        l.advise(
            &Advice::Pair {
                state: id(0),
                target: id(2),
            },
            &p,
        )
        .unwrap();
        let (gamma, alpha) = (0.9, 0.1);
        assert!((l.q(k1) - 0.9).abs() < 1e-9);
        let mut q2 = q2_star;
        let (mut rv1, mut rv2) = (0.0f64, 0.0f64);
        for sweep in 1..=30 {
            // Targets from the row's old values: bias +1 on a², −1 on a¹.
            let f2 = 0.5 * ((1.0 - gamma) * q2); // ω*(1) U, r_τ = 0
            let f1 = (-0.1f64).max(0.5 * (-q2)).min(0.0); // ω_*(−1) vs ω*(1) L'
            rv2 += alpha * (f2 - rv2);
            rv1 += alpha * (f1 - rv1);
            let q1 = rv1 + gamma * 1.0;
            q2 = p02 * (rv2 + gamma * 1.0) + (1.0 - p02) * gamma * q2;
            l.sweep(&p).unwrap();
            for (k, q, rv) in [(k1, q1, rv1), (k2, q2, rv2)] {
                assert!(
                    (l.q(k) - q).abs() < 1e-14 && (l.user_reward(k) - rv).abs() < 1e-14,
                    "{update:?} sweep {sweep} pair {k:?}: Q {} vs {q}, r_v {} vs {rv}",
                    l.q(k),
                    l.user_reward(k)
                );
            }
            if sweep == 1 {
                // The first sweep's numbers by hand.
                assert!((rv2 - 0.1 * 0.5 * 0.1 * q2_star).abs() < 1e-15);
                assert!((rv1 + 0.01).abs() < 1e-15);
            }
        }
        // The history records the same rows.
        let rows: Vec<_> = l.history().iter().filter(|h| h.pair == k2).collect();
        assert_eq!(rows.len(), 31);
        assert_eq!(rows[0].user_reward, 0.0);
        assert!((rows[30].user_reward - rv2).abs() < 1e-14);
        assert_eq!(rows[30].bias, 1);
    }
}

/// A chain `n → n−1 → … → 1 → 0` with the goal 0, `P = 1`. Synchronous
/// sweeps move the reward one state per sweep: `n` sweeps, plus one that
/// changes nothing. In place, in state order, one sweep carries it the whole
/// way when the goal comes first; when it comes last, in place is no faster.
#[test]
fn exact_sweep_counts_on_chains() {
    for n in [1u32, 3, 6] {
        let goal_first: Vec<Vec<u32>> = (0..=n)
            .map(|k| if k == 0 { vec![] } else { vec![k - 1] })
            .collect();
        let goal_last: Vec<Vec<u32>> = (0..=n)
            .map(|k| if k == n { vec![] } else { vec![k + 1] })
            .collect();
        let count = |adj: &[Vec<u32>], start: u32, goal: u32, update| {
            let graph = Graph::from_adjacency(adj).unwrap();
            let p = Probabilities::certain(&graph);
            let mut l = TaskLearner::new(
                &graph,
                Task::reach(id(start), id(goal)),
                params(update),
                RewardModel::Paper,
            )
            .unwrap();
            let r = l.run(&p).unwrap();
            assert!(r.converged);
            assert!((l.v(id(start)) - 0.9f64.powi(n as i32 - 1)).abs() < 1e-15);
            r.sweeps
        };
        let n_us = n as usize;
        assert_eq!(
            count(&goal_first, n, 0, Update::Synchronous),
            n_us + 1,
            "n = {n}"
        );
        assert_eq!(count(&goal_first, n, 0, Update::InPlace), 2, "n = {n}");
        assert_eq!(
            count(&goal_last, 0, n, Update::InPlace),
            n_us + 1,
            "n = {n}"
        );
    }
}

/// The run stops only when both `ΔQ` and `Δr_v` are below the tolerance. With
/// small success probabilities at the advised state and slow smoothing,
/// `Q` moves far less than `r_v` per sweep, so a rule on `ΔQ` alone would
/// stop while `r_v` is still moving.
#[test]
fn the_stopping_rule_needs_both_changes() {
    let graph = diamond();
    let p = Probabilities::new(&graph, vec![0.02, 0.02, 1.0, 1.0]).unwrap();
    let tolerance = 1e-6;
    let mut l = TaskLearner::new(
        &graph,
        Task::reach(id(0), id(3)),
        LearnParams {
            tolerance,
            alpha_v: 0.01,
            ..LearnParams::PAPER
        },
        RewardModel::Paper,
    )
    .unwrap();
    l.run(&p).unwrap();
    l.advise(
        &Advice::Pair {
            state: id(0),
            target: id(2),
        },
        &p,
    )
    .unwrap();
    let mut seen_dq_only = false;
    let mut probe = l.clone();
    loop {
        let s = probe.sweep(&p).unwrap();
        if s.max_dq < tolerance && s.max_drv >= tolerance {
            seen_dq_only = true;
        }
        if s.max_dq < tolerance && s.max_drv < tolerance {
            break;
        }
    }
    assert!(seen_dq_only, "the case must separate the two rules");
    let r = l.run(&p).unwrap();
    assert!(
        r.converged && r.last.max_drv < tolerance && r.last.max_dq < tolerance,
        "{r:?}"
    );
    // It stopped at the first sweep where both were small, not earlier.
    assert_eq!(l.sweeps(), probe.sweeps());
}

/// Ties go to the lowest action index (lowest target), in `greedy_pair` and
/// along greedy paths.
#[test]
fn ties_go_to_the_lowest_target() {
    // 0 → {1, 2, 3}, each → 4 (goal): three equal routes.
    let graph = Graph::from_adjacency(&[vec![3, 1, 2], vec![4], vec![4], vec![4], vec![]]).unwrap();
    let p = Probabilities::certain(&graph);
    let mut l = TaskLearner::new(
        &graph,
        Task::reach(id(0), id(4)),
        LearnParams::PAPER,
        RewardModel::Paper,
    )
    .unwrap();
    // Before any sweep every Q is 0: still the lowest target.
    assert_eq!(l.greedy_pair(id(0)), graph.pair(id(0), id(1)));
    l.run(&p).unwrap();
    assert_eq!(l.greedy_pair(id(0)), graph.pair(id(0), id(1)));
    assert_eq!(l.greedy_path(id(0)).states, [id(0), id(1), id(4)]);
    assert_eq!(l.greedy_pair(id(4)), None, "goals have no greedy action");
}

/// `run_until_stable_path` counts the sweeps after which the greedy path
/// from the start last changed. `0 → {1, 2}`, `1 → 4 → 5 → 3`, `2 → 3`:
/// before any value arrives the tie goes to 1; the second synchronous sweep
/// brings `Q(0, a²) = 0.9` and the path turns to `0, 2, 3` for good.
#[test]
fn settle_sweeps_are_counted_exactly() {
    let graph =
        Graph::from_adjacency(&[vec![1, 2], vec![4], vec![3], vec![], vec![5], vec![3]]).unwrap();
    let p = Probabilities::certain(&graph);
    let mut l = TaskLearner::new(
        &graph,
        Task::reach(id(0), id(3)),
        params(Update::Synchronous),
        RewardModel::Paper,
    )
    .unwrap();
    let (report, settled) = l.run_until_stable_path(&p).unwrap();
    assert!(report.converged);
    assert_eq!(settled, 2);
    assert_eq!(l.greedy_path(id(0)).states, [id(0), id(2), id(3)]);
    // A route that never changes settles after the first sweep.
    let graph = Graph::from_adjacency(&[vec![1], vec![]]).unwrap();
    let p = Probabilities::certain(&graph);
    let mut l = TaskLearner::new(
        &graph,
        Task::reach(id(0), id(1)),
        LearnParams::PAPER,
        RewardModel::Paper,
    )
    .unwrap();
    assert_eq!(l.run_until_stable_path(&p).unwrap().1, 1);
}

/// A recommended state expands to the greedy path of the sub-task "reach
/// s′", which weighs success probabilities, not to the fewest-hops path.
/// `0 → {1, 2}`, `1 → 3` (P = 0.1), `2 → 4 → 3` (P = 1): fewest hops to 3
/// go through 1; the sub-task goes through 2 and 4.
#[test]
fn state_advice_follows_the_sub_task_not_fewest_hops() {
    let graph = Graph::from_adjacency(&[vec![1, 2], vec![3], vec![4], vec![], vec![3]]).unwrap();
    let (offsets, _) = graph.csr();
    let mut pv = vec![1.0; graph.pair_count()];
    pv[offsets[1] as usize] = 0.1;
    let p = Probabilities::new(&graph, pv).unwrap();
    let hops = graph.fewest_hops(id(0), id(3)).unwrap();
    assert_eq!(
        hops,
        [
            graph.pair(id(0), id(1)).unwrap(),
            graph.pair(id(1), id(3)).unwrap()
        ]
    );
    let mut l = TaskLearner::new(
        &graph,
        Task::reach(id(0), id(3)),
        LearnParams::PAPER,
        RewardModel::Paper,
    )
    .unwrap();
    let pairs = l
        .advise(
            &Advice::State {
                state: id(3),
                from: None,
            },
            &p,
        )
        .unwrap();
    let expect: Vec<PairId> = [(0, 2), (2, 4), (4, 3)]
        .iter()
        .map(|&(s, t)| graph.pair(id(s), id(t)).unwrap())
        .collect();
    assert_eq!(pairs, expect);
    // Each pair was recommended once: bias n_s − 1 on it.
    assert_eq!(l.bias().get(expect[0]), 1);
    assert_eq!(l.bias().get(expect[1]), 0, "n_s = 1 at state 2: bias 0");
    assert_eq!(l.bias().get(graph.pair(id(0), id(1)).unwrap()), -1);
}

/// Executions until the greedy path settles, counted exactly. One open
/// 10×10 map with via-points `a` (start), `b` and `d` (goal); the controller
/// `a → d` always fails (P = 0), the others always succeed; ε = 0, one
/// execution per episode. The robot tries `a → d` until its estimate falls
/// low enough; the count is the executions at the end of the first episode
/// whose greedy path was `a, b, d` and stayed so, read off independent runs
/// of 1, 2, … episodes.
#[test]
fn executions_to_settle_are_counted_at_the_right_episode() {
    let grid = Grid::new(10, 10);
    let points = [
        PointSpec::new("a", 1, 1),
        PointSpec::new("b", 8, 1),
        PointSpec::new("d", 8, 8),
    ];
    let world = World::split(&grid, 10, 10, &points, &[], &WorldConfig::PAPER).unwrap();
    let graph = graph_of(&world);
    let (a, b, d) = (id(0), id(1), id(2));
    let p: Vec<f64> = world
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
    let reference = [a, b, d];
    let run = |episodes: usize| {
        let mut l = TaskLearner::new(
            &graph,
            Task::reach(a, d),
            LearnParams::PAPER,
            RewardModel::Paper,
        )
        .unwrap();
        let mut sim = Simulator::new(&world, ExecutionModel::PerPair(p.clone()), 7).unwrap();
        let mut counts = Counts::new(&graph, 1.0, 1.0).unwrap();
        let params = ExploreParams {
            epsilon: 0.0,
            episodes,
            max_steps: 1,
            sweeps_per_step: 1,
            seed: 3,
        };
        explore(
            &mut l,
            &mut sim,
            &mut counts,
            Target::States,
            &params,
            Some(&reference),
        )
        .unwrap()
    };
    let full = run(12);
    // One execution per episode (the robot never reaches d in one step from
    // a), so executions after episode k are k.
    let per_episode: Vec<u64> = (1..=12).map(|k| run(k).executions).collect();
    assert_eq!(per_episode, (1..=12).collect::<Vec<u64>>());
    let first_right = full
        .paths
        .iter()
        .position(|path| path == &reference)
        .unwrap();
    assert!(
        first_right > 0,
        "the first episodes must be wrong: {:?}",
        full.paths
    );
    assert!(
        full.paths[first_right..]
            .iter()
            .all(|path| path == &reference)
    );
    assert_eq!(full.executions_to_reference, Some(per_episode[first_right]));
    // Never settling: a reference the robot never follows.
    let never = {
        let mut l = TaskLearner::new(
            &graph,
            Task::reach(a, d),
            LearnParams::PAPER,
            RewardModel::Paper,
        )
        .unwrap();
        let mut sim = Simulator::new(&world, ExecutionModel::PerPair(p.clone()), 7).unwrap();
        let mut counts = Counts::new(&graph, 1.0, 1.0).unwrap();
        let params = ExploreParams {
            epsilon: 0.0,
            episodes: 5,
            max_steps: 1,
            sweeps_per_step: 1,
            seed: 3,
        };
        explore(
            &mut l,
            &mut sim,
            &mut counts,
            Target::States,
            &params,
            Some(&[a, d]),
        )
        .unwrap()
    };
    assert_eq!(never.executions_to_reference, None);
}

/// Taking the history empties it, keeps the pairs tracked, and changes
/// nothing learnt: the rows after it are the rows a learner that kept its
/// history records from then on.
#[test]
fn taking_the_history_changes_nothing_learnt() {
    let g = diamond();
    let task = Task::reach(id(0), id(3));
    let p = Probabilities::certain(&g);
    let make = || {
        let mut l = TaskLearner::new(
            &g,
            task.clone(),
            params(Update::Synchronous),
            RewardModel::Paper,
        )
        .unwrap();
        l.advise(
            &Advice::Pair {
                state: id(0),
                target: id(2),
            },
            &p,
        )
        .unwrap();
        l
    };
    let (mut kept, mut taken) = (make(), make());
    for _ in 0..3 {
        kept.sweep(&p).unwrap();
        taken.sweep(&p).unwrap();
    }
    let first = taken.take_history();
    assert_eq!(first, kept.history());
    assert!(taken.history().is_empty());
    for _ in 0..4 {
        kept.sweep(&p).unwrap();
        taken.sweep(&p).unwrap();
    }
    assert_eq!(kept.q_values(), taken.q_values());
    assert_eq!(taken.history(), &kept.history()[first.len()..]);
    assert_eq!(
        taken.history().len(),
        4,
        "the advised pair, one row a sweep"
    );
}
