//! An exploration resumes: `a` episodes and then `b` more, with nothing in
//! between, are exactly `a + b` episodes in one go — the same executions,
//! `Q`, user rewards, `P̂`, counts, routes, random stream, features seen and
//! simulator state — for any split, any ε and seed, with a via-point target
//! and with a visual-feature target (whose goals follow what was seen).

use proptest::prelude::*;
use sculpt_advice::{Advice, PairId, RewardModel, StateId};
use sculpt_grid::Grid;
use sculpt_learn::{
    Counts, Episodes, Exploration, ExploreParams, LearnParams, Target, Task, TaskLearner, explore,
    graph_of,
};
use sculpt_topo::{ActionId, ExecutionModel, FeatureId, PointSpec, Simulator, World, WorldConfig};

/// Two 10×10 maps side by side with a wall gap, six via-points (one on the
/// shared border) and a feature seen only from the far right.
fn world() -> World {
    let mut text = String::new();
    for r in 0..10 {
        for c in 0..20 {
            text.push(if c == 10 && r != 5 && r != 6 {
                '#'
            } else {
                '.'
            });
        }
        text.push('\n');
    }
    let grid = Grid::parse_text(&text).unwrap();
    let points = [
        PointSpec::new("a", 1, 1),
        PointSpec::new("b", 8, 2),
        PointSpec::new("c", 2, 8),
        PointSpec::new("gate", 5, 10),
        PointSpec::new("d", 1, 18),
        PointSpec::new("e", 8, 17),
    ];
    let features = [PointSpec::new("lamp", 9, 19)];
    let config = WorldConfig {
        sensing_radius: 4.0,
    };
    World::split(&grid, 10, 10, &points, &features, &config).unwrap()
}

struct Run<'w> {
    learner: TaskLearner<'w>,
    sim: Simulator<'w>,
    exploration: Exploration,
}

fn fresh<'w>(
    world: &'w World,
    graph: &'w sculpt_advice::Graph,
    target: Target,
    params: &ExploreParams,
    sim_seed: u64,
) -> Run<'w> {
    let goal = StateId(world.via_point_id("e").unwrap().0);
    let task = match target {
        Target::States => Task::reach(StateId(0), goal),
        Target::Feature(_) => Task {
            goals: Vec::new(),
            ..Task::reach(StateId(0), goal)
        },
    };
    let mut learner =
        TaskLearner::new(graph, task, LearnParams::PAPER, RewardModel::Paper).unwrap();
    // Advice up front, so user rewards take part.
    let c = StateId(world.via_point_id("c").unwrap().0);
    let p0 = sculpt_learn::Probabilities::certain(graph);
    learner
        .advise(
            &Advice::Pair {
                state: StateId(0),
                target: c,
            },
            &p0,
        )
        .unwrap();
    let sim = Simulator::new(
        world,
        ExecutionModel::LengthDecay { per_cell: 0.97 },
        sim_seed,
    )
    .unwrap();
    let counts = Counts::new(graph, 1.0, 1.0).unwrap();
    let exploration = Exploration::new(world, counts, target, params).unwrap();
    Run {
        learner,
        sim,
        exploration,
    }
}

/// Everything learnt, bit for bit: `(Q, r_v, bias)` per pair.
type Learnt = Vec<(u64, u64, i64)>;

fn learnt(l: &TaskLearner<'_>) -> Learnt {
    (0..l.graph().pair_count())
        .map(|k| {
            let k = PairId(k as u32);
            (
                l.q(k).to_bits(),
                l.user_reward(k).to_bits(),
                l.bias().get(k),
            )
        })
        .collect()
}

