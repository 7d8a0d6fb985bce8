//! "Advice speeds up learning", measured without a threshold.
//!
//! Each condition has a **reference route**: the greedy route it converges
//! to with P known (the optimum without advice or with advice along it; the
//! tuned route (b) for the tuning advice). Two measures, neither with a
//! threshold:
//!
//! - **cumulative regret**: the sum over executions (sweeps with P known) of
//!   `|V(reference) − V(greedy route after it)|`, both true values from the
//!   start, divided by `V(reference)`: the executions' worth of the
//!   reference's value lost while learning. Two-sided: a route worth more
//!   than the reference (route (a) under the tuning advice) is not the
//!   reference and costs regret too;
//! - **time to the reference route**: the first execution after which the
//!   greedy route *is* the reference route and stays it through the
//!   [`WINDOW`]-th episode after (see [`Trace::time_to`]); censored when it
//!   never does within the budget.
//!
//! The conditions share their seeds (common random numbers: the same
//! simulator and exploration seeds per seed index), so they are compared
//! as pairs: the Wilcoxon signed-rank test on per-seed regret, the exact
//! sign test on the pairs whose times are ordered, seeded bootstrap
//! intervals of the median regret difference and of the net fraction of
//! faster pairs. "Within x %" survives only as a sensitivity table.
//!
//! With P known the learner is deterministic: one trace per condition and
//! update mode, sweep by sweep.

use rayon::prelude::*;
use sculpt_advice::{Advice, Graph, RewardModel, StateId};
use sculpt_learn::{
    Counts, Exploration, ExploreParams, LearnParams, Probabilities, Target, Task, TaskLearner,
    Update,
};
use sculpt_topo::{ExecutionModel, Simulator, World};
use serde::Serialize;

use crate::ExperimentError;
use crate::claim::{Claim, ClaimId, Measure, Verdict};
use crate::stats::{
    CensoredSummary, Outcome, Quartiles, SignedRank, bootstrap_interval, bootstrap_intervals,
    format_p, quantile, sign_test, wilcoxon_signed_rank,
};
use crate::trace::{Criterion, Horizon, Trace};

/// Episodes the greedy route must stay the reference after the episode in
/// which it became it.
pub const WINDOW: usize = 10;

/// The "within x %" fractions of the sensitivity table.
pub const SENSITIVITY: [f64; 4] = [0.0025, 0.005, 0.01, 0.02];

/// Significance level of the tests (after Holm's correction for the
/// P-learnt family).
pub const ALPHA: f64 = 0.05;

/// The equivalence margin of "no effect": the paired median regret
/// difference's 90 % interval must lie within ± this fraction of the
/// baseline's median regret (two one-sided tests at 5 %).
pub const EQUIVALENCE_MARGIN: f64 = 0.1;

/// Bootstrap resamples per interval.
pub const RESAMPLES: usize = 2000;

/// A world, a task and how learning runs on it: what a study needs.
pub struct Setting<'w> {
    /// Shown in reports.
    pub name: String,
    /// The world (for the simulator).
    pub world: &'w World,
    /// Its state-action graph.
    pub graph: &'w Graph,
    /// The task.
    pub task: Task,
    /// Learning parameters.
    pub params: LearnParams,
    /// The true execution model (simulated when P is learnt).
    pub execution: ExecutionModel,
    /// The true success probabilities.
    pub p: Probabilities,
}

/// One condition: advice given before learning starts.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// `"no advice"`, `"advice along (a)"`, …
    pub label: String,
    /// The advice, given up front.
    pub advice: Vec<Advice>,
}

/// How ε changes over the episodes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Schedule {
    /// ε throughout.
    Fixed,
    /// `ε · h / (h + e)` in episode `e` (0-based): half of ε after `h`
    /// episodes, a tenth after `9h`.
    Decaying {
        /// `h`.
        half_life: f64,
    },
}

impl Schedule {
    /// ε in episode `episode` (0-based) from `epsilon`.
    pub fn epsilon(self, epsilon: f64, episode: usize) -> f64 {
        match self {
            Schedule::Fixed => epsilon,
            Schedule::Decaying { half_life } => epsilon * half_life / (half_life + episode as f64),
        }
    }

    /// In words.
    pub fn text(self) -> String {
        match self {
            Schedule::Fixed => "ε fixed".into(),
            Schedule::Decaying { half_life } => {
                format!("ε decaying (half after {half_life} episodes)")
            }
        }
    }
}

/// How a study's runs are budgeted.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Budget {
    /// Runs (seeds) per condition with P learnt.
    pub seeds: usize,
    /// Episodes per run.
    pub episodes: usize,
    /// ε of the ε-greedy exploration (at the start, for a decaying
    /// schedule).
    pub epsilon: f64,
    /// Executions per episode at most.
    pub max_steps: usize,
    /// How ε changes.
    pub schedule: Schedule,
}

impl Budget {
    /// 200 seeds of 150 episodes, ε = 0.2 fixed, at most 40 executions
    /// each.
    pub const DEFAULT: Budget = Budget {
        seeds: 200,
        episodes: 150,
        epsilon: 0.2,
        max_steps: 40,
        schedule: Schedule::Fixed,
    };

    /// `episodes` more episodes of `exploration`, ε per the schedule,
    /// calling `observe` after each execution.
    pub(crate) fn episodes(
        &self,
        exploration: &mut Exploration,
        learner: &mut TaskLearner<'_>,
        sim: &mut Simulator<'_>,
        episodes: std::ops::Range<usize>,
        observe: &mut dyn FnMut(&TaskLearner<'_>),
        mut after: impl FnMut(&TaskLearner<'_>, &Exploration),
    ) -> Result<(), ExperimentError> {
        for e in episodes {
            exploration.set_epsilon(self.schedule.epsilon(self.epsilon, e))?;
            exploration.run_observed(learner, sim, 1, observe)?;
            after(learner, exploration);
        }
        Ok(())
    }

    /// A new exploration of this budget for run `seed`: its own random
    /// stream, the counts it starts from.
    pub(crate) fn exploration(
        &self,
        world: &World,
        counts: Counts,
        seed: u64,
    ) -> Result<Exploration, ExperimentError> {
        let params = ExploreParams {
            epsilon: self.epsilon,
            episodes: 0,
            max_steps: self.max_steps,
            sweeps_per_step: 1,
            seed: seed.wrapping_mul(1_000_003) ^ 0xE5,
        };
        Ok(Exploration::new(world, counts, Target::States, &params)?)
    }
}

/// The robustness runs: fewer seeds, longer, both schedules.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Robustness {
    /// Seeds per condition.
    pub seeds: usize,
    /// Budgets (episodes) at which the verdicts are read; the runs last the
    /// longest.
    pub budgets: Vec<usize>,
    /// The schedules.
    pub schedules: Vec<Schedule>,
}

impl Robustness {
    /// 50 seeds; 150, 300 and 600 episodes; ε fixed and decaying (half
    /// after 50 episodes).
    pub fn paper() -> Robustness {
        Robustness {
            seeds: 50,
            budgets: vec![150, 300, 600],
            schedules: vec![Schedule::Fixed, Schedule::Decaying { half_life: 50.0 }],
        }
    }
}

/// One update mode's numbers with P known (sweeps from scratch, advice
/// before the first).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct KnownRun {
    /// The first sweep after which the greedy route is the reference route
    /// until the run converges (`None`: the converged route is another).
    pub sweeps_to_route: Option<usize>,
    /// Cumulative regret over the sweeps, in reference values.
    pub regret: f64,
    /// Sweeps until the tolerance is met.
    pub sweeps_to_tolerance: usize,
}

