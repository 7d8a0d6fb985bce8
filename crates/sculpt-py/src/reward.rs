//! `sculpt.CompositeReward`: the composite reward `r_τ + r_v` of converged
//! LEARN-WITH-USER-REWARDS with given advice, frozen as a table over the
//! pairs, for any agent. The table and its loop check are
//! `sculpt_learn::FrozenReward`; this module converts.

use std::sync::OnceLock;

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sculpt_advice::{Advice, PairId, RewardModel};
use sculpt_learn::{FrozenReward, SafeDiscounts};

use crate::learner::{known_p, learn_error};
use crate::names;
use crate::scenario::Scenario;

/// The frozen composite reward of a scenario with advice, built at one γ.
#[pyclass(module = "sculpt._sculpt", frozen)]
pub struct CompositeReward {
    first: Vec<usize>,
    /// Target via-point of each pair.
    targets: Vec<usize>,
    /// `r_τ`, `r_v`, the true `P` and the γ it was built at.
    frozen: FrozenReward,
    lower: Vec<f64>,
    upper: Vec<f64>,
    pairs: Vec<(String, String)>,
    names: Vec<String>,
    /// The task's start.
    start: sculpt_advice::StateId,
    sweeps: usize,
    converged: bool,
    rewards: String,
    /// Found on first use (up to 10⁴ exact checks).
    safe: OnceLock<SafeDiscounts>,
}

#[pymethods]
impl CompositeReward {
    /// Replays the timeline `[Converge, Advise(pair), Converge, …]` (each
    /// piece of `advice`, pairs `(from, to)` by names, recommended once, in
    /// order, each followed by a convergence) through the scenario layer,
    /// with the scenario's own settings — its reward model, its P (known,
    /// or learnt with its prior and exploration schedule) — and freezes
    /// `r_τ + r_v`. `rewards` overrides the reward model: `"paper"` (the
    /// bounded quadruple) or `"unbounded"` (the baseline without bounds,
    /// `f₁ = R · ω*`, no f₂). `explore` episodes (a scenario whose P is
    /// learnt) are run first, as an `Explore` step. The learner converges
    /// at `gamma` (default: the scenario's): the bounds, and so the
    /// guarantee, hold for agents whose discount is near it (see
    /// `guarantee`). `seed` overrides the scenario's simulator seed.
    /// Releases the GIL.
    #[new]
    #[pyo3(signature = (scenario, advice = Vec::new(), gamma = None, rewards = None, explore = 0, seed = None))]
    fn new(
        py: Python<'_>,
        scenario: &Scenario,
        advice: Vec<(String, String)>,
        gamma: Option<f64>,
        rewards: Option<&str>,
        explore: usize,
        seed: Option<u64>,
    ) -> PyResult<CompositeReward> {
        let s = scenario.inner.clone();
        let (model, label) = match rewards {
            Some(r) => (model_of(r, &s)?, r.to_string()),
            None => (s.model().clone(), model_name(s.model()).to_string()),
        };
        let mut params = s.params();
        if let Some(g) = gamma {
            params.gamma = agent_gamma(g)?;
        }
        let advice = advice_of(&s, &advice)?;
        if explore > 0 && matches!(s.probabilities(), sculpt_scenario::ProbabilitySource::Known) {
            return Err(PyValueError::new_err(format!(
                "explore={explore}: {}'s P is known (probabilities: Known(...)), there is nothing to learn; \
                 use a scenario whose probabilities are Learnt(...) (such as scenarios/learnt-p.ron), or explore=0",
                s.name()
            )));
        }
        let truth = known_p(&s)?;
        let seed = seed.unwrap_or(s.seed());
        let frozen = py.detach(|| -> Result<_, String> {
            use sculpt_scenario::{Replayer, Step};
            let mut r =
                Replayer::with_learning(&s, params, model, seed).map_err(|e| e.to_string())?;
            let first = if explore > 0 {
                Step::Explore(explore, "explored".into())
            } else {
                Step::Converge("converged".into())
            };
            let step = |r: &mut Replayer<'_>, st: &Step| r.step(st).map_err(|e| e.to_string());
            let mut phase = step(&mut r, &first)?;
            for (i, a) in advice.iter().enumerate() {
                step(&mut r, &Step::Advise(*a))?;
                phase = step(&mut r, &Step::Converge(format!("advice {}", i + 1)))?;
            }
            let phase = phase.ok_or("a convergence step snapshots its phase")?;
            Ok(freeze(
                &s,
                r.learner(),
                &truth,
                phase.sweeps,
                phase.converged,
                &label,
            ))
        });
        frozen.map_err(pyo3::exceptions::PyRuntimeError::new_err)?
    }

