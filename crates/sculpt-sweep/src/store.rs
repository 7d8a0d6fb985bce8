//! A records folder: `sweep.json` (the manifest) and `records/`, one JSON
//! file per key, each written whole or not at all.

use std::collections::HashSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::SweepError;
use crate::file::{Manifest, Sweep};
use crate::key::Key;
use crate::run::{Outcome, Record, run_keys};

/// The manifest's file name in a records folder.
pub const MANIFEST: &str = "sweep.json";
/// The records' folder in a records folder.
pub const RECORDS: &str = "records";
/// The prefix of a record being written (ignored by the merge; a killed
/// process may leave one behind, which is safe to delete).
pub const TEMPORARY: &str = ".tmp-";

/// Which share of a sweep to run: shard `index` of `count`, 1-based (a key
/// belongs to shard `hash(key) mod count + 1`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// I, in 1..=N.
    pub index: usize,
    /// N ≥ 1.
    pub count: usize,
}

impl Shard {
    /// The whole sweep: 1/1.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Shard `index` of `count`.
    ///
    /// # Errors
    /// [`SweepError::Shard`] unless 1 ≤ index ≤ count.
    pub fn new(index: usize, count: usize) -> Result<Shard, SweepError> {
        if count == 0 || index == 0 || index > count {
            return Err(SweepError::Shard { index, count });
        }
        Ok(Shard { index, count })
    }

    /// `I/N`, as `--shard` takes it.
    ///
    /// # Errors
    /// Text that is not `I/N` with 1 ≤ I ≤ N.
    pub fn parse(text: &str) -> Result<Shard, SweepError> {
        let bad = || SweepError::Shard { index: 0, count: 0 };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        Shard::new(
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        )
    }

    /// Whether `key` is this shard's.
    pub fn owns(&self, key: &Key) -> bool {
        key.shard(self.count) == self.index
    }
}

/// What a shard's run did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ShardReport {
    /// The shard's keys.
    pub keys: usize,
    /// Keys whose record was already there (skipped: resume).
    pub skipped: usize,
    /// Runs made and recorded.
    pub ran: usize,
    /// Of those, runs that failed (recorded as failures).
    pub failed: usize,
}

/// A records folder opened for one sweep.
#[derive(Debug)]
pub struct Store {
    dir: PathBuf,
    records: PathBuf,
}

fn write_error(path: &Path) -> impl FnOnce(std::io::Error) -> SweepError + '_ {
    move |source| SweepError::Write {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder
/// and a rename: readers (and a rerun) see the whole file or none. The
/// temporary file is removed on error.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), SweepError> {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let dir = path.parent().expect("a file in a folder");
    let name = path.file_name().expect("a file").to_string_lossy();
    let tmp = dir.join(format!(
        "{TEMPORARY}{}-{}-{name}",
        std::process::id(),
        NEXT.fetch_add(1, Ordering::Relaxed)
    ));
    let result = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes))
        .and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(write_error(path))
}

impl Store {
    /// Opens (creating it) the records folder `dir` for `manifest`: writes
    /// `sweep.json` if absent, and refuses a folder that holds another
    /// sweep's.
    ///
    /// # Errors
    /// [`SweepError::Write`] if the folder cannot be made or written;
    /// [`SweepError::OtherSweep`]; [`SweepError::Records`] for an unreadable
    /// manifest.
    pub fn open(dir: &Path, manifest: &Manifest) -> Result<Store, SweepError> {
        let records = dir.join(RECORDS);
        std::fs::create_dir_all(&records).map_err(write_error(&records))?;
        let path = dir.join(MANIFEST);
        if path.exists() {
            let theirs = read_manifest(dir)?;
            if theirs.fingerprint != manifest.fingerprint {
                return Err(SweepError::OtherSweep {
                    dir: dir.to_path_buf(),
                    theirs: theirs.label(),
                    ours: manifest.label(),
                });
            }
        } else {
            let text = serde_json::to_string_pretty(manifest).expect("a manifest is JSON");
            write_atomically(&path, format!("{text}\n").as_bytes())?;
        }
        Ok(Store {
            dir: dir.to_path_buf(),
            records,
        })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The record files present (by file name).
    fn present(&self) -> Result<HashSet<String>, SweepError> {
        let entries = std::fs::read_dir(&self.records).map_err(|e| SweepError::Records {
            path: self.records.clone(),
            message: format!("cannot list: {e}"),
        })?;
        Ok(entries
            .filter_map(Result::ok)
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| !n.starts_with(TEMPORARY))
            .collect())
    }

    /// Writes one record, whole or not at all.
    ///
    /// # Errors
    /// [`SweepError::Write`].
    pub fn write(&self, record: &Record) -> Result<(), SweepError> {
        let mut line = serde_json::to_vec(record).expect("a record is JSON");
        line.push(b'\n');
        write_atomically(&self.records.join(record.key.file_name()), &line)
    }
}

/// Reads the manifest of the records folder `dir`.
///
/// # Errors
/// [`SweepError::Records`] when it is missing or not a manifest.
pub fn read_manifest(dir: &Path) -> Result<Manifest, SweepError> {
    let path = dir.join(MANIFEST);
    let text = std::fs::read_to_string(&path).map_err(|e| SweepError::Records {
        path: path.clone(),
        message: format!("cannot read the sweep's manifest: {e} (hint: is this a folder written by `sweep --out`?)"),
    })?;
    serde_json::from_str(&text).map_err(|e| SweepError::Records {
        path,
        message: format!("not a sweep manifest: {e}"),
    })
}

/// Runs `shard` of `sweep` into the records folder `out`, `jobs` runs at a
/// time, skipping the keys whose record is present (so a rerun resumes),
/// calling `progress(done, todo)` after each record.
///
/// # Errors
/// As [`Store::open`] and [`Store::write`]; the records written before an
/// error are kept.
pub fn run_shard(
    sweep: &Sweep,
    out: &Path,
    shard: Shard,
    jobs: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<ShardReport, SweepError> {
    let store = Store::open(out, sweep.manifest())?;
    let present = store.present()?;
    let mine: Vec<Key> = sweep.keys().into_iter().filter(|k| shard.owns(k)).collect();
    let todo: Vec<Key> = mine
        .iter()
        .filter(|k| !present.contains(&k.file_name()))
        .cloned()
        .collect();
    let (done, failed) = (AtomicUsize::new(0), AtomicUsize::new(0));
    progress(0, todo.len());
    run_keys(sweep, &todo, jobs, &|record: Record| {
        store.write(&record)?;
        if matches!(record.outcome, Outcome::Failed { .. }) {
            failed.fetch_add(1, Ordering::Relaxed);
        }
        progress(done.fetch_add(1, Ordering::Relaxed) + 1, todo.len());
        Ok(())
    })?;
    Ok(ShardReport {
        keys: mine.len(),
        skipped: mine.len() - todo.len(),
        ran: todo.len(),
        failed: failed.into_inner(),
    })
}
