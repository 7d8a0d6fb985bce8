//! The crate's one error type.

use sculpt_learn::LearnError;
use sculpt_scenario::ScenarioError;
use sculpt_topo::TopoError;

/// Why an experiment could not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// A scenario failed to load or replay.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The learner refused its input.
    #[error("learning failed: {0}")]
    Learn(#[from] LearnError),
    /// The world refused its input.
    #[error("world: {0}")]
    Topo(#[from] TopoError),
    /// A scenario does not have the shape an experiment needs.
    #[error("{scenario}: the experiment needs a scenario with a {expected}")]
    Shape {
        /// The scenario's file.
        scenario: String,
        /// What it must have.
        expected: &'static str,
    },
    /// A parameter of the experiment is out of range.
    #[error("invalid experiment parameter {name}: {expected}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// What is accepted.
        expected: &'static str,
    },
}

impl From<sculpt_advice::AdviceError> for ExperimentError {
    fn from(e: sculpt_advice::AdviceError) -> Self {
        ExperimentError::Learn(e.into())
    }
}
