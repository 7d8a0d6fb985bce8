//! The simulator behind the Gymnasium environments and the SB3 `VecEnv`:
//! one environment ([`EnvCore`]) or a batch stepped in one call
//! ([`VecEnvCore`]). The step itself (action index → controller, the seeded
//! success draw, task and user reward, termination, the mask, truncation
//! and autoreset) is `sculpt_learn::EnvLayout`'s; this module converts.

use std::sync::Arc;

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use rayon::prelude::*;
use sculpt_advice::StateId;
use sculpt_learn::{Autoreset, EnvLayout, Episode};
use sculpt_scenario::Scenario as RustScenario;
use sculpt_topo::Simulator;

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

fn layout_of(s: &RustScenario) -> EnvLayout {
    EnvLayout::new(s.graph(), s.task())
}

fn runtime(e: sculpt_learn::LearnError) -> PyErr {
    pyo3::exceptions::PyRuntimeError::new_err(e.to_string())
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
    layout: Arc<EnvLayout>,
    at: StateId,
}

#[pymethods]
impl EnvCore {
    #[new]
    #[pyo3(signature = (scenario, seed = None))]
    fn new(scenario: &Scenario, seed: Option<u64>) -> PyResult<EnvCore> {
        let s = scenario.inner.clone();
        let layout = Arc::new(layout_of(&s));
        let start = layout.start();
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
        self.at = self.layout.start();
        Ok(self.at.0)
    }

    /// Executes action `action` (an index into `actions(state)`): `(state,
    /// reward, terminated, success, invalid)`.
    fn step(&mut self, action: i64) -> PyResult<(u32, f64, bool, bool, bool)> {
        let (layout, at) = (&self.layout, self.at);
        let r = self
            .sims
            .with_dependent_mut(|_, sims| layout.step(&mut sims[0], at, action, None))
            .map_err(runtime)?;
        self.at = r.at;
        Ok((r.at.0, r.task_reward, r.terminated, r.success, r.invalid))
    }

    /// The via-point the robot is at.
    #[getter]
    fn state(&self) -> u32 {
        self.at.0
    }

    /// Puts the robot at via-point `state` (for agents that plan from
    /// chosen states).
    fn set_state(&mut self, state: u32) -> PyResult<()> {
        check_state(&self.layout, state)?;
        self.at = StateId(state);
        Ok(())
    }

    /// The size of the action space (the largest out-degree).
    #[getter]
    fn width(&self) -> usize {
        self.layout.width()
    }

    /// The number of via-points.
    #[getter]
    fn states(&self) -> usize {
        self.layout.states()
    }

    /// Target via-point (index) of each action at `state`.
    fn action_targets(&self, state: u32) -> PyResult<Vec<u32>> {
        check_state(&self.layout, state)?;
        Ok(self.layout.targets(StateId(state)).to_vec())
    }

    /// Which of the `width` actions exist at `state` (int8, 1 = exists:
    /// Gymnasium's `Discrete.sample(mask=…)` convention).
    fn action_mask<'py>(&self, py: Python<'py>, state: u32) -> PyResult<Bound<'py, PyArray1<i8>>> {
        check_state(&self.layout, state)?;
        let mut m = vec![0i8; self.layout.width()];
        self.layout.mask_into(StateId(state), &mut m);
        Ok(PyArray1::from_vec(py, m))
    }

    /// The pair index of action `action` at `state` (None if invalid).
    fn pair_of(&self, state: u32, action: i64) -> PyResult<Option<usize>> {
        check_state(&self.layout, state)?;
        Ok(self.layout.pair_of(StateId(state), action).map(|k| k.get()))
    }

    /// Whether `state` is a goal.
    fn is_goal(&self, state: u32) -> PyResult<bool> {
        check_state(&self.layout, state)?;
        Ok(self.layout.is_goal(StateId(state)))
    }
}

fn check_state(layout: &EnvLayout, state: u32) -> PyResult<()> {
    if layout.contains(StateId(state)) {
        Ok(())
    } else {
        Err(PyIndexError::new_err(format!(
            "state {state} out of range: the world has {} via-points",
            layout.states()
        )))
    }
}

/// `n` environments of one scenario stepped together, in Rust, in
/// parallel (rayon), with Gymnasium's `NEXT_STEP` autoreset (the step after
/// an episode ended resets that environment: its observation is the start,
/// reward 0, not terminated) or SB3's same-step autoreset (the step that
/// ends an episode resets it and reports the terminal observation), and
/// optionally a frozen user reward added on success.
#[pyclass(module = "sculpt._sculpt")]
pub struct VecEnvCore {
    sims: SimCell,
    layout: Arc<EnvLayout>,
    episodes: Vec<Episode>,
    max_steps: u32,
    mode: Autoreset,
    user_reward: Option<Vec<f64>>,
}

