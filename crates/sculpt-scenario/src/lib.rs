//! RON scenarios for sculpt: a world, a task, learning parameters, a reward
//! model, an advice timeline and expectations, loaded with errors located
//! as `file:line:column`, replayed, and checked.
//!
//! The format is documented in `docs/scenarios.md`. The serde types are
//! private to this crate and are converted into the validated core types
//! of `sculpt-topo`, `sculpt-advice` and `sculpt-learn`; the core types have
//! no serde derives.
//!
//! # One vocabulary by name
//!
//! [`by_name`] holds the by-name types every layer above shares — the
//! JSON report, the experiment, the session and the advisor's API:
//! [`Route`] and [`RouteEnd`], [`Recommendation`], [`NamedCheck`] and
//! [`Observed`] (a [`Verdict`] is typed with them), and [`Neutralised`].
//! Their English is their `Display`, rendered there only.
//!
//! # For an interactive advisor
//!
//! - [`Replayer`] is the timeline one step at a time, the one
//!   implementation of a replay: [`Scenario::replay`] steps it through the
//!   scenario's timeline; an advisor steps it through steps it chooses as
//!   it goes, reading the learner, P, the advice and the phases between
//!   steps.
//! - A `Grid` world (`world: Grid(rows: ["#..#", ...], map_size: (50, 50),
//!   via_points: [...], features: [...])`) holds its whole occupancy grid
//!   inline and is split into maps as a `Split` world's map file is, so a
//!   scenario can be one self-contained text.
//! - [`Scenario::parse_uploaded`] parses a scenario from a client,
//!   refusing at its place any file name in it: it never reads a file.
//! - [`Fragment`] is timeline steps by names, as a sweep file holds them;
//!   [`Scenario::variant`] is a scenario with another final reward, seed or
//!   timeline, validated as a file is.
//! - [`Scenario::to_ron`] writes a scenario (with a timeline and
//!   expectations of the caller's) back as such a text, world inline,
//!   which replays to the same phases.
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
mod builder;
pub mod by_name;
mod dto;
mod error;
pub mod json;
mod replay;
mod replayer;
mod scenario;
mod spans;
mod variant;
mod write;

pub use crate::builder::ScenarioBuilder;
pub use crate::by_name::{
    NamedCheck, NamedStep, Neutralised, Observed, OutsideBounds, Recommendation, Refusal, Route,
    RouteEnd,
};
pub use crate::error::{Cause, Location, Problem, ScenarioError};

/// The README's code examples, compiled as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
pub use crate::replay::{PairRow, Phase, Replay, Verdict};
pub use crate::replayer::Replayer;
pub use crate::scenario::{Check, Expectation, ProbabilitySource, Scenario, Step};
pub use crate::variant::{Edit, Fragment, Variant};
