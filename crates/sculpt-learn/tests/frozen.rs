//! The composite reward frozen after advice, for an agent at its own
//! discount ([`FrozenReward`]):
//!
//! 1. its exact values agree with plain value iteration of the frozen MDP
//!    (to 1e-9), at the built γ and at another;
//! 2. a reward frozen at γ after any advice, at convergence, is loop-free
//!    for an agent at that γ;
//! 3. the reported interval of safe discounts holds at its ends and fails
//!    just outside each end that lies inside (0, 1), each checked again
//!    from scratch;
//! 4. on the paper world (advice 1 and 2, built at 0.9), the reward that
//!    is safe at 0.9 loops at 0.99 (start → west-office → hall-w → start)
//!    and, on the myopic side, at 0.05: the safe interval is not (0, γ].

mod common;

use common::{names, paper_world, state};
use proptest::prelude::*;
use sculpt_advice::{Advice, Graph, RewardModel, StateId};
use sculpt_learn::{
    DISCOUNT_RESOLUTION, FrozenReward, LearnParams, PathEnd, Probabilities, Task, TaskLearner,
    model_probabilities,
};
use sculpt_topo::ExecutionModel;

#[derive(Clone, Debug)]
struct Case {
    graph: Graph,
    p: Vec<f64>,
    start: StateId,
    goal: StateId,
    gamma: f64,
    advice: Vec<(StateId, u32)>,
    /// Potential shaping (a failure reward) instead of the paper's model.
    shaping: bool,
}

fn arb_case() -> impl Strategy<Value = Case> {
    (2usize..10).prop_flat_map(|n| {
        let edges = proptest::collection::vec(proptest::bool::weighted(0.4), n * n);
        let probs = proptest::collection::vec(0.05f64..=1.0, n * n);
        let advice = proptest::collection::vec((0..n, 0..n), 0..6);
        let gammas = prop_oneof![Just(0.9), 0.3f64..0.99];
        let shaping = proptest::bool::weighted(0.25);
        (Just(n), edges, probs, 0..n, 0..n, gammas, advice, shaping).prop_map(
            |(n, edges, probs, start, goal, gamma, raw, shaping)| {
                let adj: Vec<Vec<u32>> = (0..n)
                    .map(|s| {
                        (0..n)
                            .filter(|&t| t != s && edges[s * n + t])
                            .map(|t| t as u32)
                            .collect()
                    })
                    .collect();
                let graph = Graph::from_adjacency(&adj).unwrap();
                let (offsets, targets) = graph.csr();
                let mut p = Vec::new();
                for s in 0..n {
                    for k in offsets[s] as usize..offsets[s + 1] as usize {
                        p.push(probs[s * n + targets[k] as usize]);
                    }
                }
                let advice = raw
                    .into_iter()
                    .filter_map(|(a, b)| {
                        let row = graph.targets(StateId(a as u32));
                        (!row.is_empty()).then(|| (StateId(a as u32), row[b % row.len()]))
                    })
                    .collect();
                Case {
                    graph,
                    p,
                    start: StateId(start as u32),
                    goal: StateId(goal as u32),
                    gamma,
                    advice,
                    shaping,
                }
            },
        )
    })
}

/// Converges the learner at the case's γ with its advice (each followed by
/// a convergence) and freezes it. `None` where the budget ran out.
fn frozen(case: &Case) -> Option<FrozenReward> {
    frozen_with_values(case).map(|(f, _)| f)
}

/// As [`frozen`], with the learner's own `V` per state.
fn frozen_with_values(case: &Case) -> Option<(FrozenReward, Vec<f64>)> {
    let p = Probabilities::new(&case.graph, case.p.clone()).unwrap();
    let params = LearnParams {
        gamma: case.gamma,
        tolerance: 1e-12,
        ..LearnParams::PAPER
    };
    let task = Task::reach(case.start, case.goal);
    let model = if case.shaping {
        RewardModel::Potential { k: 0.5 }
    } else {
        RewardModel::Paper
    };
    let mut l = TaskLearner::new(&case.graph, task, params, model).unwrap();
    let mut converged = l.run(&p).unwrap().converged;
    for &(s, t) in &case.advice {
        l.advise(
            &Advice::Pair {
                state: s,
                target: StateId(t),
            },
            &p,
        )
        .unwrap();
        converged &= l.run(&p).unwrap().converged;
    }
    let values = (0..case.graph.states() as u32)
        .map(|s| l.v(StateId(s)))
        .collect();
    converged.then(|| (FrozenReward::of(&l, &p).unwrap(), values))
}