    /// `r_τ + r_v` of the controller of `action` (a via-point name, or an
    /// action index) at `state` (a name or an index).
    fn reward(&self, state: &Bound<'_, PyAny>, action: &Bound<'_, PyAny>) -> PyResult<f64> {
        let s = self.state_of(state)?;
        let k = self.pair_of(s, action)?;
        Ok(self.frozen.composite(PairId(k as u32)))
    }

    /// `r_v` alone, as [`CompositeReward::reward`] is addressed.
    fn user_reward_of(&self, state: &Bound<'_, PyAny>, action: &Bound<'_, PyAny>) -> PyResult<f64> {
        let s = self.state_of(state)?;
        let k = self.pair_of(s, action)?;
        Ok(self.frozen.user_reward()[k])
    }

    /// Batched: `r_τ + r_v` for arrays of state and action indices (int64,
    /// the same length; read without copies). An action index with no
    /// controller at its state is a `ValueError` naming the position.
    fn rewards<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray1<'_, i64>,
        actions: PyReadonlyArray1<'_, i64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.batch(py, states, actions, true)
    }

    /// imitation's `RewardFn`: `(state, action, next_state, done) ->
    /// ndarray` of index arrays. As sculpt pays rewards, a transition is
    /// paid `r_τ + r_v` of its pair when the controller succeeded (the
    /// next state is the controller's target) and 0 when it failed (the
    /// robot stayed); `done` is not needed.
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        state: PyReadonlyArray1<'_, i64>,
        action: PyReadonlyArray1<'_, i64>,
        next_state: PyReadonlyArray1<'_, i64>,
        done: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let _ = done;
        let next = next_state.as_array();
        if next.len() != state.as_array().len() {
            return Err(PyValueError::new_err(format!(
                "next_state has {} entries and state {}: they must be the same length",
                next.len(),
                state.as_array().len()
            )));
        }
        let paid = self.batch(py, state.clone(), action.clone(), true)?;
        let (s, a) = (state.as_array(), action.as_array());
        let mut out: Vec<f64> = paid.to_vec()?;
        for i in 0..out.len() {
            let k = self.first[s[i] as usize] + a[i] as usize;
            let target = self.targets[k];
            if next[i] != target as i64 {
                out[i] = 0.0;
            }
        }
        Ok(PyArray1::from_vec(py, out))
    }

    /// Batched `r_v` alone.
    fn user_rewards<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray1<'_, i64>,
        actions: PyReadonlyArray1<'_, i64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.batch(py, states, actions, false)
    }

    /// Every pair as `(from, to)` names: the order of the arrays.
    #[getter]
    fn pairs(&self) -> Vec<(String, String)> {
        self.pairs.clone()
    }

    /// `r_v` per pair.
    #[getter]
    fn user_reward<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.frozen.user_reward())
    }

    /// `r_τ` per pair.
    #[getter]
    fn task_reward<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.frozen.task_reward())
    }

    /// The discount the learner converged at, which the bounds were
    /// computed for.
    #[getter]
    fn gamma(&self) -> f64 {
        self.frozen.built_at()
    }

    /// The interval of agent discounts for which the frozen reward is
    /// loop-free, as in `guarantee()["safe_discounts"]` (None when it loops
    /// at its own γ).
    #[getter]
    fn safe_discounts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        safe_dict(py, self.safe())
    }

    /// The guarantee, with numbers, for an agent that learns this frozen
    /// reward at discount `gamma` (default: the γ it was built at).
    /// `loop_free` is decided exactly for that discount: the optimal
    /// policy of the frozen MDP (the true `P`, `r_τ + r_v`, the robot stays
    /// where a controller fails) reaches the goal without repeating a state
    /// from every via-point with `V > 0` (`looping_from` and `failing`
    /// name those that do not; `route` is the optimal route from the
    /// task's start and `route_end` how it ends). `safe_discounts` is the interval of agent
    /// discounts around the built one for which it is loop-free. The
    /// bounds (`advised_pairs`, `within_bounds`) are those at the built γ's
    /// converged `Q` (`lower < r_v < upper`, up to sculpt's `BOUND_NOISE`).
    /// Releases the GIL.
    #[pyo3(signature = (gamma = None))]
    fn guarantee<'py>(&self, py: Python<'py>, gamma: Option<f64>) -> PyResult<Bound<'py, PyDict>> {
        let agent = match gamma {
            Some(g) => agent_gamma(g)?,
            None => self.frozen.built_at(),
        };
        let check = py
            .detach(|| self.frozen.loop_free_at(agent))
            .map_err(learn_error)?;
        let d = PyDict::new(py);
        let rows = pyo3::types::PyList::empty(py);
        let mut outside = 0usize;
        let user = self.frozen.user_reward();
        for (k, (a, b)) in self.pairs.iter().enumerate() {
            let (lo, rv, hi) = (self.lower[k], user[k], self.upper[k]);
            let within = sculpt_advice::within_bounds(rv, (lo, hi), sculpt_advice::BOUND_NOISE);
            if !within {
                outside += 1;
            }
            if rv != 0.0 || !within {
                let row = PyDict::new(py);
                row.set_item("pair", (a, b))?;
                row.set_item("user_reward", rv)?;
                row.set_item("lower", lo)?;
                row.set_item("upper", hi)?;
                row.set_item("within", within)?;
                rows.append(row)?;
            }
        }
        let failing = pyo3::types::PyList::empty(py);
        for &(st, end) in &check.failing {
            let row = PyDict::new(py);
            let path = self.frozen.greedy_path(&check, st);
            row.set_item("state", &self.names[st.get()])?;
            row.set_item(
                "route",
                path.states
                    .iter()
                    .map(|v| self.names[v.get()].clone())
                    .collect::<Vec<_>>(),
            )?;
            row.set_item("end", end_name(end))?;
            if let sculpt_learn::PathEnd::Loop(at) = end {
                row.set_item("at", &self.names[at.get()])?;
            }
            failing.append(row)?;
        }
        let looping: Vec<&str> = check
            .looping_from()
            .iter()
            .map(|v| self.names[v.get()].as_str())
            .collect();
        let route = self.frozen.greedy_path(&check, self.start);
        d.set_item(
            "route",
            route
                .states
                .iter()
                .map(|v| self.names[v.get()].clone())
                .collect::<Vec<_>>(),
        )?;
        d.set_item("route_end", end_name(route.end))?;
        d.set_item("gamma", agent)?;
        d.set_item("built_at", self.frozen.built_at())?;
        d.set_item("rewards", &self.rewards)?;
        d.set_item("advised_pairs", rows)?;
        d.set_item("outside_bounds", outside)?;
        d.set_item("within_bounds", outside == 0)?;
        d.set_item("loop_free", check.loop_free())?;
        d.set_item("looping_from", looping)?;
        d.set_item("failing", failing)?;
        d.set_item("checked_states", check.checked)?;
        let safe = py.detach(|| *self.safe());
        d.set_item("safe_discounts", safe_dict(py, &safe)?)?;
        d.set_item("sweeps", self.sweeps)?;
        d.set_item("converged", self.converged)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "CompositeReward({}, gamma={}, {} pairs, {} with a user reward)",
            self.rewards,
            self.frozen.built_at(),
            self.pairs.len(),
            self.frozen
                .user_reward()
                .iter()
                .filter(|&&x| x != 0.0)
                .count()
        )
    }
}

