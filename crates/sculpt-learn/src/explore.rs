//! Learning `P(t | s, a^t)` from executions of the controllers in
//! `sculpt-topo`'s simulator, with an ε-greedy exploration schedule, and
//! targets given as visual features.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use sculpt_advice::{Graph, PairId, StateId};
use sculpt_topo::{
    ActionId, ExecutionModel, FeatureId, FeatureModel, Simulator, ViaPointId, World,
};

use crate::{LearnError, Probabilities, TaskLearner};

/// The state-action graph of a world: state `k` is via-point `k`, and the
/// pairs are in the world's CSR order, so `PairId(j)` is `world.edges()[j]`.
pub fn graph_of(world: &World) -> Graph {
    let csr = world.csr();
    Graph::from_csr(
        csr.offsets.to_vec(),
        csr.actions.iter().map(|a| a.0).collect(),
    )
    .expect("a world's CSR is a valid graph")
}

/// The success probabilities an [`ExecutionModel`] states for every pair of
/// `world` (`None` for the slip model, whose probabilities are only known by
/// running it: see [`estimate_probabilities`]).
pub fn model_probabilities(
    world: &World,
    graph: &Graph,
    model: &ExecutionModel,
) -> Option<Probabilities> {
    let p: Option<Vec<f64>> = world
        .edges()
        .iter()
        .map(|e| model.success_probability(world, e.from, e.to.action()))
        .collect();
    Probabilities::new(graph, p?).ok()
}

/// Monte Carlo estimates of every pair's success probability under `model`
/// (`samples` runs each, seeded): the reference for models like
/// [`ExecutionModel::Slip`]. Standard error at most `0.5 / √samples`.
pub fn estimate_probabilities(
    world: &World,
    graph: &Graph,
    model: &ExecutionModel,
    samples: usize,
    seed: u64,
) -> Result<Probabilities, LearnError> {
    let mut sim = Simulator::new(world, model.clone(), seed)?;
    let mut p = Vec::with_capacity(world.controller_count());
    for e in world.edges() {
        let mut ok = 0usize;
        for _ in 0..samples {
            ok += usize::from(sim.execute(e.from, e.to.action())?.success);
        }
        p.push(ok as f64 / samples.max(1) as f64);
    }
    Probabilities::new(graph, p)
}

/// Success and try counts per pair, with a Beta prior: the estimate of
/// `P` is `(successes + a) / (tries + a + b)`. The default prior `a = b = 1`
/// (uniform) estimates 1/2 for an untried controller.
#[derive(Clone, Debug, PartialEq)]
pub struct Counts {
    successes: Vec<u32>,
    tries: Vec<u32>,
    prior_success: f64,
    prior_failure: f64,
}

impl Counts {
    /// No executions yet, prior `Beta(a, b)` (both ≥ 0, `a + b > 0`).
    pub fn new(graph: &Graph, a: f64, b: f64) -> Result<Counts, LearnError> {
        if !(a >= 0.0 && b >= 0.0 && a + b > 0.0 && (a + b).is_finite()) {
            return Err(LearnError::InvalidParameter {
                name: "prior",
                value: a + b,
                expected: "a, b >= 0 and finite with a + b > 0",
            });
        }
        let n = graph.pair_count();
        Ok(Counts {
            successes: vec![0; n],
            tries: vec![0; n],
            prior_success: a,
            prior_failure: b,
        })
    }

    /// Records one execution of pair `k`.
    pub fn record(&mut self, k: PairId, success: bool) {
        self.tries[k.get()] += 1;
        self.successes[k.get()] += u32::from(success);
    }

    /// The estimate of pair `k`'s success probability.
    pub fn estimate(&self, k: PairId) -> f64 {
        let (s, n) = (self.successes[k.get()] as f64, self.tries[k.get()] as f64);
        (s + self.prior_success) / (n + self.prior_success + self.prior_failure)
    }

    /// Every estimate.
    pub fn probabilities(&self, graph: &Graph) -> Probabilities {
        let p = (0..self.tries.len())
            .map(|k| self.estimate(PairId(k as u32)))
            .collect();
        Probabilities::new(graph, p).expect("estimates lie in [0, 1]")
    }

    /// Total executions recorded.
    pub fn executions(&self) -> u64 {
        self.tries.iter().map(|&t| t as u64).sum()
    }
}

/// What the task's target is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// The goals given in the task.
    States,
    /// A visual feature: the goals are the closest via-points known to see
    /// it, unknown (no goal, no reward) until the robot has seen it.
    Feature(FeatureId),
}

/// The exploration schedule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExploreParams {
    /// Probability of a uniformly random applicable action instead of the
    /// greedy one, in [0, 1].
    pub epsilon: f64,
    /// Episodes to run; each starts at the task's start.
    pub episodes: usize,
    /// An episode ends at a goal, at a state without actions, or after this
    /// many executions.
    pub max_steps: usize,
    /// Sweeps after each execution (the estimates change one pair at a
    /// time), ≥ 1.
    pub sweeps_per_step: usize,
    /// Seed of the exploration's own random choices.
    pub seed: u64,
}

