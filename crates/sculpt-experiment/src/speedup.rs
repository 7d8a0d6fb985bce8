//! "Advice speeds up learning", measured. Learning is over when the greedy
//! route's **true** value from the start (its expected discounted task
//! reward under the true success probabilities) is within 1 % of the value
//! of the route the condition converges to with P known, and stays there.
//! For no advice and for advice along the best route that reference is the
//! optimum; for tuning advice it is the value of the advised route.
//!
//! With P known the learner is deterministic: one count of sweeps per
//! condition and update mode. With P learnt every seed is one run of
//! ε-greedy exploration; runs that do not settle within the episode budget
//! are censored at their executions, and the conditions are compared by
//! Kaplan–Meier curves, the log-rank test and Fisher's test on the settled
//! fractions.

use rayon::prelude::*;
use sculpt_advice::{Advice, Graph, RewardModel, StateId};
use sculpt_learn::{
    Counts, ExploreParams, LearnParams, Probabilities, Target, Task, TaskLearner, Update, explore,
};
use sculpt_topo::{ExecutionModel, Simulator, World};
use serde::Serialize;

use crate::ExperimentError;
use crate::stats::{CensoredSummary, Outcome, fisher_exact, log_rank};

/// Within this fraction of the reference value, learning is over.
pub const WITHIN: f64 = 0.01;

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

/// How a study's runs are budgeted.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Budget {
    /// Runs (seeds) per condition with P learnt.
    pub seeds: usize,
    /// Episodes per run.
    pub episodes: usize,
    /// ε of the ε-greedy exploration.
    pub epsilon: f64,
    /// Executions per episode at most.
    pub max_steps: usize,
}

impl Budget {
    /// One ε-greedy episode of this budget from the task's start (one
    /// sweep per execution), seeded by `seed`.
    pub(crate) fn episode(
        &self,
        learner: &mut TaskLearner<'_>,
        sim: &mut Simulator<'_>,
        counts: &mut Counts,
        seed: u64,
    ) -> Result<(), ExperimentError> {
        let params = ExploreParams {
            epsilon: self.epsilon,
            episodes: 1,
            max_steps: self.max_steps,
            sweeps_per_step: 1,
            seed,
        };
        explore(learner, sim, counts, Target::States, &params, None)?;
        Ok(())
    }

    /// 200 seeds of 150 episodes, ε = 0.2, at most 40 executions each.
    pub const DEFAULT: Budget = Budget {
        seeds: 200,
        episodes: 150,
        epsilon: 0.2,
        max_steps: 40,
    };
}

/// One condition's numbers.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConditionResult {
    /// The condition.
    pub label: String,
    /// The value learning must come within 1 % of.
    pub reference_value: f64,
    /// The route the condition converges to with P known.
    pub reference_route: Vec<String>,
    /// Sweeps until the true value is within 1 % for good, P known:
    /// synchronous, in place.
    pub sweeps_to_criterion: [usize; 2],
    /// Sweeps until the tolerance is met: synchronous, in place.
    pub sweeps_to_tolerance: [usize; 2],
    /// Executions until within 1 % for good, P learnt (censored).
    pub executions: CensoredSummary,
}