/// The name of a scenario's reward model, for the repr and `guarantee`.
fn model_name(m: &RewardModel) -> &'static str {
    match m {
        RewardModel::Paper => "paper",
        RewardModel::Generic { .. } => "generic",
        RewardModel::Unbounded { .. } => "unbounded",
        RewardModel::Potential { .. } => "potential",
        _ => "custom",
    }
}

/// The reward model named `rewards`.
fn model_of(rewards: &str, s: &sculpt_scenario::Scenario) -> PyResult<RewardModel> {
    match rewards {
        "paper" => Ok(RewardModel::Paper),
        "unbounded" => Ok(RewardModel::Unbounded {
            k: s.task().final_reward,
        }),
        other => Err(PyValueError::new_err(format!(
            "rewards must be \"paper\" or \"unbounded\", got {other:?}"
        ))),
    }
}

/// Pairs by names as advice.
fn advice_of(s: &sculpt_scenario::Scenario, advice: &[(String, String)]) -> PyResult<Vec<Advice>> {
    advice
        .iter()
        .map(|(a, b)| {
            let k = names::pair(s, a, b)?;
            Ok(Advice::Pair {
                state: s.graph().source(k),
                target: s.graph().target(k),
            })
        })
        .collect()
}

/// How a route ends, as the learner's `greedy_path` says it.
fn end_name(end: sculpt_learn::PathEnd) -> &'static str {
    match end {
        sculpt_learn::PathEnd::Goal => "goal",
        sculpt_learn::PathEnd::Loop(_) => "loop",
        sculpt_learn::PathEnd::DeadEnd => "dead_end",
    }
}

/// An agent's discount, or a `ValueError` saying what is accepted.
fn agent_gamma(g: f64) -> PyResult<f64> {
    if g > 0.0 && g < 1.0 {
        Ok(g)
    } else {
        Err(PyValueError::new_err(format!(
            "gamma must be a discount strictly between 0 and 1, got {g}"
        )))
    }
}

