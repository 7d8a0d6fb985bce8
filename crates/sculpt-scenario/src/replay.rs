//! Replaying a scenario and checking its expectations.

use sculpt_advice::{Advice, AdviceError, PairId, StateId};
use sculpt_learn::{
    HistoryRow, LearnError, PathEnd, Probabilities, TaskLearner, estimate_probabilities,
    model_probabilities,
};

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

/// The outcome of one expectation.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// The phase checked.
    pub phase: String,
    /// The check, as text.
    pub check: String,
    /// Whether it held.
    pub passed: bool,
    /// What was seen.
    pub seen: String,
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

    /// A piece of advice, as text.
    pub fn describe(&self, a: &Advice) -> String {
        match *a {
            Advice::Pair { state, target } => format!(
                "pair ({}, a^{})",
                self.state_name(state),
                self.state_name(target)
            ),
            Advice::State { state, from } => match from {
                Some(f) => format!(
                    "state {} from {}",
                    self.state_name(state),
                    self.state_name(f)
                ),
                None => format!("state {}", self.state_name(state)),
            },
        }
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
                &at,
                format!(
                    "via-point {} cannot be reached from {}: there is no path to recommend",
                    name(to),
                    name(from)
                ),
                "advise a via-point the agent can reach from where it is (StateFrom names where that is)",
            ),
            LearnError::Advice(AdviceError::NotApplicable { state, target }) => places.invalid(
                &at,
                format!(
                    "action a^{} is not applicable at via-point {}",
                    name(target),
                    name(state)
                ),
                "",
            ),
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
            looping_from: (0..self.graph.states() as u32)
                .map(StateId)
                .filter(|&s| !l.is_goal(s) && l.v(s) > 1e-9)
                .filter(|&s| matches!(l.greedy_path(s).end, PathEnd::Loop(_)))
                .collect(),
            executions,
            pairs,
        }
    }

    /// How a greedy path ends, in words: `reaches the target`, `loops back
    /// to NAME`, `stops at a dead end`.
    pub fn describe_end(&self, end: PathEnd) -> String {
        match end {
            PathEnd::Goal => "reaches the target".to_string(),
            PathEnd::Loop(s) => format!("loops back to {}", self.state_name(s)),
            PathEnd::DeadEnd => "stops at a dead end".to_string(),
        }
    }

    /// States as `a → b → c`, by name.
    pub fn names(&self, states: &[StateId]) -> String {
        states
            .iter()
            .map(|&s| self.state_name(s))
            .collect::<Vec<_>>()
            .join(" → ")
    }

    fn check(&self, phase: &Phase, check: &Check) -> Result<Verdict, ScenarioError> {
        let path = self.names(&phase.greedy_path);
        let end = self.describe_end(phase.end);
        let (text, passed, seen) = match check {
            Check::GreedyPath(want) => (
                format!("greedy path {}", self.names(want)),
                &phase.greedy_path == want,
                format!("{path} ({end})"),
            ),
            Check::PassesThrough(s) => (
                format!("passes through {}", self.state_name(*s)),
                phase.greedy_path.contains(s),
                path.clone(),
            ),
            Check::Avoids(s) => (
                format!("avoids {}", self.state_name(*s)),
                !phase.greedy_path.contains(s),
                path.clone(),
            ),
            Check::Loops => (
                "the greedy path loops".into(),
                !phase.loop_free(),
                format!("{path} ({end})"),
            ),
            Check::ReachesTarget => (
                "reaches the target".into(),
                phase.reached_target(),
                format!("{path} ({end})"),
            ),
            Check::Converged => (
                "converged".into(),
                phase.converged,
                format!("{} sweeps", phase.sweeps),
            ),
            Check::WithinBounds => self.within_bounds(phase),
            Check::LoopFree => self.loop_free(phase),
            Check::SpeedupAtLeast(x) => {
                let (plain, advised) = self.speedup()?;
                let (plain, advised) = (plain.to_criterion, advised.to_criterion);
                let ratio = plain as f64 / advised.max(1) as f64;
                (
                    format!("speed-up at least {x}"),
                    ratio >= *x,
                    format!("{plain} sweeps without advice, {advised} with: ×{ratio:.2}"),
                )
            }
        };
        Ok(Verdict {
            phase: phase.label.clone(),
            check: text,
            passed,
            seen,
        })
    }

    /// `WithinBounds`: (the check, whether it held, what was seen).
    fn within_bounds(&self, phase: &Phase) -> (String, bool, String) {
        let bad: Vec<String> = phase
            .pairs
            .iter()
            .filter(|r| {
                !sculpt_advice::within_bounds(r.user_reward, r.bounds, sculpt_advice::BOUND_NOISE)
            })
            .map(|r| {
                format!(
                    "({}, a^{}): r_v {:.4} outside ({:.4}, {:.4})",
                    self.state_name(r.from),
                    self.state_name(r.to),
                    r.user_reward,
                    r.bounds.0,
                    r.bounds.1
                )
            })
            .collect();
        let seen = if bad.is_empty() {
            "every user reward within its bounds".into()
        } else {
            bad.join("; ")
        };
        (
            "user rewards within the bounds".into(),
            bad.is_empty(),
            seen,
        )
    }

    /// `LoopFree`: (the check, whether it held, what was seen).
    fn loop_free(&self, phase: &Phase) -> (String, bool, String) {
        // From every state with V > 0, the greedy path repeats no state.
        let looping: Vec<&str> = phase
            .looping_from
            .iter()
            .map(|&s| self.state_name(s))
            .collect();
        let seen = if looping.is_empty() {
            "no loop".into()
        } else {
            format!("loops from {}", looping.join(", "))
        };
        (
            "loop-free from every state with V > 0".into(),
            looping.is_empty(),
            seen,
        )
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
