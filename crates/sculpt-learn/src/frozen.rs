//! The composite reward frozen after advice, and whether it is loop-free for
//! an agent that learns it at *its own* discount.
//!
//! LEARN-WITH-USER-REWARDS computes the user reward against its own `Q`:
//! the upper bound `(1 − γ) Q(s, a) − r_τ(s, a)` is a statement about one
//! γ. An agent that is handed the frozen table `r_τ + r_v` and learns it
//! with another discount (a PPO or DQN agent at γ = 0.99, say, on a reward
//! built at 0.9) is not covered by the bound, and can loop. [`FrozenReward`]
//! keeps the table with the probabilities of the world the agent acts in,
//! and decides exactly, for any agent discount, whether the optimal policy
//! of that frozen MDP reaches a goal without repeating a state
//! ([`FrozenReward::loop_free_at`]), and over which discounts around the
//! one it was built at it does ([`FrozenReward::safe_discounts`]).
//!
//! The frozen MDP: states are the via-points, the actions at `s` its pairs
//! `(s, a^t)`; the controller succeeds with `P(t | s, a^t)` and pays
//! `r_τ + r_v` of the pair, or fails, pays nothing (potential shaping: its
//! `(γ − 1) Φ(s)`) and leaves the robot at `s`; goals are absorbing with
//! value 0. Its optimal values satisfy
//! `V(s) = max_a (P (r + γ V(t)) + (1 − P) f) / (1 − γ (1 − P))`, `f` the
//! failure reward (the agent retries or switches after a failure: both give
//! this `V`, and the same greedy actions).

use sculpt_advice::{Graph, PairId, StateId};

use crate::{GreedyPath, LearnError, PathEnd, Probabilities, TaskLearner};

/// Values closer than this, relative to the larger, are a tie (broken by
/// the lowest action index, as the learner's greedy policy is). It is far
/// below the learner's own tolerance, and far above f64 rounding.
pub const TIE: f64 = 1e-12;

/// The spacing of the discounts [`FrozenReward::safe_discounts`] checks.
pub const DISCOUNT_RESOLUTION: f64 = 1e-4;

/// The lattice `k · DISCOUNT_RESOLUTION`, `k = 1 … LATTICE − 1`.
const LATTICE: u32 = 10_000;

/// `r_τ + r_v` of every pair, frozen after advice, with the success
/// probabilities of the world an agent will act in and the discount the
/// user rewards were computed at.
#[derive(Clone, Debug, PartialEq)]
pub struct FrozenReward {
    graph: Graph,
    goal: Vec<bool>,
    task_reward: Vec<f64>,
    user_reward: Vec<f64>,
    /// Paid when the controller fails and the robot stays (0 but for
    /// potential shaping's `(γ − 1) Φ(s)`).
    failure_reward: Vec<f64>,
    p: Probabilities,
    built_at: f64,
}

/// The exact optimum of a [`FrozenReward`] at one agent discount, and
/// where its greedy policy goes.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopCheck {
    /// The agent discount checked.
    pub gamma: f64,
    /// `V(s)` of the optimal policy, per state (goals 0).
    pub values: Vec<f64>,
    /// The greedy pair per state (`None` at goals and at states without
    /// actions); ties within [`TIE`] go to the lowest index.
    pub greedy: Vec<Option<PairId>>,
    /// The states with `V > 0` whose greedy path does not reach a goal
    /// without repeating a state, with how it ends instead.
    pub failing: Vec<(StateId, PathEnd)>,
    /// How many states have `V > 0` (the states the check is about).
    pub checked: usize,
}

impl LoopCheck {
    /// Whether the greedy policy reaches a goal without repeating a state
    /// from every state with `V > 0`.
    pub fn loop_free(&self) -> bool {
        self.failing.is_empty()
    }

    /// The states with `V > 0` whose greedy path runs into a loop.
    pub fn looping_from(&self) -> Vec<StateId> {
        self.failing
            .iter()
            .filter(|(_, end)| matches!(end, PathEnd::Loop(_)))
            .map(|&(s, _)| s)
            .collect()
    }
}