/// One seed's outcome, for a reader to redo the analysis.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SeedOutcome {
    /// The seed (the same index in every condition).
    pub seed: u64,
    /// Cumulative regret, in reference values.
    pub regret: f64,
    /// Time to the reference route (executions), or its censoring.
    pub time: Outcome,
    /// Index into the condition's `final_routes`.
    pub final_route: usize,
}

/// A route some runs ended on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FinalRoute {
    /// Via-points by name.
    pub route: Vec<String>,
    /// Its true value relative to the reference's, minus 1 (`-0.0109`:
    /// 1.09 % below).
    pub relative_value: f64,
    /// Runs that ended on it.
    pub runs: usize,
    /// Whether it is the reference route.
    pub is_reference: bool,
}

/// The settled fraction and median time under "within x %".
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SensitivityCell {
    /// `x` as a fraction.
    pub within: f64,
    /// Runs settled.
    pub settled: usize,
    /// Runs.
    pub n: usize,
    /// Kaplan–Meier median time (`None`: not reached).
    pub median: Option<f64>,
}

/// One condition's numbers.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConditionResult {
    /// The condition.
    pub label: String,
    /// The route the condition converges to with P known.
    pub reference_route: Vec<String>,
    /// Its true value.
    pub reference_value: f64,
    /// P known: synchronous, in place.
    pub known: [KnownRun; 2],
    /// P learnt: cumulative regret per seed, median and quartiles.
    pub regret: Quartiles,
    /// P learnt: time to the reference route (censored).
    pub time: CensoredSummary,
    /// The routes the runs ended on, most frequent first.
    pub final_routes: Vec<FinalRoute>,
    /// "Within x %" instead of the route, at [`SENSITIVITY`].
    pub sensitivity: Vec<SensitivityCell>,
    /// Per seed.
    pub seeds: Vec<SeedOutcome>,
}

/// The paired comparison of per-seed regret.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairedRegret {
    /// Pairs.
    pub n: usize,
    /// Pairs where the other condition's regret is lower, higher, equal.
    pub lower: usize,
    /// See `lower`.
    pub higher: usize,
    /// See `lower`.
    pub equal: usize,
    /// Median of `other − baseline` (in reference values).
    pub median_difference: f64,
    /// Its 95 % bootstrap interval.
    pub ci95: (f64, f64),
    /// Its 90 % bootstrap interval (the equivalence test's).
    pub ci90: (f64, f64),
    /// The equivalence margin: [`EQUIVALENCE_MARGIN`] × the baseline's
    /// median regret.
    pub margin: f64,
    /// The signed-rank test.
    pub wilcoxon: SignedRank,
    /// Holm-adjusted p within the run's family of P-learnt tests (`None`
    /// until adjusted, or outside the family).
    pub p_holm: Option<f64>,
}

/// The paired comparison of times to the reference route.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairedTime {
    /// Pairs where the other condition reached its reference first.
    pub faster: usize,
    /// … later.
    pub slower: usize,
    /// … at the same execution.
    pub same: usize,
    /// … in an unknown order (both censored, or one censored before the
    /// other settled).
    pub undetermined: usize,
    /// `(faster − slower) / pairs`.
    pub net: f64,
    /// Its 95 % bootstrap interval.
    pub ci95: (f64, f64),
    /// Exact sign test on `faster` against `slower`.
    pub sign_p: f64,
}

/// A comparison of two conditions' P-learnt runs, pair by pair.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// The baseline ("no advice").
    pub baseline: String,
    /// The other condition.
    pub other: String,
    /// Regret, pair by pair.
    pub regret: PairedRegret,
    /// Time, pair by pair.
    pub time: PairedTime,
    /// The claim under test: the other condition *lowers* regret (a
    /// speed-up), or raises it (`false`: tuning costs time).
    pub claims_lower: bool,
    /// Whether the baseline is at the floor: its median time is the
    /// earliest execution at which any learner's route can be its
    /// reference. Only a speed-up is then untestable.
    pub floor: bool,
}

/// A comparison's verdict at one budget and schedule.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobustnessRow {
    /// The other condition.
    pub other: String,
    /// The schedule.
    pub schedule: Schedule,
    /// Episodes.
    pub episodes: usize,
    /// Seeds.
    pub seeds: usize,
    /// Median paired regret difference and its 95 % interval.
    pub median_difference: f64,
    /// See `median_difference`.
    pub ci95: (f64, f64),
    /// Unadjusted signed-rank p.
    pub p: f64,
    /// The verdict these numbers give.
    pub verdict: Verdict,
}

/// One world's study.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Study {
    /// The world's name.
    pub world: String,
    /// Via-points and state-action pairs.
    pub size: (usize, usize),
    /// The budget.
    pub budget: Budget,
    /// [`WINDOW`].
    pub window: usize,
    /// The floor with P known: the earliest sweep after which any
    /// learner's route can be the baseline's reference, synchronous and in
    /// place.
    pub floor_sweeps: [usize; 2],
    /// The floor with P learnt: the same in executions (one synchronous
    /// sweep after each).
    pub floor_executions: usize,
    /// Per condition.
    pub conditions: Vec<ConditionResult>,
    /// Each condition against the first.
    pub comparisons: Vec<Comparison>,
    /// The verdicts at other budgets and schedules.
    pub robustness: Vec<RobustnessRow>,
}

