//! Via-points by name: the binding's lookups, with the CLI's hints.

use pyo3::exceptions::{PyKeyError, PyValueError};
use pyo3::prelude::*;
use sculpt_advice::StateId;
use sculpt_scenario::{Refusal, Scenario, by_name};

/// A refusal of sculpt-scenario's `by_name` as a Python exception, the
/// scenario's name first: an unknown name is a `KeyError`, the rest
/// `ValueError`s.
pub(crate) fn refused(s: &Scenario, r: Refusal) -> PyErr {
    let text = format!("{}: {r}", s.name());
    match r {
        Refusal::UnknownViaPoint { .. } => PyKeyError::new_err(text),
        _ => PyValueError::new_err(text),
    }
}

/// The via-point named `name`, or a `KeyError` naming it and the closest
/// names.
pub(crate) fn state(s: &Scenario, name: &str) -> PyResult<StateId> {
    by_name::via_point(s.world(), name).map_err(|r| refused(s, r))
}

/// The name of via-point `s`.
pub(crate) fn name(sc: &Scenario, s: StateId) -> String {
    sc.state_name(s).to_string()
}

/// The pair `(from, to)` by names, or a `ValueError` listing what is
/// applicable at `from` (a `KeyError` for an unknown name).
pub(crate) fn pair(s: &Scenario, from: &str, to: &str) -> PyResult<sculpt_advice::PairId> {
    let (a, b) = (state(s, from)?, state(s, to)?);
    s.graph()
        .pair(a, b)
        .ok_or_else(|| refused(s, Refusal::not_applicable(s.world(), s.graph(), a, b)))
}
