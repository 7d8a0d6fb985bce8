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

/// The episodes of one [`Exploration::run`], in order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Episodes {
    /// The greedy path from the start after each episode.
    pub paths: Vec<Vec<StateId>>,
    /// The exploration's executions in all (since it began) after each
    /// episode.
    pub executions_after: Vec<u64>,
}

impl Episodes {
    /// Executions until the greedy path from the start equalled `reference`
    /// and stayed so for every later episode of these, counted at the end of
    /// the first episode from which it did; `None` if it never settled (or
    /// no episode ran).
    pub fn executions_to(&self, reference: &[StateId]) -> Option<u64> {
        let last_wrong = self
            .paths
            .iter()
            .rposition(|path| path.as_slice() != reference);
        match last_wrong {
            // Right after the first episode already (and ever since).
            None => self.executions_after.first().copied(),
            Some(i) if i + 1 < self.paths.len() => Some(self.executions_after[i + 1]),
            Some(_) => None,
        }
    }
}

/// An exploration in progress, as a value that resumes: its ε-greedy
/// random stream, the features the robot has seen, the execution
/// [`Counts`] (so `P̂`) and the episodes run so far.
///
/// The contract: with nothing in between, [`Exploration::run`] of `a`
/// episodes and then of `b` more does exactly what one run of `a + b` does
/// (the same executions, `Q`, `P̂`, counts and routes, bit for bit), given
/// the same learner and simulator. So an exploration can be cut into chunks
/// (for progress, or to look at the route part way) without changing it,
/// and a clone forks it.
///
/// # Example
/// ```
/// use sculpt_advice::{RewardModel, StateId};
/// use sculpt_grid::Grid;
/// use sculpt_learn::{Counts, Exploration, ExploreParams, LearnParams, Target, Task, TaskLearner, graph_of};
/// use sculpt_topo::{ExecutionModel, PointSpec, Simulator, World, WorldConfig};
///
/// let points = [PointSpec::new("a", 1, 1), PointSpec::new("b", 8, 1), PointSpec::new("d", 8, 8)];
/// let world = World::split(&Grid::new(10, 10), 10, 10, &points, &[], &WorldConfig::PAPER)?;
/// let graph = graph_of(&world);
/// let fresh = || -> Result<_, Box<dyn std::error::Error>> {
///     let learner = TaskLearner::new(&graph, Task::reach(StateId(0), StateId(2)), LearnParams::PAPER, RewardModel::Paper)?;
///     let sim = Simulator::new(&world, ExecutionModel::LengthDecay { per_cell: 0.95 }, 1)?;
///     let exploration = Exploration::new(&world, Counts::new(&graph, 1.0, 1.0)?, Target::States, &ExploreParams::DEFAULT)?;
///     Ok((learner, sim, exploration))
/// };
/// // 10 episodes and then 10 more …
/// let (mut learner, mut sim, mut chunked) = fresh()?;
/// chunked.run(&mut learner, &mut sim, 10)?;
/// let more = chunked.run(&mut learner, &mut sim, 10)?;
/// // … are 20 episodes in one go.
/// let (mut learner2, mut sim2, mut whole) = fresh()?;
/// let all = whole.run(&mut learner2, &mut sim2, 20)?;
/// assert_eq!(chunked, whole);
/// assert_eq!(more.paths[..], all.paths[10..]);
/// assert_eq!(chunked.episodes(), 20);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Exploration {
    target: Target,
    epsilon: f64,
    max_steps: usize,
    sweeps_per_step: usize,
    rng: Xoshiro256PlusPlus,
    features: FeatureModel,
    counts: Counts,
    /// `counts`' estimates, kept in step with them.
    p: Option<Probabilities>,
    episodes: u64,
}

