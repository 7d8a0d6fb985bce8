//! `sculpt._sculpt`: the Rust half of the `sculpt` Python package.
//!
//! A thin face over the Rust crates, no engine logic of its own:
//! `scenario` loads, parses and replays scenario files; `learner` is
//! LEARN-WITH-USER-REWARDS on a scenario's world with numpy views of its
//! tables; `env` steps the seeded simulator for the Gymnasium
//! environments (one, or a batch in one call); `reward` freezes the
//! bounded composite reward for any agent; `render` draws a world as text
//! or as an RGB array. The Python package (`python/sculpt`) adds the
//! Gymnasium classes, the registration and the wrappers.
//!
//! Errors never cross as panics: bad input raises a Python exception that
//! names the value (`ScenarioError` for files, `ValueError`, `KeyError`
//! for unknown names, `IndexError`). Long computations release the GIL.

use pyo3::prelude::*;

mod bundled;
mod env;
mod learner;
mod names;
mod render;
mod reward;
mod scenario;
mod sweep;

/// An exception of `sculpt.errors` (defined in Python, so that it
/// pickles across processes), built from `args`.
pub(crate) fn raise<'py, A>(py: Python<'py>, class: &str, args: A) -> PyErr
where
    A: pyo3::call::PyCallArgs<'py>,
{
    let made = py
        .import("sculpt.errors")
        .and_then(|m| m.getattr(class))
        .and_then(|c| c.call1(args));
    match made {
        Ok(value) => PyErr::from_value(value),
        Err(e) => e,
    }
}

/// A Rust value as Python data: serialised to JSON and read back with
/// `json.loads`, so the dicts and lists are exactly what the JSON
/// documents (and their schemas) say.
pub(crate) fn to_python<T: serde::Serialize>(py: Python<'_>, value: &T) -> PyResult<Py<PyAny>> {
    let text = serde_json::to_string(value)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    let json = py.import("json")?;
    Ok(json.call_method1("loads", (text,))?.unbind())
}

/// `sculpt.reproduce_paper(seeds=200)`: the paper's experiment
/// (`cargo xtask reproduce-paper` without the files) as data: the claims,
/// the scale table, the studies.
#[pyfunction]
#[pyo3(signature = (seeds = 200))]
fn reproduce_paper(py: Python<'_>, seeds: usize) -> PyResult<Py<PyAny>> {
    if seeds == 0 {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "seeds must be at least 1",
        ));
    }
    let load = |name: &str| bundled::scenario(name).map_err(scenario::error);
    let (paper, adversarial, turtlebot, generated) = (
        load("paper")?,
        load("adversarial")?,
        load("turtlebot3")?,
        load("generated")?,
    );
    let run = py.detach(|| {
        let mut config = sculpt_experiment::Config::paper();
        config.budget.seeds = seeds;
        config.robustness.seeds = config.robustness.seeds.min(seeds);
        let inputs = sculpt_experiment::Inputs {
            paper: &paper,
            adversarial: &adversarial,
            more: vec![
                ("TurtleBot3 world", &turtlebot),
                ("generated world (seed 1)", &generated),
            ],
        };
        sculpt_experiment::PaperRun::run(&inputs, &config, &|_, _, _| {})
    });
    let run = run.map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    to_python(py, &run)
}

#[pymodule]
fn _sculpt(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<learner::Learner>()?;
    m.add_class::<env::EnvCore>()?;
    m.add_class::<env::VecEnvCore>()?;
    m.add_class::<reward::CompositeReward>()?;
    m.add_function(wrap_pyfunction!(reproduce_paper, m)?)?;
    m.add_function(wrap_pyfunction!(bundled::bundled_path, m)?)?;
    m.add_function(wrap_pyfunction!(render::render_ansi, m)?)?;
    m.add_function(wrap_pyfunction!(render::render_rgb, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_manifest, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_shard, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_merge, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::bundled_sweep_path, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
