//! Via-points by name: the binding's lookups, with the CLI's hints.

use pyo3::exceptions::{PyKeyError, PyValueError};
use pyo3::prelude::*;
use sculpt_advice::StateId;
use sculpt_scenario::Scenario;

/// The via-point named `name`, or a `KeyError` naming it and the closest
/// names.
pub(crate) fn state(s: &Scenario, name: &str) -> PyResult<StateId> {
    s.world()
        .via_point_id(name)
        .map(|v| StateId(v.0))
        .map_err(|_| {
            let names = s.world().via_points().iter().map(|v| v.name.as_str());
            let closest: Vec<String> = sculpt_topo::closest_names(name, names)
                .into_iter()
                .take(3)
                .map(|n| n.to_string())
                .collect();
            PyKeyError::new_err(format!(
                "{}: no via-point named {name:?}{}",
                s.name(),
                if closest.is_empty() {
                    String::new()
                } else {
                    format!(" (did you mean {}?)", closest.join(", "))
                }
            ))
        })
}

/// The name of via-point `s`.
pub(crate) fn name(sc: &Scenario, s: StateId) -> String {
    sc.state_name(s).to_string()
}

/// The pair `(from, to)` by names, or a `ValueError` listing what is
/// applicable at `from`.
pub(crate) fn pair(s: &Scenario, from: &str, to: &str) -> PyResult<sculpt_advice::PairId> {
    let (a, b) = (state(s, from)?, state(s, to)?);
    s.graph().pair(a, b).ok_or_else(|| {
        let applicable: Vec<String> = s
            .graph()
            .pairs(a)
            .map(|k| name(s, s.graph().target(sculpt_advice::PairId(k as u32))))
            .collect();
        PyValueError::new_err(format!(
            "{}: the controller of {to} is not applicable at {from} (applicable there: {})",
            s.name(),
            if applicable.is_empty() {
                "none".to_string()
            } else {
                applicable.join(", ")
            }
        ))
    })
}

/// A finite, non-negative parameter, or a `ValueError` naming it.
pub(crate) fn non_negative(name: &str, x: f64) -> PyResult<f64> {
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err(PyValueError::new_err(format!(
            "{name} must be a finite number ≥ 0, got {x}"
        )))
    }
}
