//! `cargo xtask check`: every scenario under `scenarios/`, each of which
//! must have expectations.

use std::path::PathBuf;

use crate::run::{Require, replay_all};
use crate::{Failure, flags};

impl flags::Check {
    pub(crate) fn run(self) -> Result<(), Failure> {
        let dir = project_root().join("scenarios");
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .map_err(|e| Failure::input(anyhow::anyhow!("cannot list {}: {e}", dir.display())))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "ron"))
            .collect();
        files.sort();
        if files.is_empty() {
            return Err(Failure::input(anyhow::anyhow!(
                "no scenarios in {}",
                dir.display()
            )));
        }
        replay_all(&files, None, Require::Expectations)?;
        crate::say!("{} scenarios checked", files.len());
        Ok(())
    }
}

/// The workspace root (the folder above `xtask/`).
pub(crate) fn project_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}
