//! Sweeps of sculpt runs: scenarios × seeds × final rewards × advice
//! schedules, run in shards on any engine, one record per run, merged
//! exactly.
//!
//! - A **sweep file** (RON, docs/sweeps.md) names scenario files, seeds,
//!   final rewards, advice schedules (timeline fragments by via-point
//!   names, in a scenario's own syntax) and what each run records: the
//!   learning-speed measures of a P-learnt run ([`RecordKind::Speed`]) or
//!   the scenario's replay report ([`RecordKind::Report`]).
//! - Every run has a [`Key`] (scenario, seed, R, schedule) and a stable
//!   hash (FNV-1a 64 of [`Key::text`]); shard `I/N` (1-based) runs the keys
//!   whose `hash mod N + 1` is `I`, so any engine that can start N
//!   processes with an index (a Slurm job array, a Kubernetes Indexed Job,
//!   Ray tasks, a process pool) runs a sweep without coordination.
//! - [`run_shard`] writes each run's [`Record`] as one JSON line in a file
//!   of its own, through a temporary name and a rename: a killed process
//!   leaves whole records only, two processes given the same shard write
//!   each record once (the same file), and a rerun skips the records
//!   present (resume). A run that fails is a record of its error.
//! - [`merge`] checks that every key of the sweep is recorded exactly once,
//!   sorts the records by key and summarises them with sculpt-experiment's
//!   statistics (cumulative regret quartiles, Kaplan–Meier time to the
//!   reference route, the paired comparison with the baseline schedule,
//!   Holm-adjusted). Its bytes do not depend on the shards, their order or
//!   the engine.
//!
//! What it deliberately does not do: schedule work, retry, or talk to a
//! cluster. Engines do that; a sweep only has to be safe to run on them.
//!
//! # Example
//! ```
//! # let dir = std::env::temp_dir().join(format!("sculpt-sweep-doc-{}", std::process::id()));
//! # let _ = std::fs::remove_dir_all(&dir);
//! use sculpt_sweep::{Shard, Sweep, merge, run_shard};
//!
//! let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/sweeps/advice-speedup.ron");
//! let sweep = Sweep::load(file)?.with_seeds(2);
//! // Two shards, as two machines would run them, into one folder.
//! for i in 1..=2 {
//!     run_shard(&sweep, &dir, Shard::new(i, 2)?, 1, &|_, _| {})?;
//! }
//! let merged = merge(&dir)?;
//! assert_eq!(merged.runs, sweep.keys().len());
//! assert_eq!(merged.failed, 0);
//! # std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod error;
mod file;
mod key;
mod merge;
mod run;
mod store;

pub use crate::error::SweepError;
pub use crate::file::{Claim, Manifest, RecordKind, ScenarioSpec, ScheduleSpec, Sweep};
pub use crate::key::Key;
pub use crate::merge::{Condition, FinalRoute, Group, Merged, Paired, ReportSummary, merge};
pub use crate::run::{Outcome, Record, SpeedRecord};
pub use crate::store::{
    MANIFEST, RECORDS, Shard, ShardReport, Store, TEMPORARY, read_manifest, run_shard,
};
