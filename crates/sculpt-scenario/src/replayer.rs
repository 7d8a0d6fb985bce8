//! The timeline, one step at a time: the one implementation of a replay,
//! which [`Scenario::replay`] runs to the end and an interactive caller
//! (an advisor) drives step by step.

use sculpt_advice::Advice;
use sculpt_learn::{Counts, Exploration, ExploreParams, LearnError, Probabilities, TaskLearner};
use sculpt_topo::Simulator;

use crate::{Phase, ProbabilitySource, Scenario, ScenarioError, Step};

/// A scenario's learner part way through a timeline: the learner, the
/// simulator, the exploration (its random stream, the features seen and
/// the counts: P learnt) or the known P, the advice given and the phases
/// snapshot so far.
///
/// Every `Explore` step continues one [`Exploration`]: its random stream
/// and its memory of the features seen go on from the step before (the
/// convergence run between them is the only difference from exploring
/// their episodes in one step).
///
/// Stepping it through `scenario.timeline()` is exactly
/// [`Scenario::replay`]; any other sequence of [`Step`]s (one an advisor
/// chooses as it goes) runs the same way. Cloning it forks the run: the
/// clone continues identically, simulator and random streams included.
///
/// # Example
/// ```
/// use sculpt_scenario::{Replayer, Scenario};
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper.ron");
/// let scenario = Scenario::load(path)?;
/// let mut replayer = Replayer::new(&scenario)?;
/// for step in scenario.timeline() {
///     replayer.step(step)?;
/// }
/// assert_eq!(replayer.phases(), scenario.replay()?.phases);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct Replayer<'s> {
    scenario: &'s Scenario,
    learner: TaskLearner<'s>,
    sim: Simulator<'s>,
    /// The one exploration every `Explore` step continues.
    exploration: Exploration,
    /// P, when the scenario states it; else the exploration's estimate is P.
    known: Option<Probabilities>,
    advice: Vec<Advice>,
    phases: Vec<Phase>,
    /// Whether phases are kept in `phases` (an interactive caller that
    /// keeps its own states turns this off: each phase holds every pair).
    keep_phases: bool,
}

impl<'s> Replayer<'s> {
    /// A fresh learner of `scenario` before its first step: no sweeps, no
    /// advice, no executions; a known P is computed here (the slip model's
    /// by Monte Carlo, as [`Scenario::known_probabilities`]).
    ///
    /// # Errors
    /// [`ScenarioError::Learn`] or [`ScenarioError::World`] if the learner,
    /// the known P or the simulator cannot be made.
    pub fn new(scenario: &'s Scenario) -> Result<Replayer<'s>, ScenarioError> {
        Replayer::with_learning(
            scenario,
            scenario.params,
            scenario.model.clone(),
            scenario.seed,
        )
    }

    /// As [`Replayer::new`], with the learner at other parameters (a
    /// composite reward built at another γ), another reward model (the
    /// unbounded baseline) and another simulator seed; everything else —
    /// the task, P known or learnt with its prior and exploration schedule
    /// — is the scenario's.
    ///
    /// # Errors
    /// As [`Replayer::new`], and [`ScenarioError::Learn`] for parameters
    /// out of range.
    pub fn with_learning(
        scenario: &'s Scenario,
        params: sculpt_learn::LearnParams,
        model: sculpt_advice::RewardModel,
        seed: u64,
    ) -> Result<Replayer<'s>, ScenarioError> {
        let places = scenario.places();
        let fail = |e: LearnError| places.learn(e);
        let learner = TaskLearner::new(&scenario.graph, scenario.task.clone(), params, model)
            .map_err(fail)?;
        let known = match scenario.probabilities {
            ProbabilitySource::Known => Some(scenario.known_probabilities()?),
            ProbabilitySource::Learnt { .. } => None,
        };
        let (prior, mut schedule) = match &scenario.probabilities {
            ProbabilitySource::Learnt { prior, explore } => (*prior, *explore),
            ProbabilitySource::Known => ((1.0, 1.0), ExploreParams::DEFAULT),
        };
        if seed != scenario.seed {
            // Its own stream, derived as the scenario's is from its seed.
            schedule.seed = seed ^ crate::build::learning::EXPLORE_STREAM;
        }
        let sim = Simulator::new(&scenario.world, scenario.execution.clone(), seed)
            .map_err(|e| places.world(e))?;
        let counts = Counts::new(&scenario.graph, prior.0, prior.1).map_err(fail)?;
        let exploration =
            Exploration::new(&scenario.world, counts, scenario.target, &schedule).map_err(fail)?;
        Ok(Replayer {
            scenario,
            learner,
            sim,
            exploration,
            known,
            advice: Vec::new(),
            phases: Vec::new(),
            keep_phases: true,
        })
    }

