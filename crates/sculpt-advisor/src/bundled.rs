//! The bundled scenarios: a fixed list of names, each mapped by the server
//! to `scenarios/NAME.ron` under the repository root.

use std::path::{Path, PathBuf};

use axum::http::StatusCode;

use crate::error::ApiError;

/// The names of the bundled scenarios, in the order the page lists them.
pub const BUNDLED: [&str; 8] = [
    "paper",
    "adversarial",
    "naive-loop",
    "learnt-p",
    "patrol",
    "pbrs",
    "feature-target",
    "turtlebot3",
];

/// The file of the bundled scenario `name`, or 422 `unknown_scenario`.
/// Only names of [`BUNDLED`] map to a file; anything else is refused
/// before a path is formed.
pub(crate) fn path(root: &Path, name: &str) -> Result<PathBuf, ApiError> {
    match BUNDLED.iter().find(|b| **b == name) {
        Some(known) => Ok(root.join("scenarios").join(format!("{known}.ron"))),
        None => Err(ApiError::new(
            StatusCode::UNPROCESSABLE_ENTITY,
            crate::error::ServerCode::UnknownScenario,
            format!(
                "there is no bundled scenario {:?}",
                name.chars().take(60).collect::<String>()
            ),
        )
        .with_hint(format!("the bundled scenarios are {}", BUNDLED.join(", ")))),
    }
}
