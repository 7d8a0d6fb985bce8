//! RON scenarios for sculpt: a world, a task, learning parameters, a reward
//! model, an advice timeline and expectations, loaded with errors located
//! as `file:line:column`, replayed, and checked.
//!
//! The format is documented in `docs/scenarios.md`. The serde types are
//! private to this crate and are converted into the validated core types
//! of `sculpt-topo`, `sculpt-advice` and `sculpt-learn`; the core types have
//! no serde derives.
//!
//! # Example
//! ```
//! use sculpt_scenario::Scenario;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper.ron");
//! let scenario = Scenario::load(path)?;
//! let replay = scenario.replay()?;
//! assert!(replay.passed(), "{:?}", replay.verdicts);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod build;
mod dto;
mod error;
pub mod json;
mod replay;
mod scenario;
mod spans;

pub use crate::error::{Cause, Location, ScenarioError};

/// The README's code examples, compiled as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
pub use crate::replay::{PairRow, Phase, Replay, Verdict};
pub use crate::scenario::{Check, Expectation, ProbabilitySource, Scenario, Step};