/// The agent discounts, on the lattice of [`DISCOUNT_RESOLUTION`], around
/// the one a [`FrozenReward`] was built at, for which it is loop-free.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SafeDiscounts {
    /// The discount the user rewards were computed at.
    pub built_at: f64,
    /// The lattice's spacing.
    pub resolution: f64,
    /// `[low, high]`: every lattice discount in it, and `built_at`, was
    /// checked and is loop-free. `None` when the reward loops at
    /// `built_at` itself (an unbounded reward model, say).
    pub interval: Option<(f64, f64)>,
    /// The lattice discount just below `low`, checked and not loop-free
    /// (`None` where `low` is the lattice's first point, 1e-4).
    pub fails_below: Option<f64>,
    /// The lattice discount just above `high`, checked and not loop-free
    /// (`None` where `high` is the lattice's last point, 0.9999).
    pub fails_above: Option<f64>,
    /// How many discounts were checked.
    pub checks: usize,
}

impl SafeDiscounts {
    /// Whether `gamma` lies in the interval.
    pub fn contains(&self, gamma: f64) -> bool {
        self.interval
            .is_some_and(|(lo, hi)| gamma >= lo && gamma <= hi)
    }
}

impl std::fmt::Display for SafeDiscounts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.interval {
            None => write!(
                f,
                "none: it loops at the γ it was built at ({})",
                self.built_at
            ),
            Some((lo, hi)) => write!(f, "[{lo}, {hi}] (built at {})", self.built_at),
        }
    }
}

fn check_gamma(gamma: f64) -> Result<(), LearnError> {
    if gamma > 0.0 && gamma < 1.0 {
        Ok(())
    } else {
        Err(LearnError::InvalidParameter {
            name: "gamma",
            value: gamma,
            expected: "an agent discount strictly between 0 and 1",
        })
    }
}

impl FrozenReward {
    /// Freezes the learner's current `r_τ + r_v` (its smoothed user
    /// rewards), built at its γ, for an agent acting in a world with the
    /// success probabilities `p` (the true ones, for an agent in the
    /// simulator; they need not be those the learner used).
    pub fn of(learner: &TaskLearner<'_>, p: &Probabilities) -> Result<FrozenReward, LearnError> {
        let g = learner.graph();
        let pairs = (0..g.pair_count()).map(|k| PairId(k as u32));
        let mut f = FrozenReward::new(
            g.clone(),
            &learner.task().goals,
            pairs.clone().map(|k| learner.task_reward(k)).collect(),
            pairs.clone().map(|k| learner.user_reward(k)).collect(),
            p.clone(),
            learner.params().gamma,
        )?;
        f.failure_reward = pairs.map(|k| learner.failure_reward(k)).collect();
        Ok(f)
    }

    /// A frozen reward from its parts: one task and one user reward per
    /// pair of `graph` (finite), the goals (absorbing), the success
    /// probabilities and the discount the user rewards were built at.
    pub fn new(
        graph: Graph,
        goals: &[StateId],
        task_reward: Vec<f64>,
        user_reward: Vec<f64>,
        p: Probabilities,
        built_at: f64,
    ) -> Result<FrozenReward, LearnError> {
        check_gamma(built_at)?;
        let n = graph.pair_count();
        for (name, v) in [("task_reward", &task_reward), ("user_reward", &user_reward)] {
            if v.len() != n {
                return Err(LearnError::InvalidParameter {
                    name,
                    value: v.len() as f64,
                    expected: "one value per pair of the graph",
                });
            }
            if let Some(&x) = v.iter().find(|x| !x.is_finite()) {
                return Err(LearnError::InvalidParameter {
                    name,
                    value: x,
                    expected: "finite rewards",
                });
            }
        }
        if p.len() != n {
            return Err(LearnError::ProbabilityCount {
                pairs: n,
                got: p.len(),
            });
        }
        let mut goal = vec![false; graph.states()];
        for &s in goals {
            graph.check(s)?;
            goal[s.get()] = true;
        }
        Ok(FrozenReward {
            failure_reward: vec![0.0; n],
            graph,
            goal,
            task_reward,
            user_reward,
            p,
            built_at,
        })
    }

