//! The guarantee for every task in its class: a single final reward `R > 0`
//! on transitions into the goals, every other task reward `≤ 0` (states to
//! avoid with large penalties, negative intermediate rewards), several
//! goals, success probabilities small or 1, and advice of every kind:
//! pairs, states, advice towards states to avoid, repeated and
//! contradicting. After every piece of advice the learner is run to
//! convergence and, at that fixed point:
//!
//! (i) every positive user reward lies strictly below its upper bound, every
//!     negative one strictly above its lower bound, and none exceeds
//!     `max(U, 0)`;
//! (ii) the greedy policy from every state with `V > 0` reaches a goal
//!     without repeating a state;
//! (iii) every state whose greedy route without advice reaches a goal
//!     without paying a penalty still reaches one.
//!
//! (iii) is stated for penalty-free routes because the bounds are local: a
//! route that pays a penalty can stop paying it when advice lowers the value
//! behind it ([`penalised_route_is_outside_the_guarantee`] keeps that
//! counterexample on record). The fixed cases below pin the broken case of
//! the printed `f₂` and the tie it makes at the lower bound.

use std::sync::Arc;

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sculpt_advice::{
    Advice, Graph, PairContext, PairId, RewardModel, StateId, UserRewardFn, omega_lower,
    omega_star, upper_bound,
};
use sculpt_learn::{LearnParams, PathEnd, Probabilities, Task, TaskLearner, Update};

/// The paper's quadruple exactly as printed (no clamp, the bound reached):
/// the model the fixes are measured against.
struct Printed;

impl UserRewardFn for Printed {
    fn user_reward(&self, c: &PairContext) -> f64 {
        let x = c.bias as f64;
        if c.bias > 0 {
            let u = upper_bound(c.gamma, c.q, c.task_reward);
            if u > 0.0 { omega_star(x) * u } else { 0.0 }
        } else if c.bias < 0 {
            omega_lower(x).max(-c.max_q_other - c.task_reward)
        } else {
            0.0
        }
    }
}

/// The printed `f₂` with only the clamp at 0 (docs/readings.md).
struct PrintedClamped;

impl UserRewardFn for PrintedClamped {
    fn user_reward(&self, c: &PairContext) -> f64 {
        Printed
            .user_reward(c)
            .min(if c.bias < 0 { 0.0 } else { f64::INFINITY })
    }
}

fn params(update: Update, alpha_v: f64) -> LearnParams {
    LearnParams {
        tolerance: 1e-13,
        max_sweeps: 1_000_000,
        update,
        alpha_v,
        ..LearnParams::PAPER
    }
}

fn id(k: u32) -> StateId {
    StateId(k)
}

