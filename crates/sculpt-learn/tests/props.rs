//! The guarantee users rely on, as property tests on random graphs with
//! random success probabilities in (0, 1], random single-final-reward tasks
//! and random advice sequences (pairs and states, backwards and into dead
//! ends included), at convergence:
//!
//! 1. positive user rewards lie strictly below the upper bound, negative
//!    ones at or above the lower bound;
//! 2. the greedy policy from every state with V > 0 reaches the goal
//!    without repeating a state;
//! 3. every state that reaches the goal without advice still does;
//! 4. without advice, Q equals plain value iteration's to 1e-9;
//! 5. with the bounds off, the fixed Figure-3 graph with its advice loops;
//! 6. a patrol task (a task reward that loops) keeps its loop under advice;
//! 7. the biases at every state sum to zero.

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sculpt_advice::{Advice, Graph, PairId, RewardModel, StateId};
use sculpt_learn::{LearnParams, PathEnd, Probabilities, Task, TaskLearner, Update};

#[derive(Clone, Debug)]
struct Case {
    graph: Graph,
    p: Vec<f64>,
    start: StateId,
    goal: StateId,
    advice: Vec<(usize, Advice)>, // (sweeps to run before it, advice)
}

fn arb_case() -> impl Strategy<Value = Case> {
    (2usize..12).prop_flat_map(|n| {
        let edges = proptest::collection::vec(proptest::bool::weighted(0.35), n * n);
        let probs = proptest::collection::vec(0.05f64..=1.0, n * n);
        let advice =
            proptest::collection::vec((0usize..30, proptest::bool::ANY, 0..n, 0..n, 0..n), 0..7);
        (Just(n), edges, probs, 0..n, 0..n, advice).prop_map(
            |(n, edges, probs, start, goal, raw)| {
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
                let mut p = Vec::with_capacity(graph.pair_count());
                for s in 0..n {
                    for k in offsets[s] as usize..offsets[s + 1] as usize {
                        p.push(probs[s * n + targets[k] as usize]);
                    }
                }
                let mut advice = Vec::new();
                for (wait, is_pair, a, b, c) in raw {
                    let s = StateId(a as u32);
                    if is_pair {
                        let row = graph.targets(s);
                        if !row.is_empty() {
                            let t = StateId(row[b % row.len()]);
                            advice.push((
                                wait,
                                Advice::Pair {
                                    state: s,
                                    target: t,
                                },
                            ));
                        }
                    } else if graph.fewest_hops(StateId(c as u32), s).is_ok() {
                        advice.push((
                            wait,
                            Advice::State {
                                state: s,
                                from: Some(StateId(c as u32)),
                            },
                        ));
                    }
                }
                Case {
                    graph,
                    p,
                    start: StateId(start as u32),
                    goal: StateId(goal as u32),
                    advice,
                }
            },
        )
    })
}

fn params(update: Update) -> LearnParams {
    LearnParams {
        tolerance: 1e-12,
        max_sweeps: 200_000,
        update,
        ..LearnParams::PAPER
    }
}

/// Plain value iteration on the same model, from its closed form per pair:
/// the fixed point of `Q = P (r + γ V(t)) + (1 − P) γ Q` is
/// `Q = P (r + γ V(t)) / (1 − γ (1 − P))`.
fn value_iteration(c: &Case, gamma: f64) -> Vec<f64> {
    let (offsets, targets) = c.graph.csr();
    let n = c.graph.states();
    let mut v = vec![0.0f64; n];
    let mut q = vec![0.0f64; c.graph.pair_count()];
    for _ in 0..100_000 {
        let mut next = vec![0.0f64; n];
        let mut change = 0.0f64;
        for s in 0..n {
            if s == c.goal.get() {
                continue;
            }
            let mut best = f64::NEG_INFINITY;
            for k in offsets[s] as usize..offsets[s + 1] as usize {
                let t = targets[k] as usize;
                let r = if t == c.goal.get() { 1.0 } else { 0.0 };
                let new = c.p[k] * (r + gamma * v[t]) / (1.0 - gamma * (1.0 - c.p[k]));
                change = change.max((new - q[k]).abs());
                q[k] = new;
                best = best.max(new);
            }
            next[s] = if best.is_finite() { best } else { 0.0 };
        }
        v = next;
        if change < 1e-14 {
            break;
        }
    }
    q
}

fn learn(
    c: &Case,
    update: Update,
    model: RewardModel,
    with_advice: bool,
) -> Result<TaskLearner<'_>, TestCaseError> {
    let task = Task::reach(c.start, c.goal);
    let p = Probabilities::new(&c.graph, c.p.clone()).unwrap();
    let mut l = TaskLearner::new(&c.graph, task, params(update), model)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    if with_advice {
        for (wait, advice) in &c.advice {
            for _ in 0..*wait {
                l.sweep(&p).unwrap();
            }
            l.advise(advice, &p)
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
        }
    }
    let report = l.run(&p).unwrap();
    prop_assert!(report.converged, "did not converge: {:?}", report);
    Ok(l)
}

