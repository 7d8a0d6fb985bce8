//! Advice for sculpt: how an advisor's recommendations become a **bias**
//! and then a bounded **user reward**, which, added to the fixed **task
//! reward**, forms the **composite reward** that the learner optimises.
//!
//! - [`Graph`]: the states and the actions applicable at each (CSR), which
//!   is all the structure advice needs (`n_s`, paths).
//! - [`Advice`]: recommend a state-action pair, or a state.
//! - [`Bias`]: the paper's `bias_T(s, a)`, integer, summing to zero at
//!   every state.
//! - [`RewardModel`]: the paper's transform quadruple (`f₁`, `f₂`, `ω*`,
//!   `ω_*`, the default), the generic `k · ω*` form, a trait for one's own
//!   ([`UserRewardFn`]), and two baselines: the bounds switched off, and
//!   potential-based shaping.
//! - The bounds, as functions the engine and the tests share:
//!   [`upper_bound`], [`lower_bound`], [`closed_form_upper_bound`].
//!
//! This crate does no learning and no I/O; `sculpt-learn` runs
//! LEARN-WITH-USER-REWARDS with it.
//!
//! # The bounds case by case
//!
//! Write `U(s, a) = (1 − γ) Q(s, a) − r_τ(s, a)` (upper bound) and
//! `L(s, a) = −max_b Q(s, b) − r_τ(s, a)` (lower bound), and
//! `L'(s, a) = −max_{b≠a} Q(s, b) − r_τ(s, a) ≥ L(s, a)`. The guarantee is
//! stated for a task reward with final reward `R > 0` on transitions into
//! the goals and every other task reward `≤ 0` (states to avoid,
//! penalties). Why it holds: at the fixed point of the update,
//! `Q(s, a^t) · ((1 − γ)(1 − P) + γP) = P (r + γ V(t))` with composite
//! reward `r = r_τ + r_v`, so `r < (1 − γ) Q(s, a^t)` and `Q(s, a^t) ≥ 0`
//! give `Q(s, a^t) < V(t)` for every `P ∈ (0, 1]`. From a state with
//! `V(s) > 0`, each greedy step into a non-goal state has `Q > 0` and
//! `r < (1 − γ) Q` (below), so `V` rises strictly: no state repeats, no
//! dead end (value 0) is entered, and the path ends at a goal.
//!
//! Each sign case of the [`RewardModel::Paper`] quadruple, decided:
//!
//! - **Positive bias, `U > 0`**: `f₁ = ω*(bias) · U` with `ω* ∈ [½, 1)`,
//!   so `0 < r_v < U` strictly, whatever the task rewards are.
//! - **Positive bias, `U ≤ 0`**: `f₁ = 0`. Only a punishment could satisfy
//!   the bound, and a recommendation never punishes. This is harmless:
//!   `U ≤ 0` means `(1 − γ) Q ≤ r_τ`, i.e. either the pair enters a goal
//!   (`r_τ = R`; the episode ends there, no loop can pass through it) or
//!   `Q ≤ r_τ / (1 − γ) ≤ 0` (never greedy at a state with `V > 0`), and
//!   `r_v = 0` is the reward without advice.
//! - **Negative bias, `L' > 0`** (every other action at `s` is worth less
//!   than `−r_τ(s, a)`, e.g. they all lead towards states to avoid): the
//!   printed `f₂ = max(ω_*, L')` would be *positive*, rewarding the
//!   discouraged pair above its upper bound, and a loop can form. Clamped:
//!   `r_v = 0`; a discouragement never rewards.
//! - **Negative bias, `L' ≤ 0`**: `r_v = max(ω_*, ω*(|bias|) · L') ∈
//!   (L', 0)`, strictly above `L' ≥ L`. So negative user rewards satisfy
//!   the lower bound strictly, as the paper states it. The printed `f₂`
//!   lands exactly on `L'`, and where `L' = L` that is on the bound: on a
//!   goal transition whose alternatives are worth 0 it makes the
//!   transition worth exactly 0, a tie with the dead end (the test
//!   `printed_f2_ties_the_goal_with_a_dead_end` in `sculpt-learn` shows the
//!   target lost with `α_v = 1`).
//! - **`r_v ≤ 0` and `U < 0`** (a discouraged goal transition, or a
//!   discouraged pair with `Q < 0`): `r_v` lies between `U` and 0. Such a
//!   pair only loses value, so it cannot close a loop.
//! - **`L > 0`** (`V(s) < −r_τ(s, a)`: the state is worth less than
//!   nothing already): no non-negative user reward satisfies the lower
//!   bound, and none is needed: the guarantee concerns states with
//!   `V > 0`, and such a pair's `r_v` is 0 or negative only if `L' < 0`.
//!
//! In short, with [`RewardModel::Paper`] (and [`RewardModel::Generic`]):
//! every positive `r_v` is `< U`, every negative `r_v` is `> L`, and
//! `r_v ≤ max(U, 0)` always. What the bounds cannot promise, being local:
//! a state whose route to the goal *pays a penalty* (a negative
//! intermediate reward, a state to avoid) may stop taking it when advice
//! elsewhere lowers the value behind the penalty below what the penalty
//! costs; `sculpt-learn`'s tests keep that counterexample on record.
//!
//! # Example
//! ```
//! use sculpt_advice::{Bias, Graph, PairContext, RewardModel, StateId};
//!
//! // State 0 has three actions: to 1, 2 and 3.
//! let graph = Graph::from_adjacency(&[vec![1, 2, 3], vec![], vec![], vec![]])?;
//! let mut bias = Bias::new();
//! let k = bias.recommend(&graph, StateId(0), StateId(2))?;
//! assert_eq!(bias.to_dense(&graph), [-1, 2, -1]); // n_s − 1 = 2 for the advised pair
//! assert_eq!(bias.sum_at(&graph, StateId(0)), 0);
//!
//! let ctx = PairContext { bias: bias.get(k), gamma: 0.9, q: 50.0, max_q_other: 60.0, max_q: 60.0, task_reward: 0.0 };
//! let r_v = RewardModel::Paper.user_reward(&ctx).unwrap();
//! assert!((r_v - 2.0 / 3.0 * 5.0).abs() < 1e-12); // ω*(2) · (1 − γ) Q
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod advice;
mod bias;
mod error;
mod graph;
mod reward;

pub use crate::advice::Advice;
pub use crate::bias::Bias;
pub use crate::error::AdviceError;
pub use crate::graph::{Graph, PairId, StateId};
pub use crate::reward::{
    BOUND_NOISE, PairContext, RewardModel, UserRewardFn, closed_form_upper_bound, lower_bound,
    omega_lower, omega_star, potentials, upper_bound, within_bounds,
};