/// Value iteration of the frozen MDP (an independent implementation:
/// `Q ← P (r + γ V(t)) + (1 − P) γ V(s)`), to 1e-14.
fn value_iteration(f: &FrozenReward, gamma: f64) -> Vec<f64> {
    let g = f.graph();
    let mut v = vec![0.0; g.states()];
    loop {
        let mut next = v.clone();
        for s in 0..g.states() {
            let s_id = StateId(s as u32);
            if f.is_goal(s_id) || g.n_actions(s_id) == 0 {
                next[s] = 0.0;
                continue;
            }
            next[s] = g
                .pairs(s_id)
                .map(|k| {
                    let pk = f.probabilities().as_slice()[k];
                    let t = g.target(sculpt_advice::PairId(k as u32)).get();
                    let r = f.task_reward()[k] + f.user_reward()[k];
                    let fail = f.failure_reward()[k];
                    pk * (r + gamma * v[t]) + (1.0 - pk) * (fail + gamma * v[s])
                })
                .fold(f64::NEG_INFINITY, f64::max);
        }
        let change = next
            .iter()
            .zip(&v)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        v = next;
        if change < 1e-14 {
            return v;
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 192, ..ProptestConfig::default() })]

    #[test]
    fn exact_values_agree_with_value_iteration(case in arb_case(), other in 0.2f64..0.97) {
        let Some(f) = frozen(&case) else { return Ok(()) };
        for gamma in [case.gamma, other] {
            let exact = f.loop_free_at(gamma).unwrap();
            let vi = value_iteration(&f, gamma);
            for (s, (a, b)) in exact.values.iter().zip(&vi).enumerate() {
                prop_assert!((a - b).abs() <= 1e-9 * (1.0 + b.abs()),
                    "γ = {gamma}, state {s}: exact {a}, value iteration {b}");
            }
        }
    }

    #[test]
    fn at_its_own_gamma_the_frozen_optimum_is_the_learners_fixed_point(case in arb_case()) {
        let Some((f, learner_v)) = frozen_with_values(&case) else { return Ok(()) };
        let exact = f.loop_free_at(case.gamma).unwrap();
        for (s, (a, b)) in exact.values.iter().zip(&learner_v).enumerate() {
            prop_assert!((a - b).abs() <= 1e-7 * (1.0 + b.abs()),
                "state {s}: frozen {a}, learner {b} (shaping: {})", case.shaping);
        }
    }

    #[test]
    fn a_reward_frozen_at_gamma_is_loop_free_at_gamma(case in arb_case()) {
        let Some(f) = frozen(&case) else { return Ok(()) };
        if case.shaping {
            // Shaping keeps the optimal policy, not the set of states with
            // V > 0 (V − Φ): the loop-free claim is the paper model's.
            return Ok(());
        }
        let check = f.loop_free_at(case.gamma).unwrap();
        prop_assert!(check.loop_free(), "built at γ = {}: {:?}", case.gamma, check.failing);
        let safe = f.safe_discounts();
        prop_assert!(safe.contains(case.gamma), "{safe:?}");
    }

    #[test]
    fn the_safe_interval_is_tight_where_it_ends_inside(case in arb_case()) {
        let Some(f) = frozen(&case) else { return Ok(()) };
        if case.shaping {
            return Ok(());
        }
        let safe = f.safe_discounts();
        let (lo, hi) = safe.interval.expect("loop-free at the built γ");
        prop_assert!(lo <= case.gamma && case.gamma <= hi);
        prop_assert!(f.loop_free_at(lo).unwrap().loop_free());
        prop_assert!(f.loop_free_at(hi).unwrap().loop_free());
        let lattice = |g: f64| (g / DISCOUNT_RESOLUTION).round() as i64;
        match safe.fails_below {
            Some(below) => {
                prop_assert!(!f.loop_free_at(below).unwrap().loop_free());
                prop_assert!(lo == case.gamma || lattice(lo) - lattice(below) == 1,
                    "{below} is the lattice point below {lo}");
                prop_assert!(below < lo);
            }
            None => prop_assert_eq!(lo, DISCOUNT_RESOLUTION),
        }
        match safe.fails_above {
            Some(above) => {
                prop_assert!(!f.loop_free_at(above).unwrap().loop_free());
                prop_assert!(hi == case.gamma || lattice(above) - lattice(hi) == 1);
                prop_assert!(above > hi);
            }
            None => prop_assert_eq!(lattice(hi), 9999),
        }
    }
}

