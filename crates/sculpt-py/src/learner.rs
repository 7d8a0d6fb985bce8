//! `sculpt.Learner`: LEARN-WITH-USER-REWARDS on a scenario's world, its
//! tables as numpy arrays.

use std::sync::Arc;

use numpy::PyArray1;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use sculpt_advice::{Advice, PairId};
use sculpt_learn::{Probabilities, TaskLearner};
use sculpt_scenario::{RouteEnd, Scenario as RustScenario};

use crate::names;
use crate::scenario::Scenario;

/// The learner a [`Cell`] owns, by its graph's lifetime.
pub(crate) type Borrowing<'a> = TaskLearner<'a>;

self_cell::self_cell!(
    /// A scenario and a learner of its graph.
    pub(crate) struct Cell {
        owner: Arc<RustScenario>,
        #[not_covariant]
        dependent: Borrowing,
    }
);

/// A learner error as a Python exception.
pub(crate) fn learn_error(e: sculpt_learn::LearnError) -> PyErr {
    match e {
        sculpt_learn::LearnError::InvalidParameter { .. } => PyValueError::new_err(e.to_string()),
        other => PyRuntimeError::new_err(other.to_string()),
    }
}

/// A fresh learner of `s` (its task, learning parameters and reward
/// model), or with `model` instead.
pub(crate) fn cell(
    s: Arc<RustScenario>,
    model: Option<sculpt_advice::RewardModel>,
) -> PyResult<Cell> {
    Cell::try_new(s, |s| {
        TaskLearner::new(
            s.graph(),
            s.task().clone(),
            s.params(),
            model.unwrap_or_else(|| s.model().clone()),
        )
    })
    .map_err(learn_error)
}

/// The scenario's true success probabilities (its execution model).
pub(crate) fn known_p(s: &RustScenario) -> PyResult<Probabilities> {
    s.known_probabilities().map_err(crate::scenario::error)
}

/// The learner of a scenario: `Q`, bias and user reward of its task, with
/// `P` known from the scenario's execution model (the truth the simulator
/// uses).
#[pyclass(module = "sculpt._sculpt")]
pub struct Learner {
    cell: Cell,
    p: Probabilities,
}

#[pymethods]
impl Learner {
    #[new]
    fn new(scenario: &Scenario) -> PyResult<Learner> {
        let s = scenario.inner.clone();
        let p = known_p(&s)?;
        Ok(Learner {
            cell: cell(s, None)?,
            p,
        })
    }

    /// Sweeps to the tolerance (or the sweep budget): `{"sweeps": n,
    /// "converged": bool}`. Releases the GIL.
    fn run(&mut self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let p = &self.p;
        let cell = &mut self.cell;
        let report = py
            .detach(|| cell.with_dependent_mut(|_, l| l.run(p)))
            .map_err(learn_error)?;
        let d = pyo3::types::PyDict::new(py);
        d.set_item("sweeps", report.sweeps)?;
        d.set_item("converged", report.converged)?;
        Ok(d.into_any().unbind())
    }

    /// `n` sweeps (at least 1). Releases the GIL.
    fn sweep(&mut self, py: Python<'_>, n: usize) -> PyResult<()> {
        let p = &self.p;
        let cell = &mut self.cell;
        py.detach(|| {
            cell.with_dependent_mut(|_, l| {
                for _ in 0..n.max(1) {
                    l.sweep(p)?;
                }
                Ok(())
            })
        })
        .map_err(learn_error)
    }