    /// The discount the user rewards were computed at.
    pub fn built_at(&self) -> f64 {
        self.built_at
    }

    /// The state-action graph.
    pub fn graph(&self) -> &Graph {
        &self.graph
    }

    /// The success probabilities of the world the agent acts in.
    pub fn probabilities(&self) -> &Probabilities {
        &self.p
    }

    /// Whether `s` is a goal.
    pub fn is_goal(&self, s: StateId) -> bool {
        self.goal[s.get()]
    }

    /// `r_τ` per pair.
    pub fn task_reward(&self) -> &[f64] {
        &self.task_reward
    }

    /// `r_v` per pair.
    pub fn user_reward(&self) -> &[f64] {
        &self.user_reward
    }

    /// The reward paid when each pair's controller fails (0 but for
    /// potential shaping).
    pub fn failure_reward(&self) -> &[f64] {
        &self.failure_reward
    }

    /// `r_τ + r_v` of pair `k`.
    pub fn composite(&self, k: PairId) -> f64 {
        self.task_reward[k.get()] + self.user_reward[k.get()]
    }

    /// Decides, exactly, whether an agent that learns this frozen reward at
    /// discount `gamma` (in (0, 1)) ends with a greedy policy that reaches
    /// a goal without repeating a state from every state with `V > 0`.
    ///
    /// The optimum is found by policy iteration: each policy is evaluated
    /// exactly (its successor graph is functional, so each chain is solved
    /// backwards and each cycle in closed form), and improved where an
    /// action is better by more than [`TIE`] (relative). It ends at the
    /// optimal policy in finitely many steps, without the tolerance of
    /// value iteration (whose convergence at γ near 1 takes ~1/(1 − γ)
    /// sweeps per digit).
    pub fn loop_free_at(&self, gamma: f64) -> Result<LoopCheck, LearnError> {
        check_gamma(gamma)?;
        Ok(self.check_from(gamma, None))
    }

    /// The interval of agent discounts around [`FrozenReward::built_at`]
    /// for which the frozen reward is loop-free: every lattice discount
    /// `k · 1e-4` from the built one outwards is checked exactly
    /// ([`FrozenReward::loop_free_at`]) until the first that is not, on
    /// each side. It is not `(0, γ]` in general: a myopic agent can be
    /// drawn round a cycle of positive user rewards.
    pub fn safe_discounts(&self) -> SafeDiscounts {
        let mut checks = 1;
        let built = self.check_from(self.built_at, None);
        let mut out = SafeDiscounts {
            built_at: self.built_at,
            resolution: DISCOUNT_RESOLUTION,
            interval: None,
            fails_below: None,
            fails_above: None,
            checks,
        };
        if !built.loop_free() {
            return out;
        }
        let at = |k: u32| f64::from(k) / f64::from(LATTICE);
        // The lattice points on either side of the built discount.
        let below = (self.built_at * f64::from(LATTICE)).ceil() as u32 - 1;
        let above = (self.built_at * f64::from(LATTICE)).floor() as u32 + 1;
        let (mut low, mut high) = (self.built_at, self.built_at);
        let mut warm = built.greedy.clone();
        let mut k = below;
        while k >= 1 {
            checks += 1;
            let c = self.check_from(at(k), Some(&warm));
            if !c.loop_free() {
                out.fails_below = Some(at(k));
                break;
            }
            low = at(k);
            warm = c.greedy;
            k -= 1;
        }
        let mut warm = built.greedy;
        let mut k = above;
        while k < LATTICE {
            checks += 1;
            let c = self.check_from(at(k), Some(&warm));
            if !c.loop_free() {
                out.fails_above = Some(at(k));
                break;
            }
            high = at(k);
            warm = c.greedy;
            k += 1;
        }
        out.interval = Some((low, high));
        out.checks = checks;
        out
    }

    /// `(P (r + γ V(t)) + (1 − P) f) / (1 − γ (1 − P))` of pair `k`.
    fn value_of(&self, k: usize, gamma: f64, v: &[f64]) -> f64 {
        let p = self.p.as_slice()[k];
        let f = self.failure_reward[k];
        let t = self.graph.target(PairId(k as u32)).get();
        let r = self.task_reward[k] + self.user_reward[k];
        (p * (r + gamma * v[t]) + (1.0 - p) * f) / (1.0 - gamma * (1.0 - p))
    }