impl Setting<'_> {
    fn learner(&self, update: Update) -> Result<TaskLearner<'_>, ExperimentError> {
        let params = LearnParams {
            update,
            ..self.params
        };
        Ok(TaskLearner::new(
            self.graph,
            self.task.clone(),
            params,
            RewardModel::Paper,
        )?)
    }

    fn value_of(&self, path: &sculpt_learn::GreedyPath) -> f64 {
        sculpt_learn::route_value(
            self.graph,
            &self.task,
            &self.p,
            self.params.gamma,
            &path.states,
            path.end,
        )
    }

    /// The route and value the condition converges to with P known.
    fn reference(&self, c: &Condition) -> Result<(Vec<StateId>, f64), ExperimentError> {
        let mut l = self.learner(Update::Synchronous)?;
        for a in &c.advice {
            l.advise(a, &self.p)?;
        }
        l.run(&self.p)?;
        let path = l.greedy_path(self.task.start);
        let value = self.value_of(&path);
        Ok((path.states, value))
    }

    /// The floor of the time to `route` in `update` mode with `p`: the
    /// earliest sweep after which *any* learner's greedy route can be
    /// `route`, advice or not. A pair's `Q` first turns positive at the same
    /// sweep for every learner (a user reward is 0 while its pair's `Q` is
    /// 0: the upper bound is then ≤ 0, and f₂ is clamped at 0), and until
    /// then the greedy choice at its state can only be that state's
    /// lowest-index action (ties). So step `i` of the route can hold from
    /// sweep 1 if it is the lowest-index action, else only from the sweep at
    /// which its `Q` turns positive; the floor is the latest of these. With
    /// P learnt (one synchronous sweep per execution, every `P̂ > 0`) the
    /// sweeps are executions.
    fn floor(
        &self,
        update: Update,
        p: &Probabilities,
        route: &[StateId],
    ) -> Result<usize, ExperimentError> {
        let graph = self.graph;
        let steps: Vec<(sculpt_advice::PairId, bool)> = route
            .windows(2)
            .map(|w| {
                let k = graph.pair(w[0], w[1]).expect("route steps are pairs");
                (k, graph.pairs(w[0]).next() == Some(k.get()))
            })
            .collect();
        let mut first: Vec<Option<usize>> = vec![None; steps.len()];
        let mut l = self.learner(update)?;
        while first.iter().any(Option::is_none) {
            let s = l.sweep(p)?;
            for (f, &(k, _)) in first.iter_mut().zip(&steps) {
                if f.is_none() && l.q(k) > 0.0 {
                    *f = Some(s.sweep);
                }
            }
            if s.sweep >= self.params.max_sweeps {
                break;
            }
        }
        Ok(steps
            .iter()
            .zip(&first)
            .map(|(&(_, lowest), f)| if lowest { 1 } else { f.unwrap_or(usize::MAX) })
            .max()
            .unwrap_or(0))
    }

    /// P known, from scratch with the advice before the first sweep.
    fn known(
        &self,
        c: &Condition,
        update: Update,
        reference: (&[StateId], f64),
    ) -> Result<KnownRun, ExperimentError> {
        let mut l = self.learner(update)?;
        for a in &c.advice {
            l.advise(a, &self.p)?;
        }
        let (mut regret, mut last_other) = (0.0, 0);
        loop {
            let s = l.sweep(&self.p)?;
            let path = l.greedy_path(self.task.start);
            regret += (reference.1 - self.value_of(&path)).abs();
            let on_reference = path.states == reference.0;
            if !on_reference {
                last_other = s.sweep;
            }
            let tol = self.params.tolerance;
            if (s.max_dq < tol && s.max_drv < tol) || s.sweep >= self.params.max_sweeps {
                return Ok(KnownRun {
                    sweeps_to_route: on_reference.then_some(last_other + 1),
                    regret: regret / reference.1,
                    sweeps_to_tolerance: s.sweep,
                });
            }
        }
    }

    /// One P-learnt run of `budget`, traced execution by execution.
    fn learnt_run(
        &self,
        c: &Condition,
        budget: &Budget,
        seed: u64,
    ) -> Result<Trace, ExperimentError> {
        let mut l = self.learner(Update::Synchronous)?;
        let counts = Counts::new(self.graph, 1.0, 1.0)?;
        let prior = counts.probabilities(self.graph);
        for a in &c.advice {
            l.advise(a, &prior)?;
        }
        let mut sim = Simulator::new(
            self.world,
            self.execution.clone(),
            seed.wrapping_mul(0x9E37_79B9) ^ 0x5EED,
        )?;
        let mut exploration = budget.exploration(self.world, counts, seed)?;
        let mut trace = Trace::default();
        let mut at = 0u64;
        let mut ends = Vec::with_capacity(budget.episodes);
        budget.episodes(
            &mut exploration,
            &mut l,
            &mut sim,
            0..budget.episodes,
            &mut |l| {
                at += 1;
                let path = l.greedy_path(self.task.start);
                trace.observe(at, &path.states, || self.value_of(&path));
            },
            |_, x| ends.push(x.counts().executions()),
        )?;
        trace.episode_ends = ends;
        Ok(trace)
    }

    fn names(&self, route: &[StateId]) -> Vec<String> {
        route
            .iter()
            .map(|&s| self.world.via_points()[s.get()].name.clone())
            .collect()
    }
}

/// A condition's reference: the greedy route from the start it converges
/// to with P known, and that route's true value.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// The route, start first.
    pub route: Vec<StateId>,
    /// Its true value from the start.
    pub value: f64,
}

/// One P-learnt run's learning-speed measures, as [`study`] computes them
/// for each seed.
#[derive(Clone, Debug, PartialEq)]
pub struct SeedMeasure {
    /// Cumulative regret over the budget's episodes, in units of the
    /// reference's value.
    pub regret: f64,
    /// Time to the reference route (executions; censored when it never
    /// settled on it within the budget less the [`WINDOW`]).
    pub time: Outcome,
    /// The greedy route at the end of the budget.
    pub final_route: Vec<StateId>,
    /// That route's true value.
    pub final_value: f64,
}

