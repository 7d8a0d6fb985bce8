//! `cargo xtask path`: the harmonic controller's cell path.

use std::io::Write;

use sculpt_harmonic::{DirectSolver, HarmonicError};

use crate::{Failure, flags, load_grid, parse_cell};

impl flags::Path {
    pub(crate) fn run(self) -> Result<(), Failure> {
        let grid = load_grid(&self.map)?;
        let goal = parse_cell("goal", &self.goal)?;
        let start = parse_cell("start", &self.start)?;
        let context =
            |e: HarmonicError| anyhow::Error::new(e).context(format!("map {}", self.map.display()));
        let solver = DirectSolver::new(&grid).map_err(|e| Failure::input(context(e)))?;
        let field = solver
            .field(&[goal])
            .map_err(|e| Failure::input(context(e)))?;
        let path = field.descend(start).map_err(|e| match e {
            HarmonicError::Unreachable { .. }
            | HarmonicError::Underflow { .. }
            | HarmonicError::Stalled { .. } => Failure::negative(context(e)),
            other => Failure::input(context(other)),
        })?;
        let mut text = String::with_capacity(path.cells.len() * 8);
        for c in &path.cells {
            text.push_str(&format!("{},{}\n", c.row, c.col));
        }
        let _ = std::io::stdout().lock().write_all(text.as_bytes());
        eprintln!(
            "{} cells, length {:.3} cells",
            path.cells.len(),
            path.length
        );
        Ok(())
    }
}
