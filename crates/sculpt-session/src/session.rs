//! The session: one checkpoint of the replayer per timeline step.

use sculpt_advice::{Advice, AdviceError, PairId, StateId};
use sculpt_learn::{LearnError, PathEnd};
use sculpt_scenario::{
    Check, Expectation, NamedStep, Neutralised, Phase, Recommendation, Replayer, Route, Scenario,
    Step,
};

use crate::SessionError;
use crate::curves::Curves;
use crate::view::*;

/// How a session starts from its scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Opening {
    /// From the world and task only: one convergence, no advice (the
    /// scenario's timeline is ignored).
    Fresh,
    /// Replaying the scenario's timeline: its first phase is the start, and
    /// every later phase a step that can be undone.
    KeepTimeline,
}

/// What one session may hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SessionLimits {
    /// Timeline steps kept (each keeps a checkpoint of the learner).
    pub max_steps: usize,
    /// Episodes one exploration request (or one `Explore` step of a loaded
    /// timeline) may ask for.
    pub max_episodes: usize,
    /// The largest sweep budget a scenario may give one step
    /// (`learning.max_sweeps`, a `Sweeps(n)` step).
    pub max_sweeps: usize,
}

impl Default for SessionLimits {
    fn default() -> Self {
        SessionLimits {
            max_steps: 500,
            max_episodes: 100_000,
            max_sweeps: 100_000,
        }
    }
}

/// What a person did in one timeline step.
#[derive(Clone, Debug, PartialEq)]
enum Action {
    /// The scenario's first phase (or a fresh convergence).
    Start,
    /// A recommendation, by names and resolved.
    Advise(Recommendation, Advice),
    /// Exploration episodes.
    Explore(usize),
    /// A later group of the loaded scenario's timeline.
    Loaded,
}

/// Checkpoints kept: the first, every `SPARSE`-th, and the last `RECENT`
/// steps'. Undo further back replays from the nearest one kept (at most
/// `SPARSE - 1` steps, deterministically: the same state bit for bit).
const SPARSE: usize = 16;
const RECENT: usize = 16;

/// An exploration request (one `Explore` step) runs in at most this many
/// chunks, with progress after each.
const EXPLORE_CHUNKS: usize = 20;

/// A timeline step, and (for some steps) the learner's state after it.
#[derive(Clone, Debug)]
struct Checkpoint<'s> {
    label: String,
    action: Action,
    /// The scenario steps it replays, ending with a phase step.
    steps: Vec<Step>,
    /// The greedy route after it.
    route: Route,
    /// Whether its convergence run met the tolerance.
    converged: bool,
    /// The replayer and the curves after it, if this checkpoint keeps
    /// them.
    kept: Option<(Replayer<'s>, Curves)>,
    /// A recommended pair `(s, a^t)` whose target's greedy route, when it
    /// was given, came back to `s`: the loop it would have closed.
    closes: Option<(PairId, Vec<StateId>)>,
}

/// An undone step, to redo exactly as it was.
#[derive(Clone, Debug)]
struct Undone {
    action: Action,
    steps: Vec<Step>,
    closes: Option<(PairId, Vec<StateId>)>,
}

/// A world, a task and a timeline of advice, with undo and redo.
///
/// Every change re-converges the learner through
/// [`sculpt_scenario::Replayer`]; the state after each step is kept, so
/// undo restores it exactly (bit for bit the state a replay of the shorter
/// timeline reaches), and redo gives the undone step again.
#[derive(Clone, Debug)]
pub struct Session<'s> {
    scenario: &'s Scenario,
    limits: SessionLimits,
    steps: Vec<Checkpoint<'s>>,
    /// The replayer after the last step.
    current: Replayer<'s>,
    /// Its phase snapshot.
    phase: Phase,
    /// The curves of the advised pairs after the last step.
    curves: Curves,
    redo: Vec<Undone>,
    revision: u64,
    world_revision: u64,
    previous_route: Option<Route>,
    world: WorldView,
}

