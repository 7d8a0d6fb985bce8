//! Sweeps: one shard of a sweep file into a records folder, and the merge
//! (sculpt-sweep), with the GIL released. The engines (a process pool,
//! Ray) are in `python/sculpt/sweep.py`.

use std::path::PathBuf;

use pyo3::prelude::*;
use sculpt_sweep::{Shard, Sweep, SweepError as RustError};

use crate::to_python;

fn error(e: RustError) -> PyErr {
    let kind = match &e {
        RustError::Invalid { .. } => "invalid",
        RustError::Read { .. } => "read",
        RustError::Shard { .. } => "shard",
        RustError::OtherSweep { .. } => "other-sweep",
        RustError::Write { .. } => "write",
        RustError::Records { .. } => "records",
        RustError::Incomplete { .. } => "incomplete",
        _ => "other",
    };
    Python::attach(|py| crate::raise(py, "SweepError", (e.to_string(), kind)))
}

fn load(path: PathBuf, seeds: Option<usize>) -> PyResult<Sweep> {
    let sweep = Sweep::load(path).map_err(error)?;
    match seeds {
        Some(0) => Err(pyo3::exceptions::PyValueError::new_err(
            "seeds=0 keeps no run (seeds=20 for a quick look)",
        )),
        Some(n) => Ok(sweep.with_seeds(n)),
        None => Ok(sweep),
    }
}

/// `_sculpt.sweep_manifest(path, seeds=None)`: the sweep's manifest (what
/// `sweep.json` holds) and its number of keys.
#[pyfunction]
#[pyo3(signature = (path, seeds = None))]
pub(crate) fn sweep_manifest(
    py: Python<'_>,
    path: PathBuf,
    seeds: Option<usize>,
) -> PyResult<Py<PyAny>> {
    let sweep = load(path, seeds)?;
    #[derive(serde::Serialize)]
    struct Out<'a> {
        manifest: &'a sculpt_sweep::Manifest,
        keys: usize,
    }
    to_python(
        py,
        &Out {
            manifest: sweep.manifest(),
            keys: sweep.keys().len(),
        },
    )
}

/// `_sculpt.sweep_shard(path, out, index=1, count=1, seeds=None, jobs=1)`:
/// runs shard `index` of `count` (1-based) into the records folder `out`,
/// skipping the records present; returns `{"keys", "ran", "skipped",
/// "failed"}`. Releases the GIL for the whole run.
#[pyfunction]
#[pyo3(signature = (path, out, index = 1, count = 1, seeds = None, jobs = 1))]
pub(crate) fn sweep_shard(
    py: Python<'_>,
    path: PathBuf,
    out: PathBuf,
    index: usize,
    count: usize,
    seeds: Option<usize>,
    jobs: usize,
) -> PyResult<Py<PyAny>> {
    let sweep = load(path, seeds)?;
    let shard = Shard::new(index, count).map_err(error)?;
    if jobs == 0 {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "jobs must be at least 1",
        ));
    }
    let report = py
        .detach(|| sculpt_sweep::run_shard(&sweep, &out, shard, jobs, &|_, _| {}))
        .map_err(error)?;
    let dict = pyo3::types::PyDict::new(py);
    dict.set_item("keys", report.keys)?;
    dict.set_item("ran", report.ran)?;
    dict.set_item("skipped", report.skipped)?;
    dict.set_item("failed", report.failed)?;
    Ok(dict.into_any().unbind())
}

/// `_sculpt.sweep_merge(out, file=None)`: merges the records folder `out`;
/// writes the merged bytes to `file` if given; returns them as text (the
/// same bytes as `cargo xtask merge`).
#[pyfunction]
#[pyo3(signature = (out, file = None))]
pub(crate) fn sweep_merge(py: Python<'_>, out: PathBuf, file: Option<PathBuf>) -> PyResult<String> {
    let bytes = py
        .detach(|| sculpt_sweep::merge(&out).map(|m| m.to_json()))
        .map_err(error)?;
    if let Some(f) = file {
        std::fs::write(&f, &bytes).map_err(|e| {
            pyo3::exceptions::PyOSError::new_err(format!("{}: cannot write: {e}", f.display()))
        })?;
    }
    String::from_utf8(bytes).map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
}

/// `_sculpt.bundled_sweep_path(name)`: where bundled sweep `name`
/// ("advice-speedup") is on disk, with the scenarios it names.
#[pyfunction]
pub(crate) fn bundled_sweep_path(name: &str) -> PyResult<String> {
    crate::bundled::sweep_path(name)
        .map(|p| p.display().to_string())
        .map_err(pyo3::exceptions::PyValueError::new_err)
}
