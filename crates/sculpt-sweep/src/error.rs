//! The crate's one error type.

use std::path::PathBuf;

/// Everything that can go wrong loading, running or merging a sweep.
///
/// A run that fails (a scenario that does not load, advice its world
/// refuses) is not an error here: it is a record of the failure
/// ([`crate::Outcome::Failed`]), so that no key is ever lost.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// The sweep file could not be read.
    #[error("{}: cannot read the sweep file: {source}", file.display())]
    Read {
        /// The file.
        file: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The sweep file is not a valid sweep.
    #[error("{}:{line}:{column}: {message} (hint: {hint})", file.display())]
    Invalid {
        /// The file.
        file: PathBuf,
        /// 1-based line of the value at fault.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
        /// How to fix it.
        hint: String,
    },
    /// A shard that does not exist (`--shard I/N` needs 1 ≤ I ≤ N).
    #[error(
        "shard {index}/{count} does not exist (hint: shards are 1-based: 1/{count} to {count}/{count}, N ≥ 1)"
    )]
    Shard {
        /// I.
        index: usize,
        /// N.
        count: usize,
    },
    /// A records folder that belongs to another sweep (or to the same
    /// sweep with other seeds or other scenario files).
    #[error("{}: holds the records of another sweep ({theirs}, this one is {ours}) (hint: use a new --out folder, or delete this one to start over)", dir.display())]
    OtherSweep {
        /// The folder.
        dir: PathBuf,
        /// Its sweep's name and fingerprint.
        theirs: String,
        /// This sweep's.
        ours: String,
    },
    /// A file or folder could not be written; the records written before
    /// it are whole and kept.
    #[error("{}: cannot write: {source} (hint: the records already written are kept; free space or fix the permissions, then rerun the same command to resume)", path.display())]
    Write {
        /// What was being written.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A records folder could not be read, or holds a file that is not a
    /// record.
    #[error("{}: {message}", path.display())]
    Records {
        /// The folder or file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The merge found keys missing or given twice.
    #[error("{}: {message}", dir.display())]
    Incomplete {
        /// The records folder.
        dir: PathBuf,
        /// Which keys (up to 10 named).
        message: String,
        /// Keys missing.
        missing: usize,
        /// Keys recorded more than once, or not of this sweep.
        duplicate: usize,
    },
}