/// The per-seed pieces of [`study`], for runs that are scheduled one by one
/// (a sweep): the same computations, so a sweep of seeds `0..n` reproduces
/// a study of `n` seeds exactly.
impl Setting<'_> {
    /// The reference of the condition with `advice` given before learning.
    ///
    /// # Errors
    /// The learner's refusal of the advice, or of the parameters.
    pub fn reference_of(&self, advice: &[Advice]) -> Result<Reference, ExperimentError> {
        let (route, value) = self.reference(&Self::condition(advice))?;
        Ok(Reference { route, value })
    }

    /// The floor of the time to `route` with P learnt: the earliest
    /// execution after which any learner's greedy route can be `route`
    /// ([`Study::floor_executions`] for the baseline's reference).
    ///
    /// # Errors
    /// As [`Setting::reference_of`].
    pub fn learnt_floor(&self, route: &[StateId]) -> Result<usize, ExperimentError> {
        let prior = Counts::new(self.graph, 1.0, 1.0)?.probabilities(self.graph);
        self.floor(Update::Synchronous, &prior, route)
    }

    /// The P-learnt run `seed` of the condition with `advice`, measured
    /// against its `reference` over `budget`'s episodes (its `seeds` are
    /// ignored).
    ///
    /// # Errors
    /// A budget with no more episodes than the [`WINDOW`] or ε outside
    /// [0, 1]; the learner's or simulator's errors.
    pub fn measure(
        &self,
        advice: &[Advice],
        reference: &Reference,
        budget: &Budget,
        seed: u64,
    ) -> Result<SeedMeasure, ExperimentError> {
        check_budget(&Budget {
            seeds: 1,
            ..*budget
        })?;
        let trace = self.learnt_run(&Self::condition(advice), budget, seed)?;
        let horizon = Horizon {
            episodes: budget.episodes,
            window: WINDOW,
        };
        let last = trace
            .final_route(budget.episodes)
            .expect("an episode has at least one execution");
        Ok(SeedMeasure {
            regret: trace.regret(reference.value, budget.episodes) / reference.value,
            time: trace.time_to(Criterion::Route(&reference.route), horizon),
            final_route: last.route.clone(),
            final_value: last.value,
        })
    }

    fn condition(advice: &[Advice]) -> Condition {
        Condition {
            label: String::new(),
            advice: advice.to_vec(),
        }
    }
}

/// A condition's P-learnt runs with its reference.
struct Runs {
    route: Vec<StateId>,
    value: f64,
    traces: Vec<Trace>,
}

impl Runs {
    fn regret(&self, episodes: usize) -> Vec<f64> {
        self.traces
            .iter()
            .map(|t| t.regret(self.value, episodes) / self.value)
            .collect()
    }

    fn times(&self, criterion: Criterion<'_>, h: Horizon) -> Vec<Outcome> {
        self.traces
            .iter()
            .map(|t| t.time_to(criterion, h))
            .collect()
    }

    fn route_times(&self, h: Horizon) -> Vec<Outcome> {
        self.times(Criterion::Route(&self.route), h)
    }
}

fn check_budget(budget: &Budget) -> Result<(), ExperimentError> {
    if budget.seeds == 0 || budget.episodes <= WINDOW {
        return Err(ExperimentError::InvalidParameter {
            name: "budget",
            expected: "at least one seed and more episodes than the window (10)",
        });
    }
    if !(0.0..=1.0).contains(&budget.epsilon) {
        return Err(ExperimentError::InvalidParameter {
            name: "epsilon",
            expected: "a probability in [0, 1]",
        });
    }
    Ok(())
}