impl<'s> Session<'s> {
    /// Opens a session on `scenario`: converges from scratch
    /// ([`Opening::Fresh`]) or replays its timeline, one checkpoint per
    /// phase ([`Opening::KeepTimeline`]).
    ///
    /// # Errors
    /// The learner refusing the scenario, or a timeline step refused (as
    /// [`SessionError::Scenario`], located at the step).
    pub fn open(
        scenario: &'s Scenario,
        opening: Opening,
        limits: &SessionLimits,
    ) -> Result<Session<'s>, SessionError> {
        check_budgets(scenario, opening, limits)?;
        let mut replayer = Replayer::new(scenario)?;
        replayer.keep_phases(false);
        let placeholder = replayer.snapshot("", false);
        let mut session = Session {
            scenario,
            limits: *limits,
            steps: Vec::new(),
            current: replayer.clone(),
            phase: placeholder,
            curves: Curves::default(),
            redo: Vec::new(),
            revision: 0,
            world_revision: 0,
            previous_route: None,
            world: crate::draft::world_view(scenario.world()),
        };
        let groups = match opening {
            Opening::Fresh => vec![vec![Step::Converge("initial".into())]],
            Opening::KeepTimeline => fold(groups(scenario.timeline()), limits.max_steps),
        };
        let mut curves = Curves::default();
        for (g, group) in groups.into_iter().enumerate() {
            let phase = session
                .run(&mut replayer, &mut curves, &group, true)?
                .expect("every group ends with a phase step");
            let action = match (g, group.as_slice()) {
                (0, _) => Action::Start,
                (_, [Step::Explore(n, _)]) => Action::Explore(*n),
                (_, [Step::Advise(a), Step::Converge(_)]) => {
                    Action::Advise(session.request_of(a), *a)
                }
                _ => Action::Loaded,
            };
            session.steps.push(Checkpoint {
                label: phase.label.clone(),
                action,
                steps: group,
                route: route_view(scenario, &phase),
                converged: phase.converged,
                kept: None,
                closes: None,
            });
            session.keep(replayer.clone(), curves.clone());
            session.current = replayer.clone();
            session.curves = curves.clone();
            session.phase = phase;
        }
        Ok(session)
    }

    /// The scenario the session was opened on.
    pub fn scenario(&self) -> &'s Scenario {
        self.scenario
    }

    /// The revision: 0 when opened, one more after every change.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// The revision at which the world last changed (a snapshot's
    /// `world_revision`).
    pub fn world_revision(&self) -> u64 {
        self.world_revision
    }

    /// Sets the revision (a server continuing a draft's numbering).
    pub fn set_revision(&mut self, revision: u64) {
        self.revision = revision;
        self.world_revision = revision;
    }

    /// Gives a recommendation and re-converges. Clears the redo list.
    ///
    /// # Errors
    /// An unknown via-point, a pair whose action is not applicable, a state
    /// that cannot be reached, a full timeline; the learner refusing.
    pub fn advise(&mut self, request: &Recommendation) -> Result<(), SessionError> {
        self.check_room()?;
        let advice = self.resolve(request)?;
        let label = self.label("advice");
        let steps = vec![Step::Advise(advice), Step::Converge(label)];
        let closes = self.would_close(&advice);
        self.give(Action::Advise(request.clone(), advice), steps, closes)?;
        self.redo.clear();
        Ok(())
    }

    /// Explores `episodes` episodes in the simulator (P learnt), calling
    /// `progress(done, of)` as they run, and re-converges. Clears the redo
    /// list.
    ///
    /// The request is one `Explore(episodes)` step of the saved timeline
    /// (label `explore-N`), converged after it. It runs in up to 20 chunks
    /// with progress after each; an exploration cut into chunks explores
    /// exactly as in one go (`sculpt_learn::Exploration`), so a replay of
    /// the saved scenario explores exactly as the session did, and the
    /// stream continues from the session's earlier explorations.
    ///
    /// # Errors
    /// [`SessionError::NothingToExplore`] when P is known; a count of 0 or
    /// above the limit; a full timeline; the learner refusing.
    pub fn explore(
        &mut self,
        episodes: usize,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<(), SessionError> {
        self.explore_with_routes(episodes, &mut |done, of, _| progress(done, of))
    }

    /// [`Session::explore`], passing also the greedy route after each chunk
    /// (`None` before the first; part way through the exploration, before
    /// the step's convergence run), so a front end can draw the route as P
    /// is learnt.
    ///
    /// # Errors
    /// As [`Session::explore`].
    pub fn explore_with_routes(
        &mut self,
        episodes: usize,
        progress: &mut dyn FnMut(usize, usize, Option<&Route>),
    ) -> Result<(), SessionError> {
        if !self.probabilities_learnt() {
            return Err(SessionError::NothingToExplore);
        }
        if episodes == 0 || episodes > self.limits.max_episodes {
            return Err(SessionError::OutOfRange {
                what: "episodes",
                value: episodes as u64,
                expected: format!("1 to {}", self.limits.max_episodes),
            });
        }
        self.check_room()?;
        let label = self.label("explore");
        let step = Step::Explore(episodes, label.clone());
        let mut replayer = self.current.clone();
        let mut curves = self.curves.clone();
        let (scenario, start) = (self.scenario, self.scenario.task().start);
        let result = replayer.explore_with_progress(
            episodes,
            EXPLORE_CHUNKS,
            &label,
            &mut |done, of, learner| {
                if done == 0 {
                    progress(0, of, None);
                } else {
                    let path = learner.greedy_path(start);
                    progress(done, of, Some(&route_of(scenario, &path.states, path.end)));
                }
            },
        );
        curves.absorb(&replayer.take_history());
        let phase = result.map_err(|e| self.refused(e, false))?;
        self.commit(
            Action::Explore(episodes),
            vec![step],
            (replayer, curves),
            phase,
            None,
        );
        self.redo.clear();
        Ok(())
    }

    /// Drops the last step: the learner returns to its state before it.
    ///
    /// # Errors
    /// [`SessionError::NothingToUndo`] at the first step.
    pub fn undo(&mut self) -> Result<(), SessionError> {
        if self.steps.len() < 2 {
            return Err(SessionError::NothingToUndo);
        }
        let route = self.route();
        let undone = self.steps.pop().expect("two steps or more");
        self.redo.push(Undone {
            action: undone.action,
            steps: undone.steps,
            closes: undone.closes,
        });
        self.restore()?;
        self.changed(route);
        Ok(())
    }

    /// Gives the last undone step again.
    ///
    /// # Errors
    /// [`SessionError::NothingToRedo`]; the learner refusing.
    pub fn redo(&mut self) -> Result<(), SessionError> {
        let undone = self.redo.pop().ok_or(SessionError::NothingToRedo)?;
        // The very steps undone, labels included: the state after them is
        // the state undone, bit for bit.
        let result = self.give(
            undone.action.clone(),
            undone.steps.clone(),
            undone.closes.clone(),
        );
        if result.is_err() {
            self.redo.push(undone);
        }
        result
    }

    /// The session's state, by names; the world only if `with_world`
    /// (it is large and changes only when edited).
    pub fn snapshot(&self, with_world: bool) -> Snapshot {
        let task = &self.scenario.task();
        let name = |s: StateId| self.name(s).to_string();
        let target = match self.scenario.target() {
            sculpt_learn::Target::Feature(f) => TargetView::Feature {
                name: self.scenario.world().feature(f).name.clone(),
            },
            sculpt_learn::Target::States => match task.goals.first() {
                Some(&g) => TargetView::ViaPoint { name: name(g) },
                None => TargetView::Nothing,
            },
        };
        Snapshot {
            revision: self.revision,
            scenario: ScenarioView {
                name: self.scenario.name().to_string(),
                description: self.scenario.description().to_string(),
            },
            world: with_world.then(|| self.world.clone()),
            world_revision: self.world_revision,
            task: Some(TaskView {
                start: name(task.start),
                target,
                final_reward: task.final_reward,
                probabilities_learnt: self.probabilities_learnt(),
                rewards: format!("{:?}", self.scenario.model()),
                bounded: self.scenario.model().is_bounded(),
            }),
            learning: Some(self.learning_view()),
            timeline: self.timeline_view(),
        }
    }

    /// The world as the page draws it (built once).
    pub fn world_view(&self) -> &WorldView {
        &self.world
    }

    /// The session as a self-contained scenario (the world inline, the
    /// timeline of the steps in effect, expectations of what holds now:
    /// the route, and where they hold, reaching the target, loop-freedom
    /// and the bounds). `cargo xtask run` replays it to the same route.
    ///
    /// # Errors
    /// [`SessionError::NotSavable`] when the timeline in effect would not
    /// load as a scenario (a feature target before any exploration: a
    /// scenario of it needs an `Explore` step).
    pub fn to_ron(&self) -> Result<String, SessionError> {
        let timeline: Vec<Step> = self.steps.iter().flat_map(|c| c.steps.clone()).collect();
        let last = &self.phase;
        let mut checks = vec![Check::GreedyPath(last.greedy_path.clone())];
        if last.reached_target() {
            checks.push(Check::ReachesTarget);
        }
        if last.looping_from.is_empty() {
            checks.push(Check::LoopFree);
        }
        if last.pairs.iter().all(|r| {
            sculpt_advice::within_bounds(r.user_reward, r.bounds, sculpt_advice::BOUND_NOISE)
        }) {
            checks.push(Check::WithinBounds);
        }
        let expect: Vec<Expectation> = checks
            .into_iter()
            .map(|check| Expectation {
                phase: last.label.clone(),
                check,
            })
            .collect();
        // Only what loads back is saved: the scenario's rules apply, checked
        // on the typed scenario (no text is parsed back).
        let saved = self
            .scenario
            .with_timeline(&timeline, &expect)
            .map_err(|e| SessionError::NotSavable { cause: Box::new(e) })?;
        Ok(saved.to_ron(saved.timeline(), saved.expect()))
    }

    // ---- steps ----

    /// Keeps `replayer` as the last step's checkpoint, and drops the one
    /// that falls out of the recent window unless it is a sparse one.
    fn keep(&mut self, replayer: Replayer<'s>, curves: Curves) {
        let n = self.steps.len();
        self.steps[n - 1].kept = Some((replayer, curves));
        if n > RECENT {
            let old = n - 1 - RECENT;
            if old % SPARSE != 0 {
                self.steps[old].kept = None;
            }
        }
    }

    /// Runs `steps` on `replayer`, moving the learner's history into
    /// `curves` after each; the last phase. A refused step of a loaded
    /// timeline (`loaded`) is the learner's error; of a person's step, by
    /// names.
    fn run(
        &self,
        replayer: &mut Replayer<'s>,
        curves: &mut Curves,
        steps: &[Step],
        loaded: bool,
    ) -> Result<Option<Phase>, SessionError> {
        let mut phase = None;
        for step in steps {
            let result = replayer.step(step);
            curves.absorb(&replayer.take_history());
            phase = result.map_err(|e| self.refused(e, loaded))?.or(phase);
        }
        Ok(phase)
    }

    /// Makes the last step's state current again: its checkpoint, or the
    /// nearest earlier one replayed forward.
    fn restore(&mut self) -> Result<(), SessionError> {
        let last = self.steps.len() - 1;
        let from = (0..=last)
            .rev()
            .find(|&i| self.steps[i].kept.is_some())
            .expect("the first step keeps its checkpoint");
        let (mut replayer, mut curves) = self.steps[from].kept.clone().expect("found above");
        for i in from + 1..=last {
            let steps = self.steps[i].steps.clone();
            self.run(&mut replayer, &mut curves, &steps, true)?;
            self.steps[i].kept = Some((replayer.clone(), curves.clone()));
        }
        let c = &self.steps[last];
        self.phase = replayer.snapshot(&c.label, c.converged);
        self.current = replayer;
        self.curves = curves;
        Ok(())
    }

    fn probabilities_learnt(&self) -> bool {
        matches!(
            self.scenario.probabilities(),
            sculpt_scenario::ProbabilitySource::Learnt { .. }
        )
    }

    fn check_room(&self) -> Result<(), SessionError> {
        if self.steps.len() >= self.limits.max_steps {
            return Err(SessionError::TimelineFull {
                limit: self.limits.max_steps,
            });
        }
        Ok(())
    }

    /// A fresh label `what-N` (N the step's position), unique in the
    /// timeline.
    fn label(&self, what: &str) -> String {
        let mut n = self.steps.len();
        loop {
            let label = format!("{what}-{n}");
            if self.steps.iter().all(|c| c.label != label) {
                return label;
            }
            n += 1;
        }
    }

    /// Runs `steps` on a copy of the current state, and keeps the step if
    /// the learner accepts it.
    fn give(
        &mut self,
        action: Action,
        steps: Vec<Step>,
        closes: Option<(PairId, Vec<StateId>)>,
    ) -> Result<(), SessionError> {
        self.check_room()?;
        let mut replayer = self.current.clone();
        let mut curves = self.curves.clone();
        let phase = self
            .run(&mut replayer, &mut curves, &steps, false)?
            .expect("a step ends with Converge or Explore");
        self.commit(action, steps, (replayer, curves), phase, closes);
        Ok(())
    }

    /// For a recommended pair `(s, a^t)`: the loop `s → t → … → s` that
    /// following it would close under the current greedy policy, if any.
    fn would_close(&self, advice: &Advice) -> Option<(PairId, Vec<StateId>)> {
        let Advice::Pair { state, target } = *advice else {
            return None;
        };
        let k = self.scenario.graph().pair(state, target)?;
        let back = self.current.learner().greedy_path(target);
        let i = back.states.iter().position(|&x| x == state)?;
        let mut cycle = vec![state];
        cycle.extend(&back.states[..i]);
        cycle.push(state);
        Some((k, cycle))
    }

    fn commit(
        &mut self,
        action: Action,
        steps: Vec<Step>,
        (replayer, curves): (Replayer<'s>, Curves),
        phase: Phase,
        closes: Option<(PairId, Vec<StateId>)>,
    ) {
        let route = self.route();
        self.steps.push(Checkpoint {
            label: phase.label.clone(),
            action,
            steps,
            route: route_view(self.scenario, &phase),
            converged: phase.converged,
            kept: None,
            closes,
        });
        self.keep(replayer.clone(), curves.clone());
        self.current = replayer;
        self.curves = curves;
        self.phase = phase;
        self.changed(route);
    }

    fn changed(&mut self, before: Route) {
        self.previous_route = Some(before);
        self.revision += 1;
    }

    // ---- names ----

    fn name(&self, s: StateId) -> &str {
        self.scenario.state_name(s)
    }

    fn resolve(&self, request: &Recommendation) -> Result<Advice, SessionError> {
        sculpt_scenario::by_name::resolve(
            self.scenario.world(),
            self.scenario.graph(),
            self.scenario.task().start,
            request,
        )
        .map_err(SessionError::from)
    }

    fn request_of(&self, advice: &Advice) -> Recommendation {
        self.scenario.recommendation(advice)
    }

    fn not_applicable(&self, s: StateId, t: StateId) -> SessionError {
        sculpt_scenario::Refusal::not_applicable(self.scenario.world(), self.scenario.graph(), s, t)
            .into()
    }

    /// The learner's refusal: of a person's step, by names; of a step of a
    /// loaded timeline (`loaded`), the learner's error.
    fn refused(&self, e: LearnError, loaded: bool) -> SessionError {
        let by_name = |s: u32| self.name(StateId(s)).to_string();
        match e {
            LearnError::Advice(AdviceError::NoPath { from, to }) if !loaded => {
                SessionError::Unreachable {
                    state: by_name(to),
                    from: by_name(from),
                }
            }
            LearnError::Advice(AdviceError::NotApplicable { state, target }) if !loaded => {
                self.not_applicable(StateId(state), StateId(target))
            }
            e => SessionError::Learn(e),
        }
    }

    // ---- views ----

    fn route(&self) -> Route {
        route_view(self.scenario, &self.phase)
    }

    fn learning_view(&self) -> LearningView {
        let (phase, learner) = (&self.phase, self.current.learner());
        let name = |s: StateId| self.name(s).to_string();
        let graph = &self.scenario.graph();
        let states = (0..graph.states() as u32)
            .map(StateId)
            .map(|s| StateView {
                name: name(s),
                v: learner.v(s),
                greedy: learner.greedy_pair(s).map(|k| name(graph.target(k))),
                goal: learner.is_goal(s),
            })
            .collect();
        let pairs = phase
            .pairs
            .iter()
            .map(|r| PairView {
                from: name(r.from),
                to: name(r.to),
                q: r.q,
                p: r.p,
                task_reward: r.task_reward,
                user_reward: r.user_reward,
                bias: r.bias,
                lower: r.bounds.0,
                upper: r.bounds.1,
            })
            .collect();
        LearningView {
            route: route_view(self.scenario, phase).into(),
            previous_route: self.previous_route.clone().map(RouteView::from),
            sweeps: phase.sweeps,
            converged: phase.converged,
            executions: phase.executions,
            goals: phase.goals.iter().map(|&s| name(s)).collect(),
            states,
            pairs,
            neutralised: self.neutralised(),
            curves: self
                .curves
                .views(self.scenario.graph(), &|s| self.name(s).to_string()),
        }
    }

    /// Recommended pairs (positive bias) that are not their state's greedy
    /// action, and the loop each would close.
    fn neutralised(&self) -> Vec<NeutralisedView> {
        if !self.scenario.model().is_bounded() {
            return Vec::new();
        }
        let learner = self.current.learner();
        let graph = &self.scenario.graph();
        let name = |s: StateId| self.name(s).to_string();
        (0..graph.pair_count())
            .map(|k| PairId(k as u32))
            .filter(|&k| {
                learner.bias().get(k) > 0 && learner.greedy_pair(graph.source(k)) != Some(k)
            })
            .map(|k| {
                let (s, t) = (graph.source(k), graph.target(k));
                let greedy = learner.greedy_pair(s).map(|g| graph.target(g));
                let loop_closed = self
                    .steps
                    .iter()
                    .rev()
                    .find_map(|c| c.closes.as_ref().filter(|(p, _)| *p == k))
                    .map(|(_, cycle)| cycle.iter().map(|&x| name(x)).collect::<Vec<_>>());
                let held = Neutralised {
                    state: name(s),
                    action: name(t),
                    greedy: greedy.map(name),
                    closes_loop: loop_closed,
                    user_reward: learner.user_reward(k),
                    upper_bound: learner.bounds(k).1,
                };
                NeutralisedView {
                    text: held.to_string(),
                    held,
                }
            })
            .collect()
    }

    fn timeline_view(&self) -> TimelineView {
        let step_view = |c: &Checkpoint<'s>| StepView {
            label: c.label.clone(),
            action: self.action_view(&c.action, &c.steps),
            route: Some(c.route.clone().into()),
        };
        TimelineView {
            steps: self.steps.iter().map(step_view).collect(),
            redo: self
                .redo
                .iter()
                .rev()
                .map(|u| StepView {
                    label: u.steps.last().map(phase_label).unwrap_or_default(),
                    action: self.action_view(&u.action, &u.steps),
                    route: None,
                })
                .collect(),
            can_undo: self.steps.len() > 1,
        }
    }

    fn action_view(&self, action: &Action, steps: &[Step]) -> ActionView {
        match action {
            Action::Start => ActionView::Start,
            Action::Advise(request, _) => ActionView::Advice {
                advice: request.clone(),
            },
            Action::Explore(n) => ActionView::Explore { episodes: *n },
            Action::Loaded => ActionView::Scenario {
                steps: steps
                    .iter()
                    .map(|s| NamedStep::of(self.scenario.world(), s))
                    .collect(),
            },
        }
    }
}

