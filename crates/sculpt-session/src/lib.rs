//! An advisor's session: a world, a task and a timeline of advice.
//!
//! A [`Session`] borrows a loaded [`sculpt_scenario::Scenario`] and keeps a
//! timeline of steps (recommendations, exploration) on top of the
//! scenario's first phase. Every step is replayed by
//! [`sculpt_scenario::Replayer`], the same code that replays scenario files,
//! so a session saved with [`Session::to_ron`] replays under
//! `cargo xtask run` to the same route. Undo drops the last step (the
//! learner returns to its state before it, kept as a checkpoint); redo
//! gives it again. [`Session::snapshot`] is the whole state by via-point
//! names, as the browser advisor draws it, in the vocabulary of
//! [`sculpt_scenario::by_name`] (routes, recommendations, neutralised
//! recommendations).
//!
//! # What is exact
//!
//! - Undo and redo are exact: the state after them is bit for bit the state
//!   a fresh session reaches by giving the advice still in effect (tested
//!   by a property test). The first step, every 16th and the last 16 keep a
//!   checkpoint of the learner; undoing further back replays the steps from
//!   the nearest checkpoint, which is deterministic.
//! - A saved session ([`Session::to_ron`]) replays, through the same
//!   `Replayer`, to the same route and the same `Q` and user rewards bit for
//!   bit; its expectations record what held when it was saved.
//! - Convergence is the scenario's: every step ends with a `Converge` (or
//!   `Explore`) run to the scenario's tolerance or its sweep budget, and
//!   [`LearningView::converged`] says which.
//! - "Neutralised by the bound" ([`LearningView::neutralised`]) is a
//!   definition, not an estimate: a pair with a positive bias whose state's
//!   greedy action is another one, under a bounded reward model. The loop
//!   it would have closed is the greedy route from its target, when the
//!   recommendation was given, back to its state (the paper's Figure 3).
//!
//! A [`Draft`] is a world still being laid out (a map with automatic
//! linkage via-points, to which a person adds via-points), before a start
//! and a target make it a scenario.
//!
//! # Example
//! ```
//! use sculpt_scenario::{Recommendation, Scenario};
//! use sculpt_session::{Opening, Session, SessionLimits};
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper.ron");
//! let scenario = Scenario::load(path)?;
//! let mut session = Session::open(&scenario, Opening::Fresh, &SessionLimits::default())?;
//! let pair = |f: &str, t: &str| Recommendation::Pair { state: f.into(), action: t.into() };
//! session.advise(&pair("start", "west-office"))?;
//! let route = |s: &Session<'_>| s.snapshot(false).learning.unwrap().route.states.clone();
//! assert_eq!(route(&session), ["start", "west-office", "hall-w", "hall-s", "target"]);
//! session.advise(&pair("hall-w", "start"))?;
//! assert_eq!(route(&session), ["start", "west-office", "hall-n", "hall-e", "target"]);
//! session.undo()?;
//! assert_eq!(route(&session), ["start", "west-office", "hall-w", "hall-s", "target"]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod curves;
mod draft;
mod error;
mod session;
mod view;

pub use crate::curves::{MAX_CURVE_POINTS, MAX_CURVES};
pub use crate::draft::Draft;
pub use crate::error::{ErrorCode, InvalidEdit, SessionError};
pub use crate::session::{Opening, Session, SessionLimits};
pub use crate::view::*;
// The by-name vocabulary the views are written in.
pub use sculpt_scenario::{Neutralised, Recommendation, Route, RouteEnd};
