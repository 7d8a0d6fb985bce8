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
    PairContext, RewardModel, UserRewardFn, closed_form_upper_bound, lower_bound, omega_lower,
    omega_star, potentials, upper_bound,
};
