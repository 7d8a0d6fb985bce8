//! sculpt's browser advisor: an HTTP server of advisor sessions, and the
//! page that draws them.
//!
//! A person opens a scenario (or a map) in the browser, sees the world, the
//! greedy route and every pair's numbers, and clicks to recommend pairs or
//! via-points; the learner re-converges and the page redraws. Each session
//! is a [`sculpt_session::Session`] run by an actor: one thread owns the
//! scenario and the session, takes commands from a bounded queue in the
//! order they arrive (so advice from many tabs is applied in order, none
//! lost), and publishes a snapshot after every change to the session's
//! server-sent events. The HTTP API, its errors and its safety rules are in
//! `docs/advisor.md`; the JSON Schema of its bodies in
//! `docs/advisor-schema.json` ([`json_schema`]).
//!
//! Safety: the server binds `127.0.0.1` by default, answers only requests
//! whose `Host` is one of its own names (DNS rebinding) and whose `Origin`,
//! if any, is its own page, limits bodies, sessions and queued requests,
//! never reads a path a client gives (uploaded scenarios go through
//! [`sculpt_scenario::Scenario::parse_uploaded`], bundled scenarios are
//! names of [`BUNDLED`]), and refuses everything with a JSON 4xx, never a
//! panic.
//!
//! # Example
//! ```no_run
//! use sculpt_advisor::{Server, ServerConfig};
//!
//! let server = Server::start(ServerConfig {
//!     bind: "127.0.0.1:8765".parse()?,
//!     ..ServerConfig::default()
//! })?;
//! let id = server.open_bundled("paper")?;
//! eprintln!("open {}", server.session_url(&id));
//! server.serve_until_ctrl_c()?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod actor;
mod bundled;
mod config;
mod error;
mod parse;
mod registry;
mod routes;
mod schema;
mod server;

pub use crate::bundled::BUNDLED;
pub use crate::config::{Initial, ServerConfig, default_root, derive_allowed_hosts, is_loopback};
pub use crate::error::{
    AdvisorError, ApiError, ErrorBody, ErrorCode, ErrorDetail, ServerCode, session_status,
};
pub use crate::schema::json_schema;
pub use crate::server::Server;
