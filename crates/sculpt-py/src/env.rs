//! The simulator behind the Gymnasium environments: one environment
//! ([`EnvCore`]) or a batch stepped in one call ([`VecEnvCore`]).
//!
//! State = the via-point the robot is at; action `i` = the `i`-th
//! controller applicable there (the graph's order). A step executes it in
//! sculpt's seeded simulator: on success the robot is at the controller's
//! target and is paid the task reward of the pair; on failure it stays
//! (as in the paper) and is paid nothing. An action index with no
//! controller at the robot's via-point leaves it where it is, costs the
//! step and is flagged invalid. Goals end the episode (they are absorbing
//! in sculpt's model); states to avoid pay their reward and do not.

use std::sync::Arc;

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use rayon::prelude::*;
use sculpt_advice::{PairId, StateId};
use sculpt_scenario::Scenario as RustScenario;
use sculpt_topo::{ActionId, Simulator, ViaPointId};

use crate::scenario::Scenario;

type Sims<'a> = Vec<Simulator<'a>>;

self_cell::self_cell!(
    /// A scenario and simulators of its world.
    struct SimCell {
        owner: Arc<RustScenario>,
        #[covariant]
        dependent: Sims,
    }
);

/// What every environment of a scenario shares: the graph's layout and the
/// task reward per pair, read from sculpt once.
struct Layout {
    /// Pairs of each state: `first[s]..first[s + 1]`.
    first: Vec<usize>,
    /// Target of each pair.
    target: Vec<u32>,
    /// Task reward of each pair.
    reward: Vec<f64>,
    /// Whether each state is a goal.
    goal: Vec<bool>,
    start: u32,
    /// The largest out-degree: the size of the action space.
    width: usize,
}

impl Layout {
    fn of(s: &RustScenario) -> Layout {
        let g = s.graph();
        let task = s.task();
        let n = g.states();
        let mut first = Vec::with_capacity(n + 1);
        let mut target = Vec::with_capacity(g.pair_count());
        let mut reward = Vec::with_capacity(g.pair_count());
        for st in 0..n as u32 {
            let range = g.pairs(StateId(st));
            first.push(range.start);
            for k in range {
                let t = g.target(PairId(k as u32));
                target.push(t.0);
                reward.push(sculpt_learn::task_reward(task, StateId(st), t));
            }
        }
        first.push(g.pair_count());
        let goal = (0..n)
            .map(|v| task.goals.contains(&StateId(v as u32)))
            .collect();
        let width = (0..n).map(|v| first[v + 1] - first[v]).max().unwrap_or(0);
        Layout {
            first,
            target,
            reward,
            goal,
            start: task.start.0,
            width,
        }
    }

    fn degree(&self, s: u32) -> usize {
        self.first[s as usize + 1] - self.first[s as usize]
    }
}

/// One step's outcome.
#[derive(Clone, Copy)]
struct Stepped {
    at: u32,
    reward: f64,
    terminated: bool,
    success: bool,
    invalid: bool,
}

fn step_one(
    layout: &Layout,
    sim: &mut Simulator<'_>,
    at: u32,
    action: i64,
) -> Result<Stepped, String> {
    let stay = Stepped {
        at,
        reward: 0.0,
        terminated: layout.goal[at as usize],
        success: false,
        invalid: true,
    };
    if action < 0 || action as usize >= layout.degree(at) {
        return Ok(stay);
    }
    let k = layout.first[at as usize] + action as usize;
    let t = layout.target[k];
    let outcome = sim
        .execute(ViaPointId(at), ActionId(t))
        .map_err(|e| e.to_string())?;
    let reward = if outcome.success {
        layout.reward[k]
    } else {
        0.0
    };
    Ok(Stepped {
        at: outcome.at.0,
        reward,
        terminated: layout.goal[outcome.at.0 as usize],
        success: outcome.success,
        invalid: false,
    })
}

