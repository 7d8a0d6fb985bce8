//! LEARN-WITH-USER-REWARDS (the paper's Table 1): dynamic-programming
//! updates of `Q` and of the user reward for one or many tasks, with advice
//! from `sculpt-advice` turned into bounded user rewards.
//!
//! - [`TaskLearner`]: one task's `Q`, bias and user-reward tables; sweeps
//!   (synchronous as the paper, or in place), runs to a tolerance, advice
//!   (pairs and states), per-sweep history of chosen pairs, the greedy
//!   policy and path with loop and dead-end detection, and the sweeps needed
//!   to settle on the final route.
//! - [`sweep_all`]: several tasks at once, in parallel (rayon).
//! - True values ([`route_value`], [`greedy_value`], [`optimal_learner`])
//!   and the speed of learning with P known ([`sweeps_to_value`],
//!   [`advice_speedup`]): when the greedy route's value under the true
//!   probabilities comes within a tolerance of a reference for good.
//! - [`EnvLayout`]: one step of an agent in the seeded simulator (action
//!   index → controller, the success draw, task and user reward, the mask,
//!   truncation and autoreset), the one step every environment front-end
//!   calls.
//! - [`FrozenReward`]: the composite reward `r_τ + r_v` frozen after
//!   advice, for an agent that learns it at its own discount: whether that
//!   agent's optimal policy is loop-free ([`FrozenReward::loop_free_at`],
//!   exact, by policy iteration) and the interval of discounts for which
//!   it is ([`FrozenReward::safe_discounts`]). The bounds are computed at
//!   one γ; they guarantee nothing at another.
//! - [`explore`]: `P(t | s, a^t)` learnt from executions in
//!   `sculpt-topo`'s simulator ([`Counts`] with a Beta prior, ε-greedy
//!   episodes from the start), and targets given as visual features.
//!
//! No I/O. Deterministic.
//!
//! # Example
//! ```
//! use sculpt_advice::{Advice, Graph, RewardModel, StateId};
//! use sculpt_learn::{LearnParams, Probabilities, Task, TaskLearner};
//!
//! // 0 → 1 → 3 (short) and 0 → 2 → 3; state 3 is the goal.
//! let graph = Graph::from_adjacency(&[vec![1, 2], vec![0, 3], vec![0, 3], vec![1, 2]])?;
//! let p = Probabilities::certain(&graph);
//! let task = Task::reach(StateId(0), StateId(3));
//! let mut learner = TaskLearner::new(&graph, task, LearnParams::PAPER, RewardModel::Paper)?;
//! learner.run(&p)?;
//! assert_eq!(learner.greedy_path(StateId(0)).states, [StateId(0), StateId(1), StateId(3)]);
//!
//! // Advice: take the other route at 0. The bounded user reward tips the tie.
//! learner.advise(&Advice::Pair { state: StateId(0), target: StateId(2) }, &p)?;
//! learner.run(&p)?;
//! assert_eq!(learner.greedy_path(StateId(0)).states, [StateId(0), StateId(2), StateId(3)]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod engine;
mod env;
mod error;
mod explore;
mod frozen;
mod task;
mod value;

pub use crate::engine::{GreedyPath, HistoryRow, PathEnd, RunReport, SweepReport, TaskLearner};
pub use crate::env::{Advanced, Autoreset, EnvLayout, Episode, Step};
pub use crate::error::LearnError;
pub use crate::explore::{
    Counts, Episodes, Exploration, ExploreParams, ExploreReport, Target, estimate_probabilities,
    explore, graph_of, model_probabilities,
};
pub use crate::frozen::{DISCOUNT_RESOLUTION, FrozenReward, LoopCheck, SafeDiscounts, TIE};
pub use crate::task::{LearnParams, Probabilities, Task, Update};
pub use crate::value::{
    SweepsToValue, advice_speedup, greedy_value, optimal_learner, route_value, sweeps_to_value,
    task_reward,
};

use rayon::prelude::*;

/// One sweep of every learner, tasks in parallel. Each learner's result is
/// as if swept alone.
pub fn sweep_all(
    learners: &mut [TaskLearner<'_>],
    p: &Probabilities,
) -> Result<Vec<SweepReport>, LearnError> {
    learners.par_iter_mut().map(|l| l.sweep(p)).collect()
}