fn route_view(scenario: &Scenario, phase: &Phase) -> Route {
    route_of(scenario, &phase.greedy_path, phase.end)
}

/// A greedy route by via-point names.
fn route_of(scenario: &Scenario, states: &[StateId], end: PathEnd) -> Route {
    scenario.route(states, end)
}

/// Splits a scenario's timeline into groups that each end with a phase
/// step (`Converge`, `Explore`); trailing steps after the last phase get a
/// `Converge` of their own.
fn groups(timeline: &[Step]) -> Vec<Vec<Step>> {
    let mut groups = Vec::new();
    let mut group = Vec::new();
    for step in timeline {
        group.push(step.clone());
        if matches!(step, Step::Converge(_) | Step::Explore(..)) {
            groups.push(std::mem::take(&mut group));
        }
    }
    if !group.is_empty() {
        let mut label = "final".to_string();
        while timeline
            .iter()
            .any(|s| matches!(s, Step::Converge(l) | Step::Explore(_, l) if *l == label))
        {
            label.push('\'');
        }
        group.push(Step::Converge(label));
        groups.push(group);
    }
    groups
}

/// The label of a phase step.
fn phase_label(step: &Step) -> String {
    match step {
        Step::Converge(l) | Step::Explore(_, l) => l.clone(),
        _ => String::new(),
    }
}