fn new_sims(s: &Arc<RustScenario>, seeds: &[u64]) -> PyResult<SimCell> {
    SimCell::try_new(s.clone(), |s| {
        seeds
            .iter()
            .map(|&seed| Simulator::new(s.world(), s.execution().clone(), seed))
            .collect::<Result<Vec<_>, _>>()
    })
    .map_err(|e| PyValueError::new_err(e.to_string()))
}

/// One environment: the robot's via-point and the seeded simulator.
#[pyclass(module = "sculpt._sculpt")]
pub struct EnvCore {
    sims: SimCell,
    layout: Arc<Layout>,
    at: u32,
}

#[pymethods]
impl EnvCore {
    #[new]
    #[pyo3(signature = (scenario, seed = None))]
    fn new(scenario: &Scenario, seed: Option<u64>) -> PyResult<EnvCore> {
        let s = scenario.inner.clone();
        let layout = Arc::new(Layout::of(&s));
        let start = layout.start;
        Ok(EnvCore {
            sims: new_sims(&s, &[seed.unwrap_or(s.seed())])?,
            layout,
            at: start,
        })
    }

    /// Back to the task's start; `seed` restarts the simulator's random
    /// stream. Returns the start.
    #[pyo3(signature = (seed = None))]
    fn reset(&mut self, seed: Option<u64>) -> PyResult<u32> {
        if let Some(seed) = seed {
            let s = self.sims.borrow_owner().clone();
            self.sims = new_sims(&s, &[seed])?;
        }
        self.at = self.layout.start;
        Ok(self.at)
    }

    /// Executes action `action` (an index into `actions(state)`): `(state,
    /// reward, terminated, success, invalid)`.
    fn step(&mut self, action: i64) -> PyResult<(u32, f64, bool, bool, bool)> {
        let (layout, at) = (&self.layout, self.at);
        let r = self
            .sims
            .with_dependent_mut(|_, sims| step_one(layout, &mut sims[0], at, action))
            .map_err(pyo3::exceptions::PyRuntimeError::new_err)?;
        self.at = r.at;
        Ok((r.at, r.reward, r.terminated, r.success, r.invalid))
    }

    /// The via-point the robot is at.
    #[getter]
    fn state(&self) -> u32 {
        self.at
    }

    /// Puts the robot at via-point `state` (for agents that plan from
    /// chosen states).
    fn set_state(&mut self, state: u32) -> PyResult<()> {
        check_state(&self.layout, state)?;
        self.at = state;
        Ok(())
    }

    /// The size of the action space (the largest out-degree).
    #[getter]
    fn width(&self) -> usize {
        self.layout.width
    }

    /// The number of via-points.
    #[getter]
    fn states(&self) -> usize {
        self.layout.goal.len()
    }

    /// Target via-point (index) of each action at `state`.
    fn action_targets(&self, state: u32) -> PyResult<Vec<u32>> {
        check_state(&self.layout, state)?;
        let (a, b) = (
            self.layout.first[state as usize],
            self.layout.first[state as usize + 1],
        );
        Ok(self.layout.target[a..b].to_vec())
    }

    /// Which of the `width` actions exist at `state`.
    fn action_mask<'py>(
        &self,
        py: Python<'py>,
        state: u32,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        check_state(&self.layout, state)?;
        let d = self.layout.degree(state);
        Ok(PyArray1::from_vec(
            py,
            (0..self.layout.width).map(|i| i < d).collect(),
        ))
    }

    /// The pair index of action `action` at `state` (None if invalid).
    fn pair_of(&self, state: u32, action: i64) -> PyResult<Option<usize>> {
        check_state(&self.layout, state)?;
        Ok(
            (action >= 0 && (action as usize) < self.layout.degree(state))
                .then(|| self.layout.first[state as usize] + action as usize),
        )
    }

    /// Whether `state` is a goal.
    fn is_goal(&self, state: u32) -> PyResult<bool> {
        check_state(&self.layout, state)?;
        Ok(self.layout.goal[state as usize])
    }
}

