//! The session: one checkpoint of the replayer per timeline step.

use std::collections::HashMap;

use sculpt_advice::{Advice, AdviceError, PairId, StateId};
use sculpt_learn::{LearnError, PathEnd};
use sculpt_scenario::{Check, Expectation, Phase, Replayer, Scenario, Step};

use crate::SessionError;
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
    /// Episodes one exploration request may ask for.
    pub max_episodes: usize,
}

impl Default for SessionLimits {
    fn default() -> Self {
        SessionLimits {
            max_steps: 500,
            max_episodes: 100_000,
        }
    }
}

/// What a person did in one timeline step.
#[derive(Clone, Debug, PartialEq)]
enum Action {
    /// The scenario's first phase (or a fresh convergence).
    Start,
    /// A recommendation, by names and resolved.
    Advise(AdviceRequest, Advice),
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

/// Curves of advised pairs a snapshot carries (the most recently advised).
pub const MAX_CURVES: usize = 24;
/// Points per curve a snapshot carries at most.
pub const MAX_CURVE_POINTS: usize = 200;

/// Keeps every k-th point of a curve (and its last) so that at most
/// [`MAX_CURVE_POINTS`] remain.
fn thin(c: CurveView) -> CurveView {
    let n = c.sweeps.len();
    if n <= MAX_CURVE_POINTS {
        return c;
    }
    let k = n.div_ceil(MAX_CURVE_POINTS - 1);
    let keep = |i: usize| i % k == 0 || i == n - 1;
    let pick = |v: &[f64]| -> Vec<f64> {
        v.iter()
            .enumerate()
            .filter(|&(i, _)| keep(i))
            .map(|(_, &x)| x)
            .collect()
    };
    CurveView {
        sweeps: c
            .sweeps
            .iter()
            .enumerate()
            .filter(|&(i, _)| keep(i))
            .map(|(_, &x)| x)
            .collect(),
        user_reward: pick(&c.user_reward),
        q: pick(&c.q),
        ..c
    }
}

/// An exploration request runs as at most this many `Explore` steps, with
/// progress after each.
const EXPLORE_CHUNKS: usize = 20;

/// A timeline step, and (for some steps) the learner's state after it.
#[derive(Clone, Debug)]
struct Checkpoint<'s> {
    label: String,
    action: Action,
    /// The scenario steps it replays, ending with a phase step.
    steps: Vec<Step>,
    /// The greedy route after it.
    route: RouteView,
    /// Whether its convergence run met the tolerance.
    converged: bool,
    /// The replayer after it, if this checkpoint keeps one.
    replayer: Option<Replayer<'s>>,
    /// A recommended pair `(s, a^t)` whose target's greedy route, when it
    /// was given, came back to `s`: the loop it would have closed.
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
    redo: Vec<Action>,
    revision: u64,
    world_revision: u64,
    previous_route: Option<RouteView>,
    world: WorldView,
    index: HashMap<String, StateId>,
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
        let index = scenario
            .world
            .via_points()
            .iter()
            .enumerate()
            .map(|(i, v)| (v.name.clone(), StateId(i as u32)))
            .collect();
        let mut replayer = Replayer::new(scenario)?;
        replayer.keep_phases(false);
        let placeholder = replayer.snapshot("", false);
        let mut session = Session {
            scenario,
            limits: *limits,
            steps: Vec::new(),
            current: replayer.clone(),
            phase: placeholder,
            redo: Vec::new(),
            revision: 0,
            world_revision: 0,
            previous_route: None,
            world: crate::draft::world_view(&scenario.world),
            index,
        };
        let groups = match opening {
            Opening::Fresh => vec![vec![Step::Converge("initial".into())]],
            Opening::KeepTimeline => groups(&scenario.timeline),
        };
        for (g, group) in groups.into_iter().enumerate() {
            let mut phase = None;
            for step in &group {
                let index = scenario.timeline.iter().position(|s| s == step);
                phase = replayer
                    .step(step)
                    .map_err(|e| session.refused(e, index))?
                    .or(phase);
            }
            let phase = phase.expect("every group ends with a phase step");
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
                replayer: None,
                closes: None,
            });
            session.keep(replayer.clone());
            session.current = replayer.clone();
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
    pub fn advise(&mut self, request: &AdviceRequest) -> Result<(), SessionError> {
        let advice = self.resolve(request)?;
        self.push(Action::Advise(request.clone(), advice))?;
        self.redo.clear();
        Ok(())
    }

    /// Explores `episodes` episodes in the simulator (P learnt), calling
    /// `progress(done, of)` as they run, and re-converges. Clears the redo
    /// list.
    ///
    /// The episodes run in up to 20 chunks, each an `Explore` step of the
    /// saved timeline (label `explore-N-1`, `explore-N-2`, …, the last
    /// `explore-N`) converged after it, so the progress is real and a replay
    /// of the saved scenario explores exactly as the session did. (One
    /// `Explore(n)` step and the same `n` episodes in chunks are different
    /// random explorations.)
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
    /// (`None` before the first), so a front end can draw the route as P is
    /// learnt.
    ///
    /// # Errors
    /// As [`Session::explore`].
    pub fn explore_with_routes(
        &mut self,
        episodes: usize,
        progress: &mut dyn FnMut(usize, usize, Option<&RouteView>),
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
        // In up to EXPLORE_CHUNKS chunks, each an `Explore` step of its own
        // (so progress is real and the saved timeline replays them as
        // given); the last carries the step's label.
        let chunk = episodes.div_ceil(EXPLORE_CHUNKS);
        let mut replayer = self.current.clone();
        let (mut steps, mut done, mut phase) = (Vec::new(), 0, None);
        progress(0, episodes, None);
        while done < episodes {
            let n = chunk.min(episodes - done);
            done += n;
            let part = if done == episodes {
                label.clone()
            } else {
                format!("{label}-{}", steps.len() + 1)
            };
            let step = Step::Explore(n, part);
            let chunk_phase = replayer.step(&step).map_err(|e| self.refused(e, None))?;
            steps.push(step);
            if let Some(p) = &chunk_phase {
                progress(done, episodes, Some(&route_view(self.scenario, p)));
            }
            phase = chunk_phase;
        }
        let phase = phase.expect("at least one episode");
        self.commit(Action::Explore(episodes), steps, replayer, phase, None);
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
        self.redo.push(undone.action);
        self.restore()?;
        self.changed(route);
        Ok(())
    }

    /// Gives the last undone step again.
    ///
    /// # Errors
    /// [`SessionError::NothingToRedo`]; the learner refusing.
    pub fn redo(&mut self) -> Result<(), SessionError> {
        let action = self.redo.pop().ok_or(SessionError::NothingToRedo)?;
        let result = match &action {
            Action::Explore(n) => {
                let mut redo = std::mem::take(&mut self.redo);
                let result = self.explore(*n, &mut |_, _| {});
                std::mem::swap(&mut self.redo, &mut redo);
                result
            }
            other => self.push(other.clone()),
        };
        if result.is_err() {
            self.redo.push(action);
        }
        result
    }

    /// The session's state, by names; the world only if `with_world`
    /// (it is large and changes only when edited).
    pub fn snapshot(&self, with_world: bool) -> Snapshot {
        let task = &self.scenario.task;
        let name = |s: StateId| self.name(s).to_string();
        let target = match self.scenario.target {
            sculpt_learn::Target::Feature(f) => TargetView::Feature {
                name: self.scenario.world.feature(f).name.clone(),
            },
            sculpt_learn::Target::States => match task.goals.first() {
                Some(&g) => TargetView::ViaPoint { name: name(g) },
                None => TargetView::Nothing,
            },
        };
        Snapshot {
            revision: self.revision,
            scenario: ScenarioView {
                name: self.scenario.name.clone(),
                description: self.scenario.description.clone(),
            },
            world: with_world.then(|| self.world.clone()),
            world_revision: self.world_revision,
            task: Some(TaskView {
                start: name(task.start),
                target,
                final_reward: task.final_reward,
                probabilities_learnt: self.probabilities_learnt(),
                rewards: format!("{:?}", self.scenario.model),
                bounded: self.scenario.model.is_bounded(),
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
    pub fn to_ron(&self) -> String {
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
        self.scenario.to_ron(&timeline, &expect)
    }

    // ---- steps ----

    /// Keeps `replayer` as the last step's checkpoint, and drops the one
    /// that falls out of the recent window unless it is a sparse one.
    fn keep(&mut self, replayer: Replayer<'s>) {
        let n = self.steps.len();
        self.steps[n - 1].replayer = Some(replayer);
        if n > RECENT {
            let old = n - 1 - RECENT;
            if old % SPARSE != 0 {
                self.steps[old].replayer = None;
            }
        }
    }

    /// Makes the last step's state current again: its checkpoint, or the
    /// nearest earlier one replayed forward.
    fn restore(&mut self) -> Result<(), SessionError> {
        let last = self.steps.len() - 1;
        let from = (0..=last)
            .rev()
            .find(|&i| self.steps[i].replayer.is_some())
            .expect("the first step keeps its checkpoint");
        let mut replayer = self.steps[from].replayer.clone().expect("found above");
        for i in from + 1..=last {
            for step in self.steps[i].steps.clone() {
                replayer.step(&step).map_err(|e| self.refused(e, None))?;
            }
            self.steps[i].replayer = Some(replayer.clone());
        }
        let c = &self.steps[last];
        self.phase = replayer.snapshot(&c.label, c.converged);
        self.current = replayer;
        Ok(())
    }

    fn probabilities_learnt(&self) -> bool {
        matches!(
            self.scenario.probabilities,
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

    /// Gives an advice step (or a loaded group again) on a copy of the
    /// current state, and keeps it if the learner accepts it.
    fn push(&mut self, action: Action) -> Result<(), SessionError> {
        self.check_room()?;
        let Action::Advise(_, advice) = &action else {
            return Err(SessionError::InvalidEdit {
                message: "only advice and exploration can be redone".into(),
            });
        };
        let label = self.label("advice");
        let steps = vec![Step::Advise(*advice), Step::Converge(label.clone())];
        let closes = self.would_close(advice);
        let mut replayer = self.current.clone();
        let mut phase = None;
        for step in &steps {
            phase = replayer.step(step).map_err(|e| self.refused(e, None))?;
        }
        let phase = phase.expect("the step list ends with Converge");
        self.commit(action, steps, replayer, phase, closes);
        Ok(())
    }

    /// For a recommended pair `(s, a^t)`: the loop `s → t → … → s` that
    /// following it would close under the current greedy policy, if any.
    fn would_close(&self, advice: &Advice) -> Option<(PairId, Vec<StateId>)> {
        let Advice::Pair { state, target } = *advice else {
            return None;
        };
        let k = self.scenario.graph.pair(state, target)?;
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
        replayer: Replayer<'s>,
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
            replayer: None,
            closes,
        });
        self.keep(replayer.clone());
        self.current = replayer;
        self.phase = phase;
        self.changed(route);
    }

    fn changed(&mut self, before: RouteView) {
        self.previous_route = Some(before);
        self.revision += 1;
    }

    // ---- names ----

    fn name(&self, s: StateId) -> &str {
        self.scenario.state_name(s)
    }

    fn state(&self, name: &str) -> Result<StateId, SessionError> {
        self.index
            .get(name)
            .copied()
            .ok_or_else(|| SessionError::UnknownViaPoint {
                name: name.to_string(),
                known: closest(name, self.index.keys()),
            })
    }

    fn resolve(&self, request: &AdviceRequest) -> Result<Advice, SessionError> {
        match request {
            AdviceRequest::Pair { pair: [from, to] } => {
                let (s, t) = (self.state(from)?, self.state(to)?);
                if self.scenario.graph.pair(s, t).is_none() {
                    return Err(self.not_applicable(s, t));
                }
                Ok(Advice::Pair {
                    state: s,
                    target: t,
                })
            }
            AdviceRequest::State { state, from } => {
                let s = self.state(state)?;
                let f = from.as_deref().map(|f| self.state(f)).transpose()?;
                if f.unwrap_or(self.scenario.task.start) == s {
                    return Err(SessionError::EmptyRecommendation {
                        state: state.clone(),
                    });
                }
                Ok(Advice::State { state: s, from: f })
            }
        }
    }

    fn request_of(&self, advice: &Advice) -> AdviceRequest {
        let name = |s: StateId| self.name(s).to_string();
        match *advice {
            Advice::Pair { state, target } => AdviceRequest::Pair {
                pair: [name(state), name(target)],
            },
            Advice::State { state, from } => AdviceRequest::State {
                state: name(state),
                from: from.map(name),
            },
        }
    }

    fn not_applicable(&self, s: StateId, t: StateId) -> SessionError {
        SessionError::NotApplicable {
            from: self.name(s).to_string(),
            to: self.name(t).to_string(),
            applicable: self
                .scenario
                .graph
                .targets(s)
                .iter()
                .map(|&x| self.name(StateId(x)).to_string())
                .collect(),
        }
    }

    /// The learner's refusal, by names; a step of the loaded timeline
    /// (`index`) is reported at its place in the file.
    fn refused(&self, e: LearnError, index: Option<usize>) -> SessionError {
        let by_name = |s: u32| self.name(StateId(s)).to_string();
        match e {
            LearnError::Advice(AdviceError::NoPath { from, to }) if index.is_none() => {
                SessionError::Unreachable {
                    state: by_name(to),
                    from: by_name(from),
                }
            }
            LearnError::Advice(AdviceError::NotApplicable { state, target }) if index.is_none() => {
                self.not_applicable(StateId(state), StateId(target))
            }
            e => SessionError::Learn(e),
        }
    }

    // ---- views ----

    fn route(&self) -> RouteView {
        route_view(self.scenario, &self.phase)
    }

    fn learning_view(&self) -> LearningView {
        let (phase, learner) = (&self.phase, self.current.learner());
        let name = |s: StateId| self.name(s).to_string();
        let graph = &self.scenario.graph;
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
            route: route_view(self.scenario, phase),
            previous_route: self.previous_route.clone(),
            sweeps: phase.sweeps,
            converged: phase.converged,
            executions: phase.executions,
            goals: phase.goals.iter().map(|&s| name(s)).collect(),
            states,
            pairs,
            neutralised: self.neutralised(),
            curves: self.curves(),
        }
    }

    /// Recommended pairs (positive bias) that are not their state's greedy
    /// action, and the loop each would close.
    fn neutralised(&self) -> Vec<NeutralisedView> {
        if !self.scenario.model.is_bounded() {
            return Vec::new();
        }
        let learner = self.current.learner();
        let graph = &self.scenario.graph;
        let name = |s: StateId| self.name(s).to_string();
        (0..graph.pair_count())
            .map(|k| PairId(k as u32))
            .filter(|&k| learner.bias().get(k) > 0 && learner.greedy_pair(graph.source(k)) != Some(k))
            .map(|k| {
                let (s, t) = (graph.source(k), graph.target(k));
                let greedy = learner.greedy_pair(s).map(|g| graph.target(g));
                let loop_closed = self
                    .steps
                    .iter()
                    .rev()
                    .find_map(|c| c.closes.as_ref().filter(|(p, _)| *p == k))
                    .map(|(_, cycle)| cycle.iter().map(|&x| name(x)).collect::<Vec<_>>());
                let (r, (_, upper)) = (learner.user_reward(k), learner.bounds(k));
                let held = format!(
                    "the bound holds r_v({}, a^{}) = {r:.4} below U = {upper:.4}",
                    name(s),
                    name(t)
                );
                let reason = match (&loop_closed, greedy) {
                    (Some(cycle), _) => format!(
                        "neutralised by the bound: when it was given, following it would have closed the loop {}; {held}",
                        cycle.join(" → ")
                    ),
                    (None, Some(g)) => format!(
                        "neutralised by the bound: a^{} stays greedy at {}; {held}",
                        name(g),
                        name(s)
                    ),
                    (None, None) => format!("neutralised by the bound; {held}"),
                };
                NeutralisedView {
                    from: name(s),
                    to: name(t),
                    greedy: greedy.map(name),
                    loop_closed,
                    reason,
                }
            })
            .collect()
    }

    /// The per-sweep history of the advised pairs: the last
    /// [`MAX_CURVES`] advised, each thinned to at most
    /// [`MAX_CURVE_POINTS`] points (every k-th row, the last always kept),
    /// so that a snapshot stays small however long the session.
    fn curves(&self) -> Vec<CurveView> {
        let learner = self.current.learner();
        let graph = &self.scenario.graph;
        let mut by_pair: Vec<(PairId, CurveView)> = Vec::new();
        for row in learner.history() {
            let at = match by_pair.iter().position(|(k, _)| *k == row.pair) {
                Some(i) => i,
                None => {
                    by_pair.push((
                        row.pair,
                        CurveView {
                            from: self.name(graph.source(row.pair)).to_string(),
                            to: self.name(graph.target(row.pair)).to_string(),
                            sweeps: Vec::new(),
                            user_reward: Vec::new(),
                            q: Vec::new(),
                        },
                    ));
                    by_pair.len() - 1
                }
            };
            let curve = &mut by_pair[at].1;
            curve.sweeps.push(row.sweep);
            curve.user_reward.push(row.user_reward);
            curve.q.push(row.q);
        }
        let skip = by_pair.len().saturating_sub(MAX_CURVES);
        by_pair
            .into_iter()
            .skip(skip)
            .map(|(_, c)| thin(c))
            .collect()
    }

    fn timeline_view(&self) -> TimelineView {
        let step_view = |c: &Checkpoint<'s>| StepView {
            label: c.label.clone(),
            action: self.action_view(&c.action, &c.steps),
            route: Some(c.route.clone()),
        };
        TimelineView {
            steps: self.steps.iter().map(step_view).collect(),
            redo: self
                .redo
                .iter()
                .rev()
                .map(|a| StepView {
                    label: String::new(),
                    action: self.action_view(a, &[]),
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
                steps: steps.iter().map(|s| self.describe_step(s)).collect(),
            },
        }
    }

    fn describe_step(&self, step: &Step) -> String {
        match step {
            Step::Converge(label) => format!("converge ({label})"),
            Step::Sweeps(n) => format!("{n} sweeps"),
            Step::Explore(n, label) => format!("explore {n} episodes ({label})"),
            Step::Advise(a) => format!("advise {}", self.scenario.describe(a)),
        }
    }
}

fn route_view(scenario: &Scenario, phase: &Phase) -> RouteView {
    let name = |s: StateId| scenario.state_name(s).to_string();
    RouteView {
        states: phase.greedy_path.iter().map(|&s| name(s)).collect(),
        end: match phase.end {
            PathEnd::Goal => RouteEndView::Goal,
            PathEnd::Loop(s) => RouteEndView::Loop { at: name(s) },
            PathEnd::DeadEnd => RouteEndView::DeadEnd,
        },
    }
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

/// Up to three known names closest to `name` (by edit distance), for a
/// hint.
pub(crate) fn closest<'a>(name: &str, known: impl Iterator<Item = &'a String>) -> Vec<String> {
    let mut scored: Vec<(usize, &String)> = known.map(|k| (distance(name, k), k)).collect();
    scored.sort();
    let limit = name.chars().count().max(3) / 2 + 1;
    scored
        .into_iter()
        .filter(|(d, _)| *d <= limit)
        .take(3)
        .map(|(_, k)| k.clone())
        .collect()
}

/// Levenshtein distance in characters.
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let next = (row[j] + 1)
                .min(row[j + 1] + 1)
                .min(diagonal + usize::from(ca != cb));
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}