/// A comparison of two conditions' P-learnt runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// The baseline (usually "no advice").
    pub baseline: String,
    /// The other condition.
    pub other: String,
    /// Log-rank χ² and p.
    pub log_rank: (f64, f64),
    /// Fisher's exact p on the settled fractions.
    pub fisher_p: f64,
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
    /// Per condition.
    pub conditions: Vec<ConditionResult>,
    /// Each condition against the first.
    pub comparisons: Vec<Comparison>,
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

    fn true_value(&self, l: &TaskLearner<'_>) -> f64 {
        sculpt_learn::greedy_value(l, &self.p)
    }

    /// The route and value the condition converges to with P known.
    fn reference(&self, c: &Condition) -> Result<(Vec<StateId>, f64), ExperimentError> {
        let mut l = self.learner(Update::Synchronous)?;
        for a in &c.advice {
            l.advise(a, &self.p)?;
        }
        l.run(&self.p)?;
        Ok((l.greedy_path(self.task.start).states, self.true_value(&l)))
    }

    /// Sweeps to the criterion and to the tolerance, P known, from scratch
    /// with the advice given before the first sweep.
    fn sweeps(
        &self,
        c: &Condition,
        update: Update,
        reference: f64,
    ) -> Result<(usize, usize), ExperimentError> {
        let mut l = self.learner(update)?;
        for a in &c.advice {
            l.advise(a, &self.p)?;
        }
        let r = sculpt_learn::sweeps_to_value(&mut l, &self.p, reference, WITHIN)?;
        Ok((r.to_criterion, r.to_tolerance))
    }

    /// One P-learnt run: executions until within the criterion for good.
    fn learnt_run(
        &self,
        c: &Condition,
        budget: &Budget,
        seed: u64,
        reference: f64,
    ) -> Result<Outcome, ExperimentError> {
        let mut l = self.learner(Update::Synchronous)?;
        let mut counts = Counts::new(self.graph, 1.0, 1.0)?;
        let prior = counts.probabilities(self.graph);
        for a in &c.advice {
            l.advise(a, &prior)?;
        }
        let mut sim = Simulator::new(
            self.world,
            self.execution.clone(),
            seed.wrapping_mul(0x9E37_79B9) ^ 0x5EED,
        )?;
        let mut settled_at: Option<u64> = None;
        for episode in 0..budget.episodes {
            let episode_seed = seed.wrapping_mul(1_000_003).wrapping_add(episode as u64);
            budget.episode(&mut l, &mut sim, &mut counts, episode_seed)?;
            if self.true_value(&l) >= (1.0 - WITHIN) * reference {
                settled_at.get_or_insert(counts.executions());
            } else {
                settled_at = None;
            }
        }
        Ok(match settled_at {
            Some(t) => Outcome::settled(t as f64),
            None => Outcome::censored(counts.executions() as f64),
        })
    }
}