    /// Policy iteration from `start` (or the best immediate reward), then
    /// the greedy policy of the optimum and its paths.
    fn check_from(&self, gamma: f64, start: Option<&[Option<PairId>]>) -> LoopCheck {
        let n = self.graph.states();
        let zero = vec![0.0; n];
        let mut policy: Vec<Option<usize>> = match start {
            Some(s) => s.iter().map(|k| k.map(PairId::get)).collect(),
            None => (0..n).map(|s| self.best(s, gamma, &zero, None)).collect(),
        };
        // Policy iteration terminates: each improvement raises V by more
        // than TIE somewhere and there are finitely many policies. The cap
        // is a guard against a defect, far above what is ever needed.
        let mut values = self.evaluate(&policy, gamma);
        for _ in 0..(4 * n + 64) {
            let mut changed = false;
            for (s, current) in policy.iter_mut().enumerate() {
                let next = self.best(s, gamma, &values, *current);
                if next != *current {
                    *current = next;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
            values = self.evaluate(&policy, gamma);
        }
        let greedy: Vec<Option<PairId>> = (0..n)
            .map(|s| self.best(s, gamma, &values, None).map(|k| PairId(k as u32)))
            .collect();
        let mut check = LoopCheck {
            gamma,
            values,
            greedy,
            failing: Vec::new(),
            checked: 0,
        };
        for s in 0..n as u32 {
            let s = StateId(s);
            if self.goal[s.get()] || check.values[s.get()] <= 0.0 {
                continue;
            }
            check.checked += 1;
            let path = self.greedy_path(&check, s);
            if path.end != PathEnd::Goal {
                check.failing.push((s, path.end));
            }
        }
        check
    }

    /// The greedy path of `check` (made by this reward) from `from`, until
    /// a goal, a repeated state or a state without actions.
    pub fn greedy_path(&self, check: &LoopCheck, from: StateId) -> GreedyPath {
        crate::engine::walk(
            &self.graph,
            from,
            |s| self.goal[s.get()],
            |s| check.greedy[s.get()],
        )
    }

    /// The best pair at `s` under `v`: with `current`, it is kept unless
    /// another is better by more than [`TIE`]; without, the lowest index
    /// within [`TIE`] of the maximum. `None` at goals and empty rows.
    fn best(&self, s: usize, gamma: f64, v: &[f64], current: Option<usize>) -> Option<usize> {
        if self.goal[s] {
            return None;
        }
        let range = self.graph.pairs(StateId(s as u32));
        if range.is_empty() {
            return None;
        }
        let x: Vec<f64> = range.clone().map(|k| self.value_of(k, gamma, v)).collect();
        let max = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let tie = |a: f64| max - a <= TIE * max.abs().max(a.abs());
        if let Some(c) = current
            && range.contains(&c)
            && tie(x[c - range.start])
        {
            return Some(c);
        }
        x.iter().position(|&a| tie(a)).map(|i| range.start + i)
    }

    /// The exact value of a policy: `V(s) = c_s + d_s V(next(s))` along
    /// the policy's functional successor graph, chains backwards and each
    /// cycle in closed form.
    fn evaluate(&self, policy: &[Option<usize>], gamma: f64) -> Vec<f64> {
        let n = policy.len();
        // (c_s, d_s, next(s)); a goal or an empty row ends a chain (with
        // P = 0, d_s = 0: the chain's value stops at c_s).
        let step: Vec<Option<(f64, f64, usize)>> = (0..n)
            .map(|s| {
                let k = policy[s]?;
                let p = self.p.as_slice()[k];
                let den = 1.0 - gamma * (1.0 - p);
                let r = self.task_reward[k] + self.user_reward[k];
                let f = self.failure_reward[k];
                let t = self.graph.target(PairId(k as u32)).get();
                Some(((p * r + (1.0 - p) * f) / den, p * gamma / den, t))
            })
            .collect();
        let mut v = vec![0.0; n];
        // 0 unvisited, 1 on the current walk, 2 done.
        let mut state = vec![0u8; n];
        let mut walk: Vec<usize> = Vec::new();
        for s0 in 0..n {
            if state[s0] != 0 {
                continue;
            }
            walk.clear();
            let mut s = s0;
            // Walk forward until a done state, a chain's end or a cycle.
            loop {
                if state[s] == 2 {
                    break;
                }
                if state[s] == 1 {
                    // A cycle from s round to s.
                    let from = walk.iter().position(|&x| x == s).expect("on the walk");
                    let cycle = &walk[from..];
                    let (mut num, mut prod) = (0.0, 1.0);
                    for &x in cycle {
                        let (c, d, _) = step[x].expect("a cycle has steps");
                        num += prod * c;
                        prod *= d;
                    }
                    v[s] = num / (1.0 - prod);
                    state[s] = 2;
                    for &x in cycle[1..].iter().rev() {
                        let (c, d, t) = step[x].expect("a cycle has steps");
                        v[x] = c + d * v[t];
                        state[x] = 2;
                    }
                    walk.truncate(from);
                    break;
                }
                state[s] = 1;
                walk.push(s);
                match step[s] {
                    Some((_, _, t)) => s = t,
                    None => {
                        v[s] = 0.0;
                        state[s] = 2;
                        walk.pop();
                        break;
                    }
                }
            }
            while let Some(x) = walk.pop() {
                let (c, d, t) = step[x].expect("on a chain with steps");
                v[x] = c + d * v[t];
                state[x] = 2;
            }
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 0 → 1 → 2 (goal), and 1 → 0 back.
    fn line(user_back: f64) -> FrozenReward {
        let g = Graph::from_adjacency(&[vec![1], vec![0, 2], vec![]]).unwrap();
        // Pairs: (0,1), (1,0), (1,2).
        FrozenReward::new(
            g.clone(),
            &[StateId(2)],
            vec![0.0, 0.0, 1.0],
            vec![0.0, user_back, 0.0],
            Probabilities::certain(&g),
            0.9,
        )
        .unwrap()
    }

    #[test]
    fn values_are_exact_on_a_chain_and_a_cycle() {
        let f = line(0.0);
        let c = f.loop_free_at(0.9).unwrap();
        assert_eq!(c.values, vec![0.9, 1.0, 0.0]);
        assert!(c.loop_free());
        assert_eq!(c.checked, 2);
        // A reward of 2 back to 0 makes 1 → 0 → 1 worth 2 / (1 − γ²) at 1.
        let f = line(2.0);
        let c = f.loop_free_at(0.9).unwrap();
        let v1 = 2.0 / (1.0 - 0.81);
        assert!((c.values[1] - v1).abs() < 1e-12 * v1, "{:?}", c.values);
        assert!((c.values[0] - 0.9 * v1).abs() < 1e-12 * v1);
        assert_eq!(c.looping_from(), vec![StateId(0), StateId(1)]);
        assert!(!c.loop_free());
    }

    #[test]
    fn the_loop_appears_where_the_discount_makes_it_pay() {
        // Going back pays 0.15 now; the goal pays 1 now. The cycle is
        // worth 0.15/(1 − γ²) at 1 against 1: it wins for γ² > 0.85.
        let f = line(0.15);
        assert!(f.loop_free_at(0.9).unwrap().loop_free());
        assert!(!f.loop_free_at(0.93).unwrap().loop_free());
        let safe = f.safe_discounts();
        let (lo, hi) = safe.interval.unwrap();
        assert_eq!(lo, 1e-4);
        assert_eq!(safe.fails_below, None);
        let edge = 0.85f64.sqrt();
        assert!(hi < edge && hi + DISCOUNT_RESOLUTION > edge, "{safe:?}");
        assert_eq!(safe.fails_above, Some(((hi * 1e4).round() + 1.0) / 1e4));
        assert!(safe.contains(0.9) && !safe.contains(0.93));
    }

    #[test]
    fn bad_discounts_are_refused() {
        let f = line(0.0);
        for g in [0.0, 1.0, -0.5, f64::NAN, f64::INFINITY] {
            assert!(f.loop_free_at(g).is_err(), "{g}");
        }
    }
}
