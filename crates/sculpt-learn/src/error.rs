//! The crate's one error type.

use sculpt_advice::AdviceError;
use sculpt_topo::TopoError;

/// Why a task, its parameters or a learning run were refused.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LearnError {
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
    /// The success probabilities do not match the graph.
    #[error("expected one success probability per pair ({pairs}), got {got}")]
    ProbabilityCount {
        /// Pairs of the graph.
        pairs: usize,
        /// Probabilities given.
        got: usize,
    },
    /// A success probability outside [0, 1] (or NaN).
    #[error("success probability of pair {pair} is {value}: expected a number in [0, 1]")]
    Probability {
        /// The pair index.
        pair: usize,
        /// The value.
        value: f64,
    },
    /// A task or advice names a state or pair the graph does not have.
    #[error(transparent)]
    Advice(#[from] AdviceError),
    /// The world or the simulator refused.
    #[error(transparent)]
    Topo(#[from] TopoError),
}