/// Runs the study of `conditions` on `setting`; `progress` is called after
/// every finished run with `(runs done, runs in all)`.
pub fn study(
    setting: &Setting<'_>,
    conditions: &[Condition],
    budget: &Budget,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Study, ExperimentError> {
    if budget.seeds == 0 || budget.episodes == 0 {
        return Err(ExperimentError::InvalidParameter {
            name: "budget",
            expected: "at least one seed and one episode",
        });
    }
    let total = conditions.len() * budget.seeds;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let mut results = Vec::new();
    let mut outcomes = Vec::new();
    for c in conditions {
        let (route, reference) = setting.reference(c)?;
        let sync = setting.sweeps(c, Update::Synchronous, reference)?;
        let in_place = setting.sweeps(c, Update::InPlace, reference)?;
        let runs: Vec<Outcome> = (0..budget.seeds as u64)
            .into_par_iter()
            .map(|seed| {
                let o = setting.learnt_run(c, budget, seed, reference);
                progress(
                    done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
                    total,
                );
                o
            })
            .collect::<Result<_, _>>()?;
        results.push(ConditionResult {
            label: c.label.clone(),
            reference_value: reference,
            reference_route: route
                .iter()
                .map(|&s| setting.world.via_points()[s.get()].name.clone())
                .collect(),
            sweeps_to_criterion: [sync.0, in_place.0],
            sweeps_to_tolerance: [sync.1, in_place.1],
            executions: CensoredSummary::new(&runs),
        });
        outcomes.push(runs);
    }
    let comparisons = (1..conditions.len())
        .map(|i| {
            let (a, b) = (&results[0].executions, &results[i].executions);
            Comparison {
                baseline: results[0].label.clone(),
                other: results[i].label.clone(),
                log_rank: log_rank(&outcomes[0], &outcomes[i]),
                fisher_p: fisher_exact(a.settled, a.n, b.settled, b.n),
            }
        })
        .collect();
    Ok(Study {
        world: setting.name.clone(),
        size: (setting.graph.states(), setting.graph.pair_count()),
        budget: *budget,
        conditions: results,
        comparisons,
    })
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

/// Significance level of the tests.
pub const ALPHA: f64 = 0.05;

fn median_or_inf(s: &CensoredSummary) -> f64 {
    s.median.unwrap_or(f64::INFINITY)
}

fn show(v: Option<f64>) -> String {
    v.map_or_else(|| "not reached".into(), |x| format!("{x:.0}"))
}

impl ConditionResult {
    /// `median [q1, q3]`, settled k of n (CI).
    pub fn executions_text(&self) -> String {
        let e = &self.executions;
        format!(
            "median {} [IQR {}–{}], settled {}/{} ({:.0}–{:.0} %)",
            show(e.median),
            show(e.q1),
            show(e.q3),
            e.settled,
            e.n,
            100.0 * e.settled_ci.0,
            100.0 * e.settled_ci.1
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

    /// The speed-up claims (advice along (a) against none) and, where the
    /// study has it, the tuning claim (advice 1 against none).
    pub fn claims(&self) -> Vec<crate::Claim> {
        let mut out = Vec::new();
        let Some(none) = self.condition(NO_ADVICE) else {
            return out;
        };
        for (label, id, faster) in [
            (ALONG_A, crate::ClaimId::SpeedupSweeps, true),
            (TUNING, crate::ClaimId::TuningCostsTime, false),
        ] {
            let (Some(other), Some(cmp)) = (self.condition(label), self.comparison(label)) else {
                continue;
            };
            for (mode, m) in [("synchronous", 0), ("in place", 1)] {
                let (a, b) = (none.sweeps_to_criterion[m], other.sweeps_to_criterion[m]);
                let holds = if faster { b < a } else { b > a };
                out.push(crate::Claim {
                    id,
                    scope: format!("{}, P known, {mode}", self.world),
                    holds,
                    evidence: format!(
                        "sweeps to within 1 % for good: {a} without advice, {b} with {label} (to the tolerance: {} and {})",
                        none.sweeps_to_tolerance[m], other.sweeps_to_tolerance[m]
                    ),
                    measures: vec![
                        crate::Measure::new("sweeps, no advice", a as f64),
                        crate::Measure::new("sweeps, with advice", b as f64),
                        crate::Measure::new("sweeps to tolerance, no advice", none.sweeps_to_tolerance[m] as f64),
                        crate::Measure::new("sweeps to tolerance, with advice", other.sweeps_to_tolerance[m] as f64),
                    ],
                });
            }
            let (ma, mb) = (
                median_or_inf(&none.executions),
                median_or_inf(&other.executions),
            );
            let significant = cmp.log_rank.1 < ALPHA;
            let holds = significant && if faster { mb < ma } else { mb > ma };
            out.push(crate::Claim {
                id: if faster { crate::ClaimId::SpeedupExecutions } else { id },
                scope: format!("{}, P learnt", self.world),
                holds,
                evidence: format!(
                    "executions to within 1 % for good, {} seeds: no advice {}; {label} {}; log-rank χ² = {:.2}, p = {:.3}; Fisher p = {:.3}",
                    none.executions.n,
                    none.executions_text(),
                    other.executions_text(),
                    cmp.log_rank.0,
                    cmp.log_rank.1,
                    cmp.fisher_p
                ),
                measures: vec![
                    crate::Measure::maybe("median, no advice", none.executions.median),
                    crate::Measure::maybe("median, with advice", other.executions.median),
                    crate::Measure::new("settled, no advice", none.executions.settled as f64),
                    crate::Measure::new("settled, with advice", other.executions.settled as f64),
                    crate::Measure::new("log-rank p", cmp.log_rank.1),
                    crate::Measure::new("Fisher p", cmp.fisher_p),
                ],
            });
        }
        out
    }
}
