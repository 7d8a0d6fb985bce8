//! LEARN-WITH-USER-REWARDS (the paper's Table 1) for one task.

use std::collections::{BTreeMap, HashSet};

use rayon::prelude::*;
use sculpt_advice::{Advice, Bias, Graph, PairContext, PairId, RewardModel, StateId, potentials};

use crate::{LearnError, LearnParams, Probabilities, Task, Update};

/// What one sweep changed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepReport {
    /// The sweep's number, from 1.
    pub sweep: usize,
    /// `max |ΔQ|` over all pairs.
    pub max_dq: f64,
    /// `max |Δr_v|` over all pairs.
    pub max_drv: f64,
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunReport {
    /// Sweeps run by this call.
    pub sweeps: usize,
    /// Whether the tolerance was met (otherwise the budget ran out).
    pub converged: bool,
    /// The last sweep's changes.
    pub last: SweepReport,
}

/// One row of the per-sweep history of a tracked pair (what the paper's
/// Figures 5 and 6 plot).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HistoryRow {
    /// The learner's sweep count when the row was recorded (rows are
    /// recorded when a pair is first tracked, and after every sweep).
    pub sweep: usize,
    /// The pair.
    pub pair: PairId,
    /// Its smoothed user reward `r_v^i`.
    pub user_reward: f64,
    /// Its `Q`.
    pub q: f64,
    /// Its bias.
    pub bias: i64,
}

/// How a greedy path ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathEnd {
    /// At a goal.
    Goal,
    /// It came back to this state: a loop.
    Loop(StateId),
    /// At a non-goal state with no applicable action.
    DeadEnd,
}

/// The greedy policy followed from a state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GreedyPath {
    /// The states visited, the start first, without the repeated state of a
    /// loop.
    pub states: Vec<StateId>,
    /// How it ended.
    pub end: PathEnd,
}

impl GreedyPath {
    /// Whether it reached a goal without repeating a state.
    pub fn reaches_goal(&self) -> bool {
        self.end == PathEnd::Goal
    }
}

/// The learner of one task: its `Q`, bias and user-reward tables.
///
/// A sweep updates every state-action pair `(s, a^t)` once (Table 1, as read
/// in docs/readings.md):
/// 1. the user reward `r_v` from the bias and the current `Q` through the
///    [`RewardModel`], smoothed: `r_v^i = r_v^(i−1) + α_v (r_v − r_v^(i−1))`;
///    the composite reward `r = r_τ + r_v^i`;
/// 2. `δ_succ = r + γ max_b Q(t, b)` and `δ_fail = γ Q(s, a^t)` (a failed
///    controller leaves the robot at `s`);
/// 3. `Q(s, a^t) ← P δ_succ + (1 − P) δ_fail`.
///
/// Goals are absorbing (value 0, no actions); a non-goal state without
/// actions has value 0. `Q` starts at 0. Ties in the greedy policy go to the
/// lowest action index (lowest target). Everything is deterministic:
/// synchronous sweeps run in parallel over states but each value depends only
/// on the previous sweep.
///
/// Numerics: the fixed point is reached geometrically, `Q` at a rate of at
/// most γ per sweep and the smoothed user rewards at about `1 − α_v`;
/// "converged" means the largest changes in a sweep are below `tolerance`,
/// so values are within about `tolerance / (1 − max(γ, 1 − α_v))` of the
/// fixed point.
///
/// Memory: 8 bytes of `Q` per pair and 26 per state, plus the graph and
/// the success probabilities (owned by the caller); bias and user rewards are
/// stored only for the states that received advice (and, for potential
/// shaping, one potential per state).
#[derive(Clone, Debug)]
pub struct TaskLearner<'g> {
    graph: &'g Graph,
    task: Task,
    params: LearnParams,
    model: RewardModel,
    /// Per state: is it a goal.
    goal: Vec<bool>,
    /// Per state: the task reward of a transition into it (R, avoid).
    into_reward: Vec<f64>,
    /// Intermediate task rewards, by pair.
    extra: BTreeMap<u32, f64>,
    /// Per state: does its row need the general update (advice or
    /// intermediate rewards).
    special: Vec<bool>,
    special_rows: Vec<u32>,
    q: Vec<f64>,
    /// Per state: `r_into(s) + γ V(s)`, what a transition into `s` is worth
    /// before user and intermediate rewards: the one value a predecessor's
    /// update reads (one random access per pair).
    w: Vec<f64>,
    /// The next sweep's `w` (synchronous mode).
    w_next: Vec<f64>,
    bias: Bias,
    /// Smoothed user rewards, by pair (advised rows only).
    rv: BTreeMap<u32, f64>,
    /// Potential-shaping potentials (only for `RewardModel::Potential`).
    phi: Option<Vec<f64>>,
    sweeps: usize,
    tracked: Vec<PairId>,
    history: Vec<HistoryRow>,
}

