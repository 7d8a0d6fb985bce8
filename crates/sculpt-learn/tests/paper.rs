//! LEARN-WITH-USER-REWARDS on the paper's Figure-2 world: the Figure-4
//! experiment with a known P, the naive loop, learning P by exploration, a
//! feature target, several tasks at once, and bad input.

mod common;

use common::{names, paper_world, state};
use sculpt_advice::{Advice, RewardModel, StateId};
use sculpt_learn::{
    Counts, ExploreParams, LearnError, LearnParams, PathEnd, Probabilities, Target, Task,
    TaskLearner, explore, model_probabilities, sweep_all,
};
use sculpt_topo::{ExecutionModel, Simulator};

const DECAY: ExecutionModel = ExecutionModel::LengthDecay { per_cell: 0.995 };

#[test]
fn figure4_paths_a_b_c_and_the_naive_loop() {
    let world = paper_world();
    let graph = common::graph(&world);
    let p = model_probabilities(&world, &graph, &DECAY).unwrap();
    let (start, target) = (state(&world, "start"), state(&world, "target"));
    let hall_w = state(&world, "hall-w");
    let run = |model: RewardModel| {
        let mut l = TaskLearner::new(
            &graph,
            Task::reach(start, target),
            LearnParams::PAPER,
            model,
        )
        .unwrap();
        assert!(l.run(&p).unwrap().converged);
        let a = l.greedy_path(start);
        l.advise(
            &Advice::Pair {
                state: start,
                target: hall_w,
            },
            &p,
        )
        .unwrap();
        assert!(l.run(&p).unwrap().converged);
        let b = l.greedy_path(start);
        l.advise(
            &Advice::Pair {
                state: hall_w,
                target: start,
            },
            &p,
        )
        .unwrap();
        assert!(l.run(&p).unwrap().converged);
        let c = l.greedy_path(start);
        (a, b, c, l)
    };
    let (a, b, c, l) = run(RewardModel::Paper);
    assert_eq!(
        names(&world, &a.states),
        ["start", "hall-n", "hall-e", "target"]
    );
    assert_eq!(
        names(&world, &b.states),
        ["start", "hall-w", "hall-s", "target"]
    );
    assert!(c.reaches_goal(), "path (c) must reach the target: {c:?}");
    // The advised pairs were tracked sweep by sweep (Figures 5 and 6).
    let k1 = graph.pair(start, hall_w).unwrap();
    let rows: Vec<_> = l.history().iter().filter(|h| h.pair == k1).collect();
    assert!(rows.len() > 10 && rows.windows(2).all(|w| w[0].sweep < w[1].sweep));
    assert!(rows.last().unwrap().user_reward > 0.0);

    let (_, _, naive, _) = run(RewardModel::Unbounded { k: 1.0 });
    assert!(
        matches!(naive.end, PathEnd::Loop(_)),
        "without the bounds the loop forms: {naive:?}"
    );
}

#[test]
fn state_advice_recommends_a_path() {
    let world = paper_world();
    let graph = common::graph(&world);
    let p = model_probabilities(&world, &graph, &DECAY).unwrap();
    let (start, target) = (state(&world, "start"), state(&world, "target"));
    let mut l = TaskLearner::new(
        &graph,
        Task::reach(start, target),
        LearnParams::PAPER,
        RewardModel::Paper,
    )
    .unwrap();
    let pairs = l
        .advise(
            &Advice::State {
                state: state(&world, "hall-s"),
                from: None,
            },
            &p,
        )
        .unwrap();
    // The sub-task "reach hall-s" from start goes through hall-w.
    let path: Vec<StateId> = std::iter::once(start)
        .chain(pairs.iter().map(|&k| graph.target(k)))
        .collect();
    assert_eq!(names(&world, &path), ["start", "hall-w", "hall-s"]);
    assert!(l.run(&p).unwrap().converged);
    assert_eq!(
        names(&world, &l.greedy_path(start).states),
        ["start", "hall-w", "hall-s", "target"]
    );
}

#[test]
fn p_learnt_by_exploration_settles_on_the_optimal_path() {
    let world = paper_world();
    let graph = common::graph(&world);
    let truth = model_probabilities(&world, &graph, &DECAY).unwrap();
    let (start, target) = (state(&world, "start"), state(&world, "target"));
    let mut oracle = TaskLearner::new(
        &graph,
        Task::reach(start, target),
        LearnParams::PAPER,
        RewardModel::Paper,
    )
    .unwrap();
    oracle.run(&truth).unwrap();
    let optimal = oracle.greedy_path(start).states;

    let mut sim = Simulator::new(&world, DECAY, 11).unwrap();
    let mut counts = Counts::new(&graph, 1.0, 1.0).unwrap();
    let mut l = TaskLearner::new(
        &graph,
        Task::reach(start, target),
        LearnParams::PAPER,
        RewardModel::Paper,
    )
    .unwrap();
    let params = ExploreParams {
        episodes: 300,
        ..ExploreParams::DEFAULT
    };
    let report = explore(
        &mut l,
        &mut sim,
        &mut counts,
        Target::States,
        &params,
        Some(&optimal),
    )
    .unwrap();
    assert!(
        report.executions_to_reference.is_some(),
        "never settled: last {:?}",
        report.paths.last()
    );
    assert_eq!(report.executions, sim.executions());
    assert_eq!(report.paths.last().unwrap(), &optimal);
}

