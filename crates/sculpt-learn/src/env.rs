//! One step of an agent in a world, as every environment front-end takes
//! it (the Gymnasium environment, the native vector environment, the SB3
//! `VecEnv` of sculpt-py): action index → controller, the seeded success
//! draw, the task and user reward, termination, the mask, and the episode's
//! bookkeeping (truncation and autoreset).
//!
//! State = the via-point the robot is at; action `i` = the `i`-th
//! controller applicable there (the graph's order). On success the robot is
//! at the controller's target and is paid `r_τ` (and `r_v` when a frozen
//! user reward is given) of the pair; on failure it stays (as in the paper)
//! and is paid nothing. An action index with no controller at the robot's
//! via-point leaves it where it is, pays nothing, costs the step and is
//! flagged invalid. Goals end the episode (they are absorbing in sculpt's
//! model); states to avoid pay their reward and do not.

use sculpt_advice::{Graph, PairId, StateId};
use sculpt_topo::{ActionId, Simulator, ViaPointId};

use crate::{LearnError, Task, task_reward};

/// The layout every environment of one world and task shares: the pairs of
/// each state, their targets and task rewards, the goals and the start.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvLayout {
    /// Pairs of each state: `first[s]..first[s + 1]`.
    first: Vec<usize>,
    target: Vec<u32>,
    task_reward: Vec<f64>,
    goal: Vec<bool>,
    start: StateId,
    width: usize,
}

/// The outcome of one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// Where the robot is after it.
    pub at: StateId,
    /// `r_τ` paid (0 on a failure or an invalid action).
    pub task_reward: f64,
    /// `r_v` paid (0 without a user reward, on a failure or an invalid
    /// action).
    pub user_reward: f64,
    /// Whether the robot is at a goal.
    pub terminated: bool,
    /// Whether the controller reached its target.
    pub success: bool,
    /// Whether the action index had no controller at the robot's via-point.
    pub invalid: bool,
}

impl Step {
    /// `r_τ + r_v` paid.
    pub fn reward(&self) -> f64 {
        self.task_reward + self.user_reward
    }
}

/// When an environment of a batch that ended its episode starts the next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Autoreset {
    /// Gymnasium's `NEXT_STEP`: the step after the episode ended resets
    /// (observation: the start, reward 0) instead of acting.
    NextStep,
    /// Stable-Baselines3's `VecEnv`: the step that ends the episode resets
    /// at once; its observation is the start and the last one is kept as
    /// the terminal observation.
    SameStep,
}

/// One environment's episode: where the robot is, the steps so far and
/// whether the last step ended it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Episode {
    /// The via-point the robot is at.
    pub at: StateId,
    /// Steps of the running episode.
    pub steps: u32,
    /// Whether the last step ended the episode (`NextStep` resets on the
    /// next).
    pub ended: bool,
}

/// What one environment of a batch reports for one call.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Advanced {
    /// The observation: where the robot is (for `SameStep`, after the
    /// reset of an episode that ended).
    pub obs: StateId,
    /// The step taken (`None` when `NextStep` reset instead of acting).
    pub step: Option<Step>,
    /// Whether the step limit cut the episode (not at a goal).
    pub truncated: bool,
    /// `SameStep`: where the episode ended, when it did.
    pub terminal: Option<StateId>,
}

impl Advanced {
    /// Whether the episode reached a goal in this call.
    pub fn terminated(&self) -> bool {
        self.step.is_some_and(|s| s.terminated)
    }
}

impl EnvLayout {
    /// The layout of `task` on `graph`.
    pub fn new(graph: &Graph, task: &Task) -> EnvLayout {
        let n = graph.states();
        let mut first = Vec::with_capacity(n + 1);
        let mut target = Vec::with_capacity(graph.pair_count());
        let mut reward = Vec::with_capacity(graph.pair_count());
        for s in 0..n as u32 {
            let range = graph.pairs(StateId(s));
            first.push(range.start);
            for k in range {
                let t = graph.target(PairId(k as u32));
                target.push(t.0);
                reward.push(task_reward(task, StateId(s), t));
            }
        }
        first.push(graph.pair_count());
        let mut goal = vec![false; n];
        for g in &task.goals {
            goal[g.get()] = true;
        }
        let width = (0..n).map(|v| first[v + 1] - first[v]).max().unwrap_or(0);
        EnvLayout {
            first,
            target,
            task_reward: reward,
            goal,
            start: task.start,
            width,
        }
    }

