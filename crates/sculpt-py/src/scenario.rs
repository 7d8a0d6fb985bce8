//! `sculpt.Scenario`: a scenario file, loaded or parsed, and its replay.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;
use sculpt_scenario::ScenarioError as RustError;

use crate::to_python;

/// A scenario error as `sculpt.ScenarioError`, with `.path`, `.line` and
/// `.column` (None where the error has no place) and the CLI's message
/// (the error and its causes).
pub(crate) fn error(e: RustError) -> PyErr {
    let mut message = e.to_string();
    let mut source = std::error::Error::source(&e);
    while let Some(s) = source {
        message.push_str(&format!(": {s}"));
        source = s.source();
    }
    let (path, line, column) = match (e.location(), &e) {
        (Some(l), _) => (Some(l.file.clone()), Some(l.line), Some(l.column)),
        (
            None,
            RustError::Missing { file }
            | RustError::NotAFile { file }
            | RustError::Read { file, .. }
            | RustError::Learn { file, .. }
            | RustError::World { file, .. },
        ) => (Some(file.clone()), None, None),
        (None, _) => (None, None, None),
    };
    let kind = match &e {
        RustError::Missing { .. } => "missing",
        RustError::NotAFile { .. } => "not-a-file",
        RustError::Read { .. } => "read",
        RustError::NotText { .. } => "not-text",
        RustError::Syntax { .. } => "syntax",
        RustError::Invalid { .. } => "invalid",
        RustError::Learn { .. } => "learn",
        RustError::World { .. } => "world",
        _ => "other",
    };
    let problem = match &e {
        RustError::Invalid { problem, .. } => Some(kebab(&format!("{problem:?}"))),
        _ => None,
    };
    let path = path.map(|p| p.display().to_string());
    Python::attach(|py| {
        crate::raise(
            py,
            "ScenarioError",
            (message.clone(), path, line, column, kind, problem),
        )
    })
}

/// The variant's name of a `Debug` rendering, in kebab case:
/// `UnknownName { … }` → `unknown-name`.
fn kebab(debug: &str) -> String {
    let name: String = debug
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric())
        .collect();
    let mut out = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_ascii_uppercase() {
            if i > 0 {
                out.push('-');
            }
            out.push(c.to_ascii_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}

/// A scenario: a world, a task, how learning runs, how advice becomes
/// reward, a timeline and its expectations (docs/scenarios.md).
#[pyclass(module = "sculpt._sculpt", frozen)]
pub struct Scenario {
    pub(crate) inner: Arc<sculpt_scenario::Scenario>,
}

#[pymethods]
impl Scenario {
    /// Loads the scenario file at `path` (names inside it are relative to
    /// its folder).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Scenario> {
        let s = py
            .detach(|| sculpt_scenario::Scenario::load(&path))
            .map_err(error)?;
        Ok(Scenario { inner: Arc::new(s) })
    }

    /// Parses scenario text; `path` stands for the file in messages, and
    /// names inside the text are relative to its folder (default: the
    /// current folder).
    #[staticmethod]
    #[pyo3(signature = (text, path = None))]
    fn parse(py: Python<'_>, text: &str, path: Option<PathBuf>) -> PyResult<Scenario> {
        let path = path.unwrap_or_else(|| PathBuf::from("<text>.ron"));
        let s = py
            .detach(|| sculpt_scenario::Scenario::parse(text, &path))
            .map_err(error)?;
        Ok(Scenario { inner: Arc::new(s) })
    }

    /// A scenario bundled with the package: "paper", "adversarial",
    /// "turtlebot3" or "generated".
    #[staticmethod]
    fn bundled(py: Python<'_>, name: &str) -> PyResult<Scenario> {
        crate::bundled::path_of(name).map_err(pyo3::exceptions::PyValueError::new_err)?;
        let s = py
            .detach(|| crate::bundled::scenario(name))
            .map_err(error)?;
        Ok(Scenario { inner: Arc::new(s) })
    }

    /// Its name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Its seed (the simulator's, for environments made without one).
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.seed()
    }

    /// Its file.
    #[getter]
    fn path(&self) -> String {
        self.inner.path().display().to_string()
    }

    /// The via-points' names, in the world's order (state indices).
    #[getter]
    fn via_points(&self) -> Vec<String> {
        self.inner
            .world()
            .via_points()
            .iter()
            .map(|v| v.name.clone())
            .collect()
    }

    /// Every state-action pair as `(from, to)` names, in the graph's order.
    #[getter]
    fn pairs(&self) -> Vec<(String, String)> {
        pairs(&self.inner)
    }

    /// The true success probability of every pair (the execution model's),
    /// in the order of `pairs`.
    fn probabilities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let p = self.inner.known_probabilities().map_err(error)?;
        Ok(numpy::PyArray1::from_slice(py, p.as_slice()))
    }

    /// The task's start via-point.
    #[getter]
    fn start(&self) -> String {
        self.inner.state_name(self.inner.task().start).to_string()
    }

    /// Replays the timeline and checks the expectations: the report exactly
    /// as `cargo xtask run --json` writes it (one element of its list;
    /// docs/json-schema.json), as dicts and lists.
    fn replay(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let s = self.inner.clone();
        let report = py
            .detach(move || {
                s.require_expectations()?;
                let replay = s.replay()?;
                Ok::<_, RustError>(s.to_json(&replay))
            })
            .map_err(error)?;
        to_python(py, &report)
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}, {} via-points, {} pairs)",
            self.inner.name(),
            self.inner.graph().states(),
            self.inner.graph().pair_count()
        )
    }
}

/// `(from, to)` names of every pair, in the graph's order.
pub(crate) fn pairs(s: &sculpt_scenario::Scenario) -> Vec<(String, String)> {
    let g = s.graph();
    (0..g.states() as u32)
        .flat_map(|st| {
            g.pairs(sculpt_advice::StateId(st)).map(move |k| {
                (
                    sculpt_advice::StateId(st),
                    g.target(sculpt_advice::PairId(k as u32)),
                )
            })
        })
        .map(|(a, b)| (s.state_name(a).to_string(), s.state_name(b).to_string()))
        .collect()
}