/// Rows of this many states are one parallel work item.
const CHUNK: usize = 4096;

impl<'g> TaskLearner<'g> {
    /// A learner for `task` on `graph`, with `Q = 0` and no advice.
    ///
    /// # Errors
    /// Invalid parameters, reward model or task.
    pub fn new(
        graph: &'g Graph,
        task: Task,
        params: LearnParams,
        model: RewardModel,
    ) -> Result<Self, LearnError> {
        params.validate()?;
        model.validate()?;
        task.validate(graph)?;
        let n = graph.states();
        let mut goal = vec![false; n];
        let mut into_reward = vec![0.0; n];
        for &g in &task.goals {
            goal[g.get()] = true;
            into_reward[g.get()] += task.final_reward;
        }
        for &(s, r) in &task.avoid {
            into_reward[s.get()] += r;
        }
        let mut extra = BTreeMap::new();
        for &(s, t, r) in &task.intermediate {
            *extra.entry(graph.applicable(s, t)?.0).or_insert(0.0) += r;
        }
        let mut learner = TaskLearner {
            graph,
            task,
            params,
            model,
            goal,
            into_reward,
            extra,
            special: vec![false; n],
            special_rows: Vec::new(),
            q: vec![0.0; graph.pair_count()],
            w: Vec::new(),
            w_next: Vec::new(),
            bias: Bias::new(),
            rv: BTreeMap::new(),
            phi: None,
            sweeps: 0,
            tracked: Vec::new(),
            history: Vec::new(),
        };
        learner.refresh_special();
        learner.recompute_w();
        Ok(learner)
    }

    /// Bytes of heap this learner owns (its tables; not the graph nor the
    /// success probabilities, which the caller owns and may share).
    pub fn table_bytes(&self) -> usize {
        use std::mem::size_of;
        let pairs = self.q.capacity() * size_of::<f64>();
        let states = (self.w.capacity() + self.w_next.capacity() + self.into_reward.capacity())
            * size_of::<f64>()
            + (self.goal.capacity() + self.special.capacity()) * size_of::<bool>()
            + self.special_rows.capacity() * size_of::<u32>()
            + self
                .phi
                .as_ref()
                .map_or(0, |p| p.capacity() * size_of::<f64>());
        // B-tree maps: about 40 bytes per entry.
        let sparse = (self.rv.len() + self.extra.len() + self.bias.entries().count()) * 40;
        pairs + states + sparse + self.history.capacity() * size_of::<HistoryRow>()
    }