/// The broken case of the issue: at state 0 the only alternative to the
/// good action (to 1, then the goal 3) leads into state 2, to avoid (−10).
/// Recommending the bad pair discourages the good one; as printed, `f₂ =
/// max(ω_*, −Q(0, a²) − 0) ≈ +4` *rewards* it, above its upper bound, and
/// the greedy policy cycles 0 ↔ 1. Clamped, it does not.
#[test]
fn a_discouraged_pair_is_never_rewarded() {
    let graph = Graph::from_adjacency(&[vec![1, 2], vec![0, 3], vec![3], vec![]]).unwrap();
    let p = Probabilities::certain(&graph);
    let task = Task {
        avoid: vec![(id(2), -10.0)],
        ..Task::reach(id(0), id(3))
    };
    let bad = Advice::Pair {
        state: id(0),
        target: id(2),
    };
    let run = |model: RewardModel, times: usize| {
        let mut l = TaskLearner::new(
            &graph,
            task.clone(),
            params(Update::Synchronous, 0.1),
            model,
        )
        .unwrap();
        assert!(l.run(&p).unwrap().converged);
        for _ in 0..times {
            l.advise(&bad, &p).unwrap();
        }
        assert!(l.run(&p).unwrap().converged);
        l
    };
    let printed = run(RewardModel::Custom(Arc::new(Printed)), 1);
    let good = graph.pair(id(0), id(1)).unwrap();
    let (_, upper) = printed.bounds(good);
    assert!(
        printed.user_reward(good) > upper,
        "as printed, the discouraged pair is rewarded above its bound"
    );
    assert_eq!(printed.greedy_path(id(0)).end, PathEnd::Loop(id(0)));
    for times in [1, 2, 5, 20] {
        let l = run(RewardModel::Paper, times);
        // While the recommended pair is worth less than 0, the bound
        // −Q(0, a²) − 0 is positive and the discouragement is held at 0;
        // 20 recommendations cancel most of the penalty (the upper bound
        // allows it) and the discouragement bites, negatively.
        let rv = l.user_reward(good);
        if times <= 5 {
            assert_eq!(rv, 0.0, "{times}: a discouragement never rewards");
        } else {
            assert!(rv < 0.0 && rv > l.bounds(good).0, "{times}: {rv}");
        }
        // Loop-free and the target reached, every time; 20 recommendations
        // make the advised route (through the state to avoid) the greedy one.
        let path = l.greedy_path(id(0));
        let route = if times <= 5 {
            [id(0), id(1), id(3)]
        } else {
            [id(0), id(2), id(3)]
        };
        assert_eq!(path.states, route, "{times}: {path:?}");
        assert_eq!(path.end, PathEnd::Goal);
        // The recommended pair into the state to avoid gets ω*(n) of its
        // (positive) upper bound, and stays below it.
        let k = graph.pair(id(0), id(2)).unwrap();
        let (_, u) = l.bounds(k);
        let expected = omega_star(times as f64) * u;
        assert!((l.user_reward(k) - expected).abs() < 1e-9 && l.user_reward(k) < u);
    }
}

/// At the lower bound. State 0 can enter the goal 2 or the dead end 1
/// (worth 0). Ten recommendations of the dead end at `R = 1`: as printed
/// (and only clamped), `f₂ = max(−1, −0 − 1) = −1` makes the goal
/// transition worth exactly 0, a tie that the lowest-index rule breaks
/// towards the dead end with `α_v = 1`. The paper model weights the bound by
/// `ω*(10) = 10/11` and keeps the goal transition worth `1/11`.
#[test]
fn printed_f2_ties_the_goal_with_a_dead_end() {
    let graph = Graph::from_adjacency(&[vec![1, 2], vec![], vec![]]).unwrap();
    let p = Probabilities::certain(&graph);
    let run = |model: RewardModel| {
        let mut l = TaskLearner::new(
            &graph,
            Task::reach(id(0), id(2)),
            params(Update::Synchronous, 1.0),
            model,
        )
        .unwrap();
        for _ in 0..10 {
            l.advise(
                &Advice::Pair {
                    state: id(0),
                    target: id(1),
                },
                &p,
            )
            .unwrap();
        }
        assert!(l.run(&p).unwrap().converged);
        l
    };
    let goal = graph.pair(id(0), id(2)).unwrap();
    let clamped = run(RewardModel::Custom(Arc::new(PrintedClamped)));
    assert_eq!(clamped.q(goal), 0.0);
    assert_eq!(clamped.greedy_path(id(0)).end, PathEnd::DeadEnd);
    let paper = run(RewardModel::Paper);
    assert!(
        (paper.q(goal) - 1.0 / 11.0).abs() < 1e-15,
        "{}",
        paper.q(goal)
    );
    assert_eq!(paper.greedy_path(id(0)).states, [id(0), id(2)]);
    let (lower, _) = paper.bounds(goal);
    assert!(paper.user_reward(goal) > lower);
}