fn check_state(layout: &Layout, state: u32) -> PyResult<()> {
    if (state as usize) < layout.goal.len() {
        Ok(())
    } else {
        Err(PyIndexError::new_err(format!(
            "state {state} out of range: the world has {} via-points",
            layout.goal.len()
        )))
    }
}

/// `n` environments of one scenario stepped together, in Rust, in
/// parallel (rayon), with Gymnasium's `NEXT_STEP` autoreset: the step after
/// an episode ended resets that environment (its observation is the start,
/// reward 0, not terminated) instead of acting.
#[pyclass(module = "sculpt._sculpt")]
pub struct VecEnvCore {
    sims: SimCell,
    layout: Arc<Layout>,
    at: Vec<u32>,
    /// Steps of the running episode, per environment.
    steps: Vec<u32>,
    /// Whether the last step ended the episode (reset on the next).
    ended: Vec<bool>,
    max_steps: u32,
}

/// The buffers one batched step writes.
struct Out<'a> {
    obs: &'a mut [i64],
    reward: &'a mut [f64],
    terminated: &'a mut [bool],
    truncated: &'a mut [bool],
    invalid: &'a mut [bool],
    success: &'a mut [bool],
}

#[pymethods]
impl VecEnvCore {
    #[new]
    #[pyo3(signature = (scenario, num_envs, max_episode_steps, seed = None))]
    fn new(
        scenario: &Scenario,
        num_envs: usize,
        max_episode_steps: u32,
        seed: Option<u64>,
    ) -> PyResult<VecEnvCore> {
        if num_envs == 0 {
            return Err(PyValueError::new_err("num_envs must be at least 1"));
        }
        if max_episode_steps == 0 {
            return Err(PyValueError::new_err(
                "max_episode_steps must be at least 1",
            ));
        }
        let s = scenario.inner.clone();
        let layout = Arc::new(Layout::of(&s));
        let base = seed.unwrap_or(s.seed());
        let seeds: Vec<u64> = (0..num_envs as u64).map(|i| base.wrapping_add(i)).collect();
        Ok(VecEnvCore {
            sims: new_sims(&s, &seeds)?,
            at: vec![layout.start; num_envs],
            steps: vec![0; num_envs],
            ended: vec![false; num_envs],
            layout,
            max_steps: max_episode_steps,
        })
    }

    /// Resets every environment to the start; with `seed`, environment `i`
    /// is seeded `seed + i`. Writes the observations into `obs`.
    #[pyo3(signature = (obs, seed = None))]
    fn reset(&mut self, obs: &Bound<'_, PyArray1<i64>>, seed: Option<u64>) -> PyResult<()> {
        if let Some(seed) = seed {
            let seeds: Vec<u64> = (0..self.at.len() as u64)
                .map(|i| seed.wrapping_add(i))
                .collect();
            let s = self.sims.borrow_owner().clone();
            self.sims = new_sims(&s, &seeds)?;
        }
        self.at.fill(self.layout.start);
        self.steps.fill(0);
        self.ended.fill(false);
        let mut o = obs
            .try_readwrite()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let o = o
            .as_slice_mut()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        check_len("obs", o.len(), self.at.len())?;
        o.fill(i64::from(self.layout.start));
        Ok(())
    }