    /// The graph.
    pub fn graph(&self) -> &'g Graph {
        self.graph
    }

    /// The task.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// The parameters.
    pub fn params(&self) -> &LearnParams {
        &self.params
    }

    /// The reward model.
    pub fn model(&self) -> &RewardModel {
        &self.model
    }

    /// Sweeps run so far.
    pub fn sweeps(&self) -> usize {
        self.sweeps
    }

    /// `Q(k)`.
    pub fn q(&self, k: PairId) -> f64 {
        self.q[k.get()]
    }

    /// All `Q`, in pair order.
    pub fn q_values(&self) -> &[f64] {
        &self.q
    }

    /// `V(s) = max_b Q(s, b)` (0 at goals and dead ends).
    pub fn v(&self, s: StateId) -> f64 {
        if self.goal[s.get()] {
            return 0.0;
        }
        let row = &self.q[self.graph.pairs(s)];
        if row.is_empty() {
            0.0
        } else {
            row.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        }
    }

    fn recompute_w(&mut self) {
        let gamma = self.params.gamma;
        self.w = (0..self.graph.states())
            .map(|s| self.into_reward[s] + gamma * self.v(StateId(s as u32)))
            .collect();
        self.w_next = self.w.clone();
    }

    /// The bias table.
    pub fn bias(&self) -> &Bias {
        &self.bias
    }

    /// Whether `s` is a goal.
    pub fn is_goal(&self, s: StateId) -> bool {
        self.goal[s.get()]
    }

    /// The task reward `r_τ(k)`.
    pub fn task_reward(&self, k: PairId) -> f64 {
        self.into_reward[self.graph.target(k).get()] + self.extra.get(&k.0).copied().unwrap_or(0.0)
    }

    /// The user reward of pair `k` in the composite reward: the smoothed
    /// `r_v^i` (for potential shaping, `γ Φ(t) − Φ(s)`).
    pub fn user_reward(&self, k: PairId) -> f64 {
        match &self.phi {
            Some(phi) => {
                let (s, t) = (self.graph.source(k), self.graph.target(k));
                self.params.gamma * phi[t.get()] - phi[s.get()]
            }
            None => self.rv.get(&k.0).copied().unwrap_or(0.0),
        }
    }

    /// The reward paid when pair `k`'s controller fails and the robot stays
    /// at its source: 0, except under potential shaping, where the
    /// transition `s → s` earns `(γ − 1) Φ(s)`.
    pub fn failure_reward(&self, k: PairId) -> f64 {
        self.phi.as_ref().map_or(0.0, |phi| {
            (self.params.gamma - 1.0) * phi[self.graph.source(k).get()]
        })
    }

    /// The bounds on pair `k`'s user reward at the current `Q`:
    /// `(lower, upper)` = `(−max_b Q(s, b) − r_τ, (1 − γ) Q(s, a) − r_τ)`.
    pub fn bounds(&self, k: PairId) -> (f64, f64) {
        let s = self.graph.source(k);
        let max_q = self
            .graph
            .pairs(s)
            .map(|j| self.q[j])
            .fold(f64::NEG_INFINITY, f64::max);
        let r = self.task_reward(k);
        (
            sculpt_advice::lower_bound(max_q, r),
            sculpt_advice::upper_bound(self.params.gamma, self.q(k), r),
        )
    }

    /// Replaces the goal set (a feature target resolved to via-points). The
    /// values learnt so far are kept; rows of new goals are cleared (goals
    /// are absorbing).
    pub fn set_goals(&mut self, goals: &[StateId]) -> Result<(), LearnError> {
        for &g in goals {
            self.graph.check(g)?;
        }
        let mut goals = goals.to_vec();
        goals.sort_unstable();
        goals.dedup();
        let goals = &goals[..];
        for &g in &self.task.goals {
            self.goal[g.get()] = false;
            self.into_reward[g.get()] -= self.task.final_reward;
        }
        self.task.goals = goals.to_vec();
        for &g in goals {
            self.goal[g.get()] = true;
            self.into_reward[g.get()] += self.task.final_reward;
            for j in self.graph.pairs(g) {
                self.q[j] = 0.0;
            }
        }
        self.refresh_special();
        self.recompute_w();
        Ok(())
    }

    /// Follows the history of pair `k` from now on (see [`Self::history`]).
    pub fn track(&mut self, k: PairId) {
        if !self.tracked.contains(&k) {
            self.tracked.push(k);
            self.record(k);
        }
    }

    /// The per-sweep history of the tracked pairs.
    pub fn history(&self) -> &[HistoryRow] {
        &self.history
    }

    /// Takes the history recorded so far, leaving it empty; the pairs stay
    /// tracked. For callers that keep their own (thinned) record of long
    /// runs: learning is unaffected.
    pub fn take_history(&mut self) -> Vec<HistoryRow> {
        std::mem::take(&mut self.history)
    }

    fn record(&mut self, k: PairId) {
        let row = HistoryRow {
            sweep: self.sweeps,
            pair: k,
            user_reward: self.user_reward(k),
            q: self.q(k),
            bias: self.bias.get(k),
        };
        self.history.push(row);
    }

    /// Takes a piece of advice: a recommended pair updates the bias; a
    /// recommended state is turned into the pairs of a path from `from`
    /// (default: the task's start) to it, each recommended once. The path
    /// is the greedy path of the sub-task "reach s′" (learnt to convergence
    /// by a fresh learner with `R = 1`, no advice, the same `p`), or, if
    /// that sub-task does not converge within the sweep budget or its greedy
    /// path does not reach `s′`, the fewest-hops path of the graph.
    ///
    /// Returns the pairs recommended. The advised pairs are tracked.
    pub fn advise(
        &mut self,
        advice: &Advice,
        p: &Probabilities,
    ) -> Result<Vec<PairId>, LearnError> {
        let pairs = match *advice {
            Advice::Pair { state, target } => vec![self.graph.applicable(state, target)?],
            Advice::State { state, from } => {
                let from = from.unwrap_or(self.task.start);
                self.graph.check(state)?;
                self.graph.check(from)?;
                self.path_to(from, state, p)?
            }
        };
        for &k in &pairs {
            self.bias.recommend_pair(self.graph, k);
        }
        self.refresh_special();
        for &k in &pairs {
            self.track(k);
        }
        Ok(pairs)
    }

    /// The pairs of the path used to recommend state `to` from `from`.
    pub fn path_to(
        &self,
        from: StateId,
        to: StateId,
        p: &Probabilities,
    ) -> Result<Vec<PairId>, LearnError> {
        if from == to {
            return Ok(Vec::new());
        }
        let mut sub = TaskLearner::new(
            self.graph,
            Task::reach(from, to),
            self.params,
            RewardModel::Paper,
        )?;
        let report = sub.run(p)?;
        if report.converged {
            let path = sub.greedy_path(from);
            if path.reaches_goal() {
                return Ok(path
                    .states
                    .windows(2)
                    .map(|w| self.graph.pair(w[0], w[1]).expect("greedy steps are pairs"))
                    .collect());
            }
        }
        Ok(self.graph.fewest_hops(from, to)?)
    }

    fn refresh_special(&mut self) {
        self.special.iter_mut().for_each(|f| *f = false);
        for &k in self.extra.keys() {
            self.special[self.graph.source(PairId(k)).get()] = true;
        }
        for (k, _) in self.bias.entries() {
            self.special[self.graph.source(k).get()] = true;
            if !matches!(self.model, RewardModel::Potential { .. }) {
                self.rv.entry(k.0).or_insert(0.0);
            }
        }
        if let RewardModel::Potential { k } = self.model {
            let mut phi = potentials(k, self.graph, &self.bias);
            // Terminal states (goals, states without actions) keep Φ = 0, as
            // the invariance theorem of shaping requires: their value is
            // fixed at 0 and cannot absorb a shift.
            for (s, v) in phi.iter_mut().enumerate() {
                if self.goal[s] || self.graph.n_actions(StateId(s as u32)) == 0 {
                    *v = 0.0;
                }
            }
            // Shaping touches every pair out of or into a state with Φ ≠ 0.
            for s in 0..self.graph.states() {
                let s_id = StateId(s as u32);
                if phi[s] != 0.0
                    || self
                        .graph
                        .targets(s_id)
                        .iter()
                        .any(|&t| phi[t as usize] != 0.0)
                {
                    self.special[s] = true;
                }
            }
            self.phi = Some(phi);
        }
        self.special_rows = (0..self.graph.states() as u32)
            .filter(|&s| self.special[s as usize])
            .collect();
    }

    /// One sweep over every state-action pair with success probabilities
    /// `p`.
    pub fn sweep(&mut self, p: &Probabilities) -> Result<SweepReport, LearnError> {
        self.check_len(p)?;
        Ok(self.sweep_unchecked(p.as_slice()))
    }

    fn check_len(&self, p: &Probabilities) -> Result<(), LearnError> {
        if p.len() == self.graph.pair_count() {
            Ok(())
        } else {
            Err(LearnError::ProbabilityCount {
                pairs: self.graph.pair_count(),
                got: p.len(),
            })
        }
    }

    fn sweep_unchecked(&mut self, p: &[f64]) -> SweepReport {
        let (max_dq, max_drv) = match self.params.update {
            Update::Synchronous => self.sweep_synchronous(p),
            Update::InPlace => self.sweep_in_place(p),
        };
        self.sweeps += 1;
        for i in 0..self.tracked.len() {
            let k = self.tracked[i];
            self.record(k);
        }
        SweepReport {
            sweep: self.sweeps,
            max_dq,
            max_drv,
        }
    }

    /// A synchronous sweep: plain rows in parallel chunks from the previous
    /// sweep's `w`, then the special rows; returns `(max |ΔQ|, max |Δr_v|)`.
    fn sweep_synchronous(&mut self, p: &[f64]) -> (f64, f64) {
        let gamma = self.params.gamma;
        let (offsets, targets) = self.graph.csr();
        let w_old = &self.w;
        let (goal, special, into) = (&self.goal, &self.special, &self.into_reward);
        // Row-aligned chunks of Q and of the next w.
        let mut chunks = Vec::new();
        let (mut q_rest, mut w_rest) = (&mut self.q[..], &mut self.w_next[..]);
        let n = offsets.len() - 1;
        let mut s0 = 0;
        while s0 < n {
            let s1 = (s0 + CHUNK).min(n);
            let (qa, qb) = q_rest.split_at_mut((offsets[s1] - offsets[s0]) as usize);
            let (wa, wb) = w_rest.split_at_mut(s1 - s0);
            chunks.push((s0, qa, wa));
            (q_rest, w_rest) = (qb, wb);
            s0 = s1;
        }
        let mut max_dq = chunks
            .into_par_iter()
            .map_init(Vec::new, |gathered: &mut Vec<f64>, (s0, qa, wa)| {
                let base = offsets[s0] as usize;
                // Gather the successors' values first: independent
                // loads, many in flight (the random reads dominate).
                let end = base + qa.len();
                gathered.clear();
                gathered.extend(targets[base..end].iter().map(|&t| w_old[t as usize]));
                let mut dq = 0.0f64;
                for (i, w_new) in wa.iter_mut().enumerate() {
                    let s = s0 + i;
                    if goal[s] || special[s] {
                        continue;
                    }
                    let (a, b) = (offsets[s] as usize, offsets[s + 1] as usize);
                    let (best, d) = dense_row(
                        &mut qa[a - base..b - base],
                        gathered[a - base..b - base].iter().copied(),
                        &p[a..b],
                        gamma,
                    );
                    *w_new = into[s] + gamma * best;
                    dq = dq.max(d);
                }
                dq
            })
            .reduce(|| 0.0, f64::max);
        let mut max_drv = 0.0f64;
        for idx in 0..self.special_rows.len() {
            let s = self.special_rows[idx] as usize;
            if self.goal[s] {
                continue;
            }
            let (best, dq, drv) = self.special_row(s, p);
            self.w_next[s] = self.into_reward[s] + gamma * best;
            max_dq = max_dq.max(dq);
            max_drv = max_drv.max(drv);
        }
        std::mem::swap(&mut self.w, &mut self.w_next);
        (max_dq, max_drv)
    }

    /// An in-place sweep, state by state, each row reading the latest `w`.
    fn sweep_in_place(&mut self, p: &[f64]) -> (f64, f64) {
        let gamma = self.params.gamma;
        let (offsets, targets) = self.graph.csr();
        let (mut max_dq, mut max_drv) = (0.0f64, 0.0f64);
        for s in 0..self.graph.states() {
            if self.goal[s] {
                continue;
            }
            let (best, dq, drv) = if self.special[s] {
                self.special_row(s, p)
            } else {
                let (a, b) = (offsets[s] as usize, offsets[s + 1] as usize);
                let w = &self.w;
                let (best, dq) = dense_row(
                    &mut self.q[a..b],
                    targets[a..b].iter().map(|&t| w[t as usize]),
                    &p[a..b],
                    gamma,
                );
                (best, dq, 0.0)
            };
            self.w[s] = self.into_reward[s] + gamma * best;
            max_dq = max_dq.max(dq);
            max_drv = max_drv.max(drv);
        }
        (max_dq, max_drv)
    }

    /// The general update of one row (advice, intermediate rewards):
    /// user rewards from the row's old `Q`, smoothed; then the Q update.
    /// Reads `w` (the previous sweep's in synchronous mode; the latest in
    /// place).
    fn special_row(&mut self, s: usize, p: &[f64]) -> (f64, f64, f64) {
        let gamma = self.params.gamma;
        let alpha = self.params.alpha_v;
        let range = self.graph.pairs(StateId(s as u32));
        let old: Vec<f64> = self.q[range.clone()].to_vec();
        let max_q = old.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let (mut best, mut max_dq, mut max_drv) = (f64::NEG_INFINITY, 0.0f64, 0.0f64);
        for (idx, k) in range.clone().enumerate() {
            let kid = PairId(k as u32);
            let t = self.graph.target(kid).get();
            let extra = self.extra.get(&(k as u32)).copied().unwrap_or(0.0);
            let r_task = self.into_reward[t] + extra;
            let r_user = match &self.phi {
                Some(phi) => gamma * phi[t] - phi[s],
                None => match self.rv.get(&(k as u32)).copied() {
                    None => 0.0,
                    Some(prev) => {
                        let max_q_other = old
                            .iter()
                            .enumerate()
                            .filter(|&(j, _)| j != idx)
                            .map(|(_, &q)| q)
                            .fold(f64::NEG_INFINITY, f64::max);
                        let ctx = PairContext {
                            bias: self.bias.get(kid),
                            gamma,
                            q: old[idx],
                            max_q_other: if max_q_other.is_finite() {
                                max_q_other
                            } else {
                                0.0
                            },
                            max_q,
                            task_reward: r_task,
                        };
                        let target = self.model.user_reward(&ctx).expect("pairwise model");
                        let next = prev + alpha * (target - prev);
                        max_drv = max_drv.max((next - prev).abs());
                        self.rv.insert(k as u32, next);
                        next
                    }
                },
            };
            let pk = p[k];
            // A failure is a transition from s to s: under potential shaping
            // it earns F(s, s) = (γ − 1) Φ(s), without which shaping would
            // not leave the optimal policy unchanged when P < 1.
            let fail_shaping = self.phi.as_ref().map_or(0.0, |phi| (gamma - 1.0) * phi[s]);
            let new =
                pk * (self.w[t] + extra + r_user) + (1.0 - pk) * (fail_shaping + gamma * old[idx]);
            max_dq = max_dq.max((new - old[idx]).abs());
            self.q[k] = new;
            best = best.max(new);
        }
        (if range.is_empty() { 0.0 } else { best }, max_dq, max_drv)
    }

    /// Sweeps until converged (largest changes below the tolerance) or the
    /// sweep budget runs out.
    pub fn run(&mut self, p: &Probabilities) -> Result<RunReport, LearnError> {
        self.check_len(p)?;
        let p = p.as_slice();
        let mut sweeps = 0;
        loop {
            let last = self.sweep_unchecked(p);
            sweeps += 1;
            let converged =
                last.max_dq < self.params.tolerance && last.max_drv < self.params.tolerance;
            if converged || sweeps >= self.params.max_sweeps {
                return Ok(RunReport {
                    sweeps,
                    converged,
                    last,
                });
            }
        }
    }

    /// Like [`Self::run`], and also returns the first sweep (counted by this
    /// run, from 1) after which the greedy path from the task's start was
    /// the same as at the end and never changed again: the sweeps this run
    /// needed to settle on its final route.
    pub fn run_until_stable_path(
        &mut self,
        p: &Probabilities,
    ) -> Result<(RunReport, usize), LearnError> {
        self.check_len(p)?;
        let p = p.as_slice();
        let start = self.task.start;
        let mut sweeps = 0;
        let mut last_path = self.greedy_path(start);
        let mut stable_since = 0;
        loop {
            let last = self.sweep_unchecked(p);
            sweeps += 1;
            let path = self.greedy_path(start);
            if path != last_path {
                stable_since = sweeps;
                last_path = path;
            }
            let converged =
                last.max_dq < self.params.tolerance && last.max_drv < self.params.tolerance;
            if converged || sweeps >= self.params.max_sweeps {
                return Ok((
                    RunReport {
                        sweeps,
                        converged,
                        last,
                    },
                    stable_since.max(1),
                ));
            }
        }
    }

    /// The greedy action at `s`: the pair with the largest `Q`, the lowest
    /// index on a tie. `None` at goals and at states without actions.
    pub fn greedy_pair(&self, s: StateId) -> Option<PairId> {
        if self.goal[s.get()] {
            return None;
        }
        let mut best: Option<(usize, f64)> = None;
        for k in self.graph.pairs(s) {
            if best.is_none_or(|(_, q)| self.q[k] > q) {
                best = Some((k, self.q[k]));
            }
        }
        best.map(|(k, _)| PairId(k as u32))
    }

    /// Follows the greedy policy from `from` until a goal, a repeated state
    /// (a loop) or a dead end.
    pub fn greedy_path(&self, from: StateId) -> GreedyPath {
        walk(
            self.graph,
            from,
            |s| self.goal[s.get()],
            |s| self.greedy_pair(s),
        )
    }
}