impl Exploration {
    /// A new exploration of `world` for `target`, continuing from `counts`
    /// (the executions already recorded), with `params`' ε, step limit,
    /// sweeps per step and seed (its `episodes` are what [`explore`] runs;
    /// here each [`Exploration::run`] says how many).
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] if ε is not a probability.
    pub fn new(
        world: &World,
        counts: Counts,
        target: Target,
        params: &ExploreParams,
    ) -> Result<Exploration, LearnError> {
        if !(0.0..=1.0).contains(&params.epsilon) {
            return Err(LearnError::InvalidParameter {
                name: "epsilon",
                value: params.epsilon,
                expected: "a probability in [0, 1]",
            });
        }
        Ok(Exploration {
            target,
            epsilon: params.epsilon,
            max_steps: params.max_steps,
            sweeps_per_step: params.sweeps_per_step.max(1),
            rng: Xoshiro256PlusPlus::seed_from_u64(params.seed),
            features: FeatureModel::new(world),
            counts,
            p: None,
            episodes: 0,
        })
    }

    /// Runs `episodes` more episodes with `learner` (whose graph must be
    /// [`graph_of`] the simulator's world) in `sim`: each from the task's
    /// start, ε-greedy, one count per execution, a few sweeps after each.
    /// For a [`Target::Feature`], the robot looks around wherever it
    /// arrives and the learner's goals follow [`FeatureModel::resolve`].
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] if the learner's graph is not the
    /// simulator's world's; the learner's and the simulator's failures.
    pub fn run(
        &mut self,
        learner: &mut TaskLearner<'_>,
        sim: &mut Simulator<'_>,
        episodes: usize,
    ) -> Result<Episodes, LearnError> {
        self.run_observed(learner, sim, episodes, &mut |_| {})
    }

    /// [`Exploration::run`], calling `observe` with the learner after every
    /// execution (once its sweeps are done): the hook for measures taken
    /// execution by execution, such as cumulative regret. Observing does
    /// not change the exploration: `run_observed` with any observer does
    /// exactly what `run` does.
    ///
    /// # Errors
    /// As [`Exploration::run`].
    pub fn run_observed(
        &mut self,
        learner: &mut TaskLearner<'_>,
        sim: &mut Simulator<'_>,
        episodes: usize,
        observe: &mut dyn FnMut(&TaskLearner<'_>),
    ) -> Result<Episodes, LearnError> {
        let (world, graph) = (sim.world(), learner.graph());
        if graph.pair_count() != world.controller_count()
            || graph.states() != world.via_point_count()
            || self.counts.tries.len() != graph.pair_count()
        {
            return Err(LearnError::InvalidParameter {
                name: "graph",
                value: graph.pair_count() as f64,
                expected: "the learner's graph and the counts' must be graph_of(the simulator's world)",
            });
        }
        let mut done = Episodes {
            paths: Vec::with_capacity(episodes),
            executions_after: Vec::with_capacity(episodes),
        };
        for _ in 0..episodes {
            self.episode(learner, sim, observe)?;
            self.episodes += 1;
            done.paths
                .push(learner.greedy_path(learner.task().start).states);
            done.executions_after.push(self.counts.executions());
        }
        Ok(done)
    }

    /// One episode from the start: at most `max_steps` executions, ending
    /// early at a goal or a state without actions.
    fn episode(
        &mut self,
        learner: &mut TaskLearner<'_>,
        sim: &mut Simulator<'_>,
        observe: &mut dyn FnMut(&TaskLearner<'_>),
    ) -> Result<(), LearnError> {
        let graph = learner.graph();
        let mut p = match self.p.take() {
            Some(p) => p,
            None => self.counts.probabilities(graph),
        };
        let mut at = learner.task().start;
        self.look(learner, sim.world(), at)?;
        for _ in 0..self.max_steps {
            if learner.is_goal(at) || graph.n_actions(at) == 0 {
                break;
            }
            let k = self.choose(learner, at);
            let outcome = sim.execute(ViaPointId(at.0), ActionId(graph.target(k).0))?;
            self.counts.record(k, outcome.success);
            p.set(k.get(), self.counts.estimate(k))?;
            at = StateId(outcome.at.0);
            self.look(learner, sim.world(), at)?;
            for _ in 0..self.sweeps_per_step {
                learner.sweep(&p)?;
            }
            observe(learner);
        }
        self.p = Some(p);
        Ok(())
    }

    /// ε-greedy: a uniformly random applicable pair at `at` with
    /// probability ε, else the greedy one.
    fn choose(&mut self, learner: &TaskLearner<'_>, at: StateId) -> PairId {
        if self.rng.random_bool(self.epsilon) {
            PairId(self.rng.random_range(learner.graph().pairs(at)) as u32)
        } else {
            learner
                .greedy_pair(at)
                .expect("a non-goal state with actions")
        }
    }

    /// Looks around at `at`; a feature target's goals follow what is known.
    fn look(
        &mut self,
        learner: &mut TaskLearner<'_>,
        world: &World,
        at: StateId,
    ) -> Result<(), LearnError> {
        if let Target::Feature(f) = self.target {
            self.features.observe(world, ViaPointId(at.0));
            if let Some(goals) = self.features.resolve(world, f) {
                let goals: Vec<StateId> = goals.iter().map(|v| StateId(v.0)).collect();
                if goals != learner.task().goals {
                    learner.set_goals(&goals)?;
                }
            }
        }
        Ok(())
    }

    /// The executions recorded so far (including those the exploration
    /// started from).
    pub fn counts(&self) -> &Counts {
        &self.counts
    }

    /// The counts, the exploration ended.
    pub fn into_counts(self) -> Counts {
        self.counts
    }

    /// The estimate of `P` from the counts so far.
    pub fn probabilities(&self, graph: &Graph) -> Probabilities {
        match &self.p {
            Some(p) => p.clone(),
            None => self.counts.probabilities(graph),
        }
    }

    /// Sets ε for the episodes still to run (a decaying schedule calls
    /// this between runs).
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] if ε is not a probability; ε is
    /// then unchanged.
    pub fn set_epsilon(&mut self, epsilon: f64) -> Result<(), LearnError> {
        if !(0.0..=1.0).contains(&epsilon) {
            return Err(LearnError::InvalidParameter {
                name: "epsilon",
                value: epsilon,
                expected: "a probability in [0, 1]",
            });
        }
        self.epsilon = epsilon;
        Ok(())
    }

    /// ε now.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// Episodes run so far.
    pub fn episodes(&self) -> u64 {
        self.episodes
    }

    /// What the robot has seen of the features so far.
    pub fn features(&self) -> &FeatureModel {
        &self.features
    }
}