/// Outside the guarantee, on record: state 0 reaches the goal 3 through 1,
/// paying −0.85 on (0, a¹), worth 0.05 without advice; its alternative is
/// the dead end 2. Ten recommendations of the long way at 1 (1 → 4 → 5 → 6
/// → 3) lower `V(1)` from 1 to about 0.80; paying 0.85 for `0.9 · 0.80` no
/// longer pays, and 0 turns to the dead end. Every bound holds and 1 itself
/// still reaches the goal; the penalty, not the advice, is what 0 avoids.
#[test]
fn penalised_route_is_outside_the_guarantee() {
    let graph = Graph::from_adjacency(&[
        vec![1, 2],
        vec![3, 4],
        vec![],
        vec![],
        vec![5],
        vec![6],
        vec![3],
    ])
    .unwrap();
    let p = Probabilities::certain(&graph);
    let task = Task {
        intermediate: vec![(id(0), id(1), -0.85)],
        ..Task::reach(id(0), id(3))
    };
    let mut l = TaskLearner::new(
        &graph,
        task,
        params(Update::Synchronous, 0.1),
        RewardModel::Paper,
    )
    .unwrap();
    assert!(l.run(&p).unwrap().converged);
    assert_eq!(l.greedy_path(id(0)).states, [id(0), id(1), id(3)]);
    assert!((l.v(id(0)) - 0.05).abs() < 1e-9);
    for _ in 0..10 {
        l.advise(
            &Advice::Pair {
                state: id(1),
                target: id(4),
            },
            &p,
        )
        .unwrap();
    }
    assert!(l.run(&p).unwrap().converged);
    check_bounds(&l).unwrap();
    assert_eq!(
        l.greedy_path(id(1)).states,
        [id(1), id(4), id(5), id(6), id(3)]
    );
    assert!(l.v(id(1)) < 0.85 / 0.9);
    assert_eq!(l.greedy_path(id(0)).end, PathEnd::DeadEnd);
}

/// A random task of the guarantee's class and a timeline of advice.
#[derive(Clone, Debug)]
struct Case {
    graph: Graph,
    p: Vec<f64>,
    task: Task,
    /// Each piece of advice with how often it is given in a row.
    advice: Vec<(Advice, usize)>,
}

fn adjacency(n: usize, edges: &[bool]) -> Vec<Vec<u32>> {
    (0..n)
        .map(|s| {
            (0..n)
                .filter(|&t| t != s && edges[s * n + t])
                .map(|t| t as u32)
                .collect()
        })
        .collect()
}

/// Probabilities: all 1, all small, or anywhere in (0, 1].
fn probabilities(mode: u8, raw: &[f64], count: usize) -> Vec<f64> {
    (0..count)
        .map(|k| match mode {
            0 => 1.0,
            1 => 0.01 + 0.09 * raw[k],
            _ => 0.02 + 0.98 * raw[k],
        })
        .collect()
}

type RawAdvice = (u8, usize, usize, usize, usize);

fn arb_case() -> impl Strategy<Value = Case> {
    (2usize..10).prop_flat_map(|n| {
        (
            Just(n),
            proptest::collection::vec(proptest::bool::weighted(0.4), n * n),
            (0u8..3, proptest::collection::vec(0.0f64..=1.0, n * n)),
            proptest::collection::btree_set(0..n, 1..=3.min(n - 1).max(1)),
            proptest::collection::vec(proptest::option::weighted(0.3, -20.0f64..-0.05), n),
            (0..n, 0..n),
            proptest::collection::vec((0..n, 0..n, -2.0f64..=0.0), 0..4),
            proptest::collection::vec((0u8..4, 0..n, 0..n, 0..n, 1usize..13), 1..7),
        )
            .prop_map(
                |(n, edges, (mode, raw_p), goals, avoid, (start, hub), inter, raw)| {
                    build_case(
                        n,
                        &edges,
                        mode,
                        &raw_p,
                        goals,
                        &avoid,
                        (start, hub),
                        &inter,
                        &raw,
                    )
                },
            )
    })
}