    /// Steps every environment with `actions` (int64, one per environment)
    /// and writes the results into the preallocated arrays. Releases the
    /// GIL while the environments run.
    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        py: Python<'_>,
        actions: PyReadonlyArray1<'_, i64>,
        obs: &Bound<'_, PyArray1<i64>>,
        reward: &Bound<'_, PyArray1<f64>>,
        terminated: &Bound<'_, PyArray1<bool>>,
        truncated: &Bound<'_, PyArray1<bool>>,
        invalid: &Bound<'_, PyArray1<bool>>,
        success: &Bound<'_, PyArray1<bool>>,
    ) -> PyResult<()> {
        let n = self.at.len();
        let actions = actions
            .as_slice()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        check_len("actions", actions.len(), n)?;
        let err = |e: numpy::BorrowError| PyValueError::new_err(e.to_string());
        let (mut o, mut r, mut te, mut tr, mut iv, mut su) = (
            obs.try_readwrite().map_err(err)?,
            reward.try_readwrite().map_err(err)?,
            terminated.try_readwrite().map_err(err)?,
            truncated.try_readwrite().map_err(err)?,
            invalid.try_readwrite().map_err(err)?,
            success.try_readwrite().map_err(err)?,
        );
        let slice = |e: numpy::AsSliceError| PyValueError::new_err(e.to_string());
        let out = Out {
            obs: o.as_slice_mut().map_err(slice)?,
            reward: r.as_slice_mut().map_err(slice)?,
            terminated: te.as_slice_mut().map_err(slice)?,
            truncated: tr.as_slice_mut().map_err(slice)?,
            invalid: iv.as_slice_mut().map_err(slice)?,
            success: su.as_slice_mut().map_err(slice)?,
        };
        for (name, len) in [
            ("obs", out.obs.len()),
            ("reward", out.reward.len()),
            ("terminated", out.terminated.len()),
            ("truncated", out.truncated.len()),
            ("invalid", out.invalid.len()),
            ("success", out.success.len()),
        ] {
            check_len(name, len, n)?;
        }
        let (layout, max_steps) = (&*self.layout, self.max_steps);
        let (at, steps, ended) = (&mut self.at, &mut self.steps, &mut self.ended);
        let result: Result<(), String> = py.detach(|| {
            self.sims.with_dependent_mut(|_, sims| {
                sims.par_iter_mut()
                    .zip(at.par_iter_mut())
                    .zip(steps.par_iter_mut())
                    .zip(ended.par_iter_mut())
                    .zip(actions.par_iter())
                    .zip(out.obs.par_iter_mut())
                    .zip(out.reward.par_iter_mut())
                    .zip(out.terminated.par_iter_mut())
                    .zip(out.truncated.par_iter_mut())
                    .zip(out.invalid.par_iter_mut())
                    .zip(out.success.par_iter_mut())
                    .with_min_len(64)
                    .try_for_each(
                        |((((((((((sim, at), steps), ended), &a), o), r), te), tr), iv), su)| {
                            let one = advance(layout, sim, (at, steps, ended), a, max_steps)?;
                            (*o, *r, *te, *tr, *iv, *su) = one;
                            Ok(())
                        },
                    )
            })
        });
        result.map_err(pyo3::exceptions::PyRuntimeError::new_err)
    }

    /// The number of environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.at.len()
    }

    /// The size of each action space.
    #[getter]
    fn width(&self) -> usize {
        self.layout.width
    }

    /// The number of via-points.
    #[getter]
    fn states(&self) -> usize {
        self.layout.goal.len()
    }
}

/// One environment of a batch: the step after an episode ended resets it
/// (`NEXT_STEP`), any other step acts. Returns `(obs, reward, terminated,
/// truncated, invalid, success)`.
fn advance(
    layout: &Layout,
    sim: &mut Simulator<'_>,
    (at, steps, ended): (&mut u32, &mut u32, &mut bool),
    action: i64,
    max_steps: u32,
) -> Result<(i64, f64, bool, bool, bool, bool), String> {
    if *ended {
        *at = layout.start;
        *steps = 0;
        *ended = false;
        return Ok((i64::from(*at), 0.0, false, false, false, false));
    }
    let s = step_one(layout, sim, *at, action)?;
    *steps += 1;
    *at = s.at;
    let truncated = !s.terminated && *steps >= max_steps;
    *ended = s.terminated || truncated;
    Ok((
        i64::from(s.at),
        s.reward,
        s.terminated,
        truncated,
        s.invalid,
        s.success,
    ))
}

fn check_len(name: &str, got: usize, want: usize) -> PyResult<()> {
    if got == want {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "{name} has {got} entries, expected one per environment ({want})"
        )))
    }
}
