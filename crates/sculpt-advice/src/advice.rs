//! Advice as data.

use crate::StateId;

/// One recommendation, initiated by the advisor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Advice {
    /// Recommend the state-action pair `(state, a^target)`.
    Pair {
        /// The state `s`.
        state: StateId,
        /// The target `t` of the recommended action `a^t`.
        target: StateId,
    },
    /// Recommend the state `state`: the agent recommends to itself each
    /// pair of a path from `from` (its current state; `None` = the task's
    /// start) to `state`. Which path is the learner's choice (see
    /// `sculpt-learn`).
    State {
        /// The recommended state `s′`.
        state: StateId,
        /// Where the path starts; `None` for the task's start.
        from: Option<StateId>,
    },
}
