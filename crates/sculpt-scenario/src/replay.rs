//! Replaying a scenario and checking its expectations.

use sculpt_advice::{Advice, AdviceError, PairId, StateId};
use sculpt_learn::{
    HistoryRow, LearnError, PathEnd, Probabilities, TaskLearner, estimate_probabilities,
    model_probabilities,
};

use schemars::JsonSchema;
use serde::Serialize;

use crate::by_name::{NamedCheck, Observed, OutsideBounds, Recommendation, Route};
use crate::error::Places;
use crate::{Check, ProbabilitySource, Replayer, Scenario, ScenarioError, Step};

/// One state-action pair of a phase's converged tables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairRow {
    /// The state.
    pub from: StateId,
    /// The action's target.
    pub to: StateId,
    /// Its success probability (the estimate, when learnt).
    pub p: f64,
    /// `r_τ`.
    pub task_reward: f64,
    /// The smoothed user reward.
    pub user_reward: f64,
    /// The bias.
    pub bias: i64,
    /// `Q`.
    pub q: f64,
    /// The lower and upper bounds at this `Q`.
    pub bounds: (f64, f64),
}

/// A labelled snapshot of the learner.
#[derive(Clone, Debug, PartialEq)]
pub struct Phase {
    /// The label of its `Converge`/`Explore` step.
    pub label: String,
    /// Whether the reward model keeps user rewards within the bounds.
    pub bounded: bool,
    /// The advice given so far, in order.
    pub advice: Vec<Advice>,
    /// Sweeps run so far (all phases).
    pub sweeps: usize,
    /// Whether the step's run met the tolerance (exploration: its last
    /// convergence run).
    pub converged: bool,
    /// The goals at this phase (a feature target's, once seen).
    pub goals: Vec<StateId>,
    /// The greedy path from the start.
    pub greedy_path: Vec<StateId>,
    /// How it ended.
    pub end: PathEnd,
    /// The states with `V > 0` from which the greedy path runs into a loop.
    pub looping_from: Vec<StateId>,
    /// Controller executions so far (P learnt).
    pub executions: u64,
    /// Every pair, in pair order.
    pub pairs: Vec<PairRow>,
}

impl Phase {
    /// Whether the greedy path from the start repeats no state.
    pub fn loop_free(&self) -> bool {
        !matches!(self.end, PathEnd::Loop(_))
    }

    /// Whether it reached a goal.
    pub fn reached_target(&self) -> bool {
        self.end == PathEnd::Goal
    }
}

/// The outcome of one expectation, typed: the check by names and what it
/// observed. Its English is its [`std::fmt::Display`]:
/// `PHASE: CHECK: OBSERVED`.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct Verdict {
    /// The phase checked.
    pub phase: String,
    /// The check.
    pub check: NamedCheck,
    /// Whether it held.
    pub passed: bool,
    /// What the check saw.
    pub observed: Observed,
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}: {}", self.phase, self.check, self.observed)
    }
}

/// Everything a replay produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Replay {
    /// The labelled snapshots, in timeline order.
    pub phases: Vec<Phase>,
    /// The per-sweep history of the advised pairs.
    pub history: Vec<HistoryRow>,
    /// One verdict per expectation.
    pub verdicts: Vec<Verdict>,
}

impl Replay {
    /// Whether every expectation held.
    pub fn passed(&self) -> bool {
        self.verdicts.iter().all(|v| v.passed)
    }
}

impl Scenario {
    /// The name of a via-point.
    pub fn state_name(&self, s: StateId) -> &str {
        &self.world.via_points()[s.get()].name
    }