/// Learns `P` by executing controllers in `sim` while learning `Q` with
/// `learner` (whose graph must be [`graph_of`] the simulator's world):
/// `params.episodes` episodes of a new [`Exploration`] seeded by
/// `params.seed`, continuing from `counts` (updated in place). Each call
/// starts a new random stream and a new record of the features seen; to
/// continue one exploration, keep an [`Exploration`] and call
/// [`Exploration::run`] again.
///
/// `reference`, when given, is the path the greedy policy should settle on
/// (e.g. the optimal path under the true model); the report says after how
/// many executions it did.
///
/// # Errors
/// As [`Exploration::new`] and [`Exploration::run`].
pub fn explore(
    learner: &mut TaskLearner<'_>,
    sim: &mut Simulator<'_>,
    counts: &mut Counts,
    target: Target,
    params: &ExploreParams,
    reference: Option<&[StateId]>,
) -> Result<ExploreReport, LearnError> {
    let mut exploration = Exploration::new(sim.world(), counts.clone(), target, params)?;
    let episodes = exploration.run(learner, sim, params.episodes)?;
    *counts = exploration.into_counts();
    Ok(ExploreReport {
        executions: counts.executions(),
        executions_to_reference: reference.and_then(|r| episodes.executions_to(r)),
        paths: episodes.paths,
        resolved_goals: learner.task().goals.clone(),
    })
}
