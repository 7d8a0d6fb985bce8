//! Learns with advice on a small graph (LEARN-WITH-USER-REWARDS) and prints
//! the greedy path before and after each piece of advice.
//!
//! ```sh
//! cargo run -p sculpt-learn --example advice
//! ```
//!
//! From `dock` to `goal` there are two routes of two hops, through `hall`
//! (the controllers succeed with probability 0.95 and 0.9) or through `lab`
//! (0.95 and 0.85); `store` joins them. Without advice the learner takes
//! the more reliable route through the hall. The advisor then recommends
//! `dock -> lab`: its bounded user reward tunes the route through the lab.
//! Last, wrong advice: `lab -> dock`, three times, pointing back where the
//! robot came from. It discourages `lab -> goal`, so the route returns to
//! the hall, but the bounds keep the greedy path free of loops: it still
//! reaches the goal. The advised pairs' user rewards are printed with their
//! bounds. Deterministic.

// An example reports what it did on stdout.
#![allow(clippy::print_stdout)]

use std::error::Error;

use sculpt_advice::{Advice, Graph, PairId, RewardModel, StateId};
use sculpt_learn::{GreedyPath, LearnParams, PathEnd, Probabilities, Task, TaskLearner};

const NAMES: [&str; 5] = ["dock", "hall", "lab", "store", "goal"];

fn id(name: &str) -> StateId {
    StateId(NAMES.iter().position(|n| *n == name).expect("a state") as u32)
}

/// The success probability of the controller from `s` to `t`.
fn success(s: &str, t: &str) -> f64 {
    match (s, t) {
        ("hall", "goal") => 0.9,
        ("lab", "goal") => 0.85,
        _ => 0.95,
    }
}

fn show(path: &GreedyPath) -> String {
    let states: Vec<&str> = path.states.iter().map(|s| NAMES[s.get()]).collect();
    let end = match path.end {
        PathEnd::Goal => "reaches the goal".to_string(),
        PathEnd::Loop(s) => format!("loops back to {}", NAMES[s.get()]),
        PathEnd::DeadEnd => "ends in a dead end".to_string(),
    };
    format!("{} ({end})", states.join(" -> "))
}

fn main() -> Result<(), Box<dyn Error>> {
    let graph = Graph::from_adjacency(&[
        vec![id("hall").0, id("lab").0],                 // dock
        vec![id("dock").0, id("store").0, id("goal").0], // hall
        vec![id("dock").0, id("store").0, id("goal").0], // lab
        vec![id("hall").0, id("lab").0],                 // store
        vec![],                                          // goal
    ])?;
    let p: Vec<f64> = (0..graph.pair_count())
        .map(|k| {
            let k = PairId(k as u32);
            success(NAMES[graph.source(k).get()], NAMES[graph.target(k).get()])
        })
        .collect();
    let p = Probabilities::new(&graph, p)?;

    let task = Task::reach(id("dock"), id("goal"));
    let mut learner = TaskLearner::new(&graph, task, LearnParams::PAPER, RewardModel::Paper)?;
    let report = learner.run(&p)?;
    println!(
        "no advice ({} sweeps, converged: {}): {}; V(dock) = {:.4}",
        report.sweeps,
        report.converged,
        show(&learner.greedy_path(id("dock"))),
        learner.v(id("dock"))
    );

    let phases: [(&str, Advice, usize); 2] = [
        (
            "advice dock -> lab",
            Advice::Pair {
                state: id("dock"),
                target: id("lab"),
            },
            1,
        ),
        (
            "wrong advice lab -> dock (x3)",
            Advice::Pair {
                state: id("lab"),
                target: id("dock"),
            },
            3,
        ),
    ];
    for (label, advice, times) in phases {
        for _ in 0..times {
            learner.advise(&advice, &p)?;
        }
        let report = learner.run(&p)?;
        let path = learner.greedy_path(id("dock"));
        println!(
            "{label} ({} more sweeps, converged: {}): {}; V(dock) = {:.4}",
            report.sweeps,
            report.converged,
            show(&path),
            learner.v(id("dock"))
        );
        assert!(path.reaches_goal(), "the bounds keep the route to the goal");
    }

    // The advised pairs' user rewards sit strictly inside their bounds.
    for (s, t) in [("dock", "lab"), ("dock", "hall"), ("lab", "dock")] {
        let k = graph.applicable(id(s), id(t))?;
        let (lower, upper) = learner.bounds(k);
        println!(
            "  {s} -> {t}: bias {:>2}, user reward {:>8.5} in ({lower:.5}, {upper:.5}), Q {:.5}",
            learner.bias().get(k),
            learner.user_reward(k),
            learner.q(k)
        );
    }
    Ok(())
}