    /// Recommends a pair, `advise(pair=("start", "west-office"))`, or a
    /// state, `advise(state="hall-w", from_="start")` (`from_` defaults to
    /// the task's start). Returns the pairs recommended, by names.
    #[pyo3(signature = (pair = None, state = None, from_ = None))]
    fn advise(
        &mut self,
        py: Python<'_>,
        pair: Option<(String, String)>,
        state: Option<String>,
        from_: Option<String>,
    ) -> PyResult<Vec<(String, String)>> {
        let s = self.cell.borrow_owner().clone();
        let advice = match (pair, state) {
            (Some((a, b)), None) => {
                if from_.is_some() {
                    return Err(PyValueError::new_err(
                        "from_ goes with state=, not with pair=",
                    ));
                }
                let k = names::pair(&s, &a, &b)?;
                Advice::Pair {
                    state: s.graph().source(k),
                    target: s.graph().target(k),
                }
            }
            (None, Some(st)) => {
                let to = names::state(&s, &st)?;
                let from = from_.as_deref().map(|f| names::state(&s, f)).transpose()?;
                if from.unwrap_or(s.task().start) == to {
                    return Err(PyValueError::new_err(format!(
                        "recommending {st} from {st} recommends nothing: name another state or from_"
                    )));
                }
                Advice::State { state: to, from }
            }
            _ => {
                return Err(PyValueError::new_err(
                    "advise takes exactly one of pair=(from, to) or state=name",
                ));
            }
        };
        let p = &self.p;
        let cell = &mut self.cell;
        // A recommended state converges a sub-task: release the GIL.
        let pairs = py
            .detach(|| cell.with_dependent_mut(|_, l| l.advise(&advice, p)))
            .map_err(learn_error)?;
        let g = s.graph();
        Ok(pairs
            .into_iter()
            .map(|k| (names::name(&s, g.source(k)), names::name(&s, g.target(k))))
            .collect())
    }

    /// The greedy route from `start` (default: the task's start): the
    /// via-points' names and how it ends (`{"kind": "goal"}`,
    /// `{"kind": "loop", "at": name}`, `{"kind": "dead_end"}`).
    #[pyo3(signature = (start = None))]
    fn greedy_path(
        &self,
        py: Python<'_>,
        start: Option<String>,
    ) -> PyResult<(Vec<String>, Py<PyAny>)> {
        let s = self.cell.borrow_owner();
        let from = match start {
            Some(n) => names::state(s, &n)?,
            None => s.task().start,
        };
        let path = self.cell.with_dependent(|_, l| l.greedy_path(from));
        let end = RouteEnd::of(s.world(), path.end);
        Ok((
            path.states.iter().map(|&x| names::name(s, x)).collect(),
            crate::to_python(py, &end)?,
        ))
    }

    /// Every pair as `(from, to)` names: the order of the arrays.
    #[getter]
    fn pairs(&self) -> Vec<(String, String)> {
        crate::scenario::pairs(self.cell.borrow_owner())
    }

    /// `Q` per pair (a new array).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.cell
            .with_dependent(|_, l| PyArray1::from_slice(py, l.q_values()))
    }

    /// The smoothed user reward `r_v` per pair.
    #[getter]
    fn user_reward<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_pair(py, |l, k| l.user_reward(k))
    }

    /// The bias per pair.
    #[getter]
    fn bias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        self.cell.with_dependent(|_, l| {
            let v: Vec<i64> = (0..l.graph().pair_count())
                .map(|k| l.bias().get(PairId(k as u32)))
                .collect();
            PyArray1::from_vec(py, v)
        })
    }

    /// The task reward per pair.
    #[getter]
    fn task_reward<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_pair(py, |l, k| l.task_reward(k))
    }

    /// The lower bound on each pair's user reward at the current `Q`.
    #[getter]
    fn lower_bound<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_pair(py, |l, k| l.bounds(k).0)
    }

    /// The upper bound on each pair's user reward at the current `Q`.
    #[getter]
    fn upper_bound<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_pair(py, |l, k| l.bounds(k).1)
    }

    /// Sweeps run so far.
    #[getter]
    fn sweeps(&self) -> usize {
        self.cell.with_dependent(|_, l| l.sweeps())
    }

    fn __repr__(&self) -> String {
        let s = self.cell.borrow_owner();
        format!(
            "Learner({:?}, {} sweeps)",
            s.name(),
            self.cell.with_dependent(|_, l| l.sweeps())
        )
    }
}

impl Learner {
    fn per_pair<'py>(
        &self,
        py: Python<'py>,
        f: impl Fn(&TaskLearner<'_>, PairId) -> f64,
    ) -> Bound<'py, PyArray1<f64>> {
        self.cell.with_dependent(|_, l| {
            let v: Vec<f64> = (0..l.graph().pair_count())
                .map(|k| f(l, PairId(k as u32)))
                .collect();
            PyArray1::from_vec(py, v)
        })
    }
}