/// Batches of at least this many environments are stepped in parallel
/// (rayon); smaller ones on the calling thread.
const PARALLEL_FROM: usize = 512;

/// The buffers one batched step writes.
struct Out<'a> {
    obs: &'a mut [i64],
    reward: &'a mut [f64],
    terminated: &'a mut [bool],
    truncated: &'a mut [bool],
    invalid: &'a mut [bool],
    success: &'a mut [bool],
    /// The terminal observation (same-step autoreset), −1 where none.
    terminal: &'a mut [i64],
}

/// One environment's slots of [`Out`].
type Slots<'a> = (
    &'a mut i64,
    &'a mut f64,
    &'a mut bool,
    &'a mut bool,
    &'a mut bool,
    &'a mut bool,
    &'a mut i64,
);

#[pymethods]
impl VecEnvCore {
    #[new]
    #[pyo3(signature = (scenario, max_episode_steps, seeds, same_step = false, user_reward = None))]
    fn new(
        scenario: &Scenario,
        max_episode_steps: u32,
        seeds: Vec<u64>,
        same_step: bool,
        user_reward: Option<Vec<f64>>,
    ) -> PyResult<VecEnvCore> {
        if seeds.is_empty() {
            return Err(PyValueError::new_err(
                "num_envs must be at least 1 (one seed per environment)",
            ));
        }
        if max_episode_steps == 0 {
            return Err(PyValueError::new_err(
                "max_episode_steps must be at least 1",
            ));
        }
        let s = scenario.inner.clone();
        let layout = Arc::new(layout_of(&s));
        if let Some(u) = &user_reward {
            check_len("user_reward (one per pair)", u.len(), layout.pairs())?;
        }
        Ok(VecEnvCore {
            sims: new_sims(&s, &seeds)?,
            episodes: vec![layout.episode(); seeds.len()],
            layout,
            max_steps: max_episode_steps,
            mode: if same_step {
                Autoreset::SameStep
            } else {
                Autoreset::NextStep
            },
            user_reward,
        })
    }

    /// Resets every environment to the start; with `seeds` (one per
    /// environment) each simulator restarts its random stream. Writes the
    /// observations into `obs`.
    #[pyo3(signature = (obs, seeds = None))]
    fn reset(&mut self, obs: &Bound<'_, PyArray1<i64>>, seeds: Option<Vec<u64>>) -> PyResult<()> {
        let n = self.episodes.len();
        if let Some(seeds) = seeds {
            check_len("seeds", seeds.len(), n)?;
            let s = self.sims.borrow_owner().clone();
            self.sims = new_sims(&s, &seeds)?;
        }
        self.episodes.fill(self.layout.episode());
        let mut o = obs
            .try_readwrite()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let o = o
            .as_slice_mut()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        check_len("obs", o.len(), n)?;
        o.fill(i64::from(self.layout.start().0));
        Ok(())
    }