    /// Runs one step, as [`Scenario::replay`] does: `Converge` and
    /// `Explore` return their phase's snapshot (also kept in
    /// [`Replayer::phases`]); `Sweeps` and `Advise` return `None`.
    ///
    /// The step is not checked against the scenario's rules (an `Explore`
    /// with P known explores the simulator but learns on the known P; a
    /// label may repeat); the learner's refusals are returned as they are,
    /// for the caller to report ([`Scenario::replay`] reports refused
    /// advice at its step). After an error the replayer may be part way
    /// through the step: clone it first to be able to go back.
    ///
    /// # Errors
    /// The learner's: advice that is not applicable or cannot be reached,
    /// a failure of a sweep or of the simulator.
    pub fn step(&mut self, step: &Step) -> Result<Option<Phase>, LearnError> {
        match step {
            Step::Converge(label) => self.converge(label).map(Some),
            Step::Explore(episodes, label) => {
                self.explore(*episodes)?;
                self.converge(label).map(Some)
            }
            Step::Sweeps(n) => {
                let p = self.probabilities();
                for _ in 0..*n {
                    self.learner.sweep(&p)?;
                }
                Ok(None)
            }
            Step::Advise(a) => {
                let p = self.probabilities();
                self.learner.advise(a, &p)?;
                self.advice.push(*a);
                Ok(None)
            }
        }
    }

    /// `step(&Step::Explore(episodes, label))`, in `chunks` parts (at
    /// least 1) with `progress(done, of, learner)` after each (and
    /// `progress(0, episodes, learner)` before the first): the phase is
    /// exactly the `Explore` step's, since an [`Exploration`] cut into
    /// parts explores as it does in one go. The learner passed is part way
    /// through the exploration (not converged), for a caller that shows the
    /// route as P is learnt.
    ///
    /// # Errors
    /// As [`Replayer::step`].
    pub fn explore_with_progress(
        &mut self,
        episodes: usize,
        chunks: usize,
        label: &str,
        progress: &mut dyn FnMut(usize, usize, &TaskLearner<'s>),
    ) -> Result<Phase, LearnError> {
        let chunk = episodes.div_ceil(chunks.max(1)).max(1);
        let mut done = 0;
        progress(0, episodes, &self.learner);
        while done < episodes {
            let n = chunk.min(episodes - done);
            self.explore(n)?;
            done += n;
            progress(done, episodes, &self.learner);
        }
        self.converge(label)
    }

    /// `episodes` more ε-greedy episodes of the exploration, as an
    /// `Explore` step runs them before it converges.
    fn explore(&mut self, episodes: usize) -> Result<(), LearnError> {
        let (l, sim) = (&mut self.learner, &mut self.sim);
        self.exploration.run(l, sim, episodes)?;
        Ok(())
    }

    /// Sweeps until converged (or the budget) on the current P, and
    /// snapshots the phase `label`.
    fn converge(&mut self, label: &str) -> Result<Phase, LearnError> {
        let p = self.probabilities();
        let report = self.learner.run(&p)?;
        let phase = self.snapshot_with(label, &p, report.converged);
        if self.keep_phases {
            self.phases.push(phase.clone());
        }
        Ok(phase)
    }

    /// The learner, as it is now.
    pub fn learner(&self) -> &TaskLearner<'s> {
        &self.learner
    }

    /// The current P: the known one, or the estimate from the executions so
    /// far.
    pub fn probabilities(&self) -> Probabilities {
        self.known
            .clone()
            .unwrap_or_else(|| self.exploration.probabilities(&self.scenario.graph))
    }

    /// Takes the learner's per-sweep history of the tracked pairs so far
    /// ([`sculpt_learn::TaskLearner::take_history`]): a caller that clones
    /// the replayer often keeps its own record instead of copying it.
    pub fn take_history(&mut self) -> Vec<sculpt_learn::HistoryRow> {
        self.learner.take_history()
    }

    /// The advice given so far, in order.
    pub fn advice(&self) -> &[Advice] {
        &self.advice
    }

    /// Whether later phases are kept in [`Replayer::phases`] (the default).
    /// Each phase holds a row per pair, so a caller that runs long timelines
    /// and clones the replayer (an advisor's undo checkpoints) turns it off.
    pub fn keep_phases(&mut self, keep: bool) {
        self.keep_phases = keep;
    }

    /// The phases snapshot so far, in order.
    pub fn phases(&self) -> &[Phase] {
        &self.phases
    }

    /// Controller executions so far (P learnt; 0 with P known).
    pub fn executions(&self) -> u64 {
        self.exploration.counts().executions()
    }

    /// The exploration every `Explore` step continues (with P known too:
    /// its episodes then learn on its own estimate, and converge on the
    /// known P).
    pub fn exploration(&self) -> &Exploration {
        &self.exploration
    }

    /// The scenario being replayed.
    pub fn scenario(&self) -> &'s Scenario {
        self.scenario
    }

    /// A snapshot of the learner now, labelled `label`, recording whether
    /// its last run `converged` (not kept in [`Replayer::phases`]).
    pub fn snapshot(&self, label: &str, converged: bool) -> Phase {
        self.snapshot_with(label, &self.probabilities(), converged)
    }

    fn snapshot_with(&self, label: &str, p: &Probabilities, converged: bool) -> Phase {
        self.scenario.snapshot(
            label,
            &self.learner,
            p,
            &self.advice,
            converged,
            self.exploration.counts().executions(),
        )
    }
}
