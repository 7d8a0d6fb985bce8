//! The bundled scenarios (`scenarios/` of the repository), embedded in the
//! module so an installed package needs no checkout. Scenario files name
//! their maps by relative paths, so the files are written once into a cache
//! folder (`$SCULPT_CACHE`, else `$XDG_CACHE_HOME/sculpt`, else
//! `~/.cache/sculpt`, else the temporary folder), under the package
//! version, and loaded from there.

use std::path::PathBuf;

use pyo3::prelude::*;
use sculpt_scenario::{Scenario, ScenarioError};

macro_rules! file {
    ($path:literal) => {
        (
            $path,
            include_bytes!(concat!("../../../scenarios/", $path)).as_slice(),
        )
    };
}

/// Every embedded file, by its path under `scenarios/`.
const FILES: &[(&str, &[u8])] = &[
    file!("paper.ron"),
    file!("adversarial.ron"),
    file!("turtlebot3.ron"),
    file!("generated.ron"),
    file!("worlds/paper/map-0.txt"),
    file!("worlds/paper/map-1.txt"),
    file!("worlds/paper/map-2.txt"),
    file!("worlds/paper/map-3.txt"),
    file!("worlds/paper/points.txt"),
    file!("maps/turtlebot3_world/map.yaml"),
    file!("maps/turtlebot3_world/map.pgm"),
    file!("maps/turtlebot3_world/README.md"),
    file!("sweeps/advice-speedup.ron"),
];

/// The bundled sweeps' names (`scenarios/sweeps/NAME.ron`).
pub(crate) const SWEEPS: [&str; 1] = ["advice-speedup"];

/// The path of bundled sweep `name`, written out with the scenarios it
/// names.
pub(crate) fn sweep_path(name: &str) -> Result<PathBuf, String> {
    if !SWEEPS.contains(&name) {
        return Err(format!(
            "no bundled sweep named {name:?}; the bundled ones are {}",
            SWEEPS.join(", ")
        ));
    }
    let root = materialise().map_err(|e| {
        format!(
            "cannot write the bundled scenarios to {}: {e}",
            cache_root().display()
        )
    })?;
    Ok(root.join("sweeps").join(format!("{name}.ron")))
}

/// The bundled scenarios' names.
pub(crate) const NAMES: [&str; 4] = ["paper", "adversarial", "turtlebot3", "generated"];

fn cache_root() -> PathBuf {
    let base = std::env::var_os("SCULPT_CACHE")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("XDG_CACHE_HOME").map(|d| PathBuf::from(d).join("sculpt")))
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache/sculpt")))
        .unwrap_or_else(|| std::env::temp_dir().join("sculpt"));
    base.join(env!("CARGO_PKG_VERSION")).join("scenarios")
}

/// Writes the embedded files where they are missing or differ (each to a
/// temporary name, then renamed, so concurrent imports never see half a
/// file) and returns the folder.
fn materialise() -> std::io::Result<PathBuf> {
    let root = cache_root();
    for (path, bytes) in FILES {
        let dest = root.join(path);
        if std::fs::read(&dest).is_ok_and(|b| b == *bytes) {
            continue;
        }
        let dir = dest.parent().expect("a file under the root");
        std::fs::create_dir_all(dir)?;
        let tmp = dir.join(format!(
            ".{}.{}.tmp",
            dest.file_name().and_then(|n| n.to_str()).unwrap_or("file"),
            std::process::id()
        ));
        std::fs::write(&tmp, bytes)?;
        std::fs::rename(&tmp, &dest)?;
    }
    Ok(root)
}

/// The path of bundled scenario `name` (one of [`NAMES`]), written out.
pub(crate) fn path_of(name: &str) -> Result<PathBuf, String> {
    if !NAMES.contains(&name) {
        return Err(format!(
            "no bundled scenario named {name:?}; the bundled ones are {}",
            NAMES.join(", ")
        ));
    }
    let root = materialise().map_err(|e| {
        format!(
            "cannot write the bundled scenarios to {}: {e}",
            cache_root().display()
        )
    })?;
    Ok(root.join(format!("{name}.ron")))
}

/// Loads bundled scenario `name`.
pub(crate) fn scenario(name: &str) -> Result<Scenario, ScenarioError> {
    let path = path_of(name).map_err(|e| ScenarioError::Read {
        file: PathBuf::from(format!("{name}.ron")),
        source: std::io::Error::other(e),
    })?;
    Scenario::load(path)
}

/// `sculpt.bundled_path(name)`: where bundled scenario `name` ("paper",
/// "adversarial", "turtlebot3", "generated") is on disk, written there on
/// first use.
#[pyfunction]
pub(crate) fn bundled_path(name: &str) -> PyResult<String> {
    path_of(name)
        .map(|p| p.display().to_string())
        .map_err(pyo3::exceptions::PyValueError::new_err)
}