/// Follows `next` from `from` on `graph` until a goal, a repeated state (a
/// loop) or a state where `next` gives no pair (a dead end).
pub(crate) fn walk(
    graph: &Graph,
    from: StateId,
    is_goal: impl Fn(StateId) -> bool,
    next: impl Fn(StateId) -> Option<PairId>,
) -> GreedyPath {
    let mut states = vec![from];
    let mut seen = HashSet::from([from]);
    let mut here = from;
    loop {
        if is_goal(here) {
            return GreedyPath {
                states,
                end: PathEnd::Goal,
            };
        }
        let Some(k) = next(here) else {
            return GreedyPath {
                states,
                end: PathEnd::DeadEnd,
            };
        };
        here = graph.target(k);
        if !seen.insert(here) {
            return GreedyPath {
                states,
                end: PathEnd::Loop(here),
            };
        }
        states.push(here);
    }
}

/// The plain update of a row without advice or intermediate rewards, given
/// the successors' `w(t) = r_into(t) + γ V(t)` in row order; returns the
/// row's best new `Q` (0 for an empty row) and its largest change.
#[inline]
fn dense_row(q: &mut [f64], w: impl Iterator<Item = f64>, p: &[f64], gamma: f64) -> (f64, f64) {
    let mut best = f64::NEG_INFINITY;
    let mut dq = 0.0f64;
    for ((qk, w), &pk) in q.iter_mut().zip(w).zip(p) {
        let new = pk * w + (1.0 - pk) * gamma * *qk;
        dq = dq.max((new - *qk).abs());
        *qk = new;
        best = best.max(new);
    }
    (if q.is_empty() { 0.0 } else { best }, dq)
}