#[test]
fn a_feature_target_is_found_by_exploration() {
    let world = paper_world();
    let graph = common::graph(&world);
    let start = state(&world, "start");
    let poster = world.feature_id("poster").unwrap();
    let task = Task {
        goals: vec![],
        ..Task::reach(start, start)
    };
    let mut l = TaskLearner::new(&graph, task, LearnParams::PAPER, RewardModel::Paper).unwrap();
    let mut sim = Simulator::new(&world, ExecutionModel::Deterministic, 5).unwrap();
    let mut counts = Counts::new(&graph, 1.0, 0.0).unwrap();
    let params = ExploreParams {
        epsilon: 0.5,
        episodes: 200,
        max_steps: 40,
        ..ExploreParams::DEFAULT
    };
    let report = explore(
        &mut l,
        &mut sim,
        &mut counts,
        Target::Feature(poster),
        &params,
        None,
    )
    .unwrap();
    assert_eq!(
        names(&world, &report.resolved_goals),
        ["target"],
        "only `target` sees the poster"
    );
    let path = l.greedy_path(start);
    assert!(path.reaches_goal(), "{path:?}");
    assert_eq!(
        names(&world, &path.states).last().map(String::as_str),
        Some("target")
    );
}

#[test]
fn several_tasks_at_once_match_one_at_a_time() {
    let world = paper_world();
    let graph = common::graph(&world);
    let p = model_probabilities(&world, &graph, &DECAY).unwrap();
    let start = state(&world, "start");
    let goals = ["target", "store", "library", "server"];
    let make = || -> Vec<TaskLearner<'_>> {
        goals
            .iter()
            .map(|g| {
                TaskLearner::new(
                    &graph,
                    Task::reach(start, state(&world, g)),
                    LearnParams::PAPER,
                    RewardModel::Paper,
                )
                .unwrap()
            })
            .collect()
    };
    let mut together = make();
    let mut alone = make();
    for _ in 0..50 {
        sweep_all(&mut together, &p).unwrap();
        for l in &mut alone {
            l.sweep(&p).unwrap();
        }
    }
    for (a, b) in together.iter().zip(&alone) {
        assert_eq!(a.q_values(), b.q_values());
    }
}

#[test]
fn bad_input_is_refused() {
    let world = paper_world();
    let graph = common::graph(&world);
    let start = state(&world, "start");
    let bad_params = [
        LearnParams {
            gamma: 1.0,
            ..LearnParams::PAPER
        },
        LearnParams {
            gamma: f64::NAN,
            ..LearnParams::PAPER
        },
        LearnParams {
            alpha_v: 0.0,
            ..LearnParams::PAPER
        },
        LearnParams {
            tolerance: -1.0,
            ..LearnParams::PAPER
        },
        LearnParams {
            max_sweeps: 0,
            ..LearnParams::PAPER
        },
    ];
    for params in bad_params {
        let err = TaskLearner::new(
            &graph,
            Task::reach(start, start),
            params,
            RewardModel::Paper,
        )
        .unwrap_err();
        assert!(matches!(err, LearnError::InvalidParameter { .. }), "{err}");
    }
    assert!(Probabilities::new(&graph, vec![0.5; 3]).is_err());
    let mut certain = Probabilities::certain(&graph);
    assert!(
        certain.set(graph.pair_count(), 0.5).is_err(),
        "a pair out of range is an error, not a panic"
    );
    let twice = Task {
        goals: vec![start, start],
        ..Task::reach(start, start)
    };
    let err = TaskLearner::new(&graph, twice, LearnParams::PAPER, RewardModel::Paper).unwrap_err();
    assert!(
        err.to_string().contains("each goal state listed once"),
        "{err}"
    );
    let mut p = vec![1.0; graph.pair_count()];
    p[7] = 1.5;
    assert_eq!(
        Probabilities::new(&graph, p).unwrap_err().to_string(),
        "success probability of pair 7 is 1.5: expected a number in [0, 1]"
    );
    let err = TaskLearner::new(
        &graph,
        Task::reach(start, StateId(99)),
        LearnParams::PAPER,
        RewardModel::Paper,
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "state 99 does not exist: the graph has 22 states"
    );
    let mut l = TaskLearner::new(
        &graph,
        Task::reach(start, state(&world, "target")),
        LearnParams::PAPER,
        RewardModel::Paper,
    )
    .unwrap();
    let p = Probabilities::certain(&graph);
    let err = l
        .advise(
            &Advice::Pair {
                state: start,
                target: state(&world, "target"),
            },
            &p,
        )
        .unwrap_err();
    assert!(err.to_string().contains("not applicable"), "{err}");
}

/// One breadth-first rule: the world's `fewest_hops` and the graph's (the
/// fallback of state advice) return the same path for every pair of
/// via-points of the paper world, ties included (neighbours in ascending
/// order, the first to reach a state is its parent).
#[test]
fn world_and_graph_agree_on_fewest_hops() {
    let world = paper_world();
    let graph = common::graph(&world);
    let n = world.via_point_count() as u32;
    let mut compared = 0;
    for a in 0..n {
        for b in 0..n {
            let from_world =
                world.fewest_hops(sculpt_topo::ViaPointId(a), sculpt_topo::ViaPointId(b));
            let from_graph = graph.fewest_hops(StateId(a), StateId(b)).ok().map(|pairs| {
                std::iter::once(a)
                    .chain(pairs.iter().map(|&k| graph.target(k).0))
                    .map(sculpt_topo::ViaPointId)
                    .collect::<Vec<_>>()
            });
            assert_eq!(from_world, from_graph, "{a} → {b}");
            compared += usize::from(from_world.as_ref().is_some_and(|p| p.len() > 2));
        }
    }
    assert!(
        compared > 100,
        "enough multi-hop pairs compared: {compared}"
    );
}