fn learnt_runs(
    setting: &Setting<'_>,
    c: &Condition,
    budget: &Budget,
    progress: &(dyn Fn() + Sync),
) -> Result<Runs, ExperimentError> {
    let (route, value) = setting.reference(c)?;
    let traces = (0..budget.seeds as u64)
        .into_par_iter()
        .map(|seed| {
            let t = setting.learnt_run(c, budget, seed);
            progress();
            t
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Runs {
        route,
        value,
        traces,
    })
}

/// Runs the study of `conditions` on `setting` (the first is the baseline)
/// with `budget`, and the robustness runs if given; `progress` is called
/// after every finished run with `(runs done, runs in all)`.
pub fn study(
    setting: &Setting<'_>,
    conditions: &[Condition],
    budget: &Budget,
    robustness: Option<&Robustness>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Study, ExperimentError> {
    check_budget(budget)?;
    let robust_budget = robustness.map(|r| Budget {
        seeds: r.seeds,
        episodes: r.budgets.iter().copied().max().unwrap_or(budget.episodes),
        ..*budget
    });
    if let Some(b) = &robust_budget {
        check_budget(b)?;
    }
    let total =
        conditions.len() * (budget.seeds + robustness.map_or(0, |r| r.seeds * r.schedules.len()));
    let done = std::sync::atomic::AtomicUsize::new(0);
    let tick = || {
        progress(
            done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
            total,
        )
    };
    let horizon = Horizon {
        episodes: budget.episodes,
        window: WINDOW,
    };
    let mut results = Vec::new();
    let mut all_runs = Vec::new();
    for c in conditions {
        let runs = learnt_runs(setting, c, budget, &tick)?;
        let reference = (runs.route.as_slice(), runs.value);
        let known = [
            setting.known(c, Update::Synchronous, reference)?,
            setting.known(c, Update::InPlace, reference)?,
        ];
        results.push(condition_result(setting, c, &runs, known, horizon));
        all_runs.push(runs);
    }
    // The floors of the baseline's reference route (the first condition's).
    let prior = Counts::new(setting.graph, 1.0, 1.0)?.probabilities(setting.graph);
    let baseline_route = &all_runs[0].route;
    let floor_executions = setting.floor(Update::Synchronous, &prior, baseline_route)?;
    let floor_sweeps = [
        setting.floor(Update::Synchronous, &setting.p, baseline_route)?,
        setting.floor(Update::InPlace, &setting.p, baseline_route)?,
    ];
    let comparisons = (1..conditions.len())
        .map(|i| {
            compare(
                &results[0].label,
                &results[i].label,
                results[i].label != TUNING,
                [&all_runs[0], &all_runs[i]],
                horizon,
                floor_executions,
                i as u64,
            )
        })
        .collect();
    let robustness = match (robustness, robust_budget) {
        (Some(r), Some(b)) => robustness_rows(setting, conditions, r, b, floor_executions, &tick)?,
        _ => Vec::new(),
    };
    Ok(Study {
        world: setting.name.clone(),
        size: (setting.graph.states(), setting.graph.pair_count()),
        budget: *budget,
        window: WINDOW,
        floor_sweeps,
        floor_executions,
        conditions: results,
        comparisons,
        robustness,
    })
}

/// The robustness runs: each schedule's runs of the longest budget, read
/// at every budget.
fn robustness_rows(
    setting: &Setting<'_>,
    conditions: &[Condition],
    r: &Robustness,
    rb: Budget,
    floor_executions: usize,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<RobustnessRow>, ExperimentError> {
    let mut rows = Vec::new();
    for &schedule in &r.schedules {
        let b = Budget { schedule, ..rb };
        let runs = conditions
            .iter()
            .map(|c| learnt_runs(setting, c, &b, tick))
            .collect::<Result<Vec<_>, _>>()?;
        for &episodes in &r.budgets {
            let h = Horizon {
                episodes,
                window: WINDOW,
            };
            for (i, c) in conditions.iter().enumerate().skip(1) {
                let cmp = compare(
                    &conditions[0].label,
                    &c.label,
                    c.label != TUNING,
                    [&runs[0], &runs[i]],
                    h,
                    floor_executions,
                    i as u64,
                );
                rows.push(RobustnessRow {
                    other: c.label.clone(),
                    schedule,
                    episodes,
                    seeds: r.seeds,
                    median_difference: cmp.regret.median_difference,
                    ci95: cmp.regret.ci95,
                    p: cmp.regret.wilcoxon.p,
                    verdict: cmp.verdict(),
                });
            }
        }
    }
    Ok(rows)
}

/// The routes the runs ended on, most frequent first (ties by route),
/// with each new rank by first-seen index and each run's first-seen index.
fn final_routes(
    setting: &Setting<'_>,
    runs: &Runs,
    h: Horizon,
) -> (Vec<FinalRoute>, Vec<usize>, Vec<usize>) {
    let mut finals: Vec<(Vec<StateId>, f64, usize)> = Vec::new();
    let mut index = Vec::with_capacity(runs.traces.len());
    for t in &runs.traces {
        let f = t.final_route(h.episodes).expect("at least one execution");
        let i = match finals.iter().position(|x| x.0 == f.route) {
            Some(i) => i,
            None => {
                finals.push((f.route.clone(), f.value, 0));
                finals.len() - 1
            }
        };
        finals[i].2 += 1;
        index.push(i);
    }
    let mut order: Vec<usize> = (0..finals.len()).collect();
    order.sort_by(|&a, &b| {
        finals[b]
            .2
            .cmp(&finals[a].2)
            .then(finals[a].0.cmp(&finals[b].0))
    });
    let rank: Vec<usize> = {
        let mut r = vec![0; finals.len()];
        for (new, &old) in order.iter().enumerate() {
            r[old] = new;
        }
        r
    };
    let final_routes = order
        .iter()
        .map(|&i| FinalRoute {
            route: setting.names(&finals[i].0),
            relative_value: finals[i].1 / runs.value - 1.0,
            runs: finals[i].2,
            is_reference: finals[i].0 == runs.route,
        })
        .collect();
    (final_routes, rank, index)
}

fn condition_result(
    setting: &Setting<'_>,
    c: &Condition,
    runs: &Runs,
    known: [KnownRun; 2],
    h: Horizon,
) -> ConditionResult {
    let regret = runs.regret(h.episodes);
    let times = runs.route_times(h);
    let (final_routes, rank, index) = final_routes(setting, runs, h);
    let sensitivity = SENSITIVITY
        .iter()
        .map(|&within| {
            let s = CensoredSummary::new(&runs.times(
                Criterion::Within {
                    reference: runs.value,
                    within,
                },
                h,
            ));
            SensitivityCell {
                within,
                settled: s.settled,
                n: s.n,
                median: s.median,
            }
        })
        .collect();
    ConditionResult {
        label: c.label.clone(),
        reference_route: setting.names(&runs.route),
        reference_value: runs.value,
        known,
        regret: Quartiles::of(&regret).expect("at least one seed"),
        time: CensoredSummary::new(&times),
        final_routes,
        sensitivity,
        seeds: (0..runs.traces.len())
            .map(|i| SeedOutcome {
                seed: i as u64,
                regret: regret[i],
                time: times[i],
                final_route: rank[index[i]],
            })
            .collect(),
    }
}

/// Which of a pair reached its reference first: `Some(Less)` when `other`
/// did, `None` when the order is unknown.
fn order(baseline: Outcome, other: Outcome) -> Option<std::cmp::Ordering> {
    match (baseline.settled, other.settled) {
        (true, true) => Some(other.time.total_cmp(&baseline.time)),
        // A censored run's time, if any, is later than its censoring.
        (false, true) => (other.time <= baseline.time).then_some(std::cmp::Ordering::Less),
        (true, false) => (baseline.time <= other.time).then_some(std::cmp::Ordering::Greater),
        (false, false) => None,
    }
}

fn median_of(idx: &[usize], d: &[f64]) -> f64 {
    let mut v: Vec<f64> = idx.iter().map(|&i| d[i]).collect();
    if v.is_empty() {
        return 0.0;
    }
    crate::stats::quantile_in_place(&mut v, 0.5)
}

fn compare(
    baseline: &str,
    other: &str,
    claims_lower: bool,
    runs: [&Runs; 2],
    h: Horizon,
    floor_executions: usize,
    salt: u64,
) -> Comparison {
    let (ra, rb) = (runs[0].regret(h.episodes), runs[1].regret(h.episodes));
    let (ta, tb) = (runs[0].route_times(h), runs[1].route_times(h));
    compare_paired(
        [baseline, other],
        claims_lower,
        [(&ra, &ta), (&rb, &tb)],
        floor_executions,
        salt.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ h.episodes as u64,
    )
}

/// The paired comparison of two conditions' runs of the same seeds, in the
/// same order: `runs[0]` the baseline's (regret, time) per seed, `runs[1]`
/// the other's. Exactly what [`study`] reports for each condition against
/// the first: the signed-rank test and seeded bootstrap intervals of the
/// median regret difference (other − baseline), the sign test on the
/// ordered times, and the floor (`floor_executions`, see
/// [`Setting::learnt_floor`]). `salt` seeds the bootstrap; [`study`] uses
/// the condition's index times 0x9E37_79B9_7F4A_7C15, XOR the budget's
/// episodes.
///
/// # Panics
/// If the two conditions have different numbers of runs, or none.
pub fn compare_paired(
    labels: [&str; 2],
    claims_lower: bool,
    runs: [(&[f64], &[Outcome]); 2],
    floor_executions: usize,
    salt: u64,
) -> Comparison {
    let [(ra, ta), (rb, tb)] = runs;
    assert!(
        !ra.is_empty() && ra.len() == rb.len() && ta.len() == ra.len() && tb.len() == ra.len(),
        "paired runs: {} and {} regrets, {} and {} times",
        ra.len(),
        rb.len(),
        ta.len(),
        tb.len()
    );
    let [baseline, other] = labels;
    let d: Vec<f64> = rb.iter().zip(ra).map(|(b, a)| b - a).collect();
    let n = d.len();
    let seed = 0xB007_5EED ^ salt;
    let stat = |idx: &[usize]| median_of(idx, &d);
    let cis = bootstrap_intervals(n, &stat, &[0.95, 0.90], RESAMPLES, seed)
        .unwrap_or_else(|| vec![(0.0, 0.0); 2]);
    let base_median = quantile(ra, 0.5).unwrap_or(0.0);
    let regret = PairedRegret {
        n,
        lower: d.iter().filter(|&&x| x < 0.0).count(),
        higher: d.iter().filter(|&&x| x > 0.0).count(),
        equal: d.iter().filter(|&&x| x == 0.0).count(),
        median_difference: quantile(&d, 0.5).unwrap_or(0.0),
        ci95: cis[0],
        ci90: cis[1],
        margin: EQUIVALENCE_MARGIN * base_median,
        wilcoxon: wilcoxon_signed_rank(&d),
        p_holm: None,
    };
    let orders: Vec<Option<std::cmp::Ordering>> =
        ta.iter().zip(tb).map(|(&a, &b)| order(a, b)).collect();
    let count = |o| orders.iter().filter(|&&x| x == Some(o)).count();
    let (faster, slower, same) = (
        count(std::cmp::Ordering::Less),
        count(std::cmp::Ordering::Greater),
        count(std::cmp::Ordering::Equal),
    );
    let score: Vec<f64> = orders
        .iter()
        .map(|o| match o {
            Some(std::cmp::Ordering::Less) => 1.0,
            Some(std::cmp::Ordering::Greater) => -1.0,
            _ => 0.0,
        })
        .collect();
    let net_of = |idx: &[usize]| idx.iter().map(|&i| score[i]).sum::<f64>() / idx.len() as f64;
    let time = PairedTime {
        faster,
        slower,
        same,
        undetermined: n - faster - slower - same,
        net: (faster as f64 - slower as f64) / n as f64,
        ci95: bootstrap_interval(n, &net_of, 0.95, RESAMPLES, seed ^ 0x71).unwrap_or((0.0, 0.0)),
        sign_p: sign_test(faster, slower),
    };
    let base_time = CensoredSummary::new(ta);
    Comparison {
        baseline: baseline.into(),
        other: other.into(),
        regret,
        time,
        claims_lower,
        floor: base_time
            .median
            .is_some_and(|m| m <= floor_executions as f64),
    }
}

impl Comparison {
    /// The p that decides: Holm-adjusted where adjusted.
    pub fn p(&self) -> f64 {
        self.regret.p_holm.unwrap_or(self.regret.wilcoxon.p)
    }

    /// Whether the 90 % interval of the median difference lies within the
    /// margin (two one-sided tests at 5 %).
    pub fn equivalent(&self) -> bool {
        let (lo, hi) = self.regret.ci90;
        self.regret.margin > 0.0 && -self.regret.margin < lo && hi < self.regret.margin
    }

    /// Whether the test belongs to the run's Holm family: a speed-up whose
    /// baseline is at the floor is not tested.
    pub fn tested(&self) -> bool {
        !(self.floor && self.claims_lower)
    }

    /// The verdict on the claim under test ([`Comparison::claims_lower`]):
    /// not testable for a speed-up at the floor; yes when the signed-rank
    /// test rejects in the claimed direction and the difference is not
    /// within the equivalence margin; no when it rejects in the other, or
    /// the difference is equivalent to 0 (significant or not: a difference
    /// inside the margin is negligible); else inconclusive.
    pub fn verdict(&self) -> Verdict {
        if !self.tested() {
            return Verdict::NotTestable;
        }
        let significant = self.p() < ALPHA && self.regret.wilcoxon.z != 0.0;
        let went_lower = self.regret.wilcoxon.z < 0.0;
        let equivalent = self.equivalent();
        if significant && went_lower == self.claims_lower && !equivalent {
            Verdict::Yes
        } else if significant || equivalent {
            Verdict::No
        } else {
            Verdict::Inconclusive
        }
    }
}

/// Advice along a route: each of its pairs recommended once.
pub fn along(route: &[StateId]) -> Vec<Advice> {
    route
        .windows(2)
        .map(|w| Advice::Pair {
            state: w[0],
            target: w[1],
        })
        .collect()
}

/// The label of the condition without advice.
pub const NO_ADVICE: &str = "no advice";
/// The label of the condition with advice along the best route (a).
pub const ALONG_A: &str = "advice along (a)";
/// The label of the condition with advice 1 (tuning).
pub const TUNING: &str = "advice 1 (tuning)";

fn show(v: Option<f64>) -> String {
    v.map_or_else(|| "not reached".into(), |x| format!("{x:.0}"))
}

impl ConditionResult {
    /// `median [q1–q3]`, settled k of n (CI), of the time to the
    /// reference route.
    pub fn time_text(&self) -> String {
        let e = &self.time;
        format!(
            "median {} [IQR {}–{}], reached {}/{} ({:.0}–{:.0} %)",
            show(e.median),
            show(e.q1),
            show(e.q3),
            e.settled,
            e.n,
            100.0 * e.settled_ci.0,
            100.0 * e.settled_ci.1
        )
    }

    /// `median [q1–q3]` of the regret.
    pub fn regret_text(&self) -> String {
        format!(
            "{:.2} [{:.2}–{:.2}]",
            self.regret.median, self.regret.q1, self.regret.q3
        )
    }
}

impl Study {
    /// A condition by label.
    pub fn condition(&self, label: &str) -> Option<&ConditionResult> {
        self.conditions.iter().find(|c| c.label == label)
    }

    /// The comparison of condition `label` with the first.
    pub fn comparison(&self, label: &str) -> Option<&Comparison> {
        self.comparisons.iter().find(|c| c.other == label)
    }

    /// The robustness verdicts of condition `label`, and whether they all
    /// agree with `verdict`.
    fn robust_text(&self, label: &str, verdict: Verdict) -> Option<String> {
        let rows: Vec<&RobustnessRow> = self
            .robustness
            .iter()
            .filter(|r| r.other == label)
            .collect();
        if rows.is_empty() {
            return None;
        }
        let flips: Vec<String> = rows
            .iter()
            .filter(|r| r.verdict != verdict)
            .map(|r| {
                format!(
                    "{} at {} episodes, {}",
                    r.verdict.word(),
                    r.episodes,
                    r.schedule.text()
                )
            })
            .collect();
        Some(if flips.is_empty() {
            format!(
                "the same verdict at every budget ({}) and schedule ({} seeds)",
                rows.iter()
                    .map(|r| r.episodes.to_string())
                    .collect::<std::collections::BTreeSet<_>>()
                    .into_iter()
                    .collect::<Vec<_>>()
                    .join(", "),
                rows[0].seeds
            )
        } else {
            format!(
                "the verdict flips: {} ({} seeds)",
                flips.join("; "),
                rows[0].seeds
            )
        })
    }

    /// The speed-up claims (advice along (a) against none) and, where the
    /// study has it, the tuning claim (advice 1 against none).
    pub fn claims(&self) -> Vec<Claim> {
        let mut out = Vec::new();
        let Some(none) = self.condition(NO_ADVICE) else {
            return out;
        };
        for (label, id, lower) in [
            (ALONG_A, ClaimId::SpeedupSweeps, true),
            (TUNING, ClaimId::TuningCostsTime, false),
        ] {
            let (Some(other), Some(cmp)) = (self.condition(label), self.comparison(label)) else {
                continue;
            };
            for (mode, m) in [("synchronous", 0), ("in place", 1)] {
                out.push(self.known_claim(id, lower, none, other, mode, m));
            }
            let verdict = cmp.verdict();
            let r = &cmp.regret;
            let robust = self
                .robust_text(label, verdict)
                .map_or_else(String::new, |t| format!("; robustness: {t}"));
            out.push(Claim {
                id: if lower { ClaimId::SpeedupExecutions } else { id },
                scope: format!("{}, P learnt", self.world),
                verdict,
                evidence: format!(
                    "cumulative regret over {} episodes, {} paired seeds (in reference values): no advice {}, {label} {}; paired median difference {:+.2} (95 % CI {:+.2} to {:+.2}), lower in {} and higher in {} pairs; Wilcoxon {}{}{}. Time to the reference route: no advice {}; {label} {}; {} pairs faster, {} slower, {} unordered (sign test {}){}{}",
                    self.budget.episodes,
                    r.n,
                    none.regret_text(),
                    other.regret_text(),
                    r.median_difference,
                    r.ci95.0,
                    r.ci95.1,
                    r.lower,
                    r.higher,
                    format_p(r.wilcoxon.p),
                    r.p_holm.map_or_else(String::new, |p| format!(", Holm-adjusted {}", format_p(p))),
                    if cmp.equivalent() {
                        format!(", within the equivalence margin of {:.2} either way (a negligible difference)", r.margin)
                    } else {
                        String::new()
                    },
                    none.time_text(),
                    other.time_text(),
                    cmp.time.faster,
                    cmp.time.slower,
                    cmp.time.undetermined,
                    format_p(cmp.time.sign_p),
                    if !cmp.tested() {
                        format!("; not testable: without advice the median run is on its reference at execution {}, the earliest any learner can be", self.floor_executions)
                    } else {
                        String::new()
                    },
                    robust
                ),
                measures: vec![
                    Measure::new("median regret, no advice", none.regret.median),
                    Measure::new("median regret, with advice", other.regret.median),
                    Measure::new("median paired regret difference", r.median_difference),
                    Measure::new("difference, 95 % CI low", r.ci95.0),
                    Measure::new("difference, 95 % CI high", r.ci95.1),
                    Measure::new("Wilcoxon p", r.wilcoxon.p),
                    Measure::maybe("Holm-adjusted p", r.p_holm),
                    Measure::maybe("median time, no advice", none.time.median),
                    Measure::maybe("median time, with advice", other.time.median),
                    Measure::new("net fraction of pairs faster", cmp.time.net),
                    Measure::new("sign test p", cmp.time.sign_p),
                ],
            });
        }
        out
    }

    fn known_claim(
        &self,
        id: ClaimId,
        lower: bool,
        none: &ConditionResult,
        other: &ConditionResult,
        mode: &str,
        m: usize,
    ) -> Claim {
        let (a, b) = (none.known[m], other.known[m]);
        let floor = lower && a.sweeps_to_route.is_some_and(|s| s <= self.floor_sweeps[m]);
        let scale = a.regret.abs().max(b.regret.abs()).max(1e-300);
        let differs = (b.regret - a.regret).abs() > 1e-9 * scale;
        let verdict = if floor {
            Verdict::NotTestable
        } else if differs && (b.regret < a.regret) == lower {
            Verdict::Yes
        } else {
            Verdict::No
        };
        let sweeps = |s: Option<usize>| s.map_or_else(|| "never".into(), |s| s.to_string());
        Claim {
            id,
            scope: format!("{}, P known, {mode}", self.world),
            verdict,
            evidence: format!(
                "sweeps to the reference route: {} without advice, {} with {}; regret over the sweeps {:.3} and {:.3} reference values (to the tolerance: {} and {} sweeps){}",
                sweeps(a.sweeps_to_route),
                sweeps(b.sweeps_to_route),
                other.label,
                a.regret,
                b.regret,
                a.sweeps_to_tolerance,
                b.sweeps_to_tolerance,
                if floor {
                    format!(
                        "; not testable: no learner's route can be the reference before sweep {}, so no advice can be faster",
                        self.floor_sweeps[m]
                    )
                } else {
                    String::new()
                }
            ),
            measures: vec![
                Measure::maybe(
                    "sweeps to the route, no advice",
                    a.sweeps_to_route.map(|s| s as f64),
                ),
                Measure::maybe(
                    "sweeps to the route, with advice",
                    b.sweeps_to_route.map(|s| s as f64),
                ),
                Measure::new("regret, no advice", a.regret),
                Measure::new("regret, with advice", b.regret),
                Measure::new("floor", self.floor_sweeps[m] as f64),
            ],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_order_of_a_pair_respects_censoring() {
        use std::cmp::Ordering::*;
        let (s, c) = (Outcome::settled, Outcome::censored);
        assert_eq!(order(s(10.0), s(5.0)), Some(Less));
        assert_eq!(order(s(5.0), s(10.0)), Some(Greater));
        assert_eq!(order(s(5.0), s(5.0)), Some(Equal));
        // The baseline never settled by 8: the other, at 5, was first …
        assert_eq!(order(c(8.0), s(5.0)), Some(Less));
        assert_eq!(order(c(8.0), s(8.0)), Some(Less));
        // … but at 9 the order is unknown.
        assert_eq!(order(c(8.0), s(9.0)), None);
        assert_eq!(order(s(3.0), c(8.0)), Some(Greater));
        assert_eq!(order(s(9.0), c(8.0)), None);
        assert_eq!(order(c(3.0), c(8.0)), None);
    }

    /// A run of 20 episodes of 3 executions: route x (worth 0.5) for the
    /// first `k` executions, then the reference y (worth 1).
    fn run_switching_at(k: u64) -> Trace {
        let mut t = Trace {
            episode_ends: (1..=20).map(|e| 3 * e).collect(),
            ..Trace::default()
        };
        let (x, y) = (vec![StateId(0), StateId(1)], vec![StateId(0), StateId(2)]);
        for at in 1..=60 {
            let on_y = at > k;
            t.observe(
                at,
                if on_y { &y } else { &x },
                || if on_y { 1.0 } else { 0.5 },
            );
        }
        t
    }

    fn runs(ks: &[u64]) -> Runs {
        Runs {
            route: vec![StateId(0), StateId(2)],
            value: 1.0,
            traces: ks.iter().map(|&k| run_switching_at(k)).collect(),
        }
    }

    const H: Horizon = Horizon {
        episodes: 20,
        window: WINDOW,
    };

    #[test]
    fn a_paired_speed_up_is_yes_and_the_opposite_claim_no() {
        let base: Vec<u64> = (0..20).map(|i| 20 + i).collect();
        let fast: Vec<u64> = (0..20).map(|i| 3 + i % 2).collect();
        let c = compare("none", "along", true, [&runs(&base), &runs(&fast)], H, 1, 0);
        // Regret 0.5 per execution on x: 0.5 k.
        assert_eq!(c.regret.lower, 20);
        assert_eq!(c.regret.median_difference, 0.5 * (3.5 - 29.5));
        assert!(c.regret.wilcoxon.p < 1e-3, "{:?}", c.regret.wilcoxon);
        assert!(
            c.regret.ci95.0 <= c.regret.median_difference
                && c.regret.median_difference <= c.regret.ci95.1
        );
        assert_eq!(
            (c.time.faster, c.time.slower, c.time.undetermined),
            (20, 0, 0)
        );
        assert_eq!(c.time.net, 1.0);
        assert_eq!(c.verdict(), Verdict::Yes);
        // The same numbers under "tuning costs time": significantly the
        // other way, so no.
        let t = compare(
            "none",
            "tuning",
            false,
            [&runs(&base), &runs(&fast)],
            H,
            1,
            0,
        );
        assert_eq!(t.verdict(), Verdict::No);
        // And the slow runs as the advised ones: tuning costs time.
        let t = compare(
            "none",
            "tuning",
            false,
            [&runs(&fast), &runs(&base)],
            H,
            1,
            0,
        );
        assert_eq!(t.verdict(), Verdict::Yes);
    }

    #[test]
    fn no_difference_is_no_by_equivalence_and_noise_is_inconclusive() {
        let same: Vec<u64> = (0..20).map(|i| 10 + i).collect();
        let c = compare("none", "along", true, [&runs(&same), &runs(&same)], H, 1, 0);
        assert_eq!((c.regret.equal, c.regret.wilcoxon.p), (20, 1.0));
        assert!(c.equivalent());
        assert_eq!(c.verdict(), Verdict::No);
        // Differences of ±0.5 and ±1 on 4 pairs: neither significant nor
        // inside the margin (0.1 × the baseline's median regret of 5).
        let c = compare(
            "none",
            "along",
            true,
            [&runs(&[10, 10, 10, 10]), &runs(&[12, 8, 14, 6])],
            H,
            1,
            0,
        );
        assert_eq!(c.regret.margin, 0.5);
        assert!(c.regret.wilcoxon.p > 0.05);
        assert!(!c.equivalent());
        assert_eq!(c.verdict(), Verdict::Inconclusive);
    }

    #[test]
    fn a_significant_but_negligible_difference_is_no() {
        // 20 pairs, each 1 execution (0.5 of regret) slower with the
        // advice against a baseline median regret of 0.5 × 40 = 20: the
        // margin is 2, the difference 0.5 in every pair.
        let base: Vec<u64> = vec![40; 20];
        let other: Vec<u64> = vec![41; 20];
        let t = compare(
            "none",
            "tuning",
            false,
            [&runs(&base), &runs(&other)],
            H,
            1,
            0,
        );
        assert!(t.regret.wilcoxon.p < 1e-3 && t.regret.wilcoxon.z > 0.0);
        assert_eq!(t.regret.margin, 2.0);
        assert!(t.equivalent());
        assert_eq!(t.verdict(), Verdict::No);
        // With a margin that small difference exceeds (baseline regret 2.5),
        // the same sign is a yes.
        let t = compare(
            "none",
            "tuning",
            false,
            [&runs(&[5; 20]), &runs(&[6; 20])],
            H,
            1,
            0,
        );
        assert!(!t.equivalent());
        assert_eq!(t.verdict(), Verdict::Yes);
    }

    #[test]
    fn a_baseline_at_the_floor_makes_a_speed_up_untestable_only() {
        // The baseline reaches y after execution 4 in most runs: its
        // median time is 4, the floor here.
        let base = [3, 3, 3, 9, 9];
        let other = [3, 3, 3, 3, 3];
        let c = compare(
            "none",
            "along",
            true,
            [&runs(&base), &runs(&other)],
            H,
            4,
            0,
        );
        assert!(c.floor && !c.tested());
        assert_eq!(c.verdict(), Verdict::NotTestable);
        let c = compare(
            "none",
            "along",
            true,
            [&runs(&base), &runs(&other)],
            H,
            3,
            0,
        );
        assert!(!c.floor);
        // Tuning is tested whatever the floor.
        let t = compare(
            "none",
            "tuning",
            false,
            [&runs(&base), &runs(&other)],
            H,
            4,
            0,
        );
        assert!(t.tested());
        assert_ne!(t.verdict(), Verdict::NotTestable);
    }

    #[test]
    fn times_are_paired_with_censoring() {
        // Switching after 55 executions (episode 19): the window of 10
        // episodes does not fit, so censored at the end of episode 10.
        let c = compare(
            "none",
            "along",
            true,
            [&runs(&[55, 55, 20]), &runs(&[10, 40, 25])],
            H,
            1,
            0,
        );
        // Censored at 30 against settled at 11: faster; both censored:
        // unknown; settled at 21 against 26: slower.
        assert_eq!(
            (
                c.time.faster,
                c.time.slower,
                c.time.same,
                c.time.undetermined
            ),
            (1, 1, 0, 1)
        );
        assert_eq!(c.time.sign_p, 1.0);
    }

    #[test]
    fn the_decaying_schedule_halves_at_its_half_life() {
        let d = Schedule::Decaying { half_life: 50.0 };
        assert_eq!(d.epsilon(0.2, 0), 0.2);
        assert!((d.epsilon(0.2, 50) - 0.1).abs() < 1e-15);
        assert!((d.epsilon(0.2, 450) - 0.02).abs() < 1e-15);
        assert_eq!(Schedule::Fixed.epsilon(0.2, 450), 0.2);
    }
}