#[test]
fn on_the_paper_world_the_reward_built_at_0_9_loops_at_0_99_and_at_0_05() {
    let world = paper_world();
    let graph = common::graph(&world);
    let p = model_probabilities(
        &world,
        &graph,
        &ExecutionModel::LengthDecay { per_cell: 0.995 },
    )
    .unwrap();
    let id = |n| state(&world, n);
    let (start, target) = (id("start"), id("target"));
    let mut l = TaskLearner::new(
        &graph,
        Task::reach(start, target),
        LearnParams::PAPER,
        RewardModel::Paper,
    )
    .unwrap();
    l.run(&p).unwrap();
    for (s, t) in [("start", "west-office"), ("hall-w", "start")] {
        l.advise(
            &Advice::Pair {
                state: id(s),
                target: id(t),
            },
            &p,
        )
        .unwrap();
        assert!(l.run(&p).unwrap().converged);
    }
    let f = FrozenReward::of(&l, &p).unwrap();
    assert_eq!(f.built_at(), 0.9);
    let at_built = f.loop_free_at(0.9).unwrap();
    assert!(at_built.loop_free(), "{:?}", at_built.failing);
    // The learner's own route (c) is the frozen reward's route at 0.9.
    assert_eq!(
        f.greedy_path(&at_built, start).states,
        l.greedy_path(start).states
    );
    let far = f.loop_free_at(0.99).unwrap();
    let path = f.greedy_path(&far, start);
    assert_eq!(path.end, PathEnd::Loop(start));
    assert_eq!(
        names(&world, &path.states),
        ["start", "west-office", "hall-w"]
    );
    assert!(!f.loop_free_at(0.05).unwrap().loop_free());
    let safe = f.safe_discounts();
    let (lo, hi) = safe.interval.unwrap();
    // Pinned: the lattice points 0.0837 and 0.9670 (0.0836 and 0.9671 loop).
    assert_eq!(
        ((lo * 1e4).round(), (hi * 1e4).round()),
        (837.0, 9670.0),
        "{safe:?}"
    );
    assert!(safe.fails_below.is_some() && safe.fails_above.is_some());
    // Every lattice point from the built one outwards, each once: the built
    // γ, 8999 down to 836 (the first that loops) and 9001 up to 9671.
    assert_eq!(safe.checks, 1 + (8999 - 836 + 1) + (9671 - 9001 + 1));
}

#[test]
fn potential_shaping_pays_its_failure_reward_and_the_interval_prints() {
    // 0 → 1 → 2 (goal), P = ½ everywhere: a failure at s earns (γ − 1) Φ(s).
    let g = sculpt_advice::Graph::from_adjacency(&[vec![1], vec![0, 2], vec![]]).unwrap();
    let p = Probabilities::new(&g, vec![0.5; g.pair_count()]).unwrap();
    let mut l = TaskLearner::new(
        &g,
        Task::reach(StateId(0), StateId(2)),
        LearnParams {
            tolerance: 1e-13,
            ..LearnParams::PAPER
        },
        RewardModel::Potential { k: 0.5 },
    )
    .unwrap();
    // Back from 1 to 0: the advised pair is not a goal transition.
    l.advise(
        &Advice::Pair {
            state: StateId(1),
            target: StateId(0),
        },
        &p,
    )
    .unwrap();
    assert!(l.run(&p).unwrap().converged);
    let f = FrozenReward::of(&l, &p).unwrap();
    let fail: Vec<f64> = (0..g.pair_count())
        .map(|k| l.failure_reward(sculpt_advice::PairId(k as u32)))
        .collect();
    assert_eq!(f.failure_reward(), &fail[..]);
    for k in 0..g.pair_count() {
        let id = sculpt_advice::PairId(k as u32);
        assert_eq!(f.composite(id), l.task_reward(id) + l.user_reward(id));
        assert_eq!(f.user_reward()[k], l.user_reward(id));
    }
    assert!(f.user_reward().iter().any(|&x| x != 0.0));
    assert!(fail.iter().any(|&x| x != 0.0), "{fail:?}");
    let exact = f.loop_free_at(0.9).unwrap();
    for s in 0..3u32 {
        let (a, b) = (exact.values[s as usize], l.v(StateId(s)));
        assert!((a - b).abs() < 1e-9, "state {s}: {a} against {b}");
    }
    let safe = f.safe_discounts();
    let text = safe.to_string();
    let (lo, hi) = safe.interval.unwrap();
    assert_eq!(text, format!("[{lo}, {hi}] (built at 0.9)"));
    let none = sculpt_learn::SafeDiscounts {
        interval: None,
        ..safe
    };
    assert_eq!(
        none.to_string(),
        "none: it loops at the γ it was built at (0.9)"
    );
}