/// `safe_discounts` as a dict: `low`, `high` (None when it loops at its own
/// γ), `resolution`, `fails_below`, `fails_above`, `built_at`.
fn safe_dict<'py>(py: Python<'py>, s: &SafeDiscounts) -> PyResult<Bound<'py, PyAny>> {
    let d = PyDict::new(py);
    d.set_item("low", s.interval.map(|i| i.0))?;
    d.set_item("high", s.interval.map(|i| i.1))?;
    d.set_item("resolution", s.resolution)?;
    d.set_item("fails_below", s.fails_below)?;
    d.set_item("fails_above", s.fails_above)?;
    d.set_item("built_at", s.built_at)?;
    Ok(d.into_any())
}

/// The converged learner's tables, frozen with the true `P`.
fn freeze(
    s: &sculpt_scenario::Scenario,
    l: &sculpt_learn::TaskLearner<'_>,
    truth: &sculpt_learn::Probabilities,
    sweeps: usize,
    converged: bool,
    rewards: &str,
) -> PyResult<CompositeReward> {
    let n = s.graph().pair_count();
    let per = |f: &dyn Fn(PairId) -> f64| (0..n).map(|k| f(PairId(k as u32))).collect::<Vec<f64>>();
    let first: Vec<usize> = (0..=s.graph().states())
        .map(|st| {
            if st == s.graph().states() {
                n
            } else {
                s.graph().pairs(sculpt_advice::StateId(st as u32)).start
            }
        })
        .collect();
    Ok(CompositeReward {
        first,
        targets: (0..n)
            .map(|k| s.graph().target(PairId(k as u32)).get())
            .collect(),
        frozen: FrozenReward::of(l, truth).map_err(learn_error)?,
        lower: per(&|k| l.bounds(k).0),
        upper: per(&|k| l.bounds(k).1),
        pairs: crate::scenario::pairs(s),
        names: s
            .world()
            .via_points()
            .iter()
            .map(|v| v.name.clone())
            .collect(),
        start: s.task().start,
        sweeps,
        converged,
        rewards: rewards.to_string(),
        safe: OnceLock::new(),
    })
}

impl CompositeReward {
    fn safe(&self) -> &SafeDiscounts {
        self.safe.get_or_init(|| self.frozen.safe_discounts())
    }

    fn state_of(&self, state: &Bound<'_, PyAny>) -> PyResult<usize> {
        if let Ok(name) = state.extract::<String>() {
            return self.names.iter().position(|n| *n == name).ok_or_else(|| {
                pyo3::exceptions::PyKeyError::new_err(format!("no via-point named {name:?}"))
            });
        }
        let i: i64 = state.extract()?;
        if i < 0 || i as usize >= self.names.len() {
            return Err(PyIndexError::new_err(format!(
                "state {i} out of range: the world has {} via-points",
                self.names.len()
            )));
        }
        Ok(i as usize)
    }

    fn pair_of(&self, s: usize, action: &Bound<'_, PyAny>) -> PyResult<usize> {
        let range = self.first[s]..self.first[s + 1];
        if let Ok(name) = action.extract::<String>() {
            return range
                .clone()
                .find(|&k| self.pairs[k].1 == name)
                .ok_or_else(|| {
                    let refusal = sculpt_scenario::Refusal::NotApplicable {
                        state: self.names[s].clone(),
                        action: name.clone(),
                        applicable: range.map(|k| self.pairs[k].1.clone()).collect(),
                    };
                    PyValueError::new_err(refusal.to_string())
                });
        }
        let a: i64 = action.extract()?;
        if a < 0 || a as usize >= range.len() {
            return Err(PyValueError::new_err(format!(
                "action {a} has no controller at {} ({} actions there)",
                self.names[s],
                range.len()
            )));
        }
        Ok(range.start + a as usize)
    }

    fn batch<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray1<'_, i64>,
        actions: PyReadonlyArray1<'_, i64>,
        with_task: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (s, a) = (states.as_array(), actions.as_array());
        if s.len() != a.len() {
            return Err(PyValueError::new_err(format!(
                "states has {} entries and actions {}: they must be the same length",
                s.len(),
                a.len()
            )));
        }
        let mut out = Vec::with_capacity(s.len());
        for (i, (&st, &ac)) in s.iter().zip(a.iter()).enumerate() {
            if st < 0 || st as usize >= self.names.len() {
                return Err(PyIndexError::new_err(format!(
                    "states[{i}] = {st} out of range: the world has {} via-points",
                    self.names.len()
                )));
            }
            let (lo, hi) = (self.first[st as usize], self.first[st as usize + 1]);
            if ac < 0 || ac as usize >= hi - lo {
                return Err(PyValueError::new_err(format!(
                    "actions[{i}] = {ac} has no controller at {} ({} actions there)",
                    self.names[st as usize],
                    hi - lo
                )));
            }
            let k = lo + ac as usize;
            let task = if with_task {
                self.frozen.task_reward()[k]
            } else {
                0.0
            };
            out.push(self.frozen.user_reward()[k] + task);
        }
        Ok(PyArray1::from_vec(py, out))
    }
}