/// At most `max_steps` groups: the first ones folded into one (the start,
/// which cannot be undone), so that a saved session opens with room.
fn fold(mut groups: Vec<Vec<Step>>, max_steps: usize) -> Vec<Vec<Step>> {
    let max = max_steps.max(1);
    if groups.len() <= max {
        return groups;
    }
    let rest = groups.split_off(groups.len() - (max - 1));
    let mut first: Vec<Step> = groups.into_iter().flatten().collect();
    first.shrink_to_fit();
    let mut folded = vec![first];
    folded.extend(rest);
    folded
}

/// Refuses a scenario whose own budgets exceed the session's limits
/// (before any learning: an uploaded timeline must not run for hours).
fn check_budgets(
    scenario: &Scenario,
    opening: Opening,
    limits: &SessionLimits,
) -> Result<(), SessionError> {
    let out = |what: &'static str, value: usize, max: usize| SessionError::OutOfRange {
        what,
        value: value as u64,
        expected: format!("at most {max} in a session"),
    };
    if scenario.params().max_sweeps > limits.max_sweeps {
        return Err(out(
            "learning.max_sweeps",
            scenario.params().max_sweeps,
            limits.max_sweeps,
        ));
    }
    if opening == Opening::KeepTimeline {
        let steps = scenario.timeline();
        if steps.len() > 8 * limits.max_steps {
            return Err(out("timeline steps", steps.len(), 8 * limits.max_steps));
        }
        for step in steps {
            match *step {
                Step::Explore(n, _) if n > limits.max_episodes => {
                    return Err(out("Explore episodes", n, limits.max_episodes));
                }
                Step::Sweeps(n) if n > limits.max_sweeps => {
                    return Err(out("Sweeps", n, limits.max_sweeps));
                }
                _ => {}
            }
        }
    }
    Ok(())
}

/// The error for an unknown via-point `name`, with the closest known names
/// ([`sculpt_topo::closest_names`]); a name too long to be a typo is
/// shortened in the message.
pub(crate) fn unknown<'a>(name: &str, known: impl Iterator<Item = &'a String>) -> SessionError {
    sculpt_scenario::by_name::unknown(name, known.map(String::as_str)).into()
}
