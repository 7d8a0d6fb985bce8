//! The two upper bounds on chains (docs/readings.md, "Bounds"): the paper's closed
//! form `(1 − γ²) γ^(n−1) R` is the exact threshold at which a user reward on
//! the backward pair of a chain closes a two-cycle; the general bound
//! `(1 − γ) Q(s, a) − r_τ`, evaluated at the fixed point, is stricter (it
//! rules out every loop, not just this one), so the two do not coincide:
//! the general bound admits at most `(1 − γ) γ^n R` here.

use std::sync::Arc;

use sculpt_advice::{
    Advice, Graph, PairContext, RewardModel, StateId, UserRewardFn, closed_form_upper_bound,
};
use sculpt_learn::{LearnParams, PathEnd, Probabilities, Task, TaskLearner};

/// The final reward of `Task::reach` (the default, 1).
fn final_reward() -> f64 {
    Task::reach(StateId(0), StateId(1)).final_reward
}

/// A fixed user reward on every advised pair.
struct Fixed(f64);

impl UserRewardFn for Fixed {
    fn user_reward(&self, ctx: &PairContext) -> f64 {
        if ctx.bias > 0 { self.0 } else { 0.0 }
    }
}

/// The chain of [`chain`]: states `0..=n + 2`, each `c_k` (k ≥ 1) stepping
/// forward to `c_{k−1}` and, below the last, back to `c_{k+1}`.
fn chain_graph(n: u32) -> Graph {
    let m = n as usize + 2;
    let adj: Vec<Vec<u32>> = (0..=m)
        .map(|k| {
            let mut v = Vec::new();
            if k >= 1 {
                v.push(k as u32 - 1);
            }
            if (1..m).contains(&k) {
                v.push(k as u32 + 1);
            }
            v
        })
        .collect();
    Graph::from_adjacency(&adj).unwrap()
}

/// A chain `c_m → … → c_1 → goal` (state `k` is `c_k`, state 0 the goal),
/// every state also able to step back (`c_k → c_{k+1}`). Returns the greedy
/// path from `c_{n+1}` after rewarding the backward pair `(c_n, a^{c_{n+1}})`
/// with `r_v`.
fn chain(n: u32, r_v: f64) -> PathEnd {
    let graph = chain_graph(n);
    let p = Probabilities::certain(&graph);
    let (s_b, s_a) = (StateId(n), StateId(n + 1));
    let model = RewardModel::Custom(Arc::new(Fixed(r_v)));
    let params = LearnParams {
        alpha_v: 1.0,
        ..LearnParams::PAPER
    };
    let mut l = TaskLearner::new(&graph, Task::reach(s_a, StateId(0)), params, model).unwrap();
    l.advise(
        &Advice::Pair {
            state: s_b,
            target: s_a,
        },
        &p,
    )
    .unwrap();
    assert!(l.run(&p).unwrap().converged);
    l.greedy_path(s_a).end
}

#[test]
fn closed_form_is_the_exact_two_cycle_threshold() {
    let (gamma, r) = (0.9f64, final_reward());
    assert_eq!(r, 1.0, "the default R");
    for n in 1..5 {
        let bound = closed_form_upper_bound(gamma, n, r);
        assert_eq!(
            chain(n, bound * 0.999),
            PathEnd::Goal,
            "n = {n}: below the bound, no loop"
        );
        assert!(
            matches!(chain(n, bound * 1.001), PathEnd::Loop(_)),
            "n = {n}: above the bound, a loop"
        );
    }
}

#[test]
fn the_general_bound_is_stricter_on_chains() {
    let gamma = 0.9f64;
    for n in 1..5u32 {
        let graph = chain_graph(n);
        let p = Probabilities::certain(&graph);
        let (s_b, s_a) = (StateId(n), StateId(n + 1));
        let mut l = TaskLearner::new(
            &graph,
            Task::reach(s_a, StateId(0)),
            LearnParams::PAPER,
            RewardModel::Paper,
        )
        .unwrap();
        for _ in 0..50 {
            l.advise(
                &Advice::Pair {
                    state: s_b,
                    target: s_a,
                },
                &p,
            )
            .unwrap();
        }
        assert!(l.run(&p).unwrap().converged);
        let k = graph.pair(s_b, s_a).unwrap();
        let (r_v, (_, upper)) = (l.user_reward(k), l.bounds(k));
        let general_limit = (1.0 - gamma) * gamma.powi(n as i32) * final_reward();
        let closed = closed_form_upper_bound(gamma, n, final_reward());
        assert!(
            r_v < upper && upper <= general_limit + 1e-12 && general_limit < closed,
            "n = {n}: {r_v} {upper} {general_limit} {closed}"
        );
        // At the fixed point f₁ is exactly ω*(bias) times the upper bound
        // (the discouraged forward pair only lowers Q, hence U, at R = 1).
        let omega = 50.0 / 51.0;
        assert!(
            (r_v - omega * upper).abs() < 1e-9,
            "n = {n}: r_v {r_v}, ω* U {}",
            omega * upper
        );
        assert_eq!(l.greedy_path(s_a).end, PathEnd::Goal);
    }
}
