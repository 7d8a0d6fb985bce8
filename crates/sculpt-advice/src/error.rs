//! The crate's one error type.

/// Why a graph or a piece of advice was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AdviceError {
    /// A state index is out of range.
    #[error("state {state} does not exist: the graph has {states} states")]
    UnknownState {
        /// The index given.
        state: u32,
        /// Number of states.
        states: usize,
    },
    /// The recommended action is not applicable at the state.
    #[error("action a^{target} is not applicable at state {state}")]
    NotApplicable {
        /// The state.
        state: u32,
        /// The action's target.
        target: u32,
    },
    /// A state lists an action to itself.
    #[error("state {state} has an action to itself: a controller's goal is another via-point")]
    SelfLoop {
        /// The state.
        state: u32,
    },
    /// A CSR layout is malformed.
    #[error("malformed graph: {0}")]
    Malformed(&'static str),
    /// A recommended state cannot be reached from where the agent is.
    #[error("state {to} cannot be reached from state {from}: no path to recommend")]
    NoPath {
        /// Where the agent is.
        from: u32,
        /// The recommended state.
        to: u32,
    },
    /// A parameter is out of range (NaN, infinite, γ outside (0, 1), …).
    #[error("invalid parameter {name} = {value}: {expected}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Value given.
        value: f64,
        /// What is accepted.
        expected: &'static str,
    },
}