    /// The size of the action space: the largest out-degree.
    pub fn width(&self) -> usize {
        self.width
    }

    /// The number of via-points.
    pub fn states(&self) -> usize {
        self.goal.len()
    }

    /// The number of pairs.
    pub fn pairs(&self) -> usize {
        self.target.len()
    }

    /// The task's start.
    pub fn start(&self) -> StateId {
        self.start
    }

    /// Whether `s` is a goal.
    pub fn is_goal(&self, s: StateId) -> bool {
        self.goal[s.get()]
    }

    /// Whether `s` is a state of the world.
    pub fn contains(&self, s: StateId) -> bool {
        s.get() < self.goal.len()
    }

    /// The number of actions at `s`.
    pub fn degree(&self, s: StateId) -> usize {
        self.first[s.get() + 1] - self.first[s.get()]
    }

    /// The target via-point of each action at `s`, in order.
    pub fn targets(&self, s: StateId) -> &[u32] {
        &self.target[self.first[s.get()]..self.first[s.get() + 1]]
    }

    /// The pairs of `s`: `first..first + degree`.
    pub fn first_pair(&self, s: StateId) -> usize {
        self.first[s.get()]
    }

    /// The pair of action `action` at `s`, if it has one.
    pub fn pair_of(&self, s: StateId, action: i64) -> Option<PairId> {
        (action >= 0 && (action as usize) < self.degree(s))
            .then(|| PairId((self.first[s.get()] + action as usize) as u32))
    }

    /// Writes which of the `width` actions exist at `s` into `mask`
    /// (length `width`).
    pub fn mask_into<T: From<bool>>(&self, s: StateId, mask: &mut [T]) {
        let d = self.degree(s);
        for (i, m) in mask.iter_mut().enumerate() {
            *m = T::from(i < d);
        }
    }

    /// Executes action `action` at `at` in `sim`; `user_reward`, one value
    /// per pair, is added on success.
    pub fn step(
        &self,
        sim: &mut Simulator<'_>,
        at: StateId,
        action: i64,
        user_reward: Option<&[f64]>,
    ) -> Result<Step, LearnError> {
        let Some(k) = self.pair_of(at, action) else {
            return Ok(Step {
                at,
                task_reward: 0.0,
                user_reward: 0.0,
                terminated: self.goal[at.get()],
                success: false,
                invalid: true,
            });
        };
        let t = self.target[k.get()];
        let outcome = sim.execute(ViaPointId(at.0), ActionId(t))?;
        let (task, user) = if outcome.success {
            (
                self.task_reward[k.get()],
                user_reward.map_or(0.0, |u| u[k.get()]),
            )
        } else {
            (0.0, 0.0)
        };
        let now = StateId(outcome.at.0);
        Ok(Step {
            at: now,
            task_reward: task,
            user_reward: user,
            terminated: self.goal[now.get()],
            success: outcome.success,
            invalid: false,
        })
    }

    /// A fresh episode at the start.
    pub fn episode(&self) -> Episode {
        Episode {
            at: self.start,
            steps: 0,
            ended: false,
        }
    }

    /// One environment of a batch for one call: acts (truncating after
    /// `max_steps`), or, with [`Autoreset::NextStep`] after an episode
    /// ended, resets instead; with [`Autoreset::SameStep`] an episode that
    /// ends is reset in the same call.
    pub fn advance(
        &self,
        sim: &mut Simulator<'_>,
        episode: &mut Episode,
        action: i64,
        max_steps: u32,
        mode: Autoreset,
        user_reward: Option<&[f64]>,
    ) -> Result<Advanced, LearnError> {
        if episode.ended && mode == Autoreset::NextStep {
            *episode = self.episode();
            return Ok(Advanced {
                obs: episode.at,
                step: None,
                truncated: false,
                terminal: None,
            });
        }
        let step = self.step(sim, episode.at, action, user_reward)?;
        episode.steps += 1;
        episode.at = step.at;
        let truncated = !step.terminated && episode.steps >= max_steps;
        episode.ended = step.terminated || truncated;
        let mut out = Advanced {
            obs: step.at,
            step: Some(step),
            truncated,
            terminal: None,
        };
        if episode.ended && mode == Autoreset::SameStep {
            out.terminal = Some(step.at);
            *episode = self.episode();
            out.obs = episode.at;
        }
        Ok(out)
    }
}
