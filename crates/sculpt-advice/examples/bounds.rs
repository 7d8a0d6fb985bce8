//! Advice on a small state-action graph: the bias it leaves, the user
//! rewards the paper's model gives each pair, and the bounds that keep them
//! from creating a loop.
//!
//! ```sh
//! cargo run -p sculpt-advice --example bounds
//! ```
//!
//! Two routes from `start` to `goal`, through `north` or `south`; each
//! side state can also go back to `start`. The task's values `Q` are those
//! of the converged task without advice (final reward R = 1, γ = 0.9, every
//! controller succeeds), computed here by a few lines of value iteration:
//! this crate does no learning (`sculpt-learn` does). The advisor
//! recommends `start → south` twice and, wrongly, `north → start` once.
//! The last part shows why the bounds matter: without them the same advice
//! makes the two-cycle `north ↔ start` pay more than reaching the goal.
//! Deterministic.

// An example reports what it did on stdout.
#![allow(clippy::print_stdout)]

use std::error::Error;

use sculpt_advice::{
    Bias, Graph, PairContext, PairId, RewardModel, StateId, closed_form_upper_bound, lower_bound,
    upper_bound,
};

const NAMES: [&str; 4] = ["start", "north", "south", "goal"];
const GOAL: usize = 3;
const GAMMA: f64 = 0.9;
const R: f64 = 1.0;

/// The task reward of a pair: R into the goal, 0 elsewhere.
fn task_reward(graph: &Graph, k: PairId) -> f64 {
    if graph.target(k).get() == GOAL {
        R
    } else {
        0.0
    }
}

/// `Q(s, a^t) = r_τ(s, a^t) + γ V(t)`, the goal absorbing (`V = 0`), by
/// value iteration to its fixed point.
fn task_values(graph: &Graph) -> Vec<f64> {
    let mut q = vec![0.0; graph.pair_count()];
    for _ in 0..200 {
        let v: Vec<f64> = (0..graph.states())
            .map(|s| {
                let s = StateId(s as u32);
                graph.pairs(s).map(|k| q[k]).fold(0.0, f64::max)
            })
            .collect();
        for (k, qk) in q.iter_mut().enumerate() {
            let k = PairId(k as u32);
            let t = graph.target(k).get();
            *qk = task_reward(graph, k) + if t == GOAL { 0.0 } else { GAMMA * v[t] };
        }
    }
    q
}

/// What a user-reward transform sees of pair `k`.
fn context(graph: &Graph, bias: &Bias, q: &[f64], k: PairId) -> PairContext {
    let s = graph.source(k);
    let others = graph.pairs(s).filter(|&j| j != k.get()).map(|j| q[j]);
    PairContext {
        bias: bias.get(k),
        gamma: GAMMA,
        q: q[k.get()],
        max_q_other: others.fold(f64::NEG_INFINITY, f64::max).max(0.0),
        max_q: graph.pairs(s).map(|j| q[j]).fold(0.0, f64::max),
        task_reward: task_reward(graph, k),
    }
}

fn main() -> Result<(), Box<dyn Error>> {
    // start → north, south; north → start, goal; south → start, goal.
    let graph = Graph::from_adjacency(&[vec![1, 2], vec![0, 3], vec![0, 3], vec![]])?;
    let q = task_values(&graph);
    let id = |name: &str| StateId(NAMES.iter().position(|n| *n == name).unwrap() as u32);
    let pair_name = |k: PairId| {
        format!(
            "{} -> {}",
            NAMES[graph.source(k).get()],
            NAMES[graph.target(k).get()]
        )
    };

    let mut bias = Bias::new();
    bias.recommend(&graph, id("start"), id("south"))?;
    bias.recommend(&graph, id("start"), id("south"))?;
    bias.recommend(&graph, id("north"), id("start"))?;
    println!("advice: start -> south (twice), north -> start (once); gamma {GAMMA}, R {R}");
    for s in ["start", "north", "south"] {
        println!("  bias at {s:<5} sums to {}", bias.sum_at(&graph, id(s)));
    }

    println!(
        "{:<16} {:>5} {:>7} {:>9} {:>9} {:>9}",
        "pair", "bias", "Q", "lower", "r_v", "upper"
    );
    for k in (0..graph.pair_count()).map(|k| PairId(k as u32)) {
        let ctx = context(&graph, &bias, &q, k);
        let r_v = RewardModel::Paper
            .user_reward(&ctx)
            .expect("the paper's model is pairwise");
        let upper = upper_bound(ctx.gamma, ctx.q, ctx.task_reward);
        let lower = lower_bound(ctx.max_q, ctx.task_reward);
        println!(
            "{:<16} {:>5} {:>7.4} {:>9.4} {:>9.4} {:>9.4}",
            pair_name(k),
            ctx.bias,
            ctx.q,
            lower,
            r_v,
            upper
        );
        // A positive user reward stays below the upper bound, a negative
        // one above the lower bound.
        assert!(r_v <= 0.0 || r_v < upper, "{}", pair_name(k));
        assert!(r_v >= 0.0 || r_v > lower, "{}", pair_name(k));
    }

    // The loop the bounds prevent: a reward r_v on north -> start makes the
    // cycle north -> start -> north pay when r_v + γ² V(north) ≥ V(north).
    let back = graph.applicable(id("north"), id("start"))?;
    let v_north = graph.pairs(id("north")).map(|j| q[j]).fold(0.0, f64::max);
    let threshold = closed_form_upper_bound(GAMMA, 1, R);
    println!(
        "north is 1 step from the goal: a reward on north -> start closes a loop from {threshold:.4} up \
         ((1 - gamma^2) gamma^0 R)"
    );
    for (label, model) in [
        ("paper (bounded)", RewardModel::Paper),
        ("bounds off, k = 1", RewardModel::Unbounded { k: 1.0 }),
    ] {
        let r_v = model
            .user_reward(&context(&graph, &bias, &q, back))
            .expect("pairwise");
        let cycle = r_v + GAMMA * GAMMA * v_north;
        let verdict = if cycle >= v_north {
            "the loop pays"
        } else {
            "no loop"
        };
        println!(
            "  {label:<18} r_v(north -> start) = {r_v:.4}: r_v + gamma^2 V(north) = {cycle:.4} vs V(north) = {v_north:.4}: {verdict}"
        );
    }
    Ok(())
}