    pub(crate) fn places(&self) -> Places<'_> {
        Places {
            file: &self.path,
            spans: &self.spans,
            reads_files: true,
            ceiling: None,
        }
    }

    /// Refuses a scenario that checks nothing: one without expectations
    /// would "pass" whatever it learns. `cargo xtask check` requires it of
    /// every bundled scenario.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] at the `expect` list (or the scenario).
    pub fn require_expectations(&self) -> Result<(), ScenarioError> {
        if self.expect.is_empty() {
            return Err(self.places().invalid(
                "expect",
                crate::error::Problem::Missing,
                "the scenario has no expectations: a replay would check nothing",
                "add expect: [(\"PHASE\", ReachesTarget), ...] naming a Converge or Explore label",
            ));
        }
        Ok(())
    }

    /// A piece of advice the learner refused, in the file's words, at the
    /// timeline step `index` that gave it.
    fn advice_error(&self, index: usize, e: LearnError) -> ScenarioError {
        let name = |s: u32| self.state_name(StateId(s)).to_string();
        let at = format!("timeline[{index}]");
        let places = self.places();
        match e {
            LearnError::Advice(AdviceError::NoPath { from, to }) => places.invalid(
                &at, crate::error::Problem::Unreachable { state: name(to), from: name(from) },
                format!(
                    "via-point {} cannot be reached from {}: there is no path to recommend",
                    name(to),
                    name(from)
                ),
                "advise a via-point the agent can reach from where it is (StateFrom names where that is)",
            ),
            LearnError::Advice(AdviceError::NotApplicable { state, target }) => {
                let applicable: Vec<String> = self
                    .graph
                    .targets(StateId(state))
                    .iter()
                    .map(|&t| name(t))
                    .collect();
                let refusal = crate::Refusal::NotApplicable {
                    state: name(state),
                    action: name(target),
                    applicable: applicable.clone(),
                };
                places.invalid(
                    &at,
                    crate::error::Problem::NotApplicable {
                        state: name(state),
                        action: name(target),
                        applicable,
                    },
                    refusal.message(),
                    refusal.hint(),
                )
            }
            e => places.learn(e),
        }
    }

    /// The success probabilities of a known model (the slip model's are
    /// estimated, 400 runs per pair, seeded).
    pub fn known_probabilities(&self) -> Result<Probabilities, ScenarioError> {
        match model_probabilities(&self.world, &self.graph, &self.execution) {
            Some(p) => Ok(p),
            None => {
                estimate_probabilities(&self.world, &self.graph, &self.execution, 400, self.seed)
                    .map_err(|e| self.places().learn(e))
            }
        }
    }

    /// Replays the timeline and checks the expectations: a [`Replayer`]
    /// stepped through [`Scenario::timeline`], then the advised pairs'
    /// history and one verdict per expectation.
    ///
    /// # Errors
    /// As [`Replayer::new`]; advice the learner refuses, at its `Advise`
    /// step ([`ScenarioError::Invalid`], by via-point names); other
    /// failures of the learner ([`ScenarioError::Learn`]); a failure of a
    /// `SpeedupAtLeast` measurement.
    pub fn replay(&self) -> Result<Replay, ScenarioError> {
        let places = self.places();
        let mut replayer = Replayer::new(self)?;
        for (index, step) in self.timeline.iter().enumerate() {
            replayer.step(step).map_err(|e| match step {
                Step::Advise(_) => self.advice_error(index, e),
                _ => places.learn(e),
            })?;
        }
        let history = replayer.learner().history().to_vec();
        let phases = replayer.phases().to_vec();
        let verdicts = self.verdicts(&phases)?;
        Ok(Replay {
            phases,
            history,
            verdicts,
        })
    }

    fn verdicts(&self, phases: &[Phase]) -> Result<Vec<Verdict>, ScenarioError> {
        self.expect
            .iter()
            .map(|e| {
                let phase = phases
                    .iter()
                    .find(|p| p.label == e.phase)
                    .expect("labels were checked at load");
                self.check(phase, &e.check)
            })
            .collect()
    }

    /// A snapshot of `l` (see [`Replayer::snapshot`]).
    pub(crate) fn snapshot(
        &self,
        label: &str,
        l: &TaskLearner<'_>,
        p: &Probabilities,
        advice: &[Advice],
        converged: bool,
        executions: u64,
    ) -> Phase {
        let path = l.greedy_path(self.task.start);
        let pairs = (0..self.graph.pair_count())
            .map(|k| {
                let kid = PairId(k as u32);
                PairRow {
                    from: self.graph.source(kid),
                    to: self.graph.target(kid),
                    p: p.as_slice()[k],
                    task_reward: l.task_reward(kid),
                    user_reward: l.user_reward(kid),
                    bias: l.bias().get(kid),
                    q: l.q(kid),
                    bounds: l.bounds(kid),
                }
            })
            .collect();
        Phase {
            label: label.to_string(),
            bounded: self.model.is_bounded(),
            advice: advice.to_vec(),
            sweeps: l.sweeps(),
            converged,
            goals: l.task().goals.clone(),
            greedy_path: path.states,
            end: path.end,
            looping_from: looping_from(l, p),
            executions,
            pairs,
        }
    }

    /// A greedy path of this scenario's learner, by names.
    pub fn route(&self, states: &[StateId], end: PathEnd) -> Route {
        Route::of(&self.world, states, end)
    }

    /// A piece of advice, by names.
    pub fn recommendation(&self, advice: &Advice) -> Recommendation {
        Recommendation::of(&self.world, advice)
    }

    /// States as `a → b → c`, by name.
    pub fn names(&self, states: &[StateId]) -> String {
        let names: Vec<&str> = states.iter().map(|&s| self.state_name(s)).collect();
        crate::by_name::arrows(&names)
    }

    /// An expectation's check, by names.
    pub fn named_check(&self, check: &Check) -> NamedCheck {
        let name = |s: StateId| self.state_name(s).to_string();
        match check {
            Check::GreedyPath(want) => NamedCheck::GreedyPath {
                states: want.iter().map(|&s| name(s)).collect(),
            },
            Check::PassesThrough(s) => NamedCheck::PassesThrough { state: name(*s) },
            Check::Avoids(s) => NamedCheck::Avoids { state: name(*s) },
            Check::LoopFree => NamedCheck::LoopFree,
            Check::Loops => NamedCheck::Loops,
            Check::ReachesTarget => NamedCheck::ReachesTarget,
            Check::WithinBounds => NamedCheck::WithinBounds,
            Check::Converged => NamedCheck::Converged,
            Check::SpeedupAtLeast(x) => NamedCheck::SpeedupAtLeast { ratio: *x },
        }
    }

    fn check(&self, phase: &Phase, check: &Check) -> Result<Verdict, ScenarioError> {
        let route = || Observed::Route {
            route: self.route(&phase.greedy_path, phase.end),
        };
        let (passed, observed) = match check {
            Check::GreedyPath(want) => (&phase.greedy_path == want, route()),
            Check::PassesThrough(s) => (phase.greedy_path.contains(s), route()),
            Check::Avoids(s) => (!phase.greedy_path.contains(s), route()),
            Check::Loops => (!phase.loop_free(), route()),
            Check::ReachesTarget => (phase.reached_target(), route()),
            Check::Converged => (
                phase.converged,
                Observed::Sweeps {
                    sweeps: phase.sweeps,
                },
            ),
            Check::WithinBounds => {
                let outside = self.outside_bounds(phase);
                (outside.is_empty(), Observed::Bounds { outside })
            }
            Check::LoopFree => {
                // From every state with V > 0, the greedy path repeats no state.
                let from: Vec<String> = phase
                    .looping_from
                    .iter()
                    .map(|&s| self.state_name(s).to_string())
                    .collect();
                (from.is_empty(), Observed::Loops { from })
            }
            Check::SpeedupAtLeast(x) => {
                let (plain, advised) = self.speedup()?;
                let (without, with) = (plain.to_criterion, advised.to_criterion);
                let ratio = without as f64 / with.max(1) as f64;
                (
                    ratio >= *x,
                    Observed::Speedup {
                        without,
                        with,
                        ratio,
                    },
                )
            }
        };
        Ok(Verdict {
            phase: phase.label.clone(),
            check: self.named_check(check),
            passed,
            observed,
        })
    }

    /// The pairs of `phase` whose user reward lies outside its bounds.
    fn outside_bounds(&self, phase: &Phase) -> Vec<OutsideBounds> {
        phase
            .pairs
            .iter()
            .filter(|r| {
                !sculpt_advice::within_bounds(r.user_reward, r.bounds, sculpt_advice::BOUND_NOISE)
            })
            .map(|r| OutsideBounds {
                state: self.state_name(r.from).to_string(),
                action: self.state_name(r.to).to_string(),
                user_reward: r.user_reward,
                lower_bound: r.bounds.0,
                upper_bound: r.bounds.1,
            })
            .collect()
    }

    /// A fresh learner of this scenario's task, parameters and reward model:
    /// the one constructor every replay and measurement uses.
    pub fn learner(&self) -> Result<TaskLearner<'_>, sculpt_learn::LearnError> {
        TaskLearner::new(
            &self.graph,
            self.task.clone(),
            self.params,
            self.model.clone(),
        )
    }

    /// The speed-up of the timeline's advice with P known
    /// ([`sculpt_learn::advice_speedup`]): sweeps from scratch until the
    /// greedy route's true value is within 1 % of the value of its final
    /// route for good, without advice and with all of the timeline's advice
    /// given before the first sweep.
    pub fn speedup(
        &self,
    ) -> Result<(sculpt_learn::SweepsToValue, sculpt_learn::SweepsToValue), ScenarioError> {
        let places = self.places();
        let p = match self.probabilities {
            ProbabilitySource::Known => self.known_probabilities()?,
            ProbabilitySource::Learnt { .. } => {
                return Err(places.invalid(
                    "learning.probabilities",
                    crate::error::Problem::Conflict,
                    "the speed-up is measured in sweeps with P known, but the scenario learns P",
                    "use probabilities: Known(...)",
                ));
            }
        };
        let advice: Vec<Advice> = self
            .timeline
            .iter()
            .filter_map(|s| match s {
                Step::Advise(a) => Some(*a),
                _ => None,
            })
            .collect();
        sculpt_learn::advice_speedup(&|| self.learner(), &advice, &p, 0.01)
            .map_err(|e| places.learn(e))
    }
}

/// The states with `V > 0` whose optimal route, for the learner's own
/// composite reward at its γ under `p`, runs into a loop: the one
/// loop-free check ([`sculpt_learn::FrozenReward::loop_free_at`]) that the
/// experiment, the session and the Python face use too.
fn looping_from(l: &TaskLearner<'_>, p: &Probabilities) -> Vec<StateId> {
    sculpt_learn::FrozenReward::of(l, p)
        .and_then(|f| f.loop_free_at(l.params().gamma))
        .map(|c| c.looping_from())
        // Unreachable: a learner's rewards are finite and its γ valid, and
        // `p` has one probability per pair of its graph.
        .unwrap_or_default()
}