#[allow(clippy::too_many_arguments)]
fn build_case(
    n: usize,
    edges: &[bool],
    mode: u8,
    raw_p: &[f64],
    goals: std::collections::BTreeSet<usize>,
    avoid: &[Option<f64>],
    (start, hub): (usize, usize),
    inter: &[(usize, usize, f64)],
    raw: &[RawAdvice],
) -> Case {
    let graph = Graph::from_adjacency(&adjacency(n, edges)).unwrap();
    let p = probabilities(mode, raw_p, graph.pair_count());
    let goals: Vec<StateId> = goals.into_iter().map(|g| id(g as u32)).collect();
    let is_goal = |s: usize| goals.contains(&id(s as u32));
    // States to avoid: random ones, and every alternative but the first at
    // the hub state.
    let mut penalty: Vec<Option<f64>> = avoid.to_vec();
    for &t in graph.targets(id(hub as u32)).iter().skip(1) {
        penalty[t as usize].get_or_insert(-10.0);
    }
    let avoid: Vec<(StateId, f64)> = (0..n)
        .filter(|&s| !is_goal(s))
        .filter_map(|s| penalty[s].map(|r| (id(s as u32), r)))
        .collect();
    let mut intermediate = Vec::new();
    for &(s, t, r) in inter {
        let (s, t) = (id(s as u32), id(t as u32));
        if graph.pair(s, t).is_some() && !intermediate.iter().any(|&(a, b, _)| (a, b) == (s, t)) {
            intermediate.push((s, t, r));
        }
    }
    let task = Task {
        start: id(start as u32),
        goals,
        final_reward: 1.0,
        avoid: avoid.clone(),
        intermediate,
    };
    let mut advice = Vec::new();
    let mut last_state = None;
    for &(kind, a, b, c, times) in raw {
        // Kind 0: a pair; 1: a pair into a state to avoid where there is
        // one; 2: the same state as the last advice, another action
        // (contradicting); 3: a state, from a random state.
        let s = if kind == 2 {
            last_state.unwrap_or(a)
        } else {
            a
        };
        let row = graph.targets(id(s as u32));
        let piece = match kind {
            3 => graph
                .fewest_hops(id(c as u32), id(a as u32))
                .ok()
                .map(|_| Advice::State {
                    state: id(a as u32),
                    from: Some(id(c as u32)),
                }),
            _ if row.is_empty() => None,
            _ => {
                let into_avoid: Vec<u32> = row
                    .iter()
                    .copied()
                    .filter(|&t| avoid.iter().any(|&(v, _)| v.0 == t))
                    .collect();
                let t = if kind == 1 && !into_avoid.is_empty() {
                    into_avoid[b % into_avoid.len()]
                } else {
                    row[b % row.len()]
                };
                Some(Advice::Pair {
                    state: id(s as u32),
                    target: id(t),
                })
            }
        };
        if let Some(piece) = piece {
            last_state = Some(s);
            advice.push((piece, times));
        }
    }
    Case {
        graph,
        p,
        task,
        advice,
    }
}

fn fail(e: impl std::fmt::Display) -> TestCaseError {
    TestCaseError::fail(e.to_string())
}

/// Convergence error allowed on a user reward (the tolerance is 1e-13 per
/// sweep, the smoothing contracts by 0.9).
const NOISE: f64 = 1e-11;

/// (i) on every pair.
fn check_bounds(l: &TaskLearner<'_>) -> Result<(), TestCaseError> {
    let g = l.graph();
    for s in 0..g.states() {
        prop_assert_eq!(l.bias().sum_at(g, id(s as u32)), 0);
        for k in g.pairs(id(s as u32)) {
            let k = PairId(k as u32);
            let rv = l.user_reward(k);
            let (lower, upper) = l.bounds(k);
            // Smoothed user rewards reach their targets geometrically; a
            // residue below NOISE is convergence error, not a reward.
            prop_assert!(
                rv <= upper.max(0.0) + NOISE,
                "{:?}: r_v {} above max(U, 0) = {}",
                k,
                rv,
                upper.max(0.0)
            );
            if rv > NOISE {
                prop_assert!(rv < upper, "{:?}: r_v {} not below U = {}", k, rv, upper);
            }
            if rv < -NOISE {
                prop_assert!(rv > lower, "{:?}: r_v {} not above L = {}", k, rv, lower);
            }
        }
    }
    Ok(())
}

/// Whether the greedy route from `s` reaches a goal without paying any
/// negative task reward on the way.
fn penalty_free(l: &TaskLearner<'_>, s: StateId) -> bool {
    let path = l.greedy_path(s);
    path.reaches_goal()
        && path.states.windows(2).all(|w| {
            let k = l.graph().pair(w[0], w[1]).unwrap();
            l.task_reward(k) >= 0.0
        })
}

fn check_case(c: &Case, update: Update, alpha_v: f64) -> Result<(), TestCaseError> {
    check_case_with(c, update, alpha_v, RewardModel::Paper)
}