fn check_guarantee(c: &Case, update: Update) -> Result<(), TestCaseError> {
    let plain = learn(c, update, RewardModel::Paper, false)?;
    // 4. Without advice: value iteration.
    let vi = value_iteration(c, 0.9);
    for (k, (a, b)) in plain.q_values().iter().zip(&vi).enumerate() {
        prop_assert!(
            (a - b).abs() <= 1e-9,
            "pair {}: engine {} vs VI {}",
            k,
            a,
            b
        );
    }
    let advised = learn(c, update, RewardModel::Paper, true)?;
    let g = &c.graph;
    for s in 0..g.states() {
        let s = StateId(s as u32);
        // 7. Biases sum to zero.
        prop_assert_eq!(advised.bias().sum_at(g, s), 0);
        // 1. Bounds.
        for k in g.pairs(s) {
            let k = PairId(k as u32);
            let rv = advised.user_reward(k);
            let (lower, upper) = advised.bounds(k);
            if rv > 0.0 {
                prop_assert!(
                    rv < upper,
                    "pair {:?}: r_v {} not below the upper bound {}",
                    k,
                    rv,
                    upper
                );
            } else if rv < 0.0 {
                prop_assert!(
                    rv >= lower - 1e-9,
                    "pair {:?}: r_v {} below the lower bound {}",
                    k,
                    rv,
                    lower
                );
            }
        }
        // 2. Loop-free from every state with V > 0.
        if advised.v(s) > 1e-9 {
            let path = advised.greedy_path(s);
            prop_assert_eq!(
                path.end,
                PathEnd::Goal,
                "from {:?} with V = {}: {:?}",
                s,
                advised.v(s),
                path
            );
        }
        // 3. Reaching the goal survives advice.
        if plain.greedy_path(s).reaches_goal() {
            let path = advised.greedy_path(s);
            prop_assert!(
                path.reaches_goal(),
                "{:?} reached the goal without advice, not with: {:?}",
                s,
                path
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn bounded_advice_never_loops_synchronous(c in arb_case()) {
        check_guarantee(&c, Update::Synchronous)?;
    }

    #[test]
    fn bounded_advice_never_loops_in_place(c in arb_case()) {
        check_guarantee(&c, Update::InPlace)?;
    }

    /// 6. A patrol task: +10 on each pair of the cycle 0 → 1 → 2 → 0, no
    /// goal; advice elsewhere (bounded) does not break the task's loop.
    #[test]
    fn patrol_loop_survives_advice(c in arb_case()) {
        let n = c.graph.states().max(3);
        let mut adj: Vec<Vec<u32>> = (0..n).map(|s| {
            if s < c.graph.states() { c.graph.targets(StateId(s as u32)).to_vec() } else { Vec::new() }
        }).collect();
        for (s, t) in [(0usize, 1u32), (1, 2), (2, 0)] {
            if !adj[s].contains(&t) { adj[s].push(t); }
        }
        let graph = Graph::from_adjacency(&adj).unwrap();
        let p = Probabilities::certain(&graph);
        let task = Task {
            start: StateId(0),
            goals: vec![],
            final_reward: 1.0,
            avoid: vec![],
            intermediate: vec![(StateId(0), StateId(1), 10.0), (StateId(1), StateId(2), 10.0), (StateId(2), StateId(0), 10.0)],
        };
        let mut l = TaskLearner::new(&graph, task, params(Update::Synchronous), RewardModel::Paper).unwrap();
        for (_, advice) in &c.advice {
            if let Advice::Pair { state, target } = *advice {
                if graph.pair(state, target).is_some() {
                    l.advise(advice, &p).unwrap();
                }
            }
        }
        prop_assert!(l.run(&p).unwrap().converged);
        let path = l.greedy_path(StateId(0));
        prop_assert!(matches!(path.end, PathEnd::Loop(_)), "the patrol loop broke: {:?}", path);
        prop_assert_eq!(&path.states[..3], &[StateId(0), StateId(1), StateId(2)]);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// The potential-shaping baseline leaves the values shifted by the
    /// potential, `Q'(s, a) = Q(s, a) − Φ(s)` (Ng, Harada & Russell), so it
    /// cannot change the optimal policy: advice cannot tune the route.
    #[test]
    fn potential_shaping_only_shifts_the_values(c in arb_case()) {
        let plain = learn(&c, Update::Synchronous, RewardModel::Paper, false)?;
        let shaped = learn(&c, Update::Synchronous, RewardModel::Potential { k: 30.0 }, true)?;
        let phi = sculpt_advice::potentials(30.0, &c.graph, shaped.bias());
        for s in 0..c.graph.states() {
            let s = StateId(s as u32);
            if plain.is_goal(s) { continue; }
            for k in c.graph.pairs(s) {
                let k = PairId(k as u32);
                let expected = plain.q(k) - phi[s.get()];
                prop_assert!((shaped.q(k) - expected).abs() <= 1e-7, "pair {:?}: {} vs {}", k, shaped.q(k), expected);
            }
        }
    }
}

/// Property 5, the bounds matter: the paper's Figure 3, `a → b → goal` and
/// `b → a`. Recommending `(b, a^a)` unbounded makes the agent cycle `a ↔ b`
/// forever; bounded, it still goes to the goal.
#[test]
fn figure3_loop_forms_without_the_bounds_only() {
    let (a, b, goal) = (StateId(0), StateId(1), StateId(2));
    let graph = Graph::from_adjacency(&[vec![1], vec![0, 2], vec![]]).unwrap();
    let p = Probabilities::certain(&graph);
    let advice = Advice::Pair {
        state: b,
        target: a,
    };
    let run = |model: RewardModel| {
        let mut l =
            TaskLearner::new(&graph, Task::reach(a, goal), LearnParams::PAPER, model).unwrap();
        l.run(&p).unwrap();
        for _ in 0..3 {
            l.advise(&advice, &p).unwrap();
        }
        assert!(l.run(&p).unwrap().converged);
        l.greedy_path(a)
    };
    let naive = run(RewardModel::Unbounded { k: 1.0 });
    assert_eq!(naive.end, PathEnd::Loop(a), "{naive:?}");
    let bounded = run(RewardModel::Paper);
    assert_eq!(bounded.states, [a, b, goal]);
    assert_eq!(bounded.end, PathEnd::Goal);
}