    /// Steps every environment with `actions` (int64, one per environment)
    /// and writes the results into the preallocated arrays (`terminal`:
    /// the terminal observation of a same-step autoreset, −1 where none).
    /// Releases the GIL while the environments run.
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
        terminal: &Bound<'_, PyArray1<i64>>,
    ) -> PyResult<()> {
        let n = self.episodes.len();
        let actions = actions
            .as_slice()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        check_len("actions", actions.len(), n)?;
        let err = |e: numpy::BorrowError| PyValueError::new_err(e.to_string());
        let (mut o, mut r, mut te, mut tr, mut iv, mut su, mut tm) = (
            obs.try_readwrite().map_err(err)?,
            reward.try_readwrite().map_err(err)?,
            terminated.try_readwrite().map_err(err)?,
            truncated.try_readwrite().map_err(err)?,
            invalid.try_readwrite().map_err(err)?,
            success.try_readwrite().map_err(err)?,
            terminal.try_readwrite().map_err(err)?,
        );
        let slice = |e: numpy::AsSliceError| PyValueError::new_err(e.to_string());
        let out = Out {
            obs: o.as_slice_mut().map_err(slice)?,
            reward: r.as_slice_mut().map_err(slice)?,
            terminated: te.as_slice_mut().map_err(slice)?,
            truncated: tr.as_slice_mut().map_err(slice)?,
            invalid: iv.as_slice_mut().map_err(slice)?,
            success: su.as_slice_mut().map_err(slice)?,
            terminal: tm.as_slice_mut().map_err(slice)?,
        };
        for (name, len) in [
            ("obs", out.obs.len()),
            ("reward", out.reward.len()),
            ("terminated", out.terminated.len()),
            ("truncated", out.truncated.len()),
            ("invalid", out.invalid.len()),
            ("success", out.success.len()),
            ("terminal", out.terminal.len()),
        ] {
            check_len(name, len, n)?;
        }
        let batch = Batch {
            layout: &self.layout,
            max_steps: self.max_steps,
            mode: self.mode,
            user: self.user_reward.as_deref(),
        };
        let episodes = &mut self.episodes;
        let result = py.detach(|| {
            self.sims
                .with_dependent_mut(|_, sims| batch.run(sims, episodes, actions, out))
        });
        result.map_err(runtime)
    }

    /// Writes the action masks of every environment's current via-point
    /// into `masks` (int8, `(num_envs, width)`).
    fn masks_into(&self, masks: &Bound<'_, PyArray2<i8>>) -> PyResult<()> {
        let mut m = masks
            .try_readwrite()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let m = m
            .as_slice_mut()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let w = self.layout.width();
        check_len("masks", m.len(), self.episodes.len() * w)?;
        for (row, ep) in m.chunks_mut(w.max(1)).zip(&self.episodes) {
            self.layout.mask_into(ep.at, row);
        }
        Ok(())
    }

    /// The via-point each environment's robot is at.
    fn states_now(&self) -> Vec<u32> {
        self.episodes.iter().map(|e| e.at.0).collect()
    }

    /// The number of environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.episodes.len()
    }

    /// The size of each action space.
    #[getter]
    fn width(&self) -> usize {
        self.layout.width()
    }

    /// The number of via-points.
    #[getter]
    fn states(&self) -> usize {
        self.layout.states()
    }
}

/// What every environment of a batched step shares.
struct Batch<'a> {
    layout: &'a EnvLayout,
    max_steps: u32,
    mode: Autoreset,
    user: Option<&'a [f64]>,
}

impl Batch<'_> {
    fn one(
        &self,
        sim: &mut Simulator<'_>,
        ep: &mut Episode,
        action: i64,
        slots: Slots<'_>,
    ) -> Result<(), sculpt_learn::LearnError> {
        let r = self
            .layout
            .advance(sim, ep, action, self.max_steps, self.mode, self.user)?;
        write(r, slots);
        Ok(())
    }

    /// Steps every environment into `out`: on the calling thread below
    /// [`PARALLEL_FROM`] environments, else on rayon's pool.
    fn run(
        &self,
        sims: &mut [Simulator<'_>],
        episodes: &mut [Episode],
        actions: &[i64],
        out: Out<'_>,
    ) -> Result<(), sculpt_learn::LearnError> {
        let n = episodes.len();
        if n < PARALLEL_FROM {
            // A small batch steps in a few microseconds: waking rayon's
            // pool would cost more, and its spinning workers would take
            // the cores from the learner (torch).
            for i in 0..n {
                let slots = (
                    &mut out.obs[i],
                    &mut out.reward[i],
                    &mut out.terminated[i],
                    &mut out.truncated[i],
                    &mut out.invalid[i],
                    &mut out.success[i],
                    &mut out.terminal[i],
                );
                self.one(&mut sims[i], &mut episodes[i], actions[i], slots)?;
            }
            return Ok(());
        }
        let slots = out
            .obs
            .par_iter_mut()
            .zip(out.reward.par_iter_mut())
            .zip(out.terminated.par_iter_mut())
            .zip(out.truncated.par_iter_mut())
            .zip(out.invalid.par_iter_mut())
            .zip(out.success.par_iter_mut())
            .zip(out.terminal.par_iter_mut())
            .map(|((((((o, r), te), tr), iv), su), tm)| (o, r, te, tr, iv, su, tm));
        sims.par_iter_mut()
            .zip(episodes.par_iter_mut())
            .zip(actions.par_iter())
            .zip(slots)
            .with_min_len(64)
            .try_for_each(|(((sim, ep), &a), slots): (_, Slots<'_>)| self.one(sim, ep, a, slots))
    }
}

/// One environment's result into its slots of the buffers.
fn write(one: sculpt_learn::Advanced, (o, r, te, tr, iv, su, tm): Slots<'_>) {
    *o = i64::from(one.obs.0);
    *tr = one.truncated;
    *tm = one.terminal.map_or(-1, |t| i64::from(t.0));
    match one.step {
        Some(s) => {
            *r = s.reward();
            *te = s.terminated;
            *iv = s.invalid;
            *su = s.success;
        }
        None => {
            *r = 0.0;
            *te = false;
            *iv = false;
            *su = false;
        }
    }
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