impl ExploreParams {
    /// ε = 0.2, 200 episodes of at most 50 executions, 1 sweep per
    /// execution, seed 0.
    pub const DEFAULT: ExploreParams = ExploreParams {
        epsilon: 0.2,
        episodes: 200,
        max_steps: 50,
        sweeps_per_step: 1,
        seed: 0,
    };
}

/// What an exploration run did.
#[derive(Clone, Debug, PartialEq)]
pub struct ExploreReport {
    /// Controller executions in all.
    pub executions: u64,
    /// The greedy path from the start after each episode.
    pub paths: Vec<Vec<StateId>>,
    /// Executions until the greedy path from the start equalled `reference`
    /// and stayed so for every later episode, counted at the end of the
    /// first episode from which it did; `None` if it never settled (or no
    /// episode ran).
    pub executions_to_reference: Option<u64>,
    /// The goals the feature target resolved to, if any.
    pub resolved_goals: Vec<StateId>,
}

/// Learns `P` by executing controllers in `sim` while learning `Q` with
/// `learner` (whose graph must be [`graph_of`] the simulator's world):
/// episodes from the task's start, ε-greedy, counts with a prior, a few
/// sweeps after each execution. For a [`Target::Feature`], the robot looks
/// around wherever it arrives and the learner's goals follow
/// [`FeatureModel::resolve`].
///
/// `reference`, when given, is the path the greedy policy should settle on
/// (e.g. the optimal path under the true model); the report says after how
/// many executions it did.
pub fn explore(
    learner: &mut TaskLearner<'_>,
    sim: &mut Simulator<'_>,
    counts: &mut Counts,
    target: Target,
    params: &ExploreParams,
    reference: Option<&[StateId]>,
) -> Result<ExploreReport, LearnError> {
    if !(0.0..=1.0).contains(&params.epsilon) {
        return Err(LearnError::InvalidParameter {
            name: "epsilon",
            value: params.epsilon,
            expected: "a probability in [0, 1]",
        });
    }
    let world = sim.world();
    let graph = learner.graph();
    if graph.pair_count() != world.controller_count() || graph.states() != world.via_point_count() {
        return Err(LearnError::InvalidParameter {
            name: "graph",
            value: graph.pair_count() as f64,
            expected: "the learner's graph must be graph_of(the simulator's world)",
        });
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(params.seed);
    let mut features = FeatureModel::new(world);
    let mut p = counts.probabilities(graph);
    let mut paths = Vec::with_capacity(params.episodes);
    let mut executions_after = Vec::with_capacity(params.episodes);
    let start = learner.task().start;
    // Look around at `at`; a feature target's goals follow what is known.
    let look = |features: &mut FeatureModel,
                learner: &mut TaskLearner<'_>,
                at: StateId|
     -> Result<(), LearnError> {
        if let Target::Feature(f) = target {
            features.observe(world, ViaPointId(at.0));
            if let Some(goals) = features.resolve(world, f) {
                let goals: Vec<StateId> = goals.iter().map(|v| StateId(v.0)).collect();
                if goals != learner.task().goals {
                    learner.set_goals(&goals)?;
                }
            }
        }
        Ok(())
    };
    for _ in 0..params.episodes {
        let mut at = start;
        look(&mut features, learner, at)?;
        for _ in 0..params.max_steps {
            if learner.is_goal(at) || graph.n_actions(at) == 0 {
                break;
            }
            let k = if rng.random_bool(params.epsilon) {
                let range = graph.pairs(at);
                PairId(rng.random_range(range) as u32)
            } else {
                learner
                    .greedy_pair(at)
                    .expect("a non-goal state with actions")
            };
            let t = graph.target(k);
            let outcome = sim.execute(ViaPointId(at.0), ActionId(t.0))?;
            counts.record(k, outcome.success);
            p.set(k.get(), counts.estimate(k))?;
            at = StateId(outcome.at.0);
            look(&mut features, learner, at)?;
            for _ in 0..params.sweeps_per_step.max(1) {
                learner.sweep(&p)?;
            }
        }
        paths.push(learner.greedy_path(start).states);
        executions_after.push(counts.executions());
    }
    let executions_to_reference = reference.and_then(|r| {
        let last_wrong = paths.iter().rposition(|path| path.as_slice() != r);
        match last_wrong {
            // Right after the first episode already (and ever since).
            None => executions_after.first().copied(),
            Some(i) if i + 1 < paths.len() => Some(executions_after[i + 1]),
            Some(_) => None,
        }
    });
    Ok(ExploreReport {
        executions: counts.executions(),
        paths,
        executions_to_reference,
        resolved_goals: learner.task().goals.clone(),
    })
}