fn check_case_with(
    c: &Case,
    update: Update,
    alpha_v: f64,
    model: RewardModel,
) -> Result<(), TestCaseError> {
    let p = Probabilities::new(&c.graph, c.p.clone()).unwrap();
    let params = params(update, alpha_v);
    let mut plain = TaskLearner::new(&c.graph, c.task.clone(), params, model).map_err(fail)?;
    prop_assert!(plain.run(&p).map_err(fail)?.converged);
    let protected: Vec<StateId> = (0..c.graph.states() as u32)
        .map(id)
        .filter(|&s| penalty_free(&plain, s))
        .collect();
    let mut l = plain.clone();
    for (phase, (advice, times)) in c.advice.iter().enumerate() {
        for _ in 0..*times {
            l.advise(advice, &p).map_err(fail)?;
        }
        let report = l.run(&p).map_err(fail)?;
        prop_assert!(report.converged, "phase {}: {:?}", phase, report);
        check_bounds(&l)?;
        for s in (0..c.graph.states() as u32).map(id) {
            if l.v(s) > 1e-7 {
                let path = l.greedy_path(s);
                prop_assert_eq!(
                    path.end,
                    PathEnd::Goal,
                    "phase {}: from {:?} (V = {}): {:?}",
                    phase,
                    s,
                    l.v(s),
                    path
                );
            }
        }
        for &s in &protected {
            let path = l.greedy_path(s);
            prop_assert!(
                path.reaches_goal(),
                "phase {}: {:?} lost the goal: {:?}",
                phase,
                s,
                path
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 384, ..ProptestConfig::default() })]

    #[test]
    fn guarantee_synchronous(c in arb_case()) {
        check_case(&c, Update::Synchronous, 0.1)?;
    }

    #[test]
    fn guarantee_in_place(c in arb_case()) {
        check_case(&c, Update::InPlace, 0.1)?;
    }

    /// A slower smoothing, and the generic `k · ω*` form.
    #[test]
    fn guarantee_generic_slow_smoothing(c in arb_case()) {
        check_case_with(&c, Update::Synchronous, 0.05, RewardModel::Generic { k: 0.5 })?;
    }
}

/// "An incremental user reward update scheme is essential for
/// oscillation-free convergence": a case the property tests found. Without
/// smoothing (`α_v = 1`) the user rewards and `Q` oscillate for good; with
/// the default `α_v = 0.1` the same advice converges.
#[test]
fn without_smoothing_this_advice_oscillates() {
    let graph =
        Graph::from_adjacency(&[vec![2, 3], vec![], vec![1, 3, 4], vec![0, 2, 4], vec![]]).unwrap();
    let p = Probabilities::certain(&graph);
    let task = Task {
        avoid: vec![(id(0), -5.742082458845413), (id(3), -10.0)],
        ..Task::reach(id(0), id(1))
    };
    let run = |alpha_v: f64| {
        let params = LearnParams {
            max_sweeps: 100_000,
            ..params(Update::InPlace, alpha_v)
        };
        let mut l = TaskLearner::new(&graph, task.clone(), params, RewardModel::Paper).unwrap();
        for (s, t, times) in [(2, 3, 7), (3, 0, 8)] {
            for _ in 0..times {
                l.advise(
                    &Advice::Pair {
                        state: id(s),
                        target: id(t),
                    },
                    &p,
                )
                .unwrap();
            }
        }
        let report = l.run(&p).unwrap();
        // Sign changes of one pair's ΔQ over 200 more sweeps.
        let k = graph.pair(id(3), id(0)).unwrap();
        let mut last = (l.q(k), 0.0f64);
        let mut flips = 0;
        for _ in 0..200 {
            l.sweep(&p).unwrap();
            let d = l.q(k) - last.0;
            if d * last.1 < 0.0 && d.abs() > 1e-12 {
                flips += 1;
            }
            last = (l.q(k), d);
        }
        (report.converged, flips)
    };
    let (converged, flips) = run(1.0);
    assert!(
        !converged && flips > 50,
        "α_v = 1: converged {converged}, {flips} sign changes"
    );
    let (converged, flips) = run(0.1);
    assert!(
        converged && flips == 0,
        "α_v = 0.1: converged {converged}, {flips} sign changes"
    );
}