fn check_split(
    target: Target,
    a: usize,
    b: usize,
    epsilon: f64,
    seed: u64,
) -> Result<(), TestCaseError> {
    let world = world();
    let graph = graph_of(&world);
    let params = ExploreParams {
        epsilon,
        episodes: 0,
        max_steps: 12,
        sweeps_per_step: 1,
        seed,
    };
    let mut split = fresh(&world, &graph, target, &params, seed ^ 7);
    let first = split
        .exploration
        .run(&mut split.learner, &mut split.sim, a)
        .unwrap();
    let second = split
        .exploration
        .run(&mut split.learner, &mut split.sim, b)
        .unwrap();
    let mut whole = fresh(&world, &graph, target, &params, seed ^ 7);
    let all = whole
        .exploration
        .run(&mut whole.learner, &mut whole.sim, a + b)
        .unwrap();

    let joined = Episodes {
        paths: [first.paths, second.paths].concat(),
        executions_after: [first.executions_after, second.executions_after].concat(),
    };
    prop_assert_eq!(&joined, &all);
    prop_assert_eq!(
        &split.exploration,
        &whole.exploration,
        "rng, counts, P̂, features"
    );
    prop_assert_eq!(split.exploration.episodes(), (a + b) as u64);
    prop_assert_eq!(learnt(&split.learner), learnt(&whole.learner));
    prop_assert_eq!(split.learner.sweeps(), whole.learner.sweeps());
    prop_assert_eq!(&split.learner.task().goals, &whole.learner.task().goals);
    prop_assert_eq!(
        split.exploration.probabilities(&graph),
        whole.exploration.probabilities(&graph)
    );
    // The simulators' random streams are at the same place too.
    for e in world.edges().iter().take(8) {
        let x = split
            .sim
            .execute(e.from, ActionId(e.to.action().0))
            .unwrap();
        let y = whole
            .sim
            .execute(e.from, ActionId(e.to.action().0))
            .unwrap();
        prop_assert_eq!(x, y);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn a_then_b_episodes_are_a_plus_b(a in 0usize..25, b in 0usize..25, epsilon in 0.0f64..=1.0, seed in any::<u64>()) {
        check_split(Target::States, a, b, epsilon, seed)?;
    }

    #[test]
    fn a_feature_target_remembers_what_it_saw(a in 0usize..25, b in 0usize..25, epsilon in 0.1f64..=1.0, seed in any::<u64>()) {
        check_split(Target::Feature(FeatureId(0)), a, b, epsilon, seed)?;
    }
}

/// The one-shot `explore` is a new exploration each call (its own stream
/// from `params.seed`): two calls of 10 repeat the stream, unlike one
/// `Exploration` run twice — the behaviour `Exploration` exists to fix.
#[test]
fn explore_restarts_and_exploration_continues() {
    let world = world();
    let graph = graph_of(&world);
    let params = ExploreParams {
        epsilon: 1.0,
        episodes: 10,
        max_steps: 12,
        sweeps_per_step: 1,
        seed: 5,
    };
    let mut resumed = fresh(&world, &graph, Target::States, &params, 3);
    resumed
        .exploration
        .run(&mut resumed.learner, &mut resumed.sim, 20)
        .unwrap();
    let mut restarted = fresh(&world, &graph, Target::States, &params, 3);
    let mut counts = Counts::new(&graph, 1.0, 1.0).unwrap();
    for _ in 0..2 {
        explore(
            &mut restarted.learner,
            &mut restarted.sim,
            &mut counts,
            Target::States,
            &params,
            None,
        )
        .unwrap();
    }
    assert_ne!(
        resumed.exploration.counts(),
        &counts,
        "a restarted stream repeats its random choices"
    );
    // One call of 20 is the resumed exploration.
    let mut once = fresh(&world, &graph, Target::States, &params, 3);
    let mut counts = Counts::new(&graph, 1.0, 1.0).unwrap();
    let twenty = ExploreParams {
        episodes: 20,
        ..params
    };
    explore(
        &mut once.learner,
        &mut once.sim,
        &mut counts,
        Target::States,
        &twenty,
        None,
    )
    .unwrap();
    assert_eq!(resumed.exploration.counts(), &counts);
    assert_eq!(learnt(&resumed.learner), learnt(&once.learner));
}

/// A bad ε is refused at construction, and a graph that is not the
/// simulator's world's at the run.
#[test]
fn bad_parameters_are_refused() {
    let world = world();
    let graph = graph_of(&world);
    let counts = Counts::new(&graph, 1.0, 1.0).unwrap();
    for epsilon in [-0.1, 1.5, f64::NAN] {
        let params = ExploreParams {
            epsilon,
            ..ExploreParams::DEFAULT
        };
        assert!(Exploration::new(&world, counts.clone(), Target::States, &params).is_err());
    }
    let other = sculpt_advice::Graph::from_adjacency(&[vec![1], vec![0]]).unwrap();
    let mut learner = TaskLearner::new(
        &other,
        Task::reach(StateId(0), StateId(1)),
        LearnParams::PAPER,
        RewardModel::Paper,
    )
    .unwrap();
    let mut sim = Simulator::new(&world, ExecutionModel::Deterministic, 0).unwrap();
    let mut exploration =
        Exploration::new(&world, counts, Target::States, &ExploreParams::DEFAULT).unwrap();
    assert!(exploration.run(&mut learner, &mut sim, 1).is_err());
}

/// The observer sees every execution once, after its sweep, and changes
/// nothing: the observed run equals the plain one, and the last learner it
/// saw is the learner the run leaves.
#[test]
fn the_observer_sees_each_execution_after_its_sweep() {
    let world = world();
    let graph = graph_of(&world);
    let params = ExploreParams {
        epsilon: 0.3,
        episodes: 0,
        max_steps: 12,
        sweeps_per_step: 2,
        seed: 11,
    };
    let mut plain = fresh(&world, &graph, Target::States, &params, 3);
    let unobserved = plain
        .exploration
        .run(&mut plain.learner, &mut plain.sim, 15)
        .unwrap();
    let mut watched = fresh(&world, &graph, Target::States, &params, 3);
    let sweeps_before = watched.learner.sweeps();
    let mut seen: Vec<(usize, Learnt)> = Vec::new();
    let observed = watched
        .exploration
        .run_observed(&mut watched.learner, &mut watched.sim, 15, &mut |l| {
            seen.push((l.sweeps(), learnt(l)))
        })
        .unwrap();
    assert_eq!(observed, unobserved);
    assert_eq!(watched.exploration, plain.exploration);
    let executions = watched.exploration.counts().executions() as usize;
    assert!(executions > 15, "{executions}");
    assert_eq!(seen.len(), executions);
    // Two sweeps after each execution, observed after both.
    for (i, (sweeps, _)) in seen.iter().enumerate() {
        assert_eq!(*sweeps, sweeps_before + 2 * (i + 1));
    }
    assert_eq!(seen.last().unwrap().1, learnt(&watched.learner));
}

#[test]
fn epsilon_can_be_changed_between_runs_and_is_checked() {
    let world = world();
    let graph = graph_of(&world);
    let params = ExploreParams {
        epsilon: 0.5,
        episodes: 0,
        max_steps: 12,
        sweeps_per_step: 1,
        seed: 2,
    };
    let mut run = fresh(&world, &graph, Target::States, &params, 3);
    assert_eq!(run.exploration.epsilon(), 0.5);
    assert!(run.exploration.set_epsilon(1.5).is_err());
    assert!(run.exploration.set_epsilon(f64::NAN).is_err());
    assert_eq!(run.exploration.epsilon(), 0.5);
    run.exploration.set_epsilon(0.0).unwrap();
    // With ε = 0 every execution is greedy: after the route is learnt, an
    // episode follows it exactly.
    run.exploration
        .run(&mut run.learner, &mut run.sim, 30)
        .unwrap();
    assert_eq!(run.exploration.epsilon(), 0.0);
    let mut other = fresh(&world, &graph, Target::States, &params, 3);
    other
        .exploration
        .run(&mut other.learner, &mut other.sim, 30)
        .unwrap();
    // ε matters: 0 and 0.5 explore differently.
    assert_ne!(run.exploration, other.exploration);
}
